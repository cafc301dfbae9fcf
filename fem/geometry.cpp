// Exact tank geometry. Every primitive is written in its tank frame (DESIGN.md section 5) and
// placed in the body frame by x = origin + Rot y; PlacedShape does the frame changes once.
#include "fem/geometry.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "fem/errors.hpp"

namespace sloshfem {
namespace {

using Eigen::Matrix3d;
using Eigen::MatrixX3d;
using Eigen::MatrixX3i;
using Eigen::Vector2d;
using Eigen::Vector3d;
using Eigen::Vector3i;
template <int N>
using VecN = Eigen::Matrix<double, N, 1>;

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

// ------------------------------------------------------------------------------------------
// Messages

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string vec(const Vector3d& v) { return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]"; }

// Throws InputError("prefix: what"), or just "what" without a prefix.
[[noreturn]] void input_error(const std::string& prefix, const std::string& what) {
  throw InputError(prefix.empty() ? what : prefix + ": " + what);
}

// ------------------------------------------------------------------------------------------
// Circular segments

// x - sin x, by its Taylor series below 2 where the subtraction would cancel.
double x_minus_sin(double x) {
  if (x >= 2.0) return x - std::sin(x);
  const double x2 = x * x;
  double term = x * x2 / 6.0, sum = term;
  for (int k = 4; std::abs(term) > 1e-17 * std::abs(sum); k += 2) {
    term *= -x2 / (k * (k + 1));
    sum += term;
  }
  return sum;
}

// 12a - 8 sin 2a + sin 4a, by series below a = 1: orders 1 and 3 cancel exactly, leaving
// sum over odd k >= 5 of (-1)^((k-1)/2) ((4a)^k - 8 (2a)^k) / k!.
double segment_psi(double a) {
  if (a >= 1.0) return 12.0 * a - 8.0 * std::sin(2.0 * a) + std::sin(4.0 * a);
  const double p = 4.0 * a, q = 2.0 * a;
  double tp = std::pow(p, 5) / 120.0, tq = std::pow(q, 5) / 120.0, sign = 1.0;
  double sum = tp - 8.0 * tq;
  for (int k = 7;; k += 2) {
    tp *= p * p / ((k - 1) * k);
    tq *= q * q / ((k - 1) * k);
    sign = -sign;
    const double term = sign * (tp - 8.0 * tq);
    sum += term;
    if (std::abs(term) <= 1e-17 * std::abs(sum)) break;
  }
  return sum;
}

// Moments of the disk segment {u^2 + v^2 <= rho^2, u <= t}: area, int u, int u^2, int v^2
// (int v = int uv = 0). With the half-angle alpha seen from the centre: area =
// rho^2 (2a - sin 2a)/2, int u = -2/3 w^3, int u^2 = rho^4 (4a - sin 4a)/16,
// int v^2 = rho^4 (12a - 8 sin 2a + sin 4a)/48, w the half chord.
struct DiskSegment {
  double area = 0.0, su = 0.0, iuu = 0.0, ivv = 0.0;
};

DiskSegment disk_segment(double rho, double t) {
  if (!(rho > 0.0) || t <= -rho) return {};
  const double r2 = rho * rho, r4 = r2 * r2;
  if (t >= rho) return {kPi * r2, 0.0, 0.25 * kPi * r4, 0.25 * kPi * r4};
  const double w = std::sqrt((rho - t) * (rho + t));
  const double alpha = std::atan2(w, -t);
  return {0.5 * r2 * x_minus_sin(2.0 * alpha), -2.0 / 3.0 * w * w * w, r4 / 16.0 * x_minus_sin(4.0 * alpha),
          r4 / 48.0 * segment_psi(alpha)};
}

// ------------------------------------------------------------------------------------------
// Quadrature and root finding

// Gauss-Legendre rule in theta on [0, pi] pulled back to [-1, 1] by x = -cos(theta): nodes x_i,
// weights w_i sin(theta_i). The substitution makes sqrt-type endpoint singularities (planes
// tangent to a section circle, dome apices) smooth, so the rule converges exponentially on them.
struct CosRule {
  std::vector<double> x, w;
};

CosRule make_cos_rule(int n) {
  CosRule rule;
  for (int i = 0; i < n; ++i) {
    double x = std::cos(kPi * (i + 0.75) / (n + 0.5)), dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    const double weight = 2.0 / ((1.0 - x * x) * dp * dp);
    const double theta = 0.5 * kPi * (1.0 + x);
    rule.x.push_back(-std::cos(theta));
    rule.w.push_back(weight * 0.5 * kPi * std::sin(theta));
  }
  return rule;
}

const CosRule& cos_rule(int n) {
  static const CosRule r24 = make_cos_rule(24), r48 = make_cos_rule(48);
  return n == 24 ? r24 : r48;
}

// Integral of f over the union of the intervals [pts[k], pts[k+1]] on which `keep` holds at the
// midpoint; f is smooth inside each interval, with algebraic singularities allowed at the ends.
// Globally adaptive (QUADPACK QAG style): each piece is estimated by the 48-point cos-mapped
// rule with the 24-point rule as error estimate, and the piece with the largest error is halved
// until the summed error is below 1e-14 |I| + floor * length in every component. Rounding noise
// (planes a few ulps from a tangency) can make that unreachable: after 2000 pieces the result is
// accepted if within 1e-9 |I| + 1e3 floor, else NumericalError.
template <int N, class F, class Keep>
VecN<N> integrate(const F& f, const std::vector<double>& pts, const Keep& keep, const VecN<N>& floor_per_length) {
  struct Piece {
    double a, b;
    VecN<N> value, err;
  };
  auto estimate = [&](double a, double b) {
    const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
    const CosRule &coarse = cos_rule(24), &fine = cos_rule(48);
    VecN<N> i1 = VecN<N>::Zero(), i2 = VecN<N>::Zero();
    for (std::size_t k = 0; k < coarse.x.size(); ++k) i1 += coarse.w[k] * f(mid + half * coarse.x[k]);
    for (std::size_t k = 0; k < fine.x.size(); ++k) i2 += fine.w[k] * f(mid + half * fine.x[k]);
    return Piece{a, b, half * i2, half * (i1 - i2).cwiseAbs()};
  };
  std::vector<Piece> pieces;
  double length = 0.0;
  for (std::size_t k = 0; k + 1 < pts.size(); ++k)
    if (keep(0.5 * (pts[k] + pts[k + 1]))) {
      pieces.push_back(estimate(pts[k], pts[k + 1]));
      length += pts[k + 1] - pts[k];
    }
  const VecN<N> floor = length * floor_per_length;
  for (;;) {
    VecN<N> value = VecN<N>::Zero(), err = VecN<N>::Zero();
    for (const Piece& p : pieces) {
      value += p.value;
      err += p.err;
    }
    const VecN<N> tol = 1e-14 * value.cwiseAbs() + floor;
    if ((err.array() <= tol.array()).all()) return value;
    if (pieces.size() >= 2000) {
      if ((err.array() <= (1e-9 * value.cwiseAbs() + 1e3 * floor).array()).all()) return value;
      throw NumericalError("geometry: adaptive quadrature over the tank axis did not converge");
    }
    std::size_t worst = 0;
    double worst_ratio = -1.0;
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      const double ratio = (pieces[k].err.array() / tol.array()).maxCoeff();
      if (ratio > worst_ratio) {
        worst_ratio = ratio;
        worst = k;
      }
    }
    const double a = pieces[worst].a, b = pieces[worst].b, mid = 0.5 * (a + b);
    pieces[worst] = estimate(a, mid);
    pieces.push_back(estimate(mid, b));
  }
}

// Appends x0 + (p +- sqrt(q)) / a (the real ones) and the merge point x0 + p / a, for roots of
// quadratics whose discriminant q was simplified by hand so that it does not cancel.
void append_roots(double x0, double p, double q, double a, std::vector<double>& out) {
  if (!(a > 0.0)) return;
  out.push_back(x0 + p / a);
  if (q < 0.0) return;
  const double r = std::sqrt(q);
  out.push_back(x0 + (p - r) / a);
  out.push_back(x0 + (p + r) / a);
}

// Sorted, de-duplicated points of `pts` strictly inside (lo, hi), framed by lo and hi.
std::vector<double> breakpoints(std::vector<double> pts, double lo, double hi) {
  std::vector<double> out{lo, hi};
  for (double p : pts)
    if (p > lo && p < hi) out.push_back(p);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// Brent's method (Numerical Recipes zbrent) on [a, b] with f(a) fa <= 0 <= fb = f(b); stops when
// |f| <= ftol or the bracket is below xtol.
template <class F>
double brent_root(const F& f, double a, double b, double fa, double fb, double xtol, double ftol) {
  double c = b, fc = fb, d = b - a, e = d;
  for (int it = 0; it < 300; ++it) {
    if ((fb > 0.0 && fc > 0.0) || (fb < 0.0 && fc < 0.0)) {
      c = a;
      fc = fa;
      e = d = b - a;
    }
    if (std::abs(fc) < std::abs(fb)) {
      a = b;
      b = c;
      c = a;
      fa = fb;
      fb = fc;
      fc = fa;
    }
    const double tol1 = 2.0 * std::numeric_limits<double>::epsilon() * std::abs(b) + 0.5 * xtol;
    const double xm = 0.5 * (c - b);
    if (std::abs(xm) <= tol1 || std::abs(fb) <= ftol) return b;
    if (std::abs(e) >= tol1 && std::abs(fa) > std::abs(fb)) {
      const double s = fb / fa;
      double p, q;
      if (a == c) {
        p = 2.0 * xm * s;
        q = 1.0 - s;
      } else {
        const double qa = fa / fc, r = fb / fc;
        p = s * (2.0 * xm * qa * (qa - r) - (b - a) * (r - 1.0));
        q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
      }
      if (p > 0.0) q = -q;
      p = std::abs(p);
      if (2.0 * p < std::min(3.0 * xm * q - std::abs(tol1 * q), std::abs(e * q))) {
        e = d;
        d = p / q;
      } else {
        d = xm;
        e = d;
      }
    } else {
      d = xm;
      e = d;
    }
    a = b;
    fa = fb;
    b += std::abs(d) > tol1 ? d : std::copysign(tol1, xm);
    fb = f(b);
  }
  throw NumericalError("free_surface_plane: the fill-fraction root finding did not converge");
}

// ------------------------------------------------------------------------------------------
// Closest points on ellipses and ellipsoids (D. Eberly, "Distance from a point to an ellipse,
// an ellipsoid, or a hyperellipsoid", 2013): exact up to rounding, by bisection.

// Root s of sum_i (r_i z_i / (s + r_i))^2 = 1, r_{n-1} = 1 for the smallest axis; g is the
// left-hand side minus 1 at s = 0.
double eberly_root(int n, const double* r, const double* z, double g) {
  double s0 = z[n - 1] - 1.0, s1 = 0.0;
  if (g >= 0.0) {
    double len2 = 0.0;
    for (int i = 0; i < n; ++i) len2 += (r[i] * z[i]) * (r[i] * z[i]);
    s1 = std::sqrt(len2) - 1.0;
  }
  double s = s0;
  for (int it = 0; it < 2200; ++it) {
    s = 0.5 * (s0 + s1);
    if (s == s0 || s == s1) break;
    double gs = -1.0;
    for (int i = 0; i < n; ++i) {
      const double q = r[i] * z[i] / (s + r[i]);
      gs += q * q;
    }
    if (gs > 0.0)
      s0 = s;
    else if (gs < 0.0)
      s1 = s;
    else
      break;
  }
  return s;
}

// Closest point of the ellipse (x0/e0)^2 + (x1/e1)^2 = 1 to y, for e0 >= e1 > 0 and y >= 0.
Vector2d closest_ellipse_sorted(double e0, double e1, double y0, double y1) {
  if (y1 > 0.0) {
    if (y0 <= 0.0) return {0.0, e1};
    const double z[2] = {y0 / e0, y1 / e1};
    const double g = z[0] * z[0] + z[1] * z[1] - 1.0;
    if (g == 0.0) return {y0, y1};
    const double r[2] = {(e0 / e1) * (e0 / e1), 1.0};
    const double s = eberly_root(2, r, z, g);
    return {r[0] * y0 / (s + r[0]), y1 / (s + 1.0)};
  }
  const double numer = e0 * y0, denom = e0 * e0 - e1 * e1;
  if (numer < denom) {
    const double xde = numer / denom;
    return {e0 * xde, e1 * std::sqrt((1.0 - xde) * (1.0 + xde))};
  }
  return {e0, 0.0};
}

// Closest point of the ellipse with semi-axes e0, e1 (any order) to y (any quadrant).
Vector2d closest_on_ellipse(double e0, double e1, const Vector2d& y) {
  const double a0 = std::abs(y.x()), a1 = std::abs(y.y());
  const Vector2d x =
      e0 >= e1 ? closest_ellipse_sorted(e0, e1, a0, a1) : Vector2d(closest_ellipse_sorted(e1, e0, a1, a0).reverse());
  return {std::copysign(x.x(), y.x()), std::copysign(x.y(), y.y())};
}

// Closest point of the ellipsoid with semi-axes e0 >= e1 >= e2 > 0 to y >= 0.
Vector3d closest_ellipsoid_sorted(double e0, double e1, double e2, double y0, double y1, double y2) {
  if (y2 > 0.0) {
    if (y1 > 0.0) {
      if (y0 > 0.0) {
        const double z[3] = {y0 / e0, y1 / e1, y2 / e2};
        const double g = z[0] * z[0] + z[1] * z[1] + z[2] * z[2] - 1.0;
        if (g == 0.0) return {y0, y1, y2};
        const double r[3] = {(e0 / e2) * (e0 / e2), (e1 / e2) * (e1 / e2), 1.0};
        const double s = eberly_root(3, r, z, g);
        return {r[0] * y0 / (s + r[0]), r[1] * y1 / (s + r[1]), y2 / (s + 1.0)};
      }
      const Vector2d x = closest_ellipse_sorted(e1, e2, y1, y2);
      return {0.0, x.x(), x.y()};
    }
    if (y0 > 0.0) {
      const Vector2d x = closest_ellipse_sorted(e0, e2, y0, y2);
      return {x.x(), 0.0, x.y()};
    }
    return {0.0, 0.0, e2};
  }
  const double denom0 = e0 * e0 - e2 * e2, denom1 = e1 * e1 - e2 * e2;
  const double numer0 = e0 * y0, numer1 = e1 * y1;
  if (numer0 < denom0 && numer1 < denom1) {
    const double xde0 = numer0 / denom0, xde1 = numer1 / denom1;
    const double discr = 1.0 - xde0 * xde0 - xde1 * xde1;
    if (discr > 0.0) return {e0 * xde0, e1 * xde1, e2 * std::sqrt(discr)};
  }
  const Vector2d x = closest_ellipse_sorted(e0, e1, y0, y1);
  return {x.x(), x.y(), 0.0};
}

// Closest point of the ellipsoid sum (x_i / e_i)^2 = 1 to y (any axes order, any octant).
Vector3d closest_on_ellipsoid(const Vector3d& e, const Vector3d& y) {
  std::array<int, 3> p{0, 1, 2};
  std::stable_sort(p.begin(), p.end(), [&](int i, int j) { return e[i] > e[j]; });
  const Vector3d xs =
      closest_ellipsoid_sorted(e[p[0]], e[p[1]], e[p[2]], std::abs(y[p[0]]), std::abs(y[p[1]]), std::abs(y[p[2]]));
  Vector3d x;
  for (int i = 0; i < 3; ++i) x[p[i]] = std::copysign(xs[i], y[p[i]]);
  return x;
}

// ------------------------------------------------------------------------------------------
// Tessellation helpers

// Arc-length parametrisation of a planar curve c(t), t in [t0, t1], tabulated on 4096 chords
// (only used to space vertices; the vertices themselves are evaluated exactly on the curve).
class ArcTable {
 public:
  template <class Curve>
  ArcTable(const Curve& c, double t0, double t1) {
    constexpr int kChords = 4096;
    Vector2d prev = c(t0);
    t_.push_back(t0);
    s_.push_back(0.0);
    for (int k = 1; k <= kChords; ++k) {
      const double t = t0 + (t1 - t0) * k / kChords;
      const Vector2d p = c(t);
      t_.push_back(t);
      s_.push_back(s_.back() + (p - prev).norm());
      prev = p;
    }
  }
  double length() const { return s_.back(); }
  // Parameter at arc length s (linear between table entries).
  double param(double s) const {
    const auto it = std::upper_bound(s_.begin(), s_.end(), s);
    if (it == s_.begin()) return t_.front();
    if (it == s_.end()) return t_.back();
    const std::size_t k = static_cast<std::size_t>(it - s_.begin());
    const double f = (s - s_[k - 1]) / (s_[k] - s_[k - 1]);
    return t_[k - 1] + f * (t_[k] - t_[k - 1]);
  }

 private:
  std::vector<double> t_, s_;
};

// A ring of wall vertices around the tank z axis, counter-clockwise seen from +z, with the
// angular parameter of each vertex (the first one below one angular step); a pole has one vertex.
struct Ring {
  std::vector<int> ids;
  std::vector<double> angles;
};

// Triangles between consecutive rings a, b (a nearer the bottom pole along the profile). The
// normal theta_hat x profile_tangent then points outward. Each step advances along the ring
// whose next vertex has the smaller angle, which keeps the strip free of folds.
void stitch_rings(const Ring& a, const Ring& b, std::vector<Vector3i>& tris) {
  const int na = static_cast<int>(a.ids.size()), nb = static_cast<int>(b.ids.size());
  if (na == 1) {
    for (int j = 0; j < nb; ++j) tris.emplace_back(a.ids[0], b.ids[(j + 1) % nb], b.ids[j]);
    return;
  }
  if (nb == 1) {
    for (int i = 0; i < na; ++i) tris.emplace_back(a.ids[i], a.ids[(i + 1) % na], b.ids[0]);
    return;
  }
  auto next_angle = [](const Ring& r, int i) {
    return i + 1 < static_cast<int>(r.angles.size()) ? r.angles[i + 1] : r.angles[0] + 2.0 * kPi;
  };
  int i = 0, j = 0;
  while (i < na || j < nb) {
    if (j == nb || (i < na && next_angle(a, i) <= next_angle(b, j))) {
      tris.emplace_back(a.ids[i], a.ids[(i + 1) % na], b.ids[j % nb]);
      ++i;
    } else {
      tris.emplace_back(a.ids[i % na], b.ids[(j + 1) % nb], b.ids[j]);
      ++j;
    }
  }
}

// Copies vertex and triangle lists into the #V x 3 / #F x 3 output matrices.
void to_matrices(const std::vector<Vector3d>& verts, const std::vector<Vector3i>& tris, MatrixX3d& V, MatrixX3i& F) {
  V.resize(static_cast<Eigen::Index>(verts.size()), 3);
  F.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (std::size_t i = 0; i < verts.size(); ++i) V.row(static_cast<Eigen::Index>(i)) = verts[i].transpose();
  for (std::size_t i = 0; i < tris.size(); ++i) F.row(static_cast<Eigen::Index>(i)) = tris[i].transpose();
}

// Ring count for a circle-like ring of perimeter `perimeter` at edge length h.
int ring_count(double perimeter, double h) { return std::max(6, static_cast<int>(std::ceil(perimeter / h))); }

// Segment count for a profile piece of length `length` at edge length h (at least `min_count`).
int piece_count(double length, double h, int min_count) {
  return std::max(min_count, static_cast<int>(std::ceil(length / h)));
}

// Closed grid triangulation of the faces of the box [lo, hi] with n[i] cells along axis i,
// outward and counter-clockwise seen from outside; shared edge vertices are created once.
void box_surface(const Vector3d& lo, const Vector3d& hi, const std::array<int, 3>& n, MatrixX3d& V, MatrixX3i& F) {
  std::vector<Vector3d> verts;
  std::vector<Vector3i> tris;
  std::unordered_map<std::int64_t, int> index;
  auto coord = [&](int axis, int i) {
    return i == n[axis] ? hi[axis] : lo[axis] + (hi[axis] - lo[axis]) * i / n[axis];
  };
  auto vertex = [&](const std::array<int, 3>& g) {
    const std::int64_t key = g[0] + std::int64_t(n[0] + 1) * (g[1] + std::int64_t(n[1] + 1) * g[2]);
    const auto [it, inserted] = index.emplace(key, static_cast<int>(verts.size()));
    if (inserted) verts.emplace_back(coord(0, g[0]), coord(1, g[1]), coord(2, g[2]));
    return it->second;
  };
  for (int k = 0; k < 3; ++k) {
    const int p = (k + 1) % 3, q = (k + 2) % 3;  // e_p x e_q = e_k
    for (int side = 0; side < 2; ++side) {
      for (int i = 0; i < n[p]; ++i)
        for (int j = 0; j < n[q]; ++j) {
          std::array<int, 4> c{};
          const int di[4] = {0, 1, 1, 0}, dj[4] = {0, 0, 1, 1};
          for (int m = 0; m < 4; ++m) {
            std::array<int, 3> g{};
            g[k] = side ? n[k] : 0;
            g[p] = i + di[m];
            g[q] = j + dj[m];
            c[m] = vertex(g);
          }
          if (side) {
            tris.emplace_back(c[0], c[1], c[2]);
            tris.emplace_back(c[0], c[2], c[3]);
          } else {
            tris.emplace_back(c[0], c[2], c[1]);
            tris.emplace_back(c[0], c[3], c[2]);
          }
        }
    }
  }
  to_matrices(verts, tris, V, F);
}

// ------------------------------------------------------------------------------------------
// Closed polyhedra cut by a plane

// Part of a triangle on the wet side w = n.y - d <= 0, in the triangle's orientation, with
// w at each polygon vertex, and the points where its boundary leaves (exit) and re-enters
// (entry) the wet side. Crossings are interpolated from the lower-indexed end of each edge so
// that both triangles of an edge produce the same point.
struct ClippedTriangle {
  std::array<Vector3d, 4> p;
  std::array<double, 4> w{};
  int size = 0;
  bool cut = false;
  Vector3d entry = Vector3d::Zero(), exit = Vector3d::Zero();
};

ClippedTriangle clip_triangle(const MatrixX3d& V, const Vector3i& tri, const Vector3d& n, double d) {
  ClippedTriangle c;
  std::array<Vector3d, 3> x;
  std::array<double, 3> w{};
  for (int k = 0; k < 3; ++k) {
    x[k] = V.row(tri[k]).transpose();
    w[k] = n.dot(x[k]) - d;
  }
  for (int k = 0; k < 3; ++k) {
    const int k1 = (k + 1) % 3;
    const bool in0 = w[k] <= 0.0, in1 = w[k1] <= 0.0;
    if (in0) {
      c.p[c.size] = x[k];
      c.w[c.size++] = w[k];
    }
    if (in0 != in1) {
      int i = k, j = k1;
      if (tri[j] < tri[i]) std::swap(i, j);
      const Vector3d y = x[i] + (w[i] / (w[i] - w[j])) * (x[j] - x[i]);
      c.p[c.size] = y;
      c.w[c.size++] = 0.0;
      (in0 ? c.exit : c.entry) = y;
      c.cut = true;
    }
  }
  return c;
}

// Moments of {y inside the closed surface (V, F) : n.y <= d}, n unit. Divergence theorem with
// the field n phi(y), phi = int_0^w f(P + s n) ds, w = n.y - d, P = y - w n: div = f and the
// field vanishes on the cut plane, so only the wetted triangle parts contribute,
//   int_Q f = sum_T (n.N_T) mean_T(phi),
// phi = w, w P + w^2/2 n, w P P^T + w^2/2 (P n^T + n P^T) + w^3/3 n n^T for f = 1, y, y y^T;
// the means are exact with the cubic 7-point rule (vertices 1/20, mid-edges 2/15, centroid 9/20).
// Terms grow like |w|^3 and cancel in the sum, so callers keep d at most the support value.
Moments polyhedron_moments(const MatrixX3d& V, const MatrixX3i& F, const Vector3d& n, double d) {
  Moments m;
  const Matrix3d nn = n * n.transpose();
  auto add_point = [&](double c, const Vector3d& y, double w) {
    const Vector3d P = y - w * n;
    m.volume += c * w;
    m.first += c * (w * P + 0.5 * w * w * n);
    const Vector3d Pn = P * (0.5 * w * w);
    m.second += c * (w * P * P.transpose() + Pn * n.transpose() + n * Pn.transpose() + (w * w * w / 3.0) * nn);
  };
  auto add_triangle = [&](const Vector3d& q0, const Vector3d& q1, const Vector3d& q2, double w0, double w1, double w2) {
    const double c = 0.5 * n.dot((q1 - q0).cross(q2 - q0));
    if (c == 0.0) return;
    add_point(c / 20.0, q0, w0);
    add_point(c / 20.0, q1, w1);
    add_point(c / 20.0, q2, w2);
    add_point(c * 2.0 / 15.0, 0.5 * (q0 + q1), 0.5 * (w0 + w1));
    add_point(c * 2.0 / 15.0, 0.5 * (q1 + q2), 0.5 * (w1 + w2));
    add_point(c * 2.0 / 15.0, 0.5 * (q2 + q0), 0.5 * (w2 + w0));
    add_point(c * 9.0 / 20.0, (q0 + q1 + q2) / 3.0, (w0 + w1 + w2) / 3.0);
  };
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const ClippedTriangle t = clip_triangle(V, F.row(f).transpose(), n, d);
    for (int k = 1; k + 1 < t.size; ++k) add_triangle(t.p[0], t.p[k], t.p[k + 1], t.w[0], t.w[k], t.w[k + 1]);
  }
  return m;
}

// Area and centroid of the cut of the closed surface (V, F) by the plane n.y = d: the cap
// boundary is the union of the triangles' cut segments, entry -> exit, counter-clockwise seen
// from +n; the shoelace fan from one of its points gives the exact polygon area and centroid.
SectionProperties polyhedron_section(const MatrixX3d& V, const MatrixX3i& F, const Vector3d& n, double d) {
  double area = 0.0;
  Vector3d first = Vector3d::Zero(), o = Vector3d::Zero();
  bool have_origin = false;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const ClippedTriangle t = clip_triangle(V, F.row(f).transpose(), n, d);
    if (!t.cut) continue;
    if (!have_origin) {
      o = t.exit;
      have_origin = true;
    }
    const double a = 0.5 * n.dot((t.entry - o).cross(t.exit - o));
    area += a;
    first += a * (o + t.entry + t.exit) / 3.0;
  }
  if (!(area > 0.0)) return {};
  return {area, first / area};
}

