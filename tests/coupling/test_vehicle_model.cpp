// Vehicle assembly (issue 17 acceptance), at the coupling level on one coarse FE analysis of a
// cylinder so that the comparisons are exact to rounding:
//  (a) one tank at the identity placement, moved from its liquid cg to the body cg by the
//      change-of-point formulas, reproduces `analyze` of that tank with the body (whose beta and
//      I_l the FE solves about the body cg directly): M_r, K_r, D(omega) and the coupled
//      frequencies to 1e-10;
//  (b) two identical tanks at cg +- d: D(omega) = sum of the single tank's D moved by the 6 x 6
//      rigid transformation: twice its translation block, twice its rotation block plus the
//      parallel-axis term [d x]^T D_xx [d x]; the sloshing poles in pairs;
//  (c) a tank whose axis is along the body y: D(omega) = the single tank's rotated;
//  (d) two tanks of different densities: the dof scaling leaves D(omega) that of the two tanks'
//      sum (the scaling is a congruence).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "coupling/coupled_modes.hpp"
#include "coupling/dynamic_mass.hpp"
#include "coupling/equivalent_model.hpp"
#include "coupling/reduced_model.hpp"
#include "coupling/reduced_truncation.hpp"
#include "coupling/vehicle_model.hpp"
#include "fem/lateral_axis.hpp"
#include <Eigen/Geometry>
#include "io/pipeline/pipeline.hpp"

namespace {

using namespace sloshfem;

struct SharedAnalysis {
  LiquidCoupling free_coupling;  // no body: xi = x_F (tank frame)
  LiquidCoupling body_coupling;  // with the body: beta solved about the body cg
  ReducedModel body_reduced;
  CoupledModes body_modes;
  RigidBody body;
  int modes = 0;
};

const SharedAnalysis& shared() {
  static const SharedAnalysis s = [] {
    SharedAnalysis r;
    TankAnalysis a;
    a.problem.source_file = "test cylinder";
    a.problem.shape.kind = ShapeKind::cylinder;
    a.problem.shape.radius = 0.5;
    a.problem.shape.length = 1.2;
    a.problem.fill = {false, 0.7};
    a.problem.density = 900.0;
    a.problem.gravity = Eigen::Vector3d(0, 0, -9.81);
    a.problem.mesh.size = 0.2;
    a.problem.mesh.order = 2;
    a.problem.modes = 6;
    a.problem.method = AnalysisMethod::three_d;  // the 3-D engine
    run_analysis(a, Stage::coupling, AnalysisRun{.progress = {}, .retained_modes = a.problem.modes});
    r.free_coupling = a.coupling;
    r.modes = int(a.coupling.lambda.size());
    r.body.mass = 300.0;
    r.body.cg = Eigen::Vector3d(0.15, -0.1, 1.4);
    r.body.inertia << 80.0, 2.0, -1.0, 2.0, 95.0, 0.5, -1.0, 0.5, 40.0;
    a.problem.body = r.body;
    a.done = Stage::modes;  // the coupling stage again, now with the body
    run_analysis(a, Stage::coupling, AnalysisRun{.progress = {}, .retained_modes = a.problem.modes});
    r.body_coupling = a.coupling;
    r.body_reduced = a.reduced;
    r.body_modes = *a.coupled_modes;
    return r;
  }();
  return s;
}

double relative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / b.norm(); }

Matrix6d rotated(const Matrix6d& D, const Eigen::Matrix3d& R) {
  Matrix6d Q = Matrix6d::Zero();
  Q.topLeftCorner<3, 3>() = R;
  Q.bottomRightCorner<3, 3>() = R;
  return Q * D * Q.transpose();
}

ReducedModel vehicle_model(const std::vector<std::pair<LiquidCoupling, TankPlacement>>& tanks, const RigidBody& body) {
  std::vector<LiquidCoupling> moved;
  for (const auto& [c, p] : tanks) moved.push_back(move_reference_point(place_coupling(c, p), body.cg));
  const LiquidCoupling v = stack_vehicle_coupling(moved, body);
  return build_reduced_model(v, int(v.lambda.size()), true);
}

