// results.json additions of the meridian route (io/pipeline/pipeline_axisymmetric.hpp): the
// `meridian` block, the picture-mesh description and the liquid values from the meridian integrals.
#include <cmath>
#include <numbers>
#include <set>

#include "fem/meridian_fe.hpp"
#include "io/pipeline/pipeline_axisymmetric.hpp"
#include "io/results/results_json.hpp"

namespace sloshfem {
namespace {

// The `mesh` block on the meridian path describes the revolved picture mesh of mesh.vtu and
// modes.vtu: P1 values on straight tetrahedra, its own edge length and vertex counts.
void describe_picture_mesh(nlohmann::json& mesh, const TankAnalysis& a) {
  std::set<int> surface_vertices;
  for (Eigen::Index f = 0; f < a.mesh.facets.rows(); ++f)
    if (a.mesh.facet_tags[f] == int(BoundaryTag::free_surface))
      for (int k = 0; k < 3; ++k) surface_vertices.insert(a.mesh.facets(f, k));
  mesh["role"] = "picture";
  mesh["description"] = "the revolved picture mesh of mesh.vtu and modes.vtu (P1 values of the meridian solutions); "
                        "the computation runs on the meridian section, see `meridian`";
  mesh["size"] = mesh["surface_size"] = a.meridian->display.bulk_size;
  mesh["order"] = 1;
  mesh["curved"] = false;
  mesh["dofs"] = a.mesh.vertices.rows();
  mesh["free_surface_dofs"] = surface_vertices.size();
}

}  // namespace

void add_meridian_blocks(nlohmann::json& results, const TankAnalysis& a) {
  results["method"] = a.method;
  results["method_reason"] = a.method_reason;
  if (!a.meridian) return;
  const MeridianAnalysis& m = *a.meridian;
  // The sizes the meridian mesh actually used (automatic sizing leaves the tank file's at 0).
  results["input"]["mesh"]["size"] = m.mesh.bulk_size;
  results["input"]["mesh"]["surface_size"] = m.mesh.surface_size;
  if (results.contains("mesh") && a.picture_mesh) describe_picture_mesh(results["mesh"], a);
  results["meridian"] = {{"role", "computation"},
                         {"description", "the meridian section every number is computed on: P2 triangles, "
                                         "isoparametric on the wall, one node per dof of each azimuthal number"},
                         {"order", 2},
                         {"curved", true},
                         {"dofs", m.mesh.nodes.rows()},
                         {"free_surface_dofs", m.mesh.surface_nodes.size()},
                         {"triangles", m.mesh.triangles.rows()},
                         {"nodes", m.mesh.nodes.rows()},
                         {"free_surface_nodes", m.mesh.surface_nodes.size()},
                         {"surface_size", m.mesh.surface_size},
                         {"bulk_size", m.mesh.bulk_size},
                         {"min_angle_deg", m.mesh.min_angle_deg},
                         {"error_estimate_triangles", {m.coarse.triangles.rows(), m.coarsest.triangles.rows()}},
                         {"picture_sectors", m.sectors}};
  if (!results.contains("liquid")) return;
  const Eigen::Vector4d mom = meridian_moments(m.mesh);
  const double pi = std::numbers::pi, rho = a.problem.density;
  const double volume = 2 * pi * mom[0], z_F = mom[1] / mom[0];
  const Eigen::Vector3d cg = m.mesh.frame.point(0.0, 0.0, z_F);
  Eigen::Matrix3d R;
  R << m.mesh.frame.e1, m.mesh.frame.e2, m.mesh.frame.up;
  const double xx = pi * mom[3], zz = 2 * pi * (mom[2] - z_F * mom[1]);
  const Eigen::Matrix3d inertia = rho * R * Eigen::Vector3d(xx + zz, xx + zz, 2 * xx).asDiagonal() * R.transpose();
  nlohmann::json& liquid = results["liquid"];
  const double exact = liquid["exact"]["volume"].get<double>();
  liquid["volume"] = volume;
  liquid["mass"] = rho * volume;
  liquid["cg"] = to_json(cg);
  liquid["frozen_inertia"] = to_json(inertia);
  liquid["volume_relative_error"] = std::abs(volume - exact) / exact;
  if (results.contains("mesh")) results["mesh"]["volume_relative_error"] = liquid["volume_relative_error"];
}

}  // namespace sloshfem
