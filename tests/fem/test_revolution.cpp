// Shapes of revolution from a meridian profile (fem/geometry/revolution): a profile cylinder is
// the cylinder (queries, tessellation, frequencies), cones and tori have their closed-form
// volumes and centroids, tilted cuts agree with a fine polyhedral model, projections land on the
// wall, and bad profiles are GeometryErrors naming the profile.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "fem/geometry.hpp"
#include "io/pipeline/pipeline.hpp"
#include "tests/tank_shapes.hpp"

namespace sloshfem {
namespace {

using Eigen::MatrixX3d;
using Eigen::MatrixX3i;
using Eigen::Vector2d;
using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

using test_support::cylinder;

TankShape revolution(std::vector<Vector2d> zr, bool spline = false) {
  TankShape s;
  s.kind = ShapeKind::revolution;
  s.profile = std::move(zr);
  s.interpolation = spline ? ProfileInterpolation::spline : ProfileInterpolation::linear;
  return s;
}

TankShape cone(double R0, double R1, double L, Dome bottom = {}, Dome top = {}) {
  TankShape s;
  s.kind = ShapeKind::cone;
  s.radius = R0;
  s.top_radius = R1;
  s.length = L;
  s.bottom = bottom;
  s.top = top;
  return s;
}

TankShape torus(double R, double a, double b) {
  TankShape s;
  s.kind = ShapeKind::torus;
  s.major_radius = R;
  s.minor_semi_axes = {a, b};
  return s;
}

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

std::vector<Vector3d> random_points(int n, const Vector3d& lo, const Vector3d& hi) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vector3d> pts;
  for (int i = 0; i < n; ++i) pts.emplace_back(lo + (hi - lo).cwiseProduct(Vector3d(u(rng), u(rng), u(rng))));
  return pts;
}

TEST(Revolution, ProfileCylinderIsTheCylinder) {
  const double R = 0.8, L = 1.7;
  TankShape a = cylinder(R, L), b = revolution({{0, 0}, {0, R}, {L, R}, {L, 0}});
  for (TankShape* s : {&a, &b}) {
    s->origin = Vector3d(0.1, -0.2, 0.3);
    s->axis = Vector3d(0.2, 0.1, 1.0).normalized();
  }
  const auto ga = TankGeometry::create(a), gb = TankGeometry::create(b);
  EXPECT_TRUE(gb->axisymmetric());
  EXPECT_LT((ga->axis_direction() - gb->axis_direction()).norm(), 1e-15);
  for (const Vector3d& x : random_points(400, Vector3d(-1.2, -1.2, -0.5), Vector3d(1.2, 1.2, 2.3))) {
    EXPECT_NEAR(ga->implicit(x), gb->implicit(x), 1e-13) << x.transpose();
    EXPECT_LT((ga->project_to_wall(x) - gb->project_to_wall(x)).norm(), 1e-13) << x.transpose();
  }
  MatrixX3d Va, Vb;
  MatrixX3i Fa, Fb;
  ga->tessellate(0.15, Va, Fa);
  gb->tessellate(0.15, Vb, Fb);
  ASSERT_EQ(Va.rows(), Vb.rows());
  ASSERT_EQ(Fa.rows(), Fb.rows());
  EXPECT_EQ((Va - Vb).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((Fa - Fb).cwiseAbs().maxCoeff(), 0);
  for (const Vector3d& up :
       {Vector3d(0, 0, 1), Vector3d(0.3, -0.2, 1).normalized(), Vector3d(1, 0, 0.1).normalized()}) {
    const double lo = ga->support_min(up), hi = ga->support_max(up);
    EXPECT_NEAR(gb->support_min(up), lo, 1e-14);
    EXPECT_NEAR(gb->support_max(up), hi, 1e-14);
    for (double f : {0.1, 0.5, 0.93}) {
      const SurfacePlane plane{up, lo + f * (hi - lo)};
      const Moments ma = ga->clipped_moments(plane), mb = gb->clipped_moments(plane);
      EXPECT_LT(rel(mb.volume, ma.volume), 1e-12);
      EXPECT_LT((mb.first - ma.first).norm(), 1e-12 * ma.volume);
      EXPECT_LT((mb.second - ma.second).norm(), 1e-12 * ma.volume);
      const SectionProperties sa = free_surface_section(*ga, plane), sb = free_surface_section(*gb, plane);
      EXPECT_LT(rel(sb.area, sa.area), 1e-11);
      EXPECT_LT((sb.centroid - sa.centroid).norm(), 1e-11);
    }
  }
}

// Acceptance of issue 16: same mesh settings, same frequencies to 1e-8.
TEST(Revolution, ProfileCylinderHasTheCylinderFrequencies) {
  auto lambdas = [](const TankShape& shape) {
    TankAnalysis a;
    a.problem.source_file = "test";
    a.problem.shape = shape;
    a.problem.fill = FillSpec{false, 0.9};
    a.problem.mesh.size = 0.3;
    a.problem.modes = 4;
    a.problem.method = AnalysisMethod::three_d;  // the 3-D engine
    run_analysis(a, Stage::modes);
    return a.quantities.lambda;
  };
  const Eigen::VectorXd a = lambdas(cylinder(1.0, 1.5)), b = lambdas(revolution({{0, 0}, {0, 1}, {1.5, 1}, {1.5, 0}}));
  ASSERT_EQ(a.size(), b.size());
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    std::printf("mode %ld: cylinder %.12f revolution %.12f rel. diff %.2e\n", long(i + 1), a(i), b(i), rel(b(i), a(i)));
    EXPECT_LT(rel(b(i), a(i)), 1e-8) << "mode " << i + 1;
  }
}

TEST(Revolution, ConeAndFrustumVolumesAndCentroids) {
  const double R0 = 1.0, R1 = 0.4, L = 1.3;
  const auto g = TankGeometry::create(cone(R0, R1, L));
  const Moments m = g->clipped_moments({Vector3d::UnitZ(), 10.0});
  const double q = R0 * R0 + R0 * R1 + R1 * R1;
  EXPECT_LT(rel(m.volume, kPi * L * q / 3.0), 1e-13);
  EXPECT_LT(rel(m.centroid().z(), L * (R0 * R0 + 2 * R0 * R1 + 3 * R1 * R1) / (4.0 * q)), 1e-13);
  // A cone standing on its apex, filled to height h: a cone of radius R1 h / L.
  const auto v = TankGeometry::create(cone(0.0, R1, L));
  const double h = 0.7, r = R1 * h / L;
  EXPECT_LT(rel(v->clipped_moments({Vector3d::UnitZ(), h}).volume, kPi * r * r * h / 3.0), 1e-13);
  EXPECT_LT(rel(free_surface_section(*v, {Vector3d::UnitZ(), h}).area, kPi * r * r), 1e-13);
  // Domes add half-ellipsoids over the end radii.
  const auto d = TankGeometry::create(cone(R0, R1, L, {DomeKind::hemispherical, 1.0}, {DomeKind::ellipsoidal, 0.5}));
  const double dv = kPi * L * q / 3.0 + 2.0 / 3.0 * kPi * R0 * R0 * R0 + 2.0 / 3.0 * kPi * R1 * R1 * (0.5 * R1);
  EXPECT_LT(rel(d->clipped_moments({Vector3d::UnitZ(), 10.0}).volume, dv), 1e-13);
  EXPECT_NEAR(d->support_min(Vector3d::UnitZ()), -R0, 1e-15);
  EXPECT_NEAR(d->support_max(Vector3d::UnitZ()), L + 0.5 * R1, 1e-15);
}

TEST(Revolution, TorusVolumeDistanceAndProjection) {
  const double R = 1.5, a = 0.4;
  const auto g = TankGeometry::create(torus(R, a, a));
  EXPECT_LT(rel(g->clipped_moments({Vector3d::UnitZ(), 1.0}).volume, 2.0 * kPi * kPi * R * a * a), 1e-13);
  // Half filled: the lower half-torus, centroid 4a/(3 pi) below the mid-plane.
  const Moments half = g->clipped_moments({Vector3d::UnitZ(), 0.0});
  EXPECT_LT(rel(half.volume, kPi * kPi * R * a * a), 1e-13);
  EXPECT_LT(rel(half.centroid().z(), -4.0 * a / (3.0 * kPi)), 1e-12);
  EXPECT_LT(rel(free_surface_section(*g, {Vector3d::UnitZ(), 0.0}).area, kPi * ((R + a) * (R + a) - (R - a) * (R - a))),
            1e-13);
  for (const Vector3d& x : random_points(300, Vector3d(-2, -2, -0.6), Vector3d(2, 2, 0.6))) {
    const double exact = std::hypot(std::hypot(x.x(), x.y()) - R, x.z()) - a;
    if (std::hypot(x.x(), x.y()) < 1e-3) continue;  // on the axis every wall circle is closest
    EXPECT_NEAR(g->implicit(x), exact, 1e-12) << x.transpose();
    if (std::abs(exact) < 0.3) {
      EXPECT_NEAR(g->implicit(g->project_to_wall(x)), 0.0, 1e-12);
    }
  }
  const auto e = TankGeometry::create(torus(R, a, 0.7));
  EXPECT_LT(rel(e->clipped_moments({Vector3d::UnitZ(), 1.0}).volume, 2.0 * kPi * kPi * R * a * 0.7), 1e-13);
  EXPECT_NEAR(e->support_max(Vector3d(1, 0, 0)), R + a, 1e-15);
}

// Tilted cuts against the exact polyhedral moments of a fine tessellation (error O(h^2)).
TEST(Revolution, TiltedCutsAgreeWithFineTessellation) {
  const std::vector<TankShape> shapes = {torus(1.2, 0.5, 0.3), cone(0.8, 0.3, 1.0, {DomeKind::ellipsoidal, 0.6}, {}),
                                         revolution({{0, 0}, {0.1, 0.6}, {0.6, 0.9}, {1.2, 0.7}, {1.6, 0.0}}, true)};
  for (const TankShape& shape : shapes) {
    const auto g = TankGeometry::create(shape);
    TankShape fine;
    fine.kind = ShapeKind::surface;
    g->tessellate(0.02, fine.surface_vertices, fine.surface_triangles);
    const auto p = TankGeometry::create(fine);
    const Vector3d up = Vector3d(0.5, 0.3, 1.0).normalized();
    const double lo = g->support_min(up), hi = g->support_max(up);
    EXPECT_LT(rel(p->support_max(up), hi), 1e-3);
    for (double f : {0.2, 0.5, 0.8}) {
      const SurfacePlane plane{up, lo + f * (hi - lo)};
      const Moments mg = g->clipped_moments(plane), mp = p->clipped_moments(plane);
      EXPECT_LT(rel(mp.volume, mg.volume), 2e-3) << int(shape.kind) << " f " << f;
      EXPECT_LT((mp.centroid() - mg.centroid()).norm(), 2e-3) << int(shape.kind) << " f " << f;
      const SectionProperties sg = free_surface_section(*g, plane), sp = free_surface_section(*p, plane);
      EXPECT_LT(rel(sp.area, sg.area), 2e-3);
      EXPECT_LT((sp.centroid - sg.centroid).norm(), 2e-3);
    }
  }
}

TEST(Revolution, SplineProfileOfACircleIsNearlyASphere) {
  std::vector<Vector2d> zr;
  const int n = 24;
  for (int k = 0; k <= n; ++k) zr.emplace_back(-std::cos(kPi * k / n), std::sin(kPi * k / n));
  zr.front().y() = zr.back().y() = 0.0;
  const auto g = TankGeometry::create(revolution(zr, true));
  EXPECT_LT(rel(g->clipped_moments({Vector3d::UnitZ(), 2.0}).volume, 4.0 * kPi / 3.0), 1e-4);
  // Given top pole first, the profile is reoriented.
  std::reverse(zr.begin(), zr.end());
  EXPECT_LT(rel(TankGeometry::create(revolution(zr, true))->clipped_moments({Vector3d::UnitZ(), 2.0}).volume,
                4.0 * kPi / 3.0),
            1e-4);
}

std::string profile_error(const std::vector<Vector2d>& zr, bool spline = false) {
  try {
    TankGeometry::create(revolution(zr, spline));
  } catch (const GeometryError& e) {
    EXPECT_EQ(e.field, GeometryField::profile);
    return e.problem;
  }
  return "";
}

TEST(Revolution, BadProfilesAreProfileErrors) {
  EXPECT_NE(profile_error({{0, 0}}).find("has 1 point"), std::string::npos);
  EXPECT_NE(profile_error({{0, 0}, {1, -0.5}, {2, 0}}).find("crosses the axis"), std::string::npos);
  EXPECT_NE(profile_error({{0, 0}, {0, 1}, {1, 1}}).find("one end is on the axis"), std::string::npos);
  EXPECT_NE(profile_error({{0, 0}, {0, 1}, {1, 0}, {2, 1}, {2, 0}}).find("touches the axis"), std::string::npos);
  EXPECT_NE(profile_error({{0, 0}, {0, 1}, {2, 0.5}, {0, 0.5}, {2, 1}, {2, 0}}).find("intersects itself"),
            std::string::npos);
  EXPECT_NE(profile_error({{0, 1}, {1, 2}, {0.2, 2.5}, {1, 1.2}}).find("intersects itself"), std::string::npos);
  EXPECT_NE(profile_error({{0, 0}, {0, 1}, {0, 1}, {1, 0}}).find("repeats"), std::string::npos);
  EXPECT_EQ(profile_error({{0, 0}, {1, 1}, {2, 0}}), "");
  EXPECT_NE(profile_error({{0, 0}, {0.01, 3}, {0.02, 0.01}, {1, 0.01}, {1.01, 3}, {1.02, 0}}, true).find("axis"),
            std::string::npos);
  try {
    TankGeometry::create(torus(1.0, 1.2, 0.5));
    ADD_FAILURE() << "a torus section reaching the axis";
  } catch (const GeometryError& e) {
    EXPECT_EQ(e.field, GeometryField::minor_semi_axes);
  }
  try {
    TankGeometry::create(cone(0.0, 1.0, 1.0, {DomeKind::hemispherical, 1.0}));
    ADD_FAILURE() << "a dome on a cone apex";
  } catch (const GeometryError& e) {
    EXPECT_EQ(e.field, GeometryField::bottom_dome);
  }
}

}  // namespace
}  // namespace sloshfem
