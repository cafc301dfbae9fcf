// Exact tank geometry (fem/geometry): closed-form moments, brute-force column integrals for
// tilted planes, cross-checks between independent shape implementations, tessellations,
// wall projection and input validation.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "fem/errors.hpp"
#include "fem/geometry.hpp"
#include "io/formats/geometry_input.hpp"
#include "tests/tank_shapes.hpp"

namespace sloshfem {
namespace {

using Eigen::Matrix3d;
using Eigen::MatrixX3d;
using Eigen::MatrixX3i;
using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

using test_support::box;
using test_support::capsule;
using test_support::cylinder;
using test_support::dome;
using test_support::ellipsoid;
using test_support::sphere;

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

// Max |a - b| over all moment entries, relative to the volume times the length scale powers.
double moments_gap(const Moments& a, const Moments& b, double lc) {
  const double v = std::max(std::abs(b.volume), 1e-300);
  return std::max({std::abs(a.volume - b.volume) / v, (a.first - b.first).cwiseAbs().maxCoeff() / (v * lc),
                   (a.second - b.second).cwiseAbs().maxCoeff() / (v * lc * lc)});
}

Vector3d unit(const Vector3d& v) { return v.normalized(); }

// Volume and first moment of {r <= rho(z), n.y <= d} for a tank-frame body of revolution
// (barrel 0..L, dome heights cb, ct) by exact integration along z columns on a polar grid with
// r = R sin(phi), which keeps the dome column ends smooth.
std::pair<double, Vector3d> revolution_columns(double R, double L, double cb, double ct, const Vector3d& n, double d,
                                               int N) {
  double V = 0.0;
  Vector3d S = Vector3d::Zero();
  for (int i = 0; i < N; ++i) {
    const double phi = 0.5 * kPi * (i + 0.5) / N, r = R * std::sin(phi), dr = R * std::cos(phi) * 0.5 * kPi / N;
    const double lo0 = -cb * std::cos(phi), hi0 = L + ct * std::cos(phi);
    for (int j = 0; j < 2 * N; ++j) {
      const double t = kPi * (j + 0.5) / N, x = r * std::cos(t), y = r * std::sin(t), dA = r * dr * kPi / N;
      double lo = lo0, hi = hi0;
      const double rhs = d - n.x() * x - n.y() * y;
      if (n.z() > 0)
        hi = std::min(hi, rhs / n.z());
      else if (n.z() < 0)
        lo = std::max(lo, rhs / n.z());
      else if (rhs < 0)
        continue;
      if (hi <= lo) continue;
      V += (hi - lo) * dA;
      S += Vector3d(x * (hi - lo), y * (hi - lo), 0.5 * (hi * hi - lo * lo)) * dA;
    }
  }
  return {V, S};
}

// Every directed edge once and its reverse once.
bool closed_and_oriented(const MatrixX3i& F) {
  std::map<std::pair<int, int>, int> count;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++count[{F(f, k), F(f, (k + 1) % 3)}];
  for (const auto& [e, c] : count) {
    if (c != 1) return false;
    const auto it = count.find({e.second, e.first});
    if (it == count.end() || it->second != 1) return false;
  }
  return true;
}

double mesh_volume(const MatrixX3d& V, const MatrixX3i& F) {
  double vol = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) vol += V.row(F(f, 0)).dot(V.row(F(f, 1)).cross(V.row(F(f, 2)))) / 6.0;
  return vol;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no InputError>";
}

// ------------------------------------------------------------------------------------------

TEST(Geometry, TankFrameRotation) {
  for (const Vector3d& axis : {Vector3d(0, 0, 1), Vector3d(0, 0, -1), Vector3d(1, 0, 0), Vector3d(1, 2, -3),
                               Vector3d(1e-9, 0, -1), Vector3d(0, -1e-12, -1), Vector3d(0.3, -0.2, 0.9)}) {
    const Matrix3d R = tank_frame_rotation(axis);
    EXPECT_LT((R.transpose() * R - Matrix3d::Identity()).norm(), 1e-14) << axis.transpose();
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
    EXPECT_LT((R * Vector3d::UnitZ() - axis.normalized()).norm(), 1e-14) << axis.transpose();
  }
  const Matrix3d flip = tank_frame_rotation(Vector3d(0, 0, -2));
  EXPECT_LT((flip - Matrix3d(Vector3d(1, -1, -1).asDiagonal())).norm(), 1e-15);
  // Smallest rotation: vectors normal to both z and the axis are fixed.
  const Vector3d a = unit(Vector3d(1, 2, 3));
  const Vector3d fixed = Vector3d::UnitZ().cross(a).normalized();
  EXPECT_LT((tank_frame_rotation(a) * fixed - fixed).norm(), 1e-15);
}

TEST(Geometry, UprightCylinderClosedForm) {
  const double R = 0.7, L = 2.5, h = 1.1;
  const Vector3d o(0.3, -1.0, 2.0);
  const auto g = TankGeometry::create(cylinder(R, L, o));
  const SurfacePlane plane = free_surface_plane(*g, Vector3d(0, 0, -9.81), FillSpec{false, h});
  EXPECT_NEAR(plane.offset, o.z() + h, 1e-15);
  const Moments m = g->clipped_moments(plane);
  const double V = kPi * R * R * h;
  EXPECT_LT(rel(m.volume, V), 1e-14);
  EXPECT_LT((m.centroid() - (o + Vector3d(0, 0, h / 2))).norm(), 1e-14);
  const Matrix3d I = m.inertia_about(m.centroid());
  const Matrix3d expect =
      Vector3d(V * (R * R / 4 + h * h / 12), V * (R * R / 4 + h * h / 12), V * R * R / 2).asDiagonal();
  EXPECT_LT((I - expect).norm() / expect.norm(), 1e-13);
  // Same tank upside down (axis -z, reference point on top): identical liquid.
  const auto flipped = TankGeometry::create(cylinder(R, L, o + Vector3d(0, 0, L), -Vector3d::UnitZ()));
  EXPECT_LT(moments_gap(flipped->clipped_moments(plane), m, L), 1e-13);
  EXPECT_NEAR(g->support_min(Vector3d::UnitZ()), o.z(), 1e-15);
  EXPECT_NEAR(g->support_max(Vector3d::UnitZ()), o.z() + L, 1e-15);
  EXPECT_NEAR(g->size_scale(), std::sqrt(8 * R * R + L * L), 1e-14);
  EXPECT_TRUE(g->axisymmetric());
  EXPECT_LT((g->axis_origin() - o).norm(), 1e-15);
  EXPECT_LT((g->axis_direction() - Vector3d::UnitZ()).norm(), 1e-15);
  const SectionProperties s = free_surface_section(*g, plane);
  EXPECT_LT(rel(s.area, kPi * R * R), 1e-14);
  EXPECT_LT((s.centroid - (o + Vector3d(0, 0, h))).norm(), 1e-14);
}

TEST(Geometry, InertiaAboutParallelAxis) {
  const auto g = TankGeometry::create(box(Vector3d(1, 2, 3)));
  const Moments m = g->clipped_moments({unit(Vector3d(0.2, 0.1, 1)), 1.4});
  const Vector3d c = m.centroid(), p(0.5, -1, 2), r = p - c;
  const Matrix3d steiner = m.volume * (r.squaredNorm() * Matrix3d::Identity() - r * r.transpose());
  EXPECT_LT((m.inertia_about(p) - (m.inertia_about(c) + steiner)).norm(), 1e-12);
}

TEST(Geometry, SphereCaps) {
  const double R = 1.3;
  const Vector3d o(1, 2, 3);
  const auto g = TankGeometry::create(sphere(R, o));
  for (const Vector3d& gravity : {Vector3d(0, 0, -1), Vector3d(1, -2, 0.5), Vector3d(0, 0, 1)}) {
    const Vector3d up = -gravity.normalized();
    for (double h : {1e-3, 0.2, 1.3, 2.0, 2.599}) {
      const SurfacePlane plane = free_surface_plane(*g, gravity, FillSpec{false, h});
      const Moments m = g->clipped_moments(plane);
      // The offset itself carries a rounding error ~ eps (|o| + R): relative 2 eps (|o| + R) / h in V.
      const double conditioning = 4e-16 * (o.norm() + R) / h;
      EXPECT_LT(rel(m.volume, kPi * h * h * (3 * R - h) / 3), 2e-13 + conditioning) << h;
      const double zc = 3 * (2 * R - h) * (2 * R - h) / (4 * (3 * R - h));  // cap centroid from the centre
      EXPECT_LT((m.centroid() - (o - zc * up)).norm(), 2e-13) << h;
      const SectionProperties s = free_surface_section(*g, plane);
      EXPECT_LT(rel(s.area, kPi * h * (2 * R - h)), 1e-12) << h;
      EXPECT_LT((s.centroid - (o + (h - R) * up)).norm(), 1e-12);
    }
  }
  TankShape full = sphere(R);
  EXPECT_LT(
      rel(TankGeometry::create(full)->clipped_moments({Vector3d::UnitZ(), 2 * R}).volume, 4 * kPi * R * R * R / 3),
      1e-15);
}

TEST(Geometry, BoxExactAndTilted) {
  const double a = 1.2, b = 0.8, c = 2.0, h = 0.7;
  const auto g = TankGeometry::create(box(Vector3d(a, b, c)));
  const Moments m = g->clipped_moments({Vector3d::UnitZ(), h});
  EXPECT_LT(rel(m.volume, a * b * h), 1e-15);
  EXPECT_LT((m.first - Vector3d(0, 0, a * b * h * h / 2)).norm(), 1e-15);
  const Matrix3d second = Vector3d(b * h * a * a * a / 12, a * h * b * b * b / 12, a * b * h * h * h / 3).asDiagonal();
  EXPECT_LT((m.second - second).norm(), 1e-15);
  const SectionProperties s = free_surface_section(*g, {Vector3d::UnitZ(), h});
  EXPECT_LT(rel(s.area, a * b), 1e-15);
  EXPECT_LT((s.centroid - Vector3d(0, 0, h)).norm(), 1e-15);
  EXPECT_FALSE(g->axisymmetric());

  // Tilted plane: z columns [0, c] cut by the plane, midpoint rule over the base.
  const Vector3d n = unit(Vector3d(0.4, -0.3, 1.0));
  const double d = 0.9;
  const int N = 1500;
  double V = 0;
  Vector3d S = Vector3d::Zero();
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) {
      const double x = a * ((i + 0.5) / N - 0.5), y = b * ((j + 0.5) / N - 0.5);
      const double top = std::clamp((d - n.x() * x - n.y() * y) / n.z(), 0.0, c), dA = a * b / N / N;
      V += top * dA;
      S += Vector3d(x * top, y * top, top * top / 2) * dA;
    }
  const Moments t = g->clipped_moments({n, d});
  EXPECT_LT(rel(t.volume, V), 1e-6);
  EXPECT_LT((t.first - S).norm() / (V * c), 1e-6);
  const SectionProperties ts = free_surface_section(*g, {n, d});
  EXPECT_LT(rel(ts.area, a * b / n.z()), 1e-14);  // the plane crosses the four side walls only
}

