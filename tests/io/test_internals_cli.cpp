// Internal hardware through the `sloshfem` executable: the bundled baffled cylinder analyzes (with
// its ring-baffle damping), and bad internals exit with code 2 and a message naming them.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/cli_harness.hpp"

namespace sloshfem {
namespace {

using test_support::run_sloshfem;
using test_support::slurp;
using test_support::source_path;
using test_support::TempDir;

TEST(InternalsCli, BaffledCylinderAnalyzes) {
  TempDir tmp("sloshfem_internals_cli");
  const auto r = run_sloshfem({"analyze", source_path("data/tanks/baffled_cylinder.yaml"), "--out", tmp.file("out"),
                               "--size", "0.25", "--modes", "4", "--quiet"},
                              tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(tmp.file("out/results.json")));
  ASSERT_GE(j["modes"].size(), 4u);
  // Lower than the bare cylinder's first mode (R = 1, h = 1.5): the upper baffle is 0.45 R deep.
  const double bare = 1.841184 * std::tanh(1.841184 * 1.5);
  const double l1 = j["modes"][0]["lambda"], l2 = j["modes"][1]["lambda"];
  EXPECT_LT(l1, bare);
  EXPECT_LT(std::abs(l1 - l2) / l1, 1e-2) << "the first lateral modes stay a pair";
  // The liquid volume misses the two baffles' wetted parts.
  const double volume = j["liquid"]["volume"];
  const double baffles = 2 * M_PI * (1.0 - 0.64) * 0.03;
  EXPECT_NEAR(volume, M_PI * 1.5 - baffles, 2e-3 * baffles);
  // Miles' ring-baffle damping on the first pair, added to the boundary-layer estimate.
  const nlohmann::json& d = j["damping"]["modes"][0];
  ASSERT_TRUE(d["ring_baffle"].is_number()) << j["damping"].dump();
  EXPECT_GT(double(d["zeta"]), double(d["ring_baffle"]));
  // The bare cylinder's closed forms are no check of a baffled one (they were listed, 19 of 20 failed).
  EXPECT_FALSE(j.contains("validation")) << j["validation"].dump();
}

TEST(InternalsCli, BadInternalsExitTwo) {
  TempDir tmp("sloshfem_internals_cli");
  const std::string head = "tank: {shape: cylinder, radius: 1.0, length: 2.0}\nfill: {height: 1.5}\n"
                           "liquid: {density: 1000}\nmesh: {size: 0.3}\ninternals:\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"  - {type: ring_baffle, height: 1, inner_radius: 0.5, thickness: 0.05, outer_radius: 1.2}\n",
       "internals[0]: the ring baffle sticks out of the tank"},
      {"  - {type: tube, outer_radius: 0.3, inner_radius: 0.2}\n",
       "internals[0]: the tube cuts the liquid into 2 separate pieces"},
      {"  - {type: ring_baffle, height: 1, inner_radius: 0.8}\n", "internals[0].thickness: missing"},
      {"  - {type: tube, outer_radius: 0.3, inner_radius: 0.2, top: 1.7}\n",
       "internals[0]: with the free surface, it cuts the liquid into 2 separate pieces"},
  };
  // The meridian path checks these tanks on their section, --method 3d with booleans: the same refusals.
  for (const char* method : {"auto", "3d"})
    for (const auto& [yaml, expected] : cases) {
      const std::string tank = tmp.write("tank.yaml", head + yaml);
      const auto r = run_sloshfem({"modes", tank, "--method", method, "--out", tmp.file("out"), "--quiet"}, tmp);
      EXPECT_EQ(r.code, 2) << method << ": " << yaml << r.err;
      EXPECT_NE(r.err.find(expected), std::string::npos) << method << ": " << r.err;
      EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
      EXPECT_FALSE(std::filesystem::exists(tmp.file("out"))) << "no half-written outputs";
    }
}

}  // namespace
}  // namespace sloshfem
