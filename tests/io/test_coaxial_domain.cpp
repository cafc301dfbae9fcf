// The coaxial liquid domain (fem/coaxial_section.hpp, fem/liquid_domain.hpp): a tank the meridian
// path takes with its internals is checked on its meridian section and refuses every bad input
// with the message the 3-D domain of booleans gives; its moments and free-surface sections are
// exact; planes across the axis and 3-D meshing still get the tessellated forms.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "fem/liquid_domain.hpp"
#include "io/formats/geometry_input.hpp"
#include "io/formats/tank_file.hpp"
#include "io/pipeline/pipeline_axisymmetric.hpp"

namespace sloshfem {
namespace {

using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

const std::string kCylinder = "tank: {shape: cylinder, radius: 1.0, length: 2.0}\nfill: {height: 1.5}\n"
                              "liquid: {density: 1000}\n";
// A waist of radius 0.6 half-way up: corners of an internal inside the tank do not make it inside.
const std::string kWaist = "tank: {shape: revolution, profile: [[0, 0], [0, 1], [1, 0.6], [2, 1], [2, 0]]}\n"
                           "fill: {height: 1.5}\nliquid: {density: 1000}\n";

TankProblem parse(const std::string& internals, const std::string& head = kCylinder) {
  return parse_tank_text("tank.yaml", head + "internals:\n" + internals);
}

// The InputError of building the domain and its free surface, on the meridian path's coaxial
// domain (`meridian`) or the 3-D one.
std::string domain_error(const std::string& internals, bool meridian, const std::string& head = kCylinder) {
  try {
    const TankProblem p = parse(internals, head);
    const auto g = tank_geometry(p, meridian);
    EXPECT_EQ(is_coaxial_domain(*g), meridian) << internals;
    tank_free_surface(p, *g);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(CoaxialDomain, RefusesWhatTheBooleansRefuse) {
  struct Case {
    std::string yaml, expected, head = kCylinder;
  };
  const std::vector<Case> cases = {
      {"  - {type: ring_baffle, height: 1, inner_radius: 0.5, thickness: 0.05, outer_radius: 1.2}\n",
       "tank.yaml: internals[0]: the ring baffle sticks out of the tank"},
      {"  - {type: tube, outer_radius: 0.75, inner_radius: 0.5, bottom: 0.3, top: 1.7}\n",
       "tank.yaml: internals[0]: the tube sticks out of the tank", kWaist},
      {"  - {type: ring_baffle, height: 1, inner_radius: 0.5, thickness: 0.1}\n"
       "  - {type: disc, height: 1.02, thickness: 0.1, outer_radius: 0.6}\n",
       "tank.yaml: internals[1]: the disc overlaps internal 0"},
      {"  - {type: tube, outer_radius: 0.3, inner_radius: 0.2}\n",
       "tank.yaml: internals[0]: the tube cuts the liquid into 2 separate pieces"},
      // A bored tube from end to end, after a ring that does not cut the liquid.
      {"  - {type: ring_baffle, height: 1.3, inner_radius: 0.5, thickness: 0.05}\n"
       "  - {type: tube, outer_radius: 0.3, inner_radius: 0.2}\n",
       "tank.yaml: internals[1]: the tube cuts the liquid into 2 separate pieces"},
      {"  - {type: tube, outer_radius: 0.3, inner_radius: 0.2, top: 1.7}\n",
       "tank.yaml: internals[0]: with the free surface, it cuts the liquid into 2 separate pieces"},
      // A solid tube standing on the bottom up through the free surface leaves one piece around it.
      {"  - {type: tube, outer_radius: 0.3, top: 1.7}\n", "no error"},
      {"  - {type: ring_baffle, height: 1.2, inner_radius: 0.5, thickness: 0.05}\n", "no error"},
  };
  for (const Case& c : cases) {
    const std::string meridian = domain_error(c.yaml, true, c.head), three_d = domain_error(c.yaml, false, c.head);
    EXPECT_NE(meridian.find(c.expected), std::string::npos) << meridian;
    EXPECT_NE(three_d.find(c.expected), std::string::npos) << three_d;
  }
}

TEST(CoaxialDomain, OnlyCoaxialTanksAlongGravity) {
  const std::string ring = "  - {type: ring_baffle, height: 1, inner_radius: 0.8, thickness: 0.03}\n";
  EXPECT_TRUE(is_coaxial_domain(*tank_geometry(parse(ring))));
  TankProblem p = parse(ring);
  p.method = AnalysisMethod::three_d;
  EXPECT_FALSE(is_coaxial_domain(*tank_geometry(p))) << "--method 3d keeps the booleans";
  p = parse(ring);
  p.gravity = Vector3d(0.1, 0.0, -9.81);
  EXPECT_FALSE(is_coaxial_domain(*tank_geometry(p))) << "gravity across the axis";
  // A tube through a domed end is the 3-D path's.
  const std::string capsule = "tank: {shape: capsule, radius: 1.0, length: 2.0, domes: {bottom: {ellipsoidal: 0.5}, "
                              "top: {ellipsoidal: 0.5}}}\nfill: {height: 1.5}\nliquid: {density: 1000}\n";
  EXPECT_FALSE(is_coaxial_domain(*tank_geometry(parse("  - {type: tube, outer_radius: 0.3, top: 1.0}\n", capsule))));
  EXPECT_TRUE(is_coaxial_domain(*tank_geometry(parse("  - {type: disc, height: 1.0, thickness: 0.05, outer_radius: 0.5}\n", capsule))));
}

// Volume of the liquid below height z in the cylinder R = 1 with a ring on the wall (opening r0,
// heights [a, b]) and a tube through the bottom (radii [t0, t1], top t).
double closed_form_volume(double z, double r0, double a, double b, double t0, double t1, double t) {
  const double ring = kPi * (1.0 - r0 * r0) * std::clamp(z - a, 0.0, b - a);
  const double tube = kPi * (t1 * t1 - t0 * t0) * std::min(z, t);
  return kPi * z - ring - tube;
}

TEST(CoaxialDomain, MomentsSectionsAndTheFillAreExact) {
  const std::string internals = "  - {type: ring_baffle, height: 1.0, inner_radius: 0.8, thickness: 0.04}\n"
                                "  - {type: tube, inner_radius: 0.1, outer_radius: 0.2, top: 0.6}\n";
  const TankProblem p = parse(internals);
  const auto g = tank_geometry(p);
  ASSERT_TRUE(is_coaxial_domain(*g));
  const auto volume = [](double z) { return closed_form_volume(z, 0.8, 0.98, 1.02, 0.1, 0.2, 0.6); };
  for (const double z : {0.3, 0.99, 1.01, 1.5, 2.0}) {
    const Moments m = g->clipped_moments({Vector3d::UnitZ(), z});
    EXPECT_LT(std::abs(m.volume - volume(z)) / volume(z), 1e-13) << "z = " << z;
    EXPECT_LT(m.first.head<2>().norm(), 1e-13);
    // Gravity pointing up the axis: the liquid above the plane, the same exact forms.
    const Moments above = g->clipped_moments({-Vector3d::UnitZ(), -z});
    EXPECT_LT(std::abs(above.volume - (volume(2.0) - volume(z))) / volume(2.0), 1e-13) << "z = " << z;
  }
  // The free surface inside the ring leaves its opening; across the tube, the annuli beside it.
  EXPECT_LT(std::abs(g->section({Vector3d::UnitZ(), 1.0}).area - kPi * 0.64) / kPi, 1e-13);
  EXPECT_LT(std::abs(g->section({Vector3d::UnitZ(), 0.5}).area - kPi * (1.0 - 0.03)) / kPi, 1e-13);
  // The fill by volume: the height whose liquid is that fraction, to the root-finder's 1e-13.
  TankProblem by_volume = p;
  by_volume.fill = {true, 0.6};
  const SurfacePlane plane = tank_free_surface(by_volume, *g);
  const double target = 0.6 * volume(2.0);
  EXPECT_LT(std::abs(volume(plane.offset) - target) / target, 1e-12);
  // The 3-D domain's faceted ring and tube are within 2e-3 of their own volumes of it.
  const auto faceted = tank_geometry(p, false);
  const double internals_volume = kPi * 2.0 - volume(2.0);
  EXPECT_LT(std::abs(faceted->clipped_moments({Vector3d::UnitZ(), 2.0}).volume - volume(2.0)), 2e-3 * internals_volume);
}

TEST(CoaxialDomain, PlanesAcrossTheAxisAndMeshingUseTheTessellations) {
  const TankProblem p = parse("  - {type: ring_baffle, height: 1.0, inner_radius: 0.8, thickness: 0.04}\n");
  const auto coaxial = tank_geometry(p), faceted = tank_geometry(p, false);
  const SurfacePlane tilted{Vector3d(0.3, 0.0, 1.0).normalized(), 1.0};
  EXPECT_NEAR(coaxial->clipped_moments(tilted).volume, faceted->clipped_moments(tilted).volume, 1e-13);
  EXPECT_NEAR(coaxial->section(tilted).area, faceted->section(tilted).area, 1e-12);
  Eigen::MatrixX3d V1, V2;
  Eigen::MatrixX3i F1, F2;
  coaxial->tessellate(0.1, V1, F1);
  faceted->tessellate(0.1, V2, F2);
  EXPECT_EQ(F1.rows(), F2.rows());
  EXPECT_EQ(V1.rows(), V2.rows());
}

// A coaxial domain that ends up on the 3-D route (here: the method switched after the geometry was
// built) is replaced by the domain of booleans, and the plane by that domain's.
TEST(CoaxialDomain, TheThreeDRouteGetsTheDomainOfBooleans) {
  TankAnalysis a;
  a.problem = parse("  - {type: ring_baffle, height: 1.0, inner_radius: 0.8, thickness: 0.04}\n");
  a.problem.fill = {true, 0.5};
  a.geometry = tank_geometry(a.problem);
  a.plane = tank_free_surface(a.problem, *a.geometry);
  ASSERT_TRUE(is_coaxial_domain(*a.geometry));
  a.problem.method = AnalysisMethod::three_d;
  EXPECT_FALSE(use_axisymmetric_method(a));
  EXPECT_FALSE(is_coaxial_domain(*a.geometry));
  const auto faceted = tank_geometry(a.problem, false);
  EXPECT_EQ(a.plane.offset, tank_free_surface(a.problem, *faceted).offset);
}

}  // namespace
}  // namespace sloshfem