TEST(Geometry, TiltedCylinderClosedFormAndColumns) {
  const double R = 0.8, L = 3.0;
  const auto g = TankGeometry::create(cylinder(R, L));
  // Plane crossing the barrel only: the region is 0 <= z <= A0 + A1 x + A2 y over the disk.
  {
    const Vector3d n = unit(Vector3d(0.3, 0.2, 1.0));
    const double d = 1.2 * n.z(), A0 = d / n.z(), A1 = -n.x() / n.z(), A2 = -n.y() / n.z();
    const double D0 = kPi * R * R, D2 = kPi * std::pow(R, 4) / 4;  // int 1, int x^2 over the disk
    Moments e;
    e.volume = A0 * D0;
    e.first = Vector3d(A1 * D2, A2 * D2, 0.5 * (A0 * A0 * D0 + (A1 * A1 + A2 * A2) * D2));
    e.second << A0 * D2, 0, A0 * A1 * D2, 0, A0 * D2, A0 * A2 * D2, A0 * A1 * D2, A0 * A2 * D2,
        (A0 * A0 * A0 * D0 + 3 * A0 * (A1 * A1 + A2 * A2) * D2) / 3;
    EXPECT_LT(moments_gap(g->clipped_moments({n, d}), e, L), 1e-13);
    const SectionProperties s = free_surface_section(*g, {n, d});
    EXPECT_LT(rel(s.area, kPi * R * R / n.z()), 1e-13);
    EXPECT_LT((s.centroid - Vector3d(0, 0, A0)).norm(), 1e-13);
  }
  // Horizontal axis: a prism over a circular segment of depth h.
  {
    const double h = 0.3, t = -R + h, w = std::sqrt(R * R - t * t), alpha = std::acos(-t / R);
    const double A = R * R * (alpha - std::sin(alpha) * std::cos(alpha));
    const Moments m = g->clipped_moments({Vector3d::UnitX(), t});
    EXPECT_LT(rel(m.volume, L * A), 1e-14);
    EXPECT_LT((m.centroid() - Vector3d(-2.0 / 3.0 * w * w * w / A, 0, L / 2)).norm(), 1e-13);
    const SectionProperties s = free_surface_section(*g, {Vector3d::UnitX(), t});
    EXPECT_LT(rel(s.area, 2 * w * L), 1e-14);
  }
  // Planes cutting the end disks: brute-force columns.
  for (const auto& [n, d] :
       {std::pair{unit(Vector3d(1.0, 0.5, 0.6)), 0.7}, std::pair{unit(Vector3d(-0.2, 0.9, 0.1)), 0.1},
        std::pair{unit(Vector3d(0.5, 0.0, -1.0)), -1.0}}) {
    const auto [V, S] = revolution_columns(R, L, 0, 0, n, d, 1000);
    const Moments m = g->clipped_moments({n, d});
    EXPECT_LT(rel(m.volume, V), 2e-6) << n.transpose();
    EXPECT_LT((m.first - S).norm() / (V * L), 2e-6);
  }
  // Planes through the centre halve the volume of a centrally symmetric tank.
  const Vector3d centre(0, 0, L / 2);
  for (const Vector3d& n : {unit(Vector3d(1, 2, 3)), unit(Vector3d(0.1, 0, 1)), unit(Vector3d(1, 1e-9, 0))}) {
    const Moments m = g->clipped_moments({n, n.dot(centre)});
    EXPECT_LT(rel(m.volume, kPi * R * R * L / 2), 1e-14);
    const Moments other = g->clipped_moments({-n, -n.dot(centre)});
    EXPECT_LT((m.first + other.first - kPi * R * R * L * centre).norm(), 1e-13);
  }
  EXPECT_LT(rel(g->clipped_moments({unit(Vector3d(1, 1, 1)), 10.0}).volume, kPi * R * R * L), 1e-14);
  EXPECT_EQ(g->clipped_moments({unit(Vector3d(1, 1, 1)), -10.0}).volume, 0.0);
}