// ------------------------------------------------------------------------------------------
// Placement in the body frame

class PlacedShape : public TankGeometry {
 public:
  PlacedShape(const Vector3d& origin, const Matrix3d& rot) : origin_(origin), rot_(rot) {}

  double implicit(const Vector3d& x) const final { return implicit_tank(to_tank(x)); }
  Vector3d project_to_wall(const Vector3d& x) const final { return origin_ + rot_ * project_tank(to_tank(x)); }
  void tessellate(double h, MatrixX3d& V, MatrixX3i& F) const final {
    if (!(h > 0.0) || !std::isfinite(h))
      throw InputError("mesh.size: " + num(h) + " (expected a finite edge length > 0)");
    tessellate_tank(h, V, F);
    V = ((V * rot_.transpose()).rowwise() + origin_.transpose()).eval();
  }
  // Body moments from tank moments m_t of the same region: x = o + Rot y gives
  // int x = V o + Rot m1, int x x^T = Rot M2 Rot^T + o (Rot m1)^T + (Rot m1) o^T + V o o^T.
  Moments clipped_moments(const SurfacePlane& plane) const final {
    const auto [n, d] = tank_plane(plane);
    const Moments t = moments_tank(n, d);
    Moments b;
    b.volume = t.volume;
    const Vector3d f = rot_ * t.first;
    b.first = t.volume * origin_ + f;
    b.second = rot_ * t.second * rot_.transpose() + origin_ * f.transpose() + f * origin_.transpose() +
               t.volume * origin_ * origin_.transpose();
    return b;
  }
  double support_min(const Vector3d& up) const final { return up.dot(origin_) - support_tank(-rot_.transpose() * up); }
  double support_max(const Vector3d& up) const final { return up.dot(origin_) + support_tank(rot_.transpose() * up); }
  double size_scale() const final {
    Vector3d extent;
    for (int i = 0; i < 3; ++i) extent[i] = support_max(Vector3d::Unit(i)) - support_min(Vector3d::Unit(i));
    return extent.norm();
  }
  Vector3d axis_origin() const final { return origin_; }
  Vector3d axis_direction() const final { return rot_.col(2); }
  SectionProperties section(const SurfacePlane& plane) const final {
    const auto [n, d] = tank_plane(plane);
    SectionProperties s = section_tank(n, d);
    if (!(s.area > 0.0)) return {};
    s.centroid = origin_ + rot_ * s.centroid;
    return s;
  }

