// The meridian path's exact free-surface rotation moment T (coupling/axisymmetric_coupling.hpp,
// issue 28 deliver 3, left unset before): against the 3-D free_surface_moments of the same
// cylinder, about the liquid cg and about a point off it (the change of point P D^T + D P^T).
// ctest label: slow
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "coupling/vehicle_model.hpp"
#include "io/formats/tank_file.hpp"
#include "io/pipeline/pipeline.hpp"
#include "tests/temp_dir.hpp"

namespace sloshfem {
namespace {

TankAnalysis analyse(const std::string& tank, const std::string& method, const std::string& mesh) {
  const test_support::TempDir tmp("sloshfem_rotation_moment");
  TankAnalysis a;
  a.problem = read_tank_file(tmp.write("tank.yaml", tank + "liquid: {density: 1000.0}\ngravity: [0, 0, -9.81]\nmesh: " +
                                                        mesh + "\nanalysis: {modes: 6, method: " + method + "}\n"));
  run_analysis(a, Stage::coupling);
  return a;
}

Eigen::Matrix3d rotation_about(const TankAnalysis& a, const Eigen::Vector3d& point) {
  LiquidCoupling c = liquid_about_cg(a.coupling);
  c = move_reference_point(c, point);
  EXPECT_TRUE(c.surface_moments && c.surface_moments->rotation);
  return c.surface_moments && c.surface_moments->rotation ? *c.surface_moments->rotation : Eigen::Matrix3d::Zero();
}

void expect_same_rotation_moment(const std::string& name, const std::string& tank, const std::string& mesh_3d) {
  const TankAnalysis meridian = analyse(tank, "axisymmetric", "{accuracy: 1e-5, order: 2, curved: true}");
  const TankAnalysis three_d = analyse(tank, "3d", mesh_3d);
  const Eigen::Vector3d cg = meridian.coupling.frozen_cg;
  for (const Eigen::Vector3d& point : {cg, Eigen::Vector3d(cg + Eigen::Vector3d(0.3, -0.2, 0.7))}) {
    const Eigen::Matrix3d Tm = rotation_about(meridian, point), T3 = rotation_about(three_d, point);
    // On the scale of D(0)(theta, theta), the frozen inertia: about the cg T nearly cancels
    // (0.17 kg m^2 against 1047), and the 3-D value converges to the meridian one there as
    // -0.19, 0.107, 0.153 -> 0.169 at sizes 0.25, 0.15, 0.1.
    const double scale = move_reference_point(liquid_about_cg(meridian.coupling), point).frozen_inertia.norm();
    const double difference = (Tm - T3).norm() / scale;
    std::printf("%s about (%.2f, %.2f, %.2f): meridian T_xx %.6f, 3-D %.6f kg m^2, difference / |I_frozen| %.2e\n",
                name.c_str(), point.x(), point.y(), point.z(), Tm(0, 0), T3(0, 0), difference);
    EXPECT_LT(difference, 2e-4) << name;
    if (point == cg) {  // symmetric in the azimuth, nothing about the axis
      EXPECT_NEAR(Tm(0, 0), Tm(1, 1), 1e-12 * scale) << name;
      EXPECT_NEAR(Tm(2, 2), 0.0, 1e-12 * scale) << name;
    }
  }
}

TEST(MeridianRotationMoment, AgreesWithTheThreeDPathOnACylinder) {
  expect_same_rotation_moment("cylinder", "tank: {shape: cylinder, radius: 1.0, length: 2.0}\nfill: {height: 1.0}\n",
                              "{size: 0.15, order: 2, curved: true}");
}

}  // namespace
}  // namespace sloshfem