TEST(Geometry, PlacementTransformsMoments) {
  const Vector3d o(1.0, -2.0, 0.5), axis = unit(Vector3d(0.3, -0.8, 0.5));
  const Matrix3d Rot = tank_frame_rotation(axis);
  const Vector3d n = unit(Vector3d(0.2, 0.5, 1.0));
  const double d = 0.6;
  const SurfacePlane placed{Rot * n, d + (Rot * n).dot(o)};
  for (const TankShape& base :
       {cylinder(0.5, 2.0), capsule(0.5, 1.0, dome(DomeKind::hemispherical), dome(DomeKind::ellipsoidal, 0.4)),
        ellipsoid(Vector3d(0.5, 0.7, 0.9)), box(Vector3d(1.0, 0.6, 1.5))}) {
    TankShape moved = base;
    moved.origin = o;
    moved.axis = axis;
    const Moments t = TankGeometry::create(base)->clipped_moments({n, d});
    const Moments b = TankGeometry::create(moved)->clipped_moments(placed);
    Moments e;
    e.volume = t.volume;
    e.first = t.volume * o + Rot * t.first;
    e.second = Rot * t.second * Rot.transpose() + o * (Rot * t.first).transpose() + (Rot * t.first) * o.transpose() +
               t.volume * o * o.transpose();
    EXPECT_LT(moments_gap(b, e, 3.0), 1e-13);
    EXPECT_NEAR(TankGeometry::create(moved)->support_max(Rot * n),
                TankGeometry::create(base)->support_max(n) + (Rot * n).dot(o), 1e-14);
  }
}

TEST(Geometry, CapsuleVolumesAndColumns) {
  const double R = 0.6, L = 1.5, k = 0.45;
  const auto g = TankGeometry::create(capsule(R, L, dome(DomeKind::hemispherical), dome(DomeKind::ellipsoidal, k)));
  const double Vb = 2.0 / 3.0 * kPi * R * R * R, Vt = 2.0 / 3.0 * kPi * R * R * k * R, Vc = kPi * R * R * L;
  EXPECT_LT(rel(g->clipped_moments({Vector3d::UnitZ(), 100}).volume, Vb + Vc + Vt), 1e-14);
  EXPECT_LT(rel(g->clipped_moments({Vector3d::UnitZ(), 0.0}).volume, Vb), 1e-14);
  EXPECT_LT(rel(g->clipped_moments({Vector3d::UnitZ(), L}).volume, Vb + Vc), 1e-14);
  EXPECT_NEAR(g->support_min(Vector3d::UnitZ()), -R, 1e-15);
  EXPECT_NEAR(g->support_max(Vector3d::UnitZ()), L + k * R, 1e-15);
  EXPECT_TRUE(g->axisymmetric());
  for (const auto& [n, d] :
       {std::pair{unit(Vector3d(1.0, 0.3, 0.8)), 0.9}, std::pair{unit(Vector3d(0.2, -1.0, 0.05)), 0.2},
        std::pair{unit(Vector3d(-0.3, 0.2, -1.0)), -0.1}, std::pair{unit(Vector3d(0.7, 0, 1)), 1.45}}) {
    const auto [V, S] = revolution_columns(R, L, R, k * R, n, d, 1000);
    const Moments m = g->clipped_moments({n, d});
    EXPECT_LT(rel(m.volume, V), 2e-6) << n.transpose() << " " << d;
    EXPECT_LT((m.first - S).norm() / (V * L), 2e-6);
  }
  // Flat bottom with an ellipsoidal top.
  const auto f = TankGeometry::create(capsule(R, L, dome(DomeKind::flat), dome(DomeKind::ellipsoidal, 1.7)));
  EXPECT_LT(rel(f->clipped_moments({Vector3d::UnitZ(), 100}).volume, Vc + 2.0 / 3.0 * kPi * R * R * 1.7 * R), 1e-14);
}