 protected:
  // The same operations in the tank frame; planes are {n.y <= d} with n unit.
  virtual double implicit_tank(const Vector3d& y) const = 0;
  virtual Vector3d project_tank(const Vector3d& y) const = 0;
  virtual void tessellate_tank(double h, MatrixX3d& V, MatrixX3i& F) const = 0;
  virtual Moments moments_tank(const Vector3d& n, double d) const = 0;
  virtual SectionProperties section_tank(const Vector3d& n, double d) const = 0;
  // max n.y over the tank, positively homogeneous in n.
  virtual double support_tank(const Vector3d& n) const = 0;

 private:
  Vector3d to_tank(const Vector3d& x) const { return rot_.transpose() * (x - origin_); }
  // Tank-frame unit normal and offset of a body-frame plane (up need not be unit).
  std::pair<Vector3d, double> tank_plane(const SurfacePlane& plane) const {
    const double len = plane.up.norm();
    if (!(len > 0.0)) throw NumericalError("geometry: the free-surface normal `up` is zero");
    return {rot_.transpose() * plane.up / len, (plane.offset - plane.up.dot(origin_)) / len};
  }

  Vector3d origin_;
  Matrix3d rot_;
};

// ------------------------------------------------------------------------------------------
// Bodies of revolution about the tank z axis: a barrel of radius R on 0 <= z <= L closed by a
// flat end or a half-ellipsoid dome (height c, rho(z)^2/R^2 + (dz/c)^2 = 1) at each end.
// Cylinder: two flat ends; sphere: L = 0 and two domes of height R; capsule: anything.

