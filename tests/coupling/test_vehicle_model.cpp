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
#include "coupling/reduced_model.hpp"
#include "coupling/vehicle_model.hpp"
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
    run_mesh_stage(a, {});
    run_fe_stage(a, {});
    run_modes_stage(a, {});
    run_coupling_stage(a, {}, a.problem.modes);
    r.free_coupling = a.coupling;
    r.modes = int(a.coupling.lambda.size());
    r.body.mass = 300.0;
    r.body.cg = Eigen::Vector3d(0.15, -0.1, 1.4);
    r.body.inertia << 80.0, 2.0, -1.0, 2.0, 95.0, 0.5, -1.0, 0.5, 40.0;
    a.problem.body = r.body;
    run_coupling_stage(a, {}, a.problem.modes);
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

}  // namespace