// A capsule with two ellipsoidal domes and no barrel is an ellipsoid of revolution: the z-slice
// integration and the affine cap formulas must agree for every tilt and offset.
TEST(Geometry, DomesAgreeWithEllipsoid) {
  const double R = 0.9, k = 0.6;
  const Vector3d o(0.2, 0.1, -0.4), axis = unit(Vector3d(0.3, 0.4, 1.0));
  const auto cap =
      TankGeometry::create(capsule(R, 0.0, dome(DomeKind::ellipsoidal, k), dome(DomeKind::ellipsoidal, k), o, axis));
  const auto ell = TankGeometry::create(ellipsoid(Vector3d(R, R, k * R), o, axis));
  const auto sph = TankGeometry::create(sphere(R, o));
  const auto ball = TankGeometry::create(ellipsoid(Vector3d(R, R, R), o));
  EXPECT_TRUE(ell->axisymmetric());
  double worst = 0, worst_section = 0;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1), f(0.001, 0.999);
  for (int trial = 0; trial < 40; ++trial) {
    const Vector3d up = unit(Vector3d(u(rng), u(rng), u(rng)));
    for (const auto& [a, b] : {std::pair{cap.get(), ell.get()}, std::pair{sph.get(), ball.get()}}) {
      const double lo = b->support_min(up), hi = b->support_max(up);
      EXPECT_NEAR(a->support_min(up), lo, 1e-14);
      EXPECT_NEAR(a->support_max(up), hi, 1e-14);
      const SurfacePlane plane{up, lo + f(rng) * (hi - lo)};
      worst = std::max(worst, moments_gap(a->clipped_moments(plane), b->clipped_moments(plane), R));
      const SectionProperties sa = a->section(plane), sb = b->section(plane);
      worst_section = std::max({worst_section, rel(sa.area, sb.area), (sa.centroid - sb.centroid).norm() / R});
    }
  }
  std::printf("  revolution vs ellipsoid: max moment gap %.2e, max section gap %.2e\n", worst, worst_section);
  EXPECT_LT(worst, 1e-13);
  EXPECT_LT(worst_section, 1e-12);
}

// Planes nearly normal or nearly parallel to the axis: the tangency breakpoints must stay
// accurate (a naive quadratic loses half the digits there).
TEST(Geometry, NearAxialPlanes) {
  const double R = 0.9, k = 0.6;
  const auto cap =
      TankGeometry::create(capsule(R, 0.0, dome(DomeKind::ellipsoidal, k), dome(DomeKind::ellipsoidal, k)));
  const auto ell = TankGeometry::create(ellipsoid(Vector3d(R, R, k * R)));
  double worst = 0, worst_section = 0;
  for (double tilt : {0.0, 1e-16, 1e-13, 1e-10, 1e-7, 1e-4, 0.5 * kPi - 1e-9, 0.5 * kPi}) {
    const Vector3d up(std::sin(tilt), 0.0, std::cos(tilt));
    const double lo = ell->support_min(up), hi = ell->support_max(up);
    for (double f : {1e-3, 0.1, 0.5, 0.9, 0.999}) {
      const SurfacePlane plane{up, lo + f * (hi - lo)};
      worst = std::max(worst, moments_gap(cap->clipped_moments(plane), ell->clipped_moments(plane), R));
      worst_section = std::max(worst_section, rel(cap->section(plane).area, ell->section(plane).area));
    }
  }
  std::printf("  near-axial planes: max moment gap %.2e, max section gap %.2e\n", worst, worst_section);
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(worst_section, 1e-11);
}

// implicit() is the exact distance: never more than the distance to any wall point (dense
// samples of the meridian), and within the sampling error of it. Flat domes (k < 1) have
// interior points whose nearest wall point is on the dome beyond the junction plane.
TEST(Geometry, CapsuleImplicitIsTheDistance) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0, 1);
  for (double k : {0.2, 0.5, 1.0, 2.5}) {
    const double L = 0.7, cb = k, ct = 0.5 * k;
    const auto g =
        TankGeometry::create(capsule(1.0, L, dome(DomeKind::ellipsoidal, k), dome(DomeKind::ellipsoidal, 0.5 * k)));
    std::vector<Eigen::Vector2d> wall;
    const int M = 20000;
    for (int i = 0; i <= M; ++i) {
      const double t = 0.5 * kPi * i / M;
      wall.emplace_back(std::sin(t), -cb * std::cos(t));
      wall.emplace_back(std::cos(t), L + ct * std::sin(t));
      wall.emplace_back(1.0, L * i / M);
    }
    double over = -1, under = 0;
    for (int q = 0; q < 100; ++q) {
      const double r = 1.3 * u(rng), z = -1.2 * cb + 1.2 * (L + ct + cb) * u(rng);
      double best = 1e9;
      for (const auto& p : wall) best = std::min(best, (p - Eigen::Vector2d(r, z)).norm());
      const double f = std::abs(g->implicit(Vector3d(r * 0.6, r * 0.8, z)));
      over = std::max(over, f - best);
      under = std::max(under, best - f);
    }
    EXPECT_LT(over, 1e-14) << k;
    EXPECT_LT(under, 1e-6) << k;
  }
}

TEST(Geometry, EllipsoidTotalAndColumns) {
  const Vector3d e(0.5, 0.9, 1.4);
  const auto g = TankGeometry::create(ellipsoid(e));
  EXPECT_FALSE(g->axisymmetric());
  const double V = 4.0 / 3.0 * kPi * e.prod();
  const Moments full = g->clipped_moments({unit(Vector3d(1, 2, 3)), 5});
  EXPECT_LT(rel(full.volume, V), 1e-15);
  EXPECT_LT((full.second - V / 5 * Matrix3d(e.cwiseProduct(e).asDiagonal())).norm(), 1e-15);
  const Vector3d n = unit(Vector3d(0.6, -0.4, 1.0));
  const double d = 0.35;
  const int N = 2000;
  double Vb = 0;
  Vector3d S = Vector3d::Zero();
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) {
      // x = a r cos t, y = b r sin t, r = sin(phi): smooth column ends at the rim.
      const double phi = 0.5 * kPi * (i + 0.5) / N, r = std::sin(phi), t = 2 * kPi * (j + 0.5) / N;
      const double dA = e.x() * e.y() * r * std::cos(phi) * (0.5 * kPi / N) * (2 * kPi / N);
      const double x = e.x() * r * std::cos(t), y = e.y() * r * std::sin(t), zm = e.z() * std::cos(phi);
      const double hi = std::min(zm, (d - n.x() * x - n.y() * y) / n.z()), lo = -zm;
      if (hi <= lo) continue;
      Vb += (hi - lo) * dA;
      S += Vector3d(x * (hi - lo), y * (hi - lo), 0.5 * (hi * hi - lo * lo)) * dA;
    }
  const Moments m = g->clipped_moments({n, d});
  EXPECT_LT(rel(m.volume, Vb), 2e-6);
  EXPECT_LT((m.first - S).norm() / (Vb * e.z()), 2e-6);
}