class RevolutionShape final : public PlacedShape {
 public:
  RevolutionShape(double radius, double length, double bottom_height, double top_height, const Vector3d& origin,
                  const Matrix3d& rot)
      : PlacedShape(origin, rot),
        R_(radius),
        L_(length),
        cb_(bottom_height),
        ct_(top_height),
        zbot_(-bottom_height),
        ztop_(length + top_height),
        volume_(kPi * radius * radius * (length + 2.0 / 3.0 * (bottom_height + top_height))),
        lc_(std::max(radius, std::max(bottom_height, length + top_height))),
        snap_tol_(1e-6 * std::sqrt(8.0 * radius * radius + (ztop_ - zbot_) * (ztop_ - zbot_))) {}

  bool axisymmetric() const override { return true; }

 private:
  // Section radius at height z (0 outside the tank).
  double rho(double z) const {
    if (z < 0.0) {
      if (cb_ == 0.0 || z <= -cb_) return 0.0;
      const double u = z / cb_;
      return R_ * std::sqrt((1.0 - u) * (1.0 + u));
    }
    if (z > L_) {
      if (ct_ == 0.0 || z >= L_ + ct_) return 0.0;
      const double u = (z - L_) / ct_;
      return R_ * std::sqrt((1.0 - u) * (1.0 + u));
    }
    return R_;
  }

  // Closest point to (r, dz) of the quarter ellipse {(R cos t, -c sin t), 0 <= t <= pi/2}
  // (a bottom dome about its junction centre). Below the junction plane the full-ellipse
  // closest point lies on this quarter. Above it, the squared distance D(t) has
  // D'(t)/2R ~ g(t) = R r sin t + c dz cos t - (R^2 - c^2) sin t cos t, positive at t = 0;
  // g/cos t is convex, so besides t = 0 (and the apex) the only local minimum is the root of g
  // after the minimum t* of g/cos t (cos^3 t* = R r / (R^2 - c^2)), present only for c < R.
  Vector2d dome_point(double r, double dz, double c) const {
    if (dz <= 0.0) {
      const Vector2d x = closest_on_ellipse(R_, c, Vector2d(r, -dz));
      return {x.x(), -x.y()};
    }
    const Vector2d q(r, dz);
    Vector2d best(R_, 0.0);
    auto consider = [&](const Vector2d& p) {
      if ((p - q).squaredNorm() < (best - q).squaredNorm()) best = p;
    };
    consider(Vector2d(0.0, -c));
    if (c < R_) {
      const double k = R_ * R_ - c * c, cube = R_ * r / k;
      if (cube < 1.0) {
        auto g = [&](double t) { return R_ * r * std::sin(t) + c * dz * std::cos(t) - k * std::sin(t) * std::cos(t); };
        double lo = std::acos(std::cbrt(cube)), hi = 0.5 * kPi;
        if (g(lo) < 0.0) {
          for (int it = 0; it < 200 && hi - lo > 1e-16; ++it) {
            const double mid = 0.5 * (lo + hi);
            (g(mid) < 0.0 ? lo : hi) = mid;
          }
          const double t = 0.5 * (lo + hi);
          consider(Vector2d(R_ * std::cos(t), -c * std::sin(t)));
        }
      }
    }
    return best;
  }

  // Exact closest wall point in the meridian half-plane (r >= 0, z): the nearest of the
  // closest points on the barrel line, the bottom end and the top end.
  Vector2d closest_meridian(double r, double z) const {
    const Vector2d q(r, z);
    Vector2d best(R_, std::clamp(z, 0.0, L_));
    auto consider = [&](const Vector2d& p) {
      if ((p - q).squaredNorm() < (best - q).squaredNorm()) best = p;
    };
    consider(cb_ > 0.0 ? dome_point(r, z, cb_) : Vector2d(std::min(r, R_), 0.0));
    if (ct_ > 0.0) {
      const Vector2d p = dome_point(r, L_ - z, ct_);
      consider(Vector2d(p.x(), L_ - p.y()));
    } else {
      consider(Vector2d(std::min(r, R_), L_));
    }
    return best;
  }

  double implicit_tank(const Vector3d& y) const override {
    const double r = std::hypot(y.x(), y.y());
    const double dist = (closest_meridian(r, y.z()) - Vector2d(r, y.z())).norm();
    const bool inside = y.z() > zbot_ && y.z() < ztop_ && r < rho(y.z());
    return inside ? -dist : dist;
  }

  Vector3d project_tank(const Vector3d& y) const override {
    const double r = std::hypot(y.x(), y.y());
    Vector2d p = closest_meridian(r, y.z());
    // Within the tolerance of both faces of a flat-end rim: onto the rim circle.
    if (std::abs(r - R_) <= snap_tol_) {
      if (cb_ == 0.0 && std::abs(y.z()) <= snap_tol_) p = Vector2d(R_, 0.0);
      if (ct_ == 0.0 && std::abs(y.z() - L_) <= snap_tol_) p = Vector2d(R_, L_);
    }
    const Vector2d dir = r > 0.0 ? Vector2d(y.x() / r, y.y() / r) : Vector2d(1.0, 0.0);
    return {p.x() * dir.x(), p.x() * dir.y(), p.y()};
  }

