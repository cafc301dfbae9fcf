// Bond, Galilei and Froude numbers and their warnings (docs/damping.md), the liquid fields of the
// tank file (name table, viscosity, surface tension) and the refusal of g = 0 (exit 2).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "coupling/flow_regime.hpp"
#include "fem/errors.hpp"
#include "io/formats/liquid_table.hpp"
#include "io/formats/tank_file.hpp"
#include "tests/temp_dir.hpp"
#include "tests/cli_harness.hpp"

namespace sloshfem {
namespace {

const Eigen::VectorXd kLambda = (Eigen::VectorXd(2) << 1.7, 1.7).finished();

TEST(FlowRegime, BondNumberOfAnUprightCylinder) {
  // L = sqrt(A / pi) = R for a circular free surface.
  const FlowRegime f = flow_regime(1000.0, 9.81, M_PI * 4.0, kLambda, 0.0728, 1e-6);
  EXPECT_NEAR(f.length, 2.0, 1e-14);
  ASSERT_TRUE(f.bond_number.has_value());
  EXPECT_NEAR(*f.bond_number, 1000.0 * 9.81 * 4.0 / 0.0728, 1e-9 * *f.bond_number);
  EXPECT_NEAR(*f.galilei_number, std::sqrt(9.81 * 8.0) / 1e-6, 1e-3);
  EXPECT_NEAR(f.froude_frequency(0), 1.7 * 2.0, 1e-14);
  EXPECT_TRUE(f.warnings.empty());
}

TEST(FlowRegime, LowBondNumberWarns) {
  // Bo = rho g R^2 / sigma with R = 1: 50 (questionable) and 5 (invalid).
  const double sigma = 0.0728;
  const FlowRegime q = flow_regime(1000.0, 50.0 * sigma / 1000.0, M_PI, kLambda, sigma, std::nullopt);
  ASSERT_EQ(q.warnings.size(), 1u);
  EXPECT_NE(q.warnings[0].find("questionable"), std::string::npos) << q.warnings[0];
  EXPECT_NEAR(*q.capillary_frequency_shift, 1.7 * 1.7 / 50.0, 1e-12);
  const FlowRegime bad = flow_regime(1000.0, 5.0 * sigma / 1000.0, M_PI, kLambda, sigma, std::nullopt);
  ASSERT_EQ(bad.warnings.size(), 1u);
  EXPECT_NE(bad.warnings[0].find("do not hold"), std::string::npos) << bad.warnings[0];
  // Without a surface tension there is no Bond number and no warning.
  const FlowRegime none = flow_regime(1000.0, 1e-6, M_PI, kLambda, std::nullopt, std::nullopt);
  EXPECT_FALSE(none.bond_number.has_value());
  EXPECT_TRUE(none.warnings.empty());
  EXPECT_THROW(flow_regime(1000.0, 0.0, M_PI, kLambda, sigma, std::nullopt), InputError);
}

std::string tank(const std::string& liquid, const std::string& gravity = "[0, 0, -9.81]") {
  return "tank: {shape: cylinder, radius: 1.0, length: 2.0}\nfill: {height: 1.0}\nliquid: " + liquid +
         "\ngravity: " + gravity + "\n";
}

TEST(FlowRegime, LiquidFieldsOfTheTankFile) {
  const test_support::TempDir tmp("sloshfem_liquid");
  const TankProblem named = read_tank_file(tmp.write("a.yaml", tank("{density: 1141.0, name: lox}")));
  const auto lox = find_liquid("lox");
  ASSERT_TRUE(lox.has_value());
  EXPECT_EQ(named.liquid_name, "lox");
  EXPECT_DOUBLE_EQ(named.kinematic_viscosity.value(), lox->kinematic_viscosity);
  EXPECT_DOUBLE_EQ(named.surface_tension.value(), lox->surface_tension);
  const TankProblem own =
      read_tank_file(tmp.write("b.yaml", tank("{density: 1000.0, name: water, kinematic_viscosity: 2.0e-6}")));
  EXPECT_DOUBLE_EQ(own.kinematic_viscosity.value(), 2.0e-6);
  EXPECT_DOUBLE_EQ(own.surface_tension.value(), find_liquid("water")->surface_tension);
  const TankProblem plain = read_tank_file(tmp.write("c.yaml", tank("{density: 1000.0}")));
  EXPECT_FALSE(plain.kinematic_viscosity.has_value());
  EXPECT_FALSE(plain.surface_tension.has_value());
  for (const char* bad : {"{density: 1000.0, name: unobtainium}", "{density: 1000.0, kinematic_viscosity: -1}",
                          "{density: 1000.0, surface_tension: 0}"}) {
    try {
      read_tank_file(tmp.write("bad.yaml", tank(bad)));
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("liquid."), std::string::npos) << e.what();
    }
  }
  for (const auto& l : liquid_table()) {
    EXPECT_GT(l.kinematic_viscosity, 0.0) << l.name;
    EXPECT_GT(l.surface_tension, 0.0) << l.name;
    EXPECT_FALSE(l.source.empty()) << l.name;
  }
}

TEST(FlowRegime, ZeroGravityExitsWithCode2) {
  const std::string bin = sloshfem::test_support::binary();
  const test_support::TempDir tmp("sloshfem_liquid");
  const std::string file = tmp.write("zero_g.yaml", tank("{density: 1000.0, name: water}", "[0, 0, 0]"));
  const std::string out = tmp.file("out");
  const int status = std::system(("'" + std::string(bin) + "' modes '" + file + "' --out '" + out + "' --quiet > '" +
                                  tmp.file("log") + "' 2>&1")
                                     .c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_FALSE(std::filesystem::exists(out + "/results.json"));
}

}  // namespace
}  // namespace sloshfem