TEST(Geometry, FractionHeightRoundTrip) {
  const Vector3d gravity(0.3, -0.2, -9.7);
  TankShape file_surface = box(Vector3d(1, 1, 1));
  {
    const auto cube =
        TankGeometry::create(box(Vector3d(0.8, 1.1, 1.3), Vector3d(0.1, 0, 0), unit(Vector3d(0.2, 0.1, 1))));
    MatrixX3d V;
    MatrixX3i F;
    cube->tessellate(0.25, V, F);
    file_surface = TankShape{};
    file_surface.kind = ShapeKind::surface;
    file_surface.surface_vertices = V;
    file_surface.surface_triangles = F;
  }
  double worst = 0;
  for (const TankShape& shape :
       {cylinder(0.5, 2.0, Vector3d(0, 0, 1), unit(Vector3d(1, 0, 0.2))), sphere(0.7),
        ellipsoid(Vector3d(0.4, 0.6, 1.1), Vector3d::Zero(), unit(Vector3d(0.5, 0.5, 1))), box(Vector3d(1, 2, 0.5)),
        capsule(0.5, 0.8, dome(DomeKind::ellipsoidal, 0.5), dome(DomeKind::hemispherical)), file_surface}) {
    const auto g = TankGeometry::create(shape);
    const Vector3d up = -gravity.normalized();
    const double total = g->clipped_moments({up, g->support_max(up)}).volume;
    for (double f : {1e-4, 0.1, 0.5, 0.77, 0.999}) {
      const SurfacePlane p = free_surface_plane(*g, gravity, FillSpec{true, f});
      const double got = g->clipped_moments(p).volume / total;
      worst = std::max(worst, std::abs(got - f) / f);
      const double h = p.offset - g->support_min(up);
      const SurfacePlane q = free_surface_plane(*g, gravity, FillSpec{false, h});
      EXPECT_NEAR(q.offset, p.offset, 1e-14 * g->size_scale());
    }
    EXPECT_EQ(free_surface_plane(*g, gravity, FillSpec{true, 1.0}).offset, g->support_max(up));
  }
  std::printf("  fraction round trip: max relative volume error %.2e\n", worst);
  EXPECT_LT(worst, 1e-12);
}

TEST(Geometry, SectionMatchesVolumeDerivative) {
  for (const TankShape& shape :
       {cylinder(0.5, 2.0, Vector3d::Zero(), unit(Vector3d(1, 0.2, 0.4))),
        capsule(0.5, 0.8, dome(DomeKind::ellipsoidal, 0.3), dome(DomeKind::hemispherical)), sphere(0.6),
        ellipsoid(Vector3d(0.4, 0.6, 1.1)), box(Vector3d(1, 2, 0.5), Vector3d::Zero(), unit(Vector3d(1, 1, 1)))}) {
    const auto g = TankGeometry::create(shape);
    for (const Vector3d& up : {unit(Vector3d(0.1, 0.3, 1)), unit(Vector3d(1, -0.5, 0.1)), Vector3d(0, 0, -1)}) {
      const double lo = g->support_min(up), hi = g->support_max(up);
      for (double f : {0.05, 0.4, 0.93}) {
        const SurfacePlane plane{up, lo + f * (hi - lo)};
        const SectionProperties exact = free_surface_section(*g, plane);
        const SectionProperties fd = g->TankGeometry::section(plane);
        EXPECT_LT(rel(fd.area, exact.area), 1e-8) << f;
        EXPECT_LT((fd.centroid - exact.centroid).norm() / g->size_scale(), 1e-8);
        EXPECT_NEAR(up.dot(exact.centroid), plane.offset, 1e-13);
      }
      EXPECT_EQ(free_surface_section(*g, {up, hi}).area, 0.0);
      EXPECT_EQ(free_surface_section(*g, {up, hi + 1}).area, 0.0);
    }
  }
}

// Tessellations: closed, outward, vertices on the wall, volume close to the exact one, and
// sharp edges (rims, box edges) made of mesh edges.
TEST(Geometry, TessellationClosedAndAccurate) {
  const Vector3d o(0.5, -0.2, 1.0), axis = unit(Vector3d(0.2, -0.3, 1));
  struct Case {
    TankShape shape;
    double h;
  };
  for (const Case& c :
       {Case{cylinder(1.0, 2.0, o, axis), 0.03}, Case{sphere(1.0, o), 0.03},
        Case{ellipsoid(Vector3d(0.6, 1.0, 1.5), o, axis), 0.03}, Case{box(Vector3d(1, 2, 3), o, axis), 0.1},
        Case{capsule(1.0, 1.0, dome(DomeKind::ellipsoidal, 0.3), dome(DomeKind::flat), o, axis), 0.03},
        Case{capsule(1.0, 1.0, dome(DomeKind::hemispherical), dome(DomeKind::ellipsoidal, 1.8), o, axis), 0.03}}) {
    const auto g = TankGeometry::create(c.shape);
    MatrixX3d V;
    MatrixX3i F;
    g->tessellate(c.h, V, F);
    EXPECT_TRUE(closed_and_oriented(F));
    const double exact = g->clipped_moments({Vector3d::UnitZ(), 1e3}).volume, vol = mesh_volume(V, F);
    EXPECT_GT(vol, 0.0);
    EXPECT_LT(rel(vol, exact), 1e-3) << int(c.shape.kind);
    double off = 0, longest = 0;
    for (Eigen::Index i = 0; i < V.rows(); ++i) off = std::max(off, std::abs(g->implicit(V.row(i).transpose())));
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k) longest = std::max(longest, (V.row(F(f, k)) - V.row(F(f, (k + 1) % 3))).norm());
    EXPECT_LT(off, 1e-12 * g->size_scale());
    EXPECT_LT(longest, 1.75 * c.h);  // ring and profile edges <= h, strip diagonals up to ~sqrt(2) h
    std::printf("  shape %d: %ld triangles, volume error %.2e, max |implicit| %.1e, longest edge %.3f h\n",
                int(c.shape.kind), long(F.rows()), rel(vol, exact), off, longest / c.h);
  }
  // Cylinder: no triangle has vertices strictly on an end disk and strictly on the barrel.
  {
    const auto g = TankGeometry::create(cylinder(1.0, 2.0));
    MatrixX3d V;
    MatrixX3i F;
    g->tessellate(0.1, V, F);
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      bool disk = false, barrel = false;
      for (int k = 0; k < 3; ++k) {
        const Vector3d p = V.row(F(f, k));
        const double r = std::hypot(p.x(), p.y());
        disk |= r < 1 - 1e-12;
        barrel |= p.z() > 1e-12 && p.z() < 2 - 1e-12;
      }
      EXPECT_FALSE(disk && barrel) << f;
    }
  }
  // Box: every triangle lies in one face.
  {
    const Vector3d size(1, 2, 3);
    const auto g = TankGeometry::create(box(size));
    MatrixX3d V;
    MatrixX3i F;
    g->tessellate(0.3, V, F);
    EXPECT_TRUE(closed_and_oriented(F));
    EXPECT_NEAR(mesh_volume(V, F), 6.0, 1e-13);
    const Vector3d lo(-0.5, -1, 0), hi(0.5, 1, 3);
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      bool common = false;
      for (int axis = 0; axis < 3; ++axis)
        for (const double side : {lo[axis], hi[axis]}) {
          bool all = true;
          for (int k = 0; k < 3; ++k) all &= V(F(f, k), axis) == side;
          common |= all;
        }
      EXPECT_TRUE(common) << f;
    }
  }
}