  // Rings of vertices on profile points spaced by about h along the meridian; the rims and
  // barrel/dome junctions are profile points, so sharp rims are rings of mesh edges.
  void tessellate_tank(double h, MatrixX3d& V, MatrixX3i& F) const override {
    std::vector<Vector2d> prof;
    auto add_line = [&](const Vector2d& a, const Vector2d& b) {
      const int m = piece_count((b - a).norm(), h, 1);
      for (int j = 1; j <= m; ++j) prof.push_back(j == m ? b : Vector2d(a + (b - a) * (double(j) / m)));
    };
    // Dome arc c(t), t in [0, pi/2], with its exact end point.
    auto add_arc = [&](const auto& curve, const Vector2d& end) {
      const ArcTable table(curve, 0.0, 0.5 * kPi);
      const int m = piece_count(table.length(), h, 2);
      for (int j = 1; j <= m; ++j) prof.push_back(j == m ? end : curve(table.param(table.length() * j / m)));
    };
    if (cb_ > 0.0) {
      prof.emplace_back(0.0, -cb_);
      add_arc([&](double t) { return Vector2d(R_ * std::sin(t), -cb_ * std::cos(t)); }, Vector2d(R_, 0.0));
    } else {
      prof.emplace_back(0.0, 0.0);
      add_line(Vector2d(0.0, 0.0), Vector2d(R_, 0.0));
    }
    if (L_ > 0.0) add_line(Vector2d(R_, 0.0), Vector2d(R_, L_));
    if (ct_ > 0.0)
      add_arc([&](double t) { return Vector2d(R_ * std::cos(t), L_ + ct_ * std::sin(t)); }, Vector2d(0.0, L_ + ct_));
    else
      add_line(Vector2d(R_, L_), Vector2d(0.0, L_));

    std::vector<Vector3d> verts;
    std::vector<Vector3i> tris;
    Ring prev;
    for (std::size_t k = 0; k < prof.size(); ++k) {
      Ring ring;
      const double r = prof[k].x(), z = prof[k].y();
      if (k == 0 || k + 1 == prof.size()) {
        ring.ids.push_back(static_cast<int>(verts.size()));
        ring.angles.push_back(0.0);
        verts.emplace_back(0.0, 0.0, z);
      } else {
        const int n = ring_count(2.0 * kPi * r, h);
        const double shift = (k % 2) ? 0.5 : 0.0;  // staggered rings give near-equilateral strips
        for (int j = 0; j < n; ++j) {
          const double a = 2.0 * kPi * (j + shift) / n;
          ring.ids.push_back(static_cast<int>(verts.size()));
          ring.angles.push_back(a);
          verts.emplace_back(r * std::cos(a), r * std::sin(a), z);
        }
      }
      if (k > 0) stitch_rings(prev, ring, tris);
      prev = std::move(ring);
    }
    to_matrices(verts, tris, V, F);
  }

  // Slices z = const: the disk of radius rho(z) cut by u <= t(z), u = (n_x x + n_y y)/s along
  // e = (n_x, n_y)/s, t = (d - n_z z)/s; the closed-form segment moments are integrated over z
  // between breakpoints at the barrel/dome junctions and where the plane is tangent to a
  // section circle (t = +-rho: linear on the barrel, a quadratic on a dome).
  Moments moments_tank(const Vector3d& n, double d) const override {
    const double s = std::hypot(n.x(), n.y()), nz = n.z();
    std::vector<double> pts{0.0, L_};
    if (s == 0.0) {
      pts.push_back(d / nz);
    } else {
      if (nz != 0.0) {
        pts.push_back((d - s * R_) / nz);
        pts.push_back((d + s * R_) / nz);
      }
      // Dome about zc: with zeta = z - zc, delta = d - n_z zc, (delta - n_z zeta)^2 =
      // s^2 R^2 (1 - zeta^2 / c^2) has zeta = (delta n_z +- s R sqrt(n_z^2 + (s^2 R^2 - delta^2)/c^2))
      // / (n_z^2 + s^2 R^2 / c^2), well conditioned also for nearly axial planes.
      for (const auto& [zc, c] : {std::pair{0.0, cb_}, std::pair{L_, ct_}}) {
        if (c == 0.0) continue;
        const double delta = d - nz * zc, sR = s * R_;
        append_roots(zc, delta * nz, sR * sR * (nz * nz + (sR - delta) * (sR + delta) / (c * c)),
                     nz * nz + sR * sR / (c * c), pts);
      }
    }
    const Vector2d e = s > 0.0 ? Vector2d(n.x() / s, n.y() / s) : Vector2d(1.0, 0.0);
    auto slice = [&](double z) {
      const double t = s > 0.0 ? (d - nz * z) / s : (nz * z <= d ? kInf : -kInf);
      const DiskSegment g = disk_segment(rho(z), t);
      VecN<7> v;
      v << g.area, g.su, g.iuu, g.ivv, z * g.area, z * g.su, z * z * g.area;
      return v;
    };
    VecN<7> scale;
    scale << 1.0, lc_, lc_ * lc_, lc_ * lc_, lc_, lc_ * lc_, lc_ * lc_;
    const VecN<7> floor = 1e-15 * volume_ / (ztop_ - zbot_) * scale;
    // Between breakpoints the slice is empty throughout when it is empty at the midpoint.
    const VecN<7> I = integrate<7>(
        slice, breakpoints(pts, zbot_, ztop_), [&](double z) { return slice(z)(0) > 0.0; }, floor);
    const Vector3d ex(e.x(), e.y(), 0.0), ep(-e.y(), e.x(), 0.0), ez = Vector3d::UnitZ();
    Moments m;
    m.volume = I(0);
    m.first = I(1) * ex + I(4) * ez;
    m.second = I(2) * ex * ex.transpose() + I(3) * ep * ep.transpose() +
               I(5) * (ex * ez.transpose() + ez * ex.transpose()) + I(6) * ez * ez.transpose();
    return m;
  }

  // The cut plane is swept by chords along e_perp = (-e_y, e_x, 0): p(sigma) = d n + sigma m,
  // m = -n_z e + s z_hat the unit in-plane direction normal to the chords, so that
  // u(sigma) = d s - n_z sigma and z(sigma) = d n_z + s sigma; the chord half-length is
  // sqrt(rho(z)^2 - u^2). Well conditioned for every tilt, unlike slicing in z.
  SectionProperties section_tank(const Vector3d& n, double d) const override {
    const double s = std::hypot(n.x(), n.y()), nz = n.z();
    const Vector2d e = s > 0.0 ? Vector2d(n.x() / s, n.y() / s) : Vector2d(1.0, 0.0);
    const Vector3d ex(e.x(), e.y(), 0.0);
    const Vector3d m = -nz * ex + s * Vector3d::UnitZ();
    double lo = -kInf, hi = kInf;
    if (nz != 0.0) {
      const double a = (d * s - R_) / nz, b = (d * s + R_) / nz;
      lo = std::max(lo, std::min(a, b));
      hi = std::min(hi, std::max(a, b));
    } else if (std::abs(d * s) >= R_) {
      return {};
    }
    if (s > 0.0) {
      lo = std::max(lo, (zbot_ - d * nz) / s);
      hi = std::min(hi, (ztop_ - d * nz) / s);
    } else if (d * nz <= zbot_ || d * nz >= ztop_) {
      return {};
    }
    if (!(lo < hi)) return {};
    std::vector<double> pts;
    if (s > 0.0) {
      pts.push_back(-d * nz / s);
      pts.push_back((L_ - d * nz) / s);
    }
    const double R2 = R_ * R_;
    // Dome about zc, measured from the plane point zc z_hat + delta n nearest to its centre
    // (sigma = sigma' + zc s, delta = d - n_z zc): c^2 u^2 + R^2 (z - zc)^2 = R^2 c^2 becomes
    // sigma' = (-delta s n_z (R^2 - c^2) +- R c sqrt(c^2 n_z^2 + R^2 s^2 - delta^2)) / (c^2 n_z^2 + R^2 s^2).
    for (const auto& [zc, c] : {std::pair{0.0, cb_}, std::pair{L_, ct_}}) {
      if (c == 0.0) continue;
      const double delta = d - nz * zc, c2 = c * c, support = std::hypot(c * nz, R_ * s);
      append_roots(zc * s, -delta * s * nz * (R2 - c2), R2 * c2 * (support - delta) * (support + delta),
                   c2 * nz * nz + R2 * s * s, pts);
    }
    auto chord = [&](double sg) {
      const double z = d * nz + s * sg, u = std::abs(d * s - nz * sg), r = rho(z);
      if (z < zbot_ || z > ztop_ || u >= r) return Vector2d(0.0, 0.0);
      const double w2 = 2.0 * std::sqrt((r - u) * (r + u));
      return Vector2d(w2, w2 * sg);
    };
    const double span = std::sqrt(4.0 * R2 + (ztop_ - zbot_) * (ztop_ - zbot_));
    const Vector2d floor = 1e-15 * 2.0 * R_ * std::max(2.0 * R_, ztop_ - zbot_) / span * Vector2d(1.0, lc_);
    const Vector2d I = integrate<2>(
        chord, breakpoints(pts, lo, hi), [&](double sg) { return chord(sg)(0) > 0.0; }, floor);
    if (!(I(0) > 0.0)) return {};
    return {I(0), d * n + m * (I(1) / I(0))};
  }

  // Rim/junction circles at z = 0 and L, or a dome's ellipsoid support point when it lies on
  // the dome half; flat ends attain their maximum on the rim.
  double support_tank(const Vector3d& n) const override {
    const double s = std::hypot(n.x(), n.y()), nz = n.z();
    double best = std::max(s * R_, nz * L_ + s * R_);
    if (ct_ > 0.0 && nz > 0.0) best = std::max(best, nz * L_ + std::hypot(R_ * s, ct_ * nz));
    if (cb_ > 0.0 && nz < 0.0) best = std::max(best, std::hypot(R_ * s, cb_ * nz));
    return best;
  }