const double kOmegas[] = {0.0, 1.3, 4.1, 7.7, 30.0};

TEST(VehicleModel, SingleTankAtIdentityReproducesAnalyze) {
  const SharedAnalysis& s = shared();
  const ReducedModel v = vehicle_model({{s.free_coupling, TankPlacement{}}}, s.body);
  ASSERT_EQ(v.num_modes, s.body_reduced.num_modes);
  EXPECT_LT(relative(v.M, s.body_reduced.M), 1e-10);
  EXPECT_LT(relative(v.K, s.body_reduced.K), 1e-10);
  const DynamicMassModel dv = dynamic_mass_model(v), da = dynamic_mass_model(s.body_reduced);
  for (double omega : kOmegas) EXPECT_LT(relative(dynamic_mass(dv, omega), dynamic_mass(da, omega)), 1e-10) << omega;
  const CoupledModes modes = compute_coupled_modes(v);
  ASSERT_EQ(modes.omega.size(), s.body_modes.omega.size());
  for (Eigen::Index k = 0; k < modes.omega.size(); ++k)
    EXPECT_NEAR(modes.omega(k), s.body_modes.omega(k), 1e-10 * (1.0 + s.body_modes.omega(k))) << k;
}

TEST(VehicleModel, SymmetricTanksSumTheMovedDynamicMass) {
  const SharedAnalysis& s = shared();
  const Eigen::Vector3d xF = s.free_coupling.frozen_cg, d(1.5, 0.0, 0.0);
  RigidBody body = s.body;
  body.cg = xF;  // placements at +-d put the tanks' liquid cgs at cg +- d
  TankPlacement plus, minus;
  plus.position = d;
  minus.position = -d;
  const ReducedModel v = vehicle_model({{s.free_coupling, plus}, {s.free_coupling, minus}}, body);
  const DynamicMassModel dv = dynamic_mass_model(v);
  const DynamicMassModel d1 = dynamic_mass_model(build_reduced_model(s.free_coupling, s.modes, true));
  const Matrix6d Tp = change_of_point(xF + d, body.cg), Tm = change_of_point(xF - d, body.cg);
  for (double omega : kOmegas) {
    const Matrix6d D1 = dynamic_mass(d1, omega);
    const Matrix6d Dp = Tp.transpose() * D1 * Tp, Dm = Tm.transpose() * D1 * Tm;
    const Matrix6d D = dynamic_mass(dv, omega);
    EXPECT_LT(relative(D, Dp + Dm), 1e-10) << omega;
    EXPECT_LT(relative(D.topLeftCorner<3, 3>(), 2.0 * Dp.topLeftCorner<3, 3>()), 1e-10) << omega;
    // Rotation block: the terms linear in d cancel between the two tanks, the parallel-axis terms add.
    const Eigen::Matrix3d C = cross_matrix(d);
    const Eigen::Matrix3d Dtt = D1.bottomRightCorner<3, 3>() + C.transpose() * D1.topLeftCorner<3, 3>() * C;
    EXPECT_LT(relative(D.bottomRightCorner<3, 3>(), 2.0 * Dtt), 1e-10) << omega;
  }
  ASSERT_EQ(dv.pole_omega.size(), 2 * s.modes);
  for (int n = 0; n < s.modes; ++n) EXPECT_EQ(dv.pole_omega(n), dv.pole_omega(n + s.modes)) << n;
  // Antiphase sloshing of the x-lateral mode of both tanks loads the body with neither force nor
  // moment about the cg (d || x): it is a coupled mode at the fixed-tank frequency, once per pair.
  const CoupledModes modes = compute_coupled_modes(v);
  int x_mode = -1;
  for (int n = 0; n < s.modes && x_mode < 0; ++n)
    if (std::abs(s.free_coupling.c_alpha(n, 0)) > 0.9 * s.free_coupling.c_alpha.row(n).norm() &&
        s.free_coupling.c_alpha.row(n).norm() > 0)
      x_mode = n;
  ASSERT_GE(x_mode, 0);
  const double w = dv.pole_omega(x_mode);
  double nearest = 1e300;
  for (Eigen::Index k = 0; k < modes.omega.size(); ++k)
    if (modes.kind[k] == CoupledModeKind::oscillation) nearest = std::min(nearest, std::abs(modes.omega(k) - w));
  EXPECT_LT(nearest, 1e-6 * w);
}