// Projection lands on the wall (implicit = 0) at the closest point (|x - p| = |implicit(x)|).
TEST(Geometry, ProjectToWall) {
  const Vector3d o(0.3, 0.2, -0.1), axis = unit(Vector3d(-0.4, 0.1, 1));
  std::mt19937 rng(3);
  for (const TankShape& shape :
       {cylinder(0.8, 1.6, o, axis), sphere(0.9, o), ellipsoid(Vector3d(0.5, 0.8, 1.3), o, axis),
        box(Vector3d(1, 0.7, 1.5), o, axis),
        capsule(0.7, 1.0, dome(DomeKind::ellipsoidal, 0.35), dome(DomeKind::ellipsoidal, 2.0), o, axis),
        capsule(0.7, 0.5, dome(DomeKind::flat), dome(DomeKind::hemispherical), o, axis)}) {
    const auto g = TankGeometry::create(shape);
    const double size = g->size_scale();
    Vector3d lo, hi;
    for (int i = 0; i < 3; ++i) {
      lo[i] = g->support_min(Vector3d::Unit(i)) - 0.1 * size;
      hi[i] = g->support_max(Vector3d::Unit(i)) + 0.1 * size;
    }
    std::uniform_real_distribution<double> u(0, 1);
    double worst_wall = 0, worst_dist = 0;
    for (int trial = 0; trial < 20000; ++trial) {
      const Vector3d x = lo + (hi - lo).cwiseProduct(Vector3d(u(rng), u(rng), u(rng)));
      const Vector3d p = g->project_to_wall(x);
      worst_wall = std::max(worst_wall, std::abs(g->implicit(p)) / size);
      worst_dist = std::max(worst_dist, std::abs((x - p).norm() - std::abs(g->implicit(x))) / size);
      EXPECT_LT((g->project_to_wall(p) - p).norm(), 1e-12 * size);
    }
    EXPECT_LT(worst_wall, 1e-12) << int(shape.kind);
    EXPECT_LT(worst_dist, 1e-12) << int(shape.kind);
  }
  // Exact signed distances of simple cases.
  const auto s = TankGeometry::create(sphere(1.0));
  EXPECT_NEAR(s->implicit(Vector3d(0.3, 0.4, 0)), -0.5, 1e-15);
  EXPECT_NEAR(s->implicit(Vector3d(0, 3, 4)), 4.0, 1e-15);
  const auto cyl = TankGeometry::create(cylinder(1.0, 2.0));
  EXPECT_NEAR(cyl->implicit(Vector3d(0.2, 0, 0.5)), -0.5, 1e-15);
  EXPECT_NEAR(cyl->implicit(Vector3d(2, 0, 3)), std::sqrt(2.0), 1e-15);
  // Near-rim and near-edge points land exactly on the sharp edge.
  const Vector3d rim = cyl->project_to_wall(Vector3d(0.6 * (1 - 2e-7), 0.8 * (1 - 2e-7), 2 - 1e-7));
  EXPECT_NEAR(rim.z(), 2.0, 1e-15);
  EXPECT_NEAR(std::hypot(rim.x(), rim.y()), 1.0, 1e-15);
  const auto b = TankGeometry::create(box(Vector3d(1, 2, 3)));
  const Vector3d edge = b->project_to_wall(Vector3d(0.5 - 1e-7, 0.3, 3 - 2e-7));
  EXPECT_EQ(edge, Vector3d(0.5, 0.3, 3.0));
  const Vector3d corner = b->project_to_wall(Vector3d(-0.5 + 1e-7, 1 + 1e-8, 1e-7));
  EXPECT_EQ(corner, Vector3d(-0.5, 1.0, 0.0));
}