  double R_, L_, cb_, ct_;  // radius, barrel length, bottom / top dome heights (0: flat end)
  double zbot_, ztop_;      // axial extent
  double volume_, lc_;      // total volume and axial length scale (quadrature tolerances)
  double snap_tol_;         // rim snapping distance, 1e-6 x tank-frame bounding diagonal
};

// ------------------------------------------------------------------------------------------
// Ellipsoid centred at the tank origin, semi-axes a, b, c along x, y, z: the image y = D u of
// the unit ball, D = diag(a, b, c).

class EllipsoidShape final : public PlacedShape {
 public:
  EllipsoidShape(const Vector3d& semi_axes, const Vector3d& origin, const Matrix3d& rot)
      : PlacedShape(origin, rot), e_(semi_axes) {}

  bool axisymmetric() const override { return e_.x() == e_.y(); }

 private:
  double implicit_tank(const Vector3d& y) const override {
    const double dist = (closest_on_ellipsoid(e_, y) - y).norm();
    return y.cwiseQuotient(e_).squaredNorm() < 1.0 ? -dist : dist;
  }
  Vector3d project_tank(const Vector3d& y) const override { return closest_on_ellipsoid(e_, y); }

  // Latitude rings (a s cos t, b s sin t, c sin phi), s = cos phi, spaced by arc length along
  // the wider meridian and, within a ring, along the ring ellipse; one vertex per pole.
  void tessellate_tank(double h, MatrixX3d& V, MatrixX3i& F) const override {
    const double a = e_.x(), b = e_.y(), c = e_.z(), wide = std::max(a, b);
    const ArcTable meridian([&](double t) { return Vector2d(wide * std::cos(t), c * std::sin(t)); }, -0.5 * kPi,
                            0.5 * kPi);
    const ArcTable equator([&](double t) { return Vector2d(a * std::cos(t), b * std::sin(t)); }, 0.0, 2.0 * kPi);
    const int m = piece_count(meridian.length(), h, 4);
    std::vector<Vector3d> verts;
    std::vector<Vector3i> tris;
    Ring prev;
    for (int k = 0; k <= m; ++k) {
      Ring ring;
      if (k == 0 || k == m) {
        ring.ids.push_back(static_cast<int>(verts.size()));
        ring.angles.push_back(0.0);
        verts.emplace_back(0.0, 0.0, k == 0 ? -c : c);
      } else {
        const double phi = meridian.param(meridian.length() * k / m), s = std::cos(phi), z = c * std::sin(phi);
        const int n = ring_count(s * equator.length(), h);
        const double shift = (k % 2) ? 0.5 : 0.0;
        for (int j = 0; j < n; ++j) {
          const double t = equator.param(equator.length() * (j + shift) / n);
          ring.ids.push_back(static_cast<int>(verts.size()));
          ring.angles.push_back(t);
          verts.emplace_back(a * s * std::cos(t), b * s * std::sin(t), z);
        }
      }
      if (k > 0) stitch_rings(prev, ring, tris);
      prev = std::move(ring);
    }
    to_matrices(verts, tris, V, F);
  }

  // Moments of the unit-ball cap {u : m.u <= -1 + e}, 0 <= e <= 1, m unit (slices of area
  // pi (1 - s^2), s = m.u): V = pi e^2 (1 - e/3), S = -pi/4 e^2 (2 - e)^2 m,
  // M = pi e^2 (1 - 5e/3 + e^2 - e^3/5) m m^T + pi/4 e^3 (4/3 - e + e^2/5) (I - m m^T),
  // written in powers of the cap height e so that thin caps do not cancel.
  static void unit_cap(double e, const Vector3d& m, double& V, Vector3d& S, Matrix3d& M) {
    const double e2 = e * e;
    V = kPi * e2 * (1.0 - e / 3.0);
    S = -0.25 * kPi * e2 * (2.0 - e) * (2.0 - e) * m;
    const double axial = kPi * e2 * (1.0 - 5.0 * e / 3.0 + e2 - e2 * e / 5.0);
    const double transverse = 0.25 * kPi * e2 * e * (4.0 / 3.0 - e + e2 / 5.0);
    const Matrix3d mm = m * m.transpose();
    M = axial * mm + transverse * (Matrix3d::Identity() - mm);
  }

  // {n.y <= d} = {m.u <= h0}, m = D n / |D n|, h0 = d / |D n|; above the centre the complement
  // cap is subtracted from the ball. Moments map as V abc, D S abc, D M D abc.
  Moments moments_tank(const Vector3d& n, double d) const override {
    const Vector3d dn = e_.cwiseProduct(n);
    const double len = dn.norm(), h0 = d / len;
    const Vector3d m = dn / len;
    if (h0 <= -1.0) return {};
    double V;
    Vector3d S;
    Matrix3d M;
    if (h0 >= 1.0) {
      V = 4.0 * kPi / 3.0;
      S.setZero();
      M = 4.0 * kPi / 15.0 * Matrix3d::Identity();
    } else if (h0 <= 0.0) {
      unit_cap(1.0 + h0, m, V, S, M);
    } else {
      unit_cap(1.0 - h0, -m, V, S, M);
      V = 4.0 * kPi / 3.0 - V;
      S = -S;
      M = 4.0 * kPi / 15.0 * Matrix3d::Identity() - M;
    }
    const double abc = e_.prod();
    const Matrix3d D = e_.asDiagonal();
    Moments out;
    out.volume = abc * V;
    out.first = abc * (D * S);
    out.second = abc * (D * M * D);
    return out;
  }

  // Unit-ball disk of radius sqrt(1 - h0^2) at h0 m; areas scale by abc |D^-1 m| = abc / |D n|.
  SectionProperties section_tank(const Vector3d& n, double d) const override {
    const Vector3d dn = e_.cwiseProduct(n);
    const double len = dn.norm(), h0 = d / len;
    if (std::abs(h0) >= 1.0) return {};
    return {kPi * (1.0 - h0) * (1.0 + h0) * e_.prod() / len, e_.cwiseProduct(dn / len) * h0};
  }

  double support_tank(const Vector3d& n) const override { return e_.cwiseProduct(n).norm(); }

  Vector3d e_;  // semi-axes
};

// ------------------------------------------------------------------------------------------
// Box [-a/2, a/2] x [-b/2, b/2] x [0, c] in the tank frame.

class BoxShape final : public PlacedShape {
 public:
  BoxShape(const Vector3d& size, const Vector3d& origin, const Matrix3d& rot)
      : PlacedShape(origin, rot), half_(0.5 * size), centre_(0.0, 0.0, 0.5 * size.z()), snap_tol_(1e-6 * size.norm()) {
    box_surface(centre_ - half_, centre_ + half_, {1, 1, 1}, V12_, F12_);
  }

  bool axisymmetric() const override { return false; }

 private:
  double implicit_tank(const Vector3d& y) const override {
    const Vector3d q = (y - centre_).cwiseAbs() - half_;
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
  }

  // Outside: clamp onto the box; inside: onto the nearest face. Then every coordinate within
  // the tolerance of its face is put on it, which lands near-edge points on edges or corners.
  Vector3d project_tank(const Vector3d& y) const override {
    Vector3d p = y - centre_;
    if ((p.cwiseAbs() - half_).maxCoeff() > 0.0) {
      p = p.cwiseMax(-half_).cwiseMin(half_);
    } else {
      Eigen::Index j;
      (half_ - p.cwiseAbs()).minCoeff(&j);
      p[j] = std::copysign(half_[j], p[j]);
    }
    for (int i = 0; i < 3; ++i)
      if (std::abs(std::abs(p[i]) - half_[i]) <= snap_tol_) p[i] = std::copysign(half_[i], p[i]);
    return p + centre_;
  }

  void tessellate_tank(double h, MatrixX3d& V, MatrixX3i& F) const override {
    std::array<int, 3> n{};
    for (int i = 0; i < 3; ++i) n[i] = piece_count(2.0 * half_[i], h, 1);
    box_surface(centre_ - half_, centre_ + half_, n, V, F);
  }

  // A plane above the top is moved down onto it: same region, and w stays of the tank's size.
  Moments moments_tank(const Vector3d& n, double d) const override {
    return polyhedron_moments(V12_, F12_, n, std::min(d, support_tank(n)));
  }
  SectionProperties section_tank(const Vector3d& n, double d) const override {
    return polyhedron_section(V12_, F12_, n, d);
  }
  double support_tank(const Vector3d& n) const override { return n.dot(centre_) + n.cwiseAbs().dot(half_); }

  Vector3d half_, centre_;
  double snap_tol_;
  MatrixX3d V12_;  // the 12-triangle boundary used for the exact moments
  MatrixX3i F12_;
};

// ------------------------------------------------------------------------------------------
// Closed triangle surface. Distance by a bounding-volume hierarchy; sign from the angle-weighted
// pseudonormal of the closest feature (Baerentzen and Aanaes 2005), exact for closed manifold
// surfaces: (x - c).n_feature > 0 exactly when x is outside.

class SurfaceShape final : public PlacedShape {
 public:
  SurfaceShape(const MatrixX3d& vertices, const MatrixX3i& triangles, const Vector3d& origin, const Matrix3d& rot,
               const std::string& where)
      : PlacedShape(origin, rot) {
    validate(vertices, triangles, where);
    build_normals();
    order_.resize(static_cast<std::size_t>(F_.rows()));
    for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<int>(i);
    build_node(0, static_cast<int>(order_.size()));
  }