TEST(VehicleModel, RotatedPlacementRotatesTheDynamicMass) {
  const SharedAnalysis& s = shared();
  TankPlacement p;
  p.position = Eigen::Vector3d(0.4, 2.0, -0.3);
  // Tank x -> body x, tank y -> body -z, tank z (the axis, up) -> body y.
  p.rotation << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  RigidBody body = s.body;
  body.cg = p.position + p.rotation * s.free_coupling.frozen_cg + Eigen::Vector3d(0.2, 0.1, -0.5);
  body.inertia = p.rotation * s.body.inertia * p.rotation.transpose();
  const ReducedModel v = vehicle_model({{s.free_coupling, p}}, body);
  EXPECT_LT((v.up - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  const DynamicMassModel dv = dynamic_mass_model(v);
  const DynamicMassModel d1 = dynamic_mass_model(build_reduced_model(s.free_coupling, s.modes, true));
  const Matrix6d T = change_of_point(p.position + p.rotation * s.free_coupling.frozen_cg, body.cg);
  for (double omega : kOmegas) {
    const Matrix6d expected = T.transpose() * rotated(dynamic_mass(d1, omega), p.rotation) * T;
    EXPECT_LT(relative(dynamic_mass(dv, omega), expected), 1e-10) << omega;
  }
}

TEST(VehicleModel, DensityScalingIsACongruence) {
  const SharedAnalysis& s = shared();
  LiquidCoupling heavy = s.free_coupling;  // the same cavity with a liquid 1.7 times denser
  const double k = 1.7;
  heavy.density *= k;
  heavy.liquid_mass *= k;
  heavy.c_alpha *= k;
  heavy.c_beta *= k;
  heavy.liquid_inertia *= k;
  heavy.frozen_inertia *= k;
  ASSERT_TRUE(heavy.surface_moments && heavy.surface_moments->rotation);
  heavy.surface_moments->tilt *= k;  // rho-weighted moments
  heavy.surface_moments->translation *= k;
  *heavy.surface_moments->rotation *= k;
  TankPlacement a, b;
  a.position = Eigen::Vector3d(0, 1.0, 0);
  b.position = Eigen::Vector3d(0, -1.0, 0.2);
  const ReducedModel v = vehicle_model({{s.free_coupling, a}, {heavy, b}}, s.body);
  const DynamicMassModel dv = dynamic_mass_model(v);
  const DynamicMassModel d1 = dynamic_mass_model(build_reduced_model(s.free_coupling, s.modes, true));
  const DynamicMassModel d2 = dynamic_mass_model(build_reduced_model(heavy, s.modes, true));
  const Eigen::Vector3d xF = s.free_coupling.frozen_cg;
  const Matrix6d Ta = change_of_point(xF + a.position, s.body.cg), Tb = change_of_point(xF + b.position, s.body.cg);
  for (double omega : kOmegas) {
    const Matrix6d expected = Ta.transpose() * dynamic_mass(d1, omega) * Ta + Tb.transpose() * dynamic_mass(d2, omega) * Tb;
    EXPECT_LT(relative(dynamic_mass(dv, omega), expected), 1e-10) << omega;
  }
}

// The equivalent model of the shared cylinder with analyze's mode selection (no body).
EquivalentModelFit selected_fit() {
  const SharedAnalysis& s = shared();
  EquivalentModelOptions options;
  options.num_modes = choose_num_modes(s.free_coupling);
  return fit_equivalent_model(s.free_coupling, options);
}

// Issue 28 found 3: place_equivalent_model left the planar fixed parts' axes in the tank frame.
TEST(VehicleModel, PlacedFixedPartAxesAreInTheBodyFrame) {
  const EquivalentModelFit fit = selected_fit();
  TankPlacement p;
  p.rotation << 0, 0, 1, 0, 1, 0, -1, 0, 0;  // tank z (up) -> body x
  const EquivalentModel placed = place_equivalent_model(fit.model, p);
  EXPECT_LT((placed.planar_fixed[0].axis - placed.lateral_x).norm(), 1e-15);
  EXPECT_LT((placed.planar_fixed[1].axis - placed.lateral_y).norm(), 1e-15);
  EXPECT_LT((placed.planar_fixed[0].axis - p.rotation * fit.model.planar_fixed[0].axis).norm(), 1e-15);
  EXPECT_LT((placed.lateral_x - Eigen::Vector3d(0, 0, -1)).norm(), 1e-15);
}

// Issue 28 found 7: one lateral-axis helper. With up within 30 degrees of body x (|up.x| > 0.87)
// the lateral axis is body y projected; the equivalent model's lateral_x follows the helper (the
// report's plots and the modal solve's cos/sin partners call the same function).
TEST(VehicleModel, LateralAxisOfATankWhoseUpIsNearBodyX) {
  const Eigen::Vector3d up = Eigen::Vector3d(0.9, 0.0, std::sqrt(1.0 - 0.81));
  EXPECT_LT((lateral_axis(up) - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  EXPECT_LT((lateral_axis_y(up) - up.cross(Eigen::Vector3d::UnitY())).norm(), 1e-15);
  const Eigen::Vector3d tilted = Eigen::Vector3d(0.5, 0.0, std::sqrt(0.75));
  EXPECT_LT((lateral_axis(tilted) - (Eigen::Vector3d::UnitX() - 0.5 * tilted).normalized()).norm(), 1e-15);
  // A tank whose axis (its up) is rotated onto up: the fitted model's lateral_x is lateral_axis(up).
  const SharedAnalysis& s = shared();
  TankPlacement p;
  p.rotation = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), up).toRotationMatrix();
  EquivalentModelOptions options;
  options.num_modes = choose_num_modes(s.free_coupling);
  const EquivalentModelFit fit = fit_equivalent_model(place_coupling(s.free_coupling, p), options);
  EXPECT_LT((fit.model.up - up).norm(), 1e-12);
  EXPECT_LT((fit.model.lateral_x - lateral_axis(up)).norm(), 1e-12);
}

// Issue 28 found 2: pitch and yaw fixed parts of an axisymmetric tank differed by 1 % (a split pair).
TEST(VehicleModel, PitchAndYawOfAnAxisymmetricTankAgree) {
  const EquivalentModelFit fit = selected_fit();
  const PlanarFixedPart& x = fit.model.planar_fixed[0];
  const PlanarFixedPart& y = fit.model.planar_fixed[1];
  const double mL = fit.model.liquid_mass, l = 1.2;
  EXPECT_NEAR(x.mass, y.mass, 1e-4 * mL);
  EXPECT_NEAR(x.height, y.height, 1e-4 * l);
  EXPECT_NEAR(x.pitch_inertia, y.pitch_inertia, 1e-4 * mL * l * l);
  int along_x = 0, along_y = 0;
  for (const EquivalentOscillator& o : fit.model.oscillators) {
    if (o.mass < 1e-4 * mL) continue;
    along_x += o.direction == "x" || o.direction == "xy";
    along_y += o.direction == "y" || o.direction == "xy";
  }
  EXPECT_EQ(along_x, along_y);
  EXPECT_GT(along_x, 0);
}

}  // namespace
