// results.json additions of the meridian route (io/pipeline/pipeline_axisymmetric.hpp): the
// `meridian` block, the picture-mesh description and the liquid values from the meridian integrals.
#include <cmath>
#include <numbers>
#include <set>

#include "fem/meridian_fe.hpp"
#include "io/formats/tank_file.hpp"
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

// Every mode says whether its error estimate can be trusted; an untrusted one carries the reason
// instead of a number (docs/axisymmetric.md).
void add_estimate_trust(nlohmann::json& results, const TankAnalysis& a) {
  if (!results.contains("modes") || !a.meridian->expansion.meridian_index.size()) return;
  const MeridianAnalysis& m = *a.meridian;
  for (auto& mode : results["modes"]) {
    const Eigen::Index n = mode["index"].get<Eigen::Index>() - 1;
    if (n < 0 || n >= m.expansion.meridian_index.size()) continue;
    const std::size_t k = std::size_t(m.expansion.meridian_index[n]);
    if (k >= m.estimate.trusted.size()) continue;
    mode["error_estimate_trusted"] = bool(m.estimate.trusted[k]);
    if (!m.estimate.trusted[k]) {
      mode.erase("relative_error_estimate");
      mode["error_estimate_reason"] = m.estimate.reason[k];
    }
  }
}

// The singular corners of the section and how they were graded.
nlohmann::json corners_json(const MeridianMesh& mesh, int graded_order) {
  nlohmann::json out = nlohmann::json::array();
  for (const MeridianCorner& c : mesh.corners)
    out.push_back({{"kind", c.kind},
                   {"r", c.point.x()},
                   {"z", c.point.y()},
                   {"interior_angle_deg", c.angle * 180.0 / std::numbers::pi},
                   {"singular_exponent", c.exponent},
                   {"graded_for_order", c.exponent < graded_order ? graded_order : 0}});
  return out;
}

}  // namespace

void add_meridian_blocks(nlohmann::json& results, const TankAnalysis& a) {
  results["method"] = analysis_method_name(a.method);
  results["method_reason"] = a.method_reason;
  if (!a.meridian) return;
  const MeridianAnalysis& m = *a.meridian;
  // The sizes the meridian mesh actually used (automatic sizing leaves the tank file's at 0).
  results["input"]["mesh"]["size"] = m.mesh.bulk_size;
  results["input"]["mesh"]["surface_size"] = m.mesh.surface_size;
  if (results.contains("mesh") && a.picture_mesh) describe_picture_mesh(results["mesh"], a);
  results["meridian"] = {{"role", "computation"},
                         {"description", "the meridian section every number is computed on: Lagrange triangles of "
                                         "`order`, isoparametric on the wall, graded towards its singular corners, "
                                         "one node per dof of each azimuthal number"},
                         {"order", m.mesh.order},
                         {"order_chosen", m.order_auto ? "auto" : "mesh.order"},
                         {"curved", true},
                         {"dofs", m.mesh.nodes.rows()},
                         {"free_surface_dofs", m.mesh.surface_nodes.size()},
                         {"triangles", m.mesh.triangles.rows()},
                         {"nodes", m.mesh.nodes.rows()},
                         {"free_surface_nodes", m.mesh.surface_nodes.size()},
                         {"surface_size", m.mesh.surface_size},
                         {"bulk_size", m.mesh.bulk_size},
                         {"min_angle_deg", m.mesh.min_angle_deg},
                         {"error_estimate", {{"method", MeridianErrorEstimate::method},
                                             {"order", m.estimate.raised.order},
                                             {"dofs", m.estimate.raised.nodes.rows()}}},
                         {"corners", corners_json(m.mesh, m.graded_order)},
                         {"picture_sectors", m.sectors}};
  add_estimate_trust(results, a);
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