  bool axisymmetric() const override { return false; }

 private:
  struct Node {
    Vector3d lo = Vector3d::Zero(), hi = Vector3d::Zero();
    int first = 0, count = 0, left = -1, right = -1;
  };
  // Closest point of the surface, its triangle and the feature it lies on: 0-2 triangle vertex,
  // 3-5 edge (k, k+1), 6 interior.
  struct Hit {
    double dist2 = kInf;
    Vector3d point = Vector3d::Zero();
    int face = -1, feature = 6;
  };

  // Checks indices, non-degenerate triangles, closed consistently oriented manifold edges
  // (each directed edge once, its reverse once) and a positive volume. The input indexing is
  // kept (tessellate returns it); unused vertices are only left out of the support.
  void validate(const MatrixX3d& V, const MatrixX3i& F, const std::string& where) {
    const Eigen::Index nv = V.rows();
    if (F.rows() < 4)
      input_error(where,
                  "the surface has " + std::to_string(F.rows()) + " triangles (a closed surface needs at least 4)");
    if (!V.allFinite()) input_error(where, "the surface has non-finite vertex coordinates");
    std::vector<bool> used(static_cast<std::size_t>(nv), false);
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int v = F(f, k);
        if (v < 0 || v >= nv)
          input_error(where, "triangle " + std::to_string(f) + " references vertex " + std::to_string(v) +
                                 " (the surface has " + std::to_string(nv) + " vertices)");
        used[v] = true;
      }
    V_ = V;
    F_ = F;
    used_vertices_.resize(std::count(used.begin(), used.end(), true), 3);
    for (Eigen::Index v = 0, k = 0; v < nv; ++v)
      if (used[v]) used_vertices_.row(k++) = V.row(v);

    const double size = (used_vertices_.colwise().maxCoeff() - used_vertices_.colwise().minCoeff()).norm();
    std::unordered_map<std::int64_t, int> directed;
    for (Eigen::Index f = 0; f < F_.rows(); ++f) {
      const Vector3d a = V_.row(F_(f, 0)), b = V_.row(F_(f, 1)), c = V_.row(F_(f, 2));
      if (!((b - a).cross(c - a).norm() > 1e-14 * size * size))
        input_error(where, "triangle " + std::to_string(f) + " has zero area");
      for (int k = 0; k < 3; ++k) {
        const std::int64_t key = std::int64_t(F_(f, k)) * nv + F_(f, (k + 1) % 3);
        if (!directed.emplace(key, static_cast<int>(f)).second)
          input_error(where,
                      "edge (" + std::to_string(F_(f, k)) + ", " + std::to_string(F_(f, (k + 1) % 3)) +
                          ") is used twice in the same direction (non-manifold or inconsistently oriented triangles)");
      }
    }
    neighbour_.assign(static_cast<std::size_t>(F_.rows()), {-1, -1, -1});
    for (Eigen::Index f = 0; f < F_.rows(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int a = F_(f, k), b = F_(f, (k + 1) % 3);
        const auto it = directed.find(std::int64_t(b) * nv + a);
        if (it == directed.end())
          input_error(where, "edge (" + std::to_string(a) + ", " + std::to_string(b) +
                                 ") has no opposite triangle (the surface is not closed)");
        neighbour_[f][k] = it->second;
      }
    double volume = 0.0;
    for (Eigen::Index f = 0; f < F_.rows(); ++f)
      volume += V_.row(F_(f, 0)).dot(V_.row(F_(f, 1)).cross(V_.row(F_(f, 2)))) / 6.0;
    if (!(volume > 0.0))
      input_error(where, "the enclosed volume is " + num(volume) +
                             " (expected > 0: triangles counter-clockwise seen from outside)");
  }

  // Unit face normals, edge pseudonormals (sum of the two face normals) and angle-weighted
  // vertex pseudonormals.
  void build_normals() {
    face_normal_.resize(static_cast<std::size_t>(F_.rows()));
    vertex_normal_.assign(static_cast<std::size_t>(V_.rows()), Vector3d::Zero());
    for (Eigen::Index f = 0; f < F_.rows(); ++f) {
      std::array<Vector3d, 3> p;
      for (int k = 0; k < 3; ++k) p[k] = V_.row(F_(f, k)).transpose();
      face_normal_[f] = (p[1] - p[0]).cross(p[2] - p[0]).normalized();
      for (int k = 0; k < 3; ++k) {
        const Vector3d u = p[(k + 1) % 3] - p[k], v = p[(k + 2) % 3] - p[k];
        vertex_normal_[F_(f, k)] += std::atan2(u.cross(v).norm(), u.dot(v)) * face_normal_[f];
      }
    }
    edge_normal_.resize(static_cast<std::size_t>(F_.rows()));
    for (Eigen::Index f = 0; f < F_.rows(); ++f)
      for (int k = 0; k < 3; ++k) edge_normal_[f][k] = face_normal_[f] + face_normal_[neighbour_[f][k]];
  }

  // Median split along the longest axis of the triangle centroids, leaves of at most 4.
  int build_node(int first, int count) {
    const int id = static_cast<int>(nodes_.size());
    nodes_.push_back(Node{});
    Vector3d lo = Vector3d::Constant(kInf), hi = Vector3d::Constant(-kInf);
    Vector3d clo = lo, chi = hi;
    for (int i = first; i < first + count; ++i) {
      Vector3d centroid = Vector3d::Zero();
      for (int k = 0; k < 3; ++k) {
        const Vector3d p = V_.row(F_(order_[i], k)).transpose();
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
        centroid += p / 3.0;
      }
      clo = clo.cwiseMin(centroid);
      chi = chi.cwiseMax(centroid);
    }
    nodes_[id].lo = lo;
    nodes_[id].hi = hi;
    nodes_[id].first = first;
    nodes_[id].count = count;
    if (count <= 4) return id;
    Eigen::Index axis;
    (chi - clo).maxCoeff(&axis);
    const int half = count / 2;
    auto centroid_coord = [&](int f) { return V_(F_(f, 0), axis) + V_(F_(f, 1), axis) + V_(F_(f, 2), axis); };
    std::nth_element(order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
                     [&](int a, int b) { return centroid_coord(a) < centroid_coord(b); });
    const int left = build_node(first, half);
    const int right = build_node(first + half, count - half);
    nodes_[id].left = left;
    nodes_[id].right = right;
    return id;
  }

  static double box_dist2(const Node& node, const Vector3d& p) {
    return (node.lo - p).cwiseMax(p - node.hi).cwiseMax(0.0).squaredNorm();
  }

  // Closest point of triangle f to p with its feature (Ericson, Real-Time Collision Detection 5.1.5).
  Hit closest_on_triangle(int f, const Vector3d& p) const {
    const Vector3d a = V_.row(F_(f, 0)), b = V_.row(F_(f, 1)), c = V_.row(F_(f, 2));
    const Vector3d ab = b - a, ac = c - a, ap = p - a;
    Hit h;
    h.face = f;
    auto done = [&](const Vector3d& x, int feature) {
      h.point = x;
      h.feature = feature;
      h.dist2 = (p - x).squaredNorm();
      return h;
    };
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0.0 && d2 <= 0.0) return done(a, 0);
    const Vector3d bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0.0 && d4 <= d3) return done(b, 1);
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return done(a + (d1 / (d1 - d3)) * ab, 3);
    const Vector3d cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0.0 && d5 <= d6) return done(c, 2);
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return done(a + (d2 / (d2 - d6)) * ac, 5);
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
      return done(b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b), 4);
    const double denom = 1.0 / (va + vb + vc);
    return done(a + ab * (vb * denom) + ac * (vc * denom), 6);
  }

  Hit closest(const Vector3d& p) const {
    Hit best;
    // Depth-first with the nearer child on top: the tree is balanced (median splits), so its
    // depth, and the stack, stay below log2(#F) + 2.
    std::array<int, 64> stack{};
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& node = nodes_[stack[--top]];
      if (box_dist2(node, p) >= best.dist2) continue;
      if (node.left < 0) {
        for (int i = node.first; i < node.first + node.count; ++i) {
          const Hit h = closest_on_triangle(order_[i], p);
          if (h.dist2 < best.dist2) best = h;
        }
        continue;
      }
      const bool left_first = box_dist2(nodes_[node.left], p) < box_dist2(nodes_[node.right], p);
      stack[top++] = left_first ? node.right : node.left;
      stack[top++] = left_first ? node.left : node.right;
    }
    return best;
  }

  double implicit_tank(const Vector3d& y) const override {
    const Hit h = closest(y);
    const double dist = std::sqrt(h.dist2);
    if (dist == 0.0) return 0.0;
    const Vector3d pn = h.feature == 6   ? face_normal_[h.face]
                        : h.feature >= 3 ? edge_normal_[h.face][h.feature - 3]
                                         : vertex_normal_[F_(h.face, h.feature)];
    return (y - h.point).dot(pn) > 0.0 ? dist : -dist;
  }
  Vector3d project_tank(const Vector3d& y) const override { return closest(y).point; }
  void tessellate_tank(double, MatrixX3d& V, MatrixX3i& F) const override {
    V = V_;
    F = F_;
  }
  Moments moments_tank(const Vector3d& n, double d) const override {
    return polyhedron_moments(V_, F_, n, std::min(d, support_tank(n)));
  }
  SectionProperties section_tank(const Vector3d& n, double d) const override {
    return polyhedron_section(V_, F_, n, d);
  }
  double support_tank(const Vector3d& n) const override { return (used_vertices_ * n).maxCoeff(); }

  MatrixX3d V_;  // tank-frame vertices, as given
  MatrixX3i F_;
  MatrixX3d used_vertices_;                    // the vertices referenced by triangles
  std::vector<std::array<int, 3>> neighbour_;  // triangle across edge (k, k+1)
  std::vector<Vector3d> face_normal_, vertex_normal_;
  std::vector<std::array<Vector3d, 3>> edge_normal_;
  std::vector<Node> nodes_;
  std::vector<int> order_;  // triangle ids, leaves index contiguous ranges
};

}  // namespace