TEST(Geometry, SurfaceKind) {
  // A box given as triangles must reproduce the box primitive.
  const Vector3d o(0.2, 0.4, -1), axis = unit(Vector3d(1, 0.5, 0.3));
  const TankShape prim = box(Vector3d(1, 0.6, 1.4));
  MatrixX3d V;
  MatrixX3i F;
  TankGeometry::create(prim)->tessellate(0.2, V, F);
  TankShape surf;
  surf.kind = ShapeKind::surface;
  surf.surface_vertices = V;
  surf.surface_triangles = F;
  surf.surface_file = "box.stl";
  surf.origin = o;
  surf.axis = axis;
  TankShape placed = prim;
  placed.origin = o;
  placed.axis = axis;
  const auto gs = TankGeometry::create(surf), gb = TankGeometry::create(placed);
  EXPECT_FALSE(gs->axisymmetric());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  double worst = 0;
  for (int i = 0; i < 5000; ++i) {
    const Vector3d x = o + Vector3d(u(rng), u(rng), u(rng));
    worst = std::max({worst, std::abs(gs->implicit(x) - gb->implicit(x)),
                      (gs->project_to_wall(x) - gb->project_to_wall(x)).norm() * (std::abs(gb->implicit(x)) > 1e-3)});
  }
  EXPECT_LT(worst, 1e-12);
  for (const Vector3d& up : {unit(Vector3d(0.2, -0.7, 1)), Vector3d(1, 0, 0)}) {
    const double lo = gb->support_min(up), hi = gb->support_max(up);
    EXPECT_NEAR(gs->support_min(up), lo, 1e-14);
    const SurfacePlane plane{up, lo + 0.37 * (hi - lo)};
    EXPECT_LT(moments_gap(gs->clipped_moments(plane), gb->clipped_moments(plane), 1.4), 1e-13);
    const SectionProperties a = free_surface_section(*gs, plane), b = free_surface_section(*gb, plane);
    EXPECT_LT(rel(a.area, b.area), 1e-13);
    EXPECT_LT((a.centroid - b.centroid).norm(), 1e-13);
  }
  MatrixX3d Vb;
  MatrixX3i Fb;
  gs->tessellate(1.0, Vb, Fb);
  EXPECT_EQ(Fb, F);
  EXPECT_LT((Vb - ((V * tank_frame_rotation(axis).transpose()).rowwise() + o.transpose())).norm(), 1e-14);

  // A fine sphere as triangles: signed distance within the chord error (the timing is printed
  // for information only; tests are never timed).
  MatrixX3d Vs;
  MatrixX3i Fs;
  TankGeometry::create(sphere(1.0))->tessellate(0.05, Vs, Fs);
  TankShape ball;
  ball.kind = ShapeKind::surface;
  ball.surface_vertices = Vs;
  ball.surface_triangles = Fs;
  const auto g = TankGeometry::create(ball);
  std::uniform_real_distribution<double> w(-1.3, 1.3);
  const int queries = 100000;
  int wrong_sign = 0;
  double worst_gap = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < queries; ++i) {
    const Vector3d x(w(rng), w(rng), w(rng));
    const double f = g->implicit(x), exact = x.norm() - 1.0;
    worst_gap = std::max(worst_gap, std::abs(f - exact));
    wrong_sign += std::abs(exact) > 1e-3 && (f > 0) != (exact > 0);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("  surface of %ld triangles: %d implicit() calls in %.3f s, max gap to the sphere %.1e\n",
              long(Fs.rows()), queries, seconds, worst_gap);
  EXPECT_GT(Fs.rows(), 10000);
  EXPECT_EQ(wrong_sign, 0);
  EXPECT_LT(worst_gap, 1e-3);
}

// Non-convex surface: sign against the generalized winding number, complementary half-spaces
// adding up to the whole tank, exact section against the volume derivative.
TEST(Geometry, NonConvexSurface) {
  MatrixX3d V;
  MatrixX3i F;
  TankGeometry::create(box(Vector3d(1, 1, 1)))->tessellate(0.1, V, F);
  for (Eigen::Index i = 0; i < V.rows(); ++i) {  // a dent in the top and one in a side
    const double x = V(i, 0), y = V(i, 1), z = V(i, 2);
    if (z > 1 - 1e-12) V(i, 2) -= 0.6 * std::exp(-20 * (x * x + y * y));
    if (x > 0.5 - 1e-12) V(i, 0) -= 0.4 * std::exp(-30 * (y * y + (z - 0.5) * (z - 0.5)));
  }
  TankShape s;
  s.kind = ShapeKind::surface;
  s.surface_vertices = V;
  s.surface_triangles = F;
  const auto g = TankGeometry::create(s);
  auto winding = [&](const Vector3d& p) {
    double w = 0;
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      const Vector3d a = V.row(F(f, 0)).transpose() - p, b = V.row(F(f, 1)).transpose() - p,
                     c = V.row(F(f, 2)).transpose() - p;
      const double la = a.norm(), lb = b.norm(), lc = c.norm();
      w += 2 * std::atan2(a.dot(b.cross(c)), la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb);
    }
    return w / (4 * kPi);
  };
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  int wrong = 0;
  for (int i = 0; i < 1000; ++i) {
    const Vector3d x(0.7 * u(rng), 0.7 * u(rng), 0.5 + 0.7 * u(rng));
    const double f = g->implicit(x);
    wrong += std::abs(f) > 1e-9 && (winding(x) > 0.5) != (f < 0);
  }
  EXPECT_EQ(wrong, 0);
  const Moments full = g->clipped_moments({Vector3d::UnitZ(), 10});
  EXPECT_LT(rel(full.volume, mesh_volume(V, F)), 1e-14);
  for (const Vector3d& up : {unit(Vector3d(0.3, -0.2, 1)), unit(Vector3d(1, 0.4, -0.2))}) {
    const double lo = g->support_min(up), hi = g->support_max(up);
    for (double f : {0.3, 0.6, 0.85}) {
      const double d = lo + f * (hi - lo);
      const Moments a = g->clipped_moments({up, d}), b = g->clipped_moments({-up, -d});
      Moments sum;
      sum.volume = a.volume + b.volume;
      sum.first = a.first + b.first;
      sum.second = a.second + b.second;
      EXPECT_LT(moments_gap(sum, full, 1.0), 1e-14);
      const SectionProperties exact = free_surface_section(*g, {up, d}), fd = g->TankGeometry::section({up, d});
      EXPECT_LT(rel(fd.area, exact.area), 1e-8);
      EXPECT_LT((fd.centroid - exact.centroid).norm(), 1e-8);
    }
  }
}

// fem reports the field and the problem; io (tank_geometry / tank_free_surface) names the key.
GeometryError error_in(const std::function<void()>& f) {
  try {
    f();
  } catch (const GeometryError& e) {
    return e;
  }
  ADD_FAILURE() << "no GeometryError";
  return GeometryError(GeometryField::origin, "none");
}

