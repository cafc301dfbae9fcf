#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <vector>

#include "fem/lateral_axis.hpp"
#include "io/report/report_html.hpp"

namespace sloshfem {

ReportGeometry make_report_geometry(const TankGeometry& geometry, const LiquidMesh& mesh,
                                    const Eigen::VectorXi& surface_nodes, const Eigen::MatrixXd& zeta, int max_modes) {
  ReportGeometry g;
  const Eigen::Vector3d up = mesh.plane.up.normalized();
  // The equivalent models' axes (fem/lateral_axis.hpp), so the plots and lateral_x agree.
  const Eigen::Vector3d lateral_x = lateral_axis(up);
  const Eigen::Vector3d lateral_y = lateral_axis_y(up);
  g.surface_axes.col(0) = lateral_x;
  g.surface_axes.col(1) = lateral_y;

  // Free surface: P1 vertices of the tagged facets.
  const Eigen::Index nv = mesh.vertices.rows();
  if (mesh.has_free_surface) {
    std::vector<int> compact(std::size_t(nv), -1);
    std::vector<int> order;
    std::vector<Eigen::Vector3i> triangles;
    for (Eigen::Index f = 0; f < mesh.facets.rows(); ++f) {
      if (f >= mesh.facet_tags.size() || mesh.facet_tags[f] != int(BoundaryTag::free_surface)) continue;
      Eigen::Vector3i t;
      for (int k = 0; k < 3; ++k) {
        const int v = mesh.facets(f, k);
        if (compact[std::size_t(v)] < 0) {
          compact[std::size_t(v)] = int(order.size());
          order.push_back(v);
        }
        t[k] = compact[std::size_t(v)];
      }
      triangles.push_back(t);
    }
    g.surface_points.resize(Eigen::Index(order.size()), 2);
    for (std::size_t i = 0; i < order.size(); ++i) {
      const Eigen::Vector3d x = mesh.vertices.row(order[i]).transpose();
      g.surface_points(Eigen::Index(i), 0) = lateral_x.dot(x);
      g.surface_points(Eigen::Index(i), 1) = lateral_y.dot(x);
    }
    g.surface_triangles.resize(Eigen::Index(triangles.size()), 3);
    for (std::size_t t = 0; t < triangles.size(); ++t) g.surface_triangles.row(Eigen::Index(t)) = triangles[t].transpose();
    const Eigen::Index modes = std::min<Eigen::Index>(std::max(0, max_modes), zeta.cols());
    if (modes > 0 && zeta.rows() == surface_nodes.size()) {
      g.surface_elevation = Eigen::MatrixXd::Zero(Eigen::Index(order.size()), modes);
      for (Eigen::Index k = 0; k < surface_nodes.size(); ++k) {
        const int node = surface_nodes[k];
        if (node < 0 || node >= nv || compact[std::size_t(node)] < 0) continue;
        g.surface_elevation.row(compact[std::size_t(node)]) = zeta.row(k).head(modes);
      }
    }
    g.free_surface_height = mesh.plane.offset;
  }

  // Tank section in the plane through the liquid cg containing the axis and up.
  Eigen::Vector3d axis = geometry.axis_direction();
  Eigen::Vector3d lateral = axis - axis.dot(up) * up;
  lateral = lateral.norm() > 1e-6 ? Eigen::Vector3d(lateral.normalized()) : lateral_x;
  g.profile_lateral = lateral;
  g.profile_up = up;
  const Moments moments = mesh_moments(mesh);
  Eigen::Vector3d centre = moments.volume > 0 ? moments.centroid() : Eigen::Vector3d(mesh.vertices.colwise().mean().transpose());
  if (!(geometry.implicit(centre) < 0)) centre = mesh.vertices.colwise().mean().transpose();
  const double reach = 2.0 * geometry.size_scale();
  const int rays = 720, steps = 400;
  std::vector<Eigen::Vector2d> profile;
  for (int k = 0; k < rays; ++k) {
    const double angle = 2.0 * std::numbers::pi * k / rays;
    const Eigen::Vector3d d = std::cos(angle) * lateral + std::sin(angle) * up;
    double inside = 0.0, outside = -1.0;
    for (int i = 1; i <= steps; ++i) {
      const double t = reach * i / steps;
      if (geometry.implicit(centre + t * d) > 0) {
        outside = t;
        break;
      }
      inside = t;
    }
    if (outside < 0) continue;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (inside + outside);
      (geometry.implicit(centre + mid * d) > 0 ? outside : inside) = mid;
    }
    const Eigen::Vector3d x = centre + 0.5 * (inside + outside) * d;
    profile.emplace_back(lateral.dot(x), up.dot(x));
  }
  g.tank_profile.resize(Eigen::Index(profile.size()), 2);
  for (std::size_t i = 0; i < profile.size(); ++i) g.tank_profile.row(Eigen::Index(i)) = profile[i].transpose();
  return g;
}

}  // namespace sloshfem