// ------------------------------------------------------------------------------------------
// Public functions

Eigen::Matrix3d Moments::inertia_about(const Eigen::Vector3d& p) const {
  const Matrix3d c = second - first * p.transpose() - p * first.transpose() + volume * p * p.transpose();
  return c.trace() * Matrix3d::Identity() - c;
}

std::unique_ptr<TankGeometry> TankGeometry::create(const TankShape& shape) { return create(shape, ""); }

std::unique_ptr<TankGeometry> TankGeometry::create(const TankShape& shape, const std::string& source_file) {
  const std::string& pre = source_file;
  auto positive = [&](double v, const std::string& field) {
    if (!(v > 0.0) || !std::isfinite(v)) input_error(pre, field + ": " + num(v) + " (expected a finite value > 0)");
    return v;
  };
  auto positive3 = [&](const Vector3d& v, const std::string& field) {
    if (!(v.minCoeff() > 0.0) || !v.allFinite())
      input_error(pre, field + ": " + vec(v) + " (expected three finite values > 0)");
    return v;
  };
  if (!shape.origin.allFinite())
    input_error(pre, "tank.origin: " + vec(shape.origin) + " (expected finite coordinates)");
  if (!shape.axis.allFinite() || !(shape.axis.norm() > 0.0))
    input_error(pre, "tank.axis: " + vec(shape.axis) + " (expected a non-zero direction)");
  const Matrix3d rot = tank_frame_rotation(shape.axis);
  const Vector3d& o = shape.origin;
  switch (shape.kind) {
    case ShapeKind::cylinder:
      return std::make_unique<RevolutionShape>(positive(shape.radius, "tank.radius"),
                                               positive(shape.length, "tank.length"), 0.0, 0.0, o, rot);
    case ShapeKind::sphere: {
      const double R = positive(shape.radius, "tank.radius");
      return std::make_unique<RevolutionShape>(R, 0.0, R, R, o, rot);
    }
    case ShapeKind::ellipsoid:
      return std::make_unique<EllipsoidShape>(positive3(shape.semi_axes, "tank.semi_axes"), o, rot);
    case ShapeKind::box:
      return std::make_unique<BoxShape>(positive3(shape.size, "tank.size"), o, rot);
    case ShapeKind::capsule: {
      const double R = positive(shape.radius, "tank.radius");
      auto dome_height = [&](const Dome& dome, const std::string& field) {
        switch (dome.kind) {
          case DomeKind::flat:
            return 0.0;
          case DomeKind::hemispherical:
            return R;
          case DomeKind::ellipsoidal:
            if (!(dome.height_ratio > 0.0) || !std::isfinite(dome.height_ratio))
              input_error(pre, field + ".ellipsoidal: " + num(dome.height_ratio) +
                                   " (expected a dome height / radius ratio > 0)");
            return dome.height_ratio * R;
        }
        input_error(pre, field + ": unknown dome kind (expected flat, hemispherical or ellipsoidal)");
      };
      const double cb = dome_height(shape.bottom, "tank.domes.bottom"), ct = dome_height(shape.top, "tank.domes.top");
      const double L = shape.length;
      if (!std::isfinite(L) || L < 0.0 || (L == 0.0 && (cb == 0.0 || ct == 0.0)))
        input_error(pre, "tank.length: " + num(L) + " (expected > 0, or >= 0 when both ends are domes)");
      return std::make_unique<RevolutionShape>(R, L, cb, ct, o, rot);
    }
    case ShapeKind::surface: {
      const std::string where =
          !shape.surface_file.empty() ? shape.surface_file : (pre.empty() ? "tank.file" : pre + ": tank.file");
      return std::make_unique<SurfaceShape>(shape.surface_vertices, shape.surface_triangles, o, rot, where);
    }
  }
  input_error(pre, "tank.shape: unknown shape (expected cylinder, sphere, ellipsoid, box, capsule or surface)");
}

// 5-point central difference of the clipped moments in the offset (dV/dd = area,
// d(first)/dd = area * centroid), with a step kept inside the support interval.
SectionProperties TankGeometry::section(const SurfacePlane& plane) const {
  const double lo = support_min(plane.up), hi = support_max(plane.up);
  if (!(plane.offset > lo && plane.offset < hi)) return {};
  // A small step: the clipped moments are exact to ~1e-15, and V(d) is only piecewise smooth
  // (kinks where the plane passes rims and junctions), so truncation error dominates.
  const double h = std::min({1e-5 * (hi - lo), (hi - plane.offset) / 2.5, (plane.offset - lo) / 2.5});
  auto at = [&](double k) { return clipped_moments(SurfacePlane{plane.up, plane.offset + k * h}); };
  const Moments m2 = at(-2.0), m1 = at(-1.0), p1 = at(1.0), p2 = at(2.0);
  const double area = (m2.volume - 8.0 * m1.volume + 8.0 * p1.volume - p2.volume) / (12.0 * h);
  const Vector3d first = (m2.first - 8.0 * m1.first + 8.0 * p1.first - p2.first) / (12.0 * h);
  if (!(area > 0.0)) return {};
  return {area, first / area};
}

SurfacePlane free_surface_plane(const TankGeometry& geometry, const Eigen::Vector3d& gravity, const FillSpec& fill,
                                const std::string& source_file) {
  const double g = gravity.norm();
  if (!(g > 0.0) || !std::isfinite(g))
    input_error(source_file, "gravity: " + vec(gravity) + " (expected a finite, non-zero acceleration)");
  SurfacePlane plane;
  plane.up = -gravity / g;
  const double lo = geometry.support_min(plane.up), hi = geometry.support_max(plane.up), span = hi - lo;
  if (!fill.by_fraction) {
    const double h = fill.value;
    const std::string range = "(expected 0 < height <= " + num(span) + ")";
    if (!(h > 0.0) || !std::isfinite(h)) input_error(source_file, "fill.height: " + num(h) + " " + range);
    if (h > span * (1.0 + 1e-12))
      input_error(source_file,
                  "fill.height: " + num(h) + " exceeds the tank height " + num(span) + " along gravity " + range);
    plane.offset = std::min(lo + h, hi);
    return plane;
  }
  const double f = fill.value;
  if (!(f > 0.0 && f <= 1.0)) input_error(source_file, "fill.fraction: " + num(f) + " (expected 0 < fraction <= 1)");
  if (f == 1.0) {
    plane.offset = hi;
    return plane;
  }
  const double total = geometry.clipped_moments(SurfacePlane{plane.up, hi}).volume, target = f * total;
  auto residual = [&](double d) { return geometry.clipped_moments(SurfacePlane{plane.up, d}).volume - target; };
  plane.offset = brent_root(residual, lo, hi, -target, total - target, 1e-15 * span, 1e-13 * target);
  if (!(std::abs(residual(plane.offset)) <= 1e-9 * target + 1e-14 * total))
    throw NumericalError("free_surface_plane: no plane holds the fill fraction " + num(f) + " to 1e-9");
  return plane;
}

SectionProperties free_surface_section(const TankGeometry& geometry, const SurfacePlane& plane) {
  if (!(plane.offset < geometry.support_max(plane.up) && plane.offset > geometry.support_min(plane.up))) return {};
  return geometry.section(plane);
}

// Rodrigues' formula R = I + [v]x + [v]x^2 / (1 + c), v = z x a, c = z.a; near a = -z the
// denominator is taken as |v|^2 / (1 - c) (same value, no cancellation), and a = -z exactly is
// the half turn about x.
Eigen::Matrix3d tank_frame_rotation(const Eigen::Vector3d& axis) {
  const double len = axis.norm();
  if (!(len > 0.0) || !std::isfinite(len))
    throw InputError("tank.axis: " + vec(axis) + " (expected a non-zero direction)");
  const Vector3d a = axis / len;
  const Vector3d v = Vector3d::UnitZ().cross(a);
  const double c = a.z(), v2 = v.squaredNorm();
  if (v2 == 0.0) return c > 0.0 ? Matrix3d::Identity() : Matrix3d(Vector3d(1.0, -1.0, -1.0).asDiagonal());
  const double one_plus_c = c >= 0.0 ? 1.0 + c : v2 / (1.0 - c);
  Matrix3d K;
  K << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return Matrix3d::Identity() + K + K * K / one_plus_c;
}

}  // namespace sloshfem
