#include "fem/revolved_mesh.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "fem/errors.hpp"
#include "fem/meridian_revolve.hpp"
#include "fem/reference_tables.hpp"

namespace sloshfem {
namespace {

// Barycentric coordinates (l0..l3) of the local nodes of fe_space.hpp's tetrahedron of `order`.
std::vector<Eigen::Vector4d> local_node_coordinates(int order) {
  std::vector<Eigen::Vector4d> out;
  for (int i = 0; i < 4; ++i) out.push_back(Eigen::Vector4d::Unit(i));
  for (const auto& e : kTetEdges)
    for (int k = 1; k < order; ++k) {
      const double t = double(k) / order;
      out.push_back((1 - t) * Eigen::Vector4d::Unit(e[0]) + t * Eigen::Vector4d::Unit(e[1]));
    }
  if (order == 3)
    for (const auto& f : kTetFaces)
      out.push_back((Eigen::Vector4d::Unit(f[0]) + Eigen::Vector4d::Unit(f[1]) + Eigen::Vector4d::Unit(f[2])) / 3.0);
  return out;
}

// Radial factor 1 + c of the P3 nodes at a third and two thirds of a sector so that the cubic
// through them has the exact arc's area: with the nodes on the arc the cubic sags inside by
// O(dtheta^4) on average (the 3/8 rule's error), and the volume and Gamma0 area, hence the
// eigenvalues, would converge like dtheta^4 instead of dtheta^6 (the cylinder at 12 and 16 sectors
// erred by -1.3e-5 and -4.3e-6 on its first mode). The factor depends on the sector angle only.
double third_node_radius_factor(double dtheta) {
  // 5-point Gauss-Legendre on [0, 1]: x y' - y x' of the cubic is of degree 5.
  static const double xg[5] = {0.0469100770306680, 0.2307653449471585, 0.5, 0.7692346550528415, 0.9530899229693320};
  static const double wg[5] = {0.1184634425280945, 0.2393143352496832, 0.2844444444444444, 0.2393143352496832,
                               0.1184634425280945};
  const auto area_defect = [&](double c) {
    const double phi[4] = {0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0};
    double area = 0.0;
    for (int q = 0; q < 5; ++q) {
      Eigen::Vector2d x = Eigen::Vector2d::Zero(), dx = Eigen::Vector2d::Zero();
      for (int i = 0; i < 4; ++i) {
        double L = 1.0, dL = 0.0;
        for (int j = 0; j < 4; ++j) {
          if (j == i) continue;
          double term = 1.0 / (phi[i] - phi[j]);
          for (int k = 0; k < 4; ++k)
            if (k != i && k != j) term *= (xg[q] - phi[k]) / (phi[i] - phi[k]);
          dL += term;
          L *= (xg[q] - phi[j]) / (phi[i] - phi[j]);
        }
        const double rho = (i == 1 || i == 2) ? 1.0 + c : 1.0;
        const Eigen::Vector2d p(rho * std::cos(phi[i] * dtheta), rho * std::sin(phi[i] * dtheta));
        x += L * p;
        dx += dL * p;
      }
      area += 0.5 * wg[q] * (x.x() * dx.y() - x.y() * dx.x());
    }
    return area - 0.5 * dtheta;
  };
  // The defect is quadratic in c with a slope near 3/4 dtheta: a few secant steps.
  double c0 = 0.0, f0 = area_defect(c0), c1 = 1e-3 * dtheta * dtheta, f1 = area_defect(c1);
  for (int it = 0; it < 20 && f1 != f0 && std::abs(f1) > 1e-17 * dtheta; ++it) {
    const double c2 = c1 - f1 * (c1 - c0) / (f1 - f0);
    c0 = c1, f0 = f1, c1 = c2, f1 = area_defect(c1);
  }
  return 1.0 + c1;
}

// Where each vertex of revolve_meridian_mesh's numbering comes from: its meridian vertex, its
// sector angle, and whether it is on the axis (one copy, no angle).
struct VertexOrigin {
  std::vector<int> meridian;
  std::vector<double> theta;
  std::vector<char> axis;
};

VertexOrigin vertex_origins(const MeridianMesh& m, const RevolvedMesh& revolved, int sectors) {
  VertexOrigin o;
  const double L = m.nodes.cwiseAbs().maxCoeff();
  for (int v = 0; v < m.vertex_count; ++v) {
    const bool on_axis = m.nodes(v, 0) <= 1e-12 * L;  // revolve_meridian_mesh's test
    for (int k = 0; k < (on_axis ? 1 : sectors); ++k) {
      o.meridian.push_back(v);
      o.theta.push_back(revolved.theta[Eigen::Index(o.theta.size())]);
      o.axis.push_back(on_axis);
    }
  }
  if (Eigen::Index(o.meridian.size()) != revolved.mesh.vertices.rows())
    throw std::logic_error("revolved_fe_space: vertex numbering differs from revolve_meridian_mesh's");
  return o;
}

using TriangleKey = std::uint64_t;

TriangleKey triangle_key(std::array<int, 3> v, int n) {
  std::sort(v.begin(), v.end());
  return (TriangleKey(v[0]) * TriangleKey(n) + TriangleKey(v[1])) * TriangleKey(n) + TriangleKey(v[2]);
}

// Places the nodes of element t of `space` through the revolution map (revolved_fe_space).
void place_element_nodes(const MeridianMesh& m, const VertexOrigin& o,
                         const std::unordered_map<TriangleKey, Eigen::Index>& triangles,
                         const std::vector<Eigen::Vector4d>& local, double dtheta, double third_factor,
                         Eigen::Index t, FeSpace& space) {
  std::array<int, 4> mv{};
  std::array<double, 4> theta{};
  std::array<bool, 4> axis{};
  double lo = 1e300, hi = -1e300;
  for (int i = 0; i < 4; ++i) {
    const int g = space.elements(t, i);
    mv[i] = o.meridian[std::size_t(g)];
    theta[i] = o.theta[std::size_t(g)];
    axis[i] = o.axis[std::size_t(g)];
    if (!axis[i]) lo = std::min(lo, theta[i]), hi = std::max(hi, theta[i]);
  }
  // The last sector's far side is angle 0: unwrapped to 2 pi.
  if (hi - lo > std::numbers::pi)
    for (int i = 0; i < 4; ++i)
      if (!axis[i] && theta[i] < std::numbers::pi) theta[i] += 2 * std::numbers::pi;
  std::array<int, 3> distinct{};
  int count = 0;
  for (int i = 0; i < 4; ++i)
    if (std::find(distinct.begin(), distinct.begin() + count, mv[i]) == distinct.begin() + count) {
      if (count == 3) throw std::logic_error("revolved_fe_space: a tetrahedron spans four meridian vertices");
      distinct[std::size_t(count++)] = mv[i];
    }
  if (count != 3) throw std::logic_error("revolved_fe_space: a degenerate tetrahedron");
  const auto found = triangles.find(triangle_key(distinct, m.vertex_count));
  if (found == triangles.end()) throw std::logic_error("revolved_fe_space: a tetrahedron off the meridian triangles");
  const Eigen::Index T = found->second;
  Eigen::VectorXd N;
  Eigen::MatrixXd dN;
  for (std::size_t k = 0; k < local.size(); ++k) {
    const Eigen::Vector4d& l = local[k];
    Eigen::Vector2d uv = Eigen::Vector2d::Zero();
    double weight = 0.0, angle = 0.0;
    for (int i = 0; i < 4; ++i) {
      if (mv[i] == m.triangles(T, 1)) uv.x() += l[i];
      if (mv[i] == m.triangles(T, 2)) uv.y() += l[i];
      if (!axis[i]) weight += l[i], angle += l[i] * theta[i];
    }
    lagrange_triangle_basis(m.order, uv, N, dN);
    Eigen::Vector2d rz = Eigen::Vector2d::Zero();
    for (Eigen::Index j = 0; j < N.size(); ++j) rz += N[j] * m.nodes.row(m.triangles(T, j)).transpose();
    const double phi = weight > 0 ? angle / weight : 0.0;
    // A node a third or two thirds of the way across its sector takes the area-preserving factor.
    const double fraction = phi / dtheta - std::floor(phi / dtheta + 1e-9);
    const bool third = std::abs(fraction - 1.0 / 3.0) < 1e-6 || std::abs(fraction - 2.0 / 3.0) < 1e-6;
    const double r = weight > 0 ? std::max(rz.x(), 0.0) * (third ? third_factor : 1.0) : 0.0;
    space.nodes.row(space.elements(t, Eigen::Index(k))) = m.frame.point(r, phi, rz.y()).transpose();
  }
}

// Smallest over the elements of min det J / max det J at the curved rule's points; throws
// NumericalError at a non-positive determinant.
double check_jacobians(const FeSpace& space) {
  const QuadratureRule& rule = curved_tetrahedron_rule(space.order);
  std::vector<Eigen::MatrixXd> dN(std::size_t(rule.points.rows()));
  Eigen::VectorXd N;
  for (Eigen::Index q = 0; q < rule.points.rows(); ++q)
    tetrahedron_basis(space.order, rule.points.row(q).transpose(), N, dN[std::size_t(q)]);
  double worst = 1.0;
  Eigen::MatrixXd X(space.elements.cols(), 3);
  for (Eigen::Index t = 0; t < space.elements.rows(); ++t) {
    for (Eigen::Index k = 0; k < space.elements.cols(); ++k) X.row(k) = space.nodes.row(space.elements(t, k));
    double lo = 1e300, hi = 0.0;
    for (const Eigen::MatrixXd& d : dN) {
      const double det = (X.transpose() * d).determinant();
      lo = std::min(lo, det);
      hi = std::max(hi, det);
    }
    if (!(lo > 0))
      throw NumericalError("revolved mesh: element " + std::to_string(t) +
                           " folds (non-positive Jacobian determinant of the revolution map)");
    worst = std::min(worst, lo / hi);
  }
  return worst;
}

}  // namespace

RevolvedSpace revolved_fe_space(const MeridianMesh& meridian, const SurfacePlane& plane, int sectors, int order) {
  if (order < 1 || order > 3) throw std::invalid_argument("revolved_fe_space: order must be 1, 2 or 3");
  if (sectors < 3) throw std::invalid_argument("revolved_fe_space: at least 3 sectors");
  RevolvedSpace out;
  out.sectors = sectors;
  RevolvedMesh revolved = revolve_meridian_mesh(meridian, plane, sectors);
  const VertexOrigin origin = vertex_origins(meridian, revolved, sectors);
  out.mesh = std::move(revolved.mesh);
  out.space = build_fe_space(out.mesh, order, nullptr);
  std::unordered_map<TriangleKey, Eigen::Index> triangles;
  triangles.reserve(std::size_t(meridian.triangles.rows()));
  for (Eigen::Index T = 0; T < meridian.triangles.rows(); ++T)
    triangles.emplace(triangle_key({meridian.triangles(T, 0), meridian.triangles(T, 1), meridian.triangles(T, 2)},
                                   meridian.vertex_count),
                      T);
  const std::vector<Eigen::Vector4d> local = local_node_coordinates(order);
  const double dtheta = 2 * std::numbers::pi / sectors;
  const double third_factor = order == 3 ? third_node_radius_factor(dtheta) : 1.0;
  for (Eigen::Index t = 0; t < out.space.elements.rows(); ++t)
    place_element_nodes(meridian, origin, triangles, local, dtheta, third_factor, t, out.space);
  // Every element follows the revolution (its sector faces are not planar): the curved rules.
  out.space.curved = order >= 2;
  out.space.element_curved.assign(std::size_t(out.space.elements.rows()), char(order >= 2));
  out.space.facet_curved.assign(std::size_t(out.space.boundary_facets.rows()), char(order >= 2));
  out.space.partially_curved_edges = 0;
  out.min_jacobian_ratio = check_jacobians(out.space);
  return out;
}

}  // namespace sloshfem