TEST(Geometry, BadInputsAreFieldErrors) {
  auto field_of = [](const TankShape& s) { return error_in([&] { TankGeometry::create(s); }).field; };
  const GeometryError radius = error_in([] { TankGeometry::create(cylinder(-1, 2)); });
  EXPECT_EQ(radius.field, GeometryField::radius);
  EXPECT_EQ(radius.problem, "-1 (expected a finite value > 0)");
  EXPECT_EQ(std::string(radius.what()), "radius: -1 (expected a finite value > 0)");
  EXPECT_EQ(field_of(cylinder(1, 0)), GeometryField::length);
  EXPECT_EQ(field_of(sphere(std::nan(""))), GeometryField::radius);
  EXPECT_EQ(field_of(ellipsoid(Vector3d(1, 0, 1))), GeometryField::semi_axes);
  EXPECT_EQ(field_of(box(Vector3d(1, 1, -2))), GeometryField::size);
  EXPECT_EQ(field_of(capsule(1, 1, dome(DomeKind::flat), dome(DomeKind::ellipsoidal, 0))), GeometryField::top_dome);
  EXPECT_EQ(field_of(capsule(1, 0, dome(DomeKind::flat), dome(DomeKind::hemispherical))), GeometryField::length);
  EXPECT_EQ(field_of(cylinder(1, 1, Vector3d::Zero(), Vector3d::Zero())), GeometryField::axis);
  EXPECT_NO_THROW(TankGeometry::create(capsule(1, 0, dome(DomeKind::hemispherical), dome(DomeKind::ellipsoidal, 0.5))));

  // io turns the field into the tank-file key.
  TankProblem problem;
  problem.source_file = "tank.yaml";
  problem.shape = cylinder(-1, 2);
  EXPECT_EQ(error_of([&] { tank_geometry(problem); }), "tank.yaml: tank.radius: -1 (expected a finite value > 0)");
  problem.shape = capsule(1, 1, dome(DomeKind::flat), dome(DomeKind::ellipsoidal, 0));
  EXPECT_NE(error_of([&] { tank_geometry(problem); }).find("tank.yaml: tank.domes.top: "), std::string::npos);

  // Surfaces: open, inconsistently oriented, inside out, bad index (the shared closed-surface check).
  MatrixX3d V;
  MatrixX3i F;
  TankGeometry::create(box(Vector3d(1, 1, 1)))->tessellate(1.0, V, F);
  TankShape s;
  s.kind = ShapeKind::surface;
  s.surface_vertices = V;
  s.surface_triangles = F.topRows(F.rows() - 1);
  EXPECT_NE(error_in([&] { TankGeometry::create(s); }).problem.find("surface is open"), std::string::npos);
  s.surface_triangles = F;
  s.surface_triangles.row(0) = F.row(0).reverse();
  EXPECT_NE(error_in([&] { TankGeometry::create(s); }).problem.find("inconsistent orientation"), std::string::npos);
  s.surface_triangles = F.rowwise().reverse();
  EXPECT_NE(error_in([&] { TankGeometry::create(s); }).problem.find("inverted"), std::string::npos);
  s.surface_triangles = F;
  s.surface_triangles(3, 1) = 99;
  EXPECT_EQ(field_of(s), GeometryField::surface);
  EXPECT_NE(error_in([&] { TankGeometry::create(s); }).problem.find("vertex 99"), std::string::npos);
  problem.shape = s;
  problem.shape.surface_file = "tank.stl";
  EXPECT_NE(error_of([&] { tank_geometry(problem); }).find("tank.yaml: tank.file: tank.stl: triangle 3"),
            std::string::npos);

  // Fill specs, from the tank file or from a command-line option.
  const auto g = TankGeometry::create(cylinder(1, 2));
  const Vector3d down(0, 0, -9.81);
  const GeometryError high = error_in([&] { free_surface_plane(*g, down, FillSpec{false, 3.2}); });
  EXPECT_EQ(high.field, GeometryField::fill_height);
  EXPECT_EQ(high.problem, "3.2 exceeds the tank height 2 along gravity (expected 0 < height <= 2)");
  EXPECT_EQ(error_in([&] { free_surface_plane(*g, down, FillSpec{false, 0}); }).field, GeometryField::fill_height);
  EXPECT_EQ(error_in([&] { free_surface_plane(*g, down, FillSpec{true, 0}); }).field, GeometryField::fill_fraction);
  EXPECT_EQ(error_in([&] { free_surface_plane(*g, down, FillSpec{true, 1.5}); }).problem,
            "1.5 (expected 0 < fraction <= 1)");
  EXPECT_EQ(error_in([&] { free_surface_plane(*g, Vector3d::Zero(), FillSpec{true, 0.5}); }).field,
            GeometryField::gravity);
  problem.shape = cylinder(1, 2);
  problem.fill = FillSpec{false, 3.2};
  EXPECT_EQ(error_of([&] { tank_free_surface(problem, *g); }),
            "tank.yaml: fill.height: 3.2 exceeds the tank height 2 along gravity (expected 0 < height <= 2)");
  problem.fill_source = "--fill-height";
  EXPECT_EQ(error_of([&] { tank_free_surface(problem, *g); }),
            "command line: --fill-height: 3.2 exceeds the tank height 2 along gravity (expected 0 < height <= 2)");
  EXPECT_THROW(
      {
        MatrixX3d Vt;
        MatrixX3i Ft;
        g->tessellate(0.0, Vt, Ft);
      },
      std::invalid_argument);
  EXPECT_NO_THROW(free_surface_plane(*g, down, FillSpec{false, 2.0}));
}

// One closed-surface check for io and fem: the surface shape built in memory refuses two
// separate bodies as the surface-file reader does (the liquid would not be connected).
TEST(Geometry, SurfaceShapeRefusesSeparateBodies) {
  MatrixX3d V;
  MatrixX3i F;
  TankGeometry::create(box(Vector3d(1, 1, 1)))->tessellate(0.5, V, F);
  TankShape s;
  s.kind = ShapeKind::surface;
  s.surface_vertices.resize(2 * V.rows(), 3);
  s.surface_vertices << V, V.rowwise() + Eigen::RowVector3d(3, 0, 0);
  s.surface_triangles.resize(2 * F.rows(), 3);
  s.surface_triangles << F, F.array() + static_cast<int>(V.rows());
  try {
    TankGeometry::create(s);
    ADD_FAILURE() << "two separate boxes accepted";
  } catch (const GeometryError& e) {
    EXPECT_EQ(e.field, GeometryField::surface);
    EXPECT_NE(e.problem.find("separate bodies"), std::string::npos) << e.problem;
  }
}

}  // namespace
}  // namespace sloshfem
