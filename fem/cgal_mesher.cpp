// The only translation unit that includes CGAL: clipping and Mesh_3.
#include "fem/cgal_mesher.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Polygon_mesh_processing/clip.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Polyhedral_mesh_domain_with_features_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/exude_mesh_3.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/perturb_mesh_3.h>

#include <Eigen/Geometry>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>
#include <type_traits>
#include <unordered_map>

#include "fem/cancellation.hpp"
#include "fem/errors.hpp"

namespace sloshfem {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using Domain = CGAL::Polyhedral_mesh_domain_with_features_3<Kernel, SurfaceMesh>;
using Triangulation = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using Complex = CGAL::Mesh_complex_3_in_triangulation_3<Triangulation, Domain::Corner_index,
                                                        Domain::Curve_index>;
using Criteria = CGAL::Mesh_criteria_3<Triangulation>;
namespace params = CGAL::parameters;

// CGAL's filtered predicates fall back to exact GMP rationals, and GMP's mpq_set_d raises
// SIGFPE on an infinite or NaN double: coordinates whose predicate products can overflow (a
// tank scaled by 1e154 overflowed in the clip's constructions) would kill the process. Inputs
// within docs/hardening.md's ranges are far below this bound.
constexpr double kLargestCoordinate = 1e30;

void require_representable(double x, const char* what) {
  if (std::abs(x) <= kLargestCoordinate) return;
  char value[32];
  std::snprintf(value, sizeof value, "%g", x);
  throw NumericalError(std::string("meshing: ") + what + " " + value +
                       " is not finite or above 1e30 in magnitude (CGAL's exact arithmetic would fail on it)");
}

SurfaceMesh to_surface_mesh(const TriangleSurface& s) {
  for (Eigen::Index i = 0; i < s.V.size(); ++i) require_representable(s.V.data()[i], "a tank surface coordinate");
  SurfaceMesh mesh;
  std::vector<SurfaceMesh::Vertex_index> index(s.V.rows());
  for (Eigen::Index i = 0; i < s.V.rows(); ++i) index[i] = mesh.add_vertex(Point(s.V(i, 0), s.V(i, 1), s.V(i, 2)));
  for (Eigen::Index f = 0; f < s.F.rows(); ++f) {
    if (mesh.add_face(index[s.F(f, 0)], index[s.F(f, 1)], index[s.F(f, 2)]) == SurfaceMesh::null_face())
      throw NumericalError("tank surface is not an oriented 2-manifold (face " + std::to_string(f) + ")");
  }
  return mesh;
}

TriangleSurface from_surface_mesh(const SurfaceMesh& mesh) {
  TriangleSurface s;
  std::unordered_map<std::size_t, int> index;
  s.V.resize(mesh.number_of_vertices(), 3);
  int n = 0;
  for (auto v : mesh.vertices()) {
    const Point& p = mesh.point(v);
    s.V.row(n) << p.x(), p.y(), p.z();
    index[std::size_t(v)] = n++;
  }
  s.F.resize(mesh.number_of_faces(), 3);
  int f = 0;
  for (auto face : mesh.faces()) {
    int k = 0;
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(face), mesh)) {
      if (k == 3) throw NumericalError("clipped surface has a non-triangular face");
      s.F(f, k++) = index.at(std::size_t(v));
    }
    ++f;
  }
  return s;
}

// A SizeField scaled by a constant, in the form Mesh_3 criteria accept as a field.
struct ScaledField {
  const SizeField* size;
  double scale;
  double operator()(const Point& p, int, const Domain::Index&) const {
    return scale * (*size)(Eigen::Vector3d(p.x(), p.y(), p.z()));
  }
};

Criteria make_criteria(const MeshingOptions& options, const SizeField& size) {
  if (!size) {
    // Constant bounds, not a constant field: keeps the uniform meshes identical to before
    // graded sizing existed.
    const double h = options.size;
    return Criteria(params::edge_size = h, params::facet_angle = 25.0, params::facet_size = h,
                    params::facet_distance = options.facet_distance_ratio * h,
                    params::cell_radius_edge_ratio = options.radius_edge_ratio, params::cell_size = h);
  }
  const ScaledField h{&size, 1.0};
  return Criteria(params::edge_size = h, params::facet_angle = 25.0, params::facet_size = h,
                  params::facet_distance = ScaledField{&size, options.facet_distance_ratio},
                  params::cell_radius_edge_ratio = options.radius_edge_ratio, params::cell_size = h);
}

}  // namespace

TriangleSurface clip_below_plane(const TriangleSurface& surface, const SurfacePlane& plane) {
  SurfaceMesh mesh = to_surface_mesh(surface);
  require_representable(plane.offset, "the free-surface plane offset");
  for (int k = 0; k < 3; ++k) require_representable(plane.up(k), "the free-surface normal");
  // CGAL keeps the negative side of the plane a x + b y + c z + d = 0, i.e. up . x < offset.
  const Kernel::Plane_3 cut(plane.up.x(), plane.up.y(), plane.up.z(), -plane.offset);
  if (!CGAL::Polygon_mesh_processing::clip(mesh, cut, params::clip_volume(true)))
    throw NumericalError("clipping the tank surface by the free-surface plane failed");
  mesh.collect_garbage();
  CGAL::Polygon_mesh_processing::triangulate_faces(mesh);
  // Where two cut edges meet the plane at the same rounded point the clip leaves zero-length
  // edges; they would become zero-length feature segments, which Mesh_3 rejects.
  CGAL::Polygon_mesh_processing::remove_degenerate_faces(mesh);
  mesh.collect_garbage();
  if (mesh.number_of_faces() == 0 || !CGAL::is_closed(mesh))
    throw NumericalError("the liquid region below the free surface is empty or not closed");
  return from_surface_mesh(mesh);
}

namespace {

// Visitor of CGAL's sliver perturber: a check point at the end of each perturbation iteration.
struct PerturbationCheckPoint {
  const std::atomic<bool>* cancel = nullptr;
  void bound_reached(double) const {}
  void end_of_perturbation_iteration(std::size_t) const { check_cancelled(cancel, "meshing"); }
};

using SliverCriterion =
    std::decay_t<decltype(params::default_values_for_mesh_3::default_sliver_criterion(std::declval<Complex&>(), 12.0))>;
using RandomPerturbation = CGAL::Mesh_3::Li_random_perturbation<Complex, Domain, SliverCriterion>;

// CGAL's last-resort perturbation (up to 100 random moves of a vertex, each a local
// re-triangulation with its surface intersections) with a deterministic budget of failures: once
// `budget` vertices have gone through all 100 moves without removing a sliver, it is not tried
// again. Where many slivers cannot be removed (the half-full torus tank: 219 failed searches on a
// 5,615-vertex mesh, 19 s of a 23 s mesh) the search is otherwise unbounded, since the perturber
// retries the same vertices at each of its twelve bounds. The other bundled tanks, the internals
// tests and the small meshes of the tests fail at most 1.3 % of their vertices, under the budget,
// so their meshes do not change.
class BudgetedRandomPerturbation final : public RandomPerturbation {
 public:
  explicit BudgetedRandomPerturbation(std::size_t budget) : RandomPerturbation(100, 0.15), budget_(budget) {}
  std::size_t failures() const { return failures_; }

 protected:
  std::pair<bool, Vertex_handle> do_perturb(const Vertex_handle& v, const std::vector<Cell_handle>& slivers,
                                            Complex& c3t3, const Domain& domain, const SliverCriterion& criterion,
                                            const FT& sliver_bound, std::vector<Vertex_handle>& modified_vertices,
                                            bool* could_lock_zone) const override {
    if (failures_ >= budget_) return {false, v};
    auto result = RandomPerturbation::do_perturb(v, slivers, c3t3, domain, criterion, sliver_bound,
                                                 modified_vertices, could_lock_zone);
    if (!result.first) ++failures_;
    return result;
  }

 private:
  std::size_t budget_;
  mutable std::size_t failures_ = 0;
};

// Failed random searches allowed: this share of the vertices, and at least kRandomFailureFloor.
constexpr double kRandomFailureShare = 0.015;
constexpr std::size_t kRandomFailureFloor = 50;

// CGAL::perturb_mesh_3 with sliver bound 12 and no time limit, built from the same parts (CGAL's
// default perturbation vector, the random one budgeted) with the check point added
// (perturb_mesh_3 takes no visitor). Returns the failed random searches and their budget.
std::pair<int, int> perturb(Complex& c3t3, const Domain& domain, const std::atomic<bool>* cancel) {
  const SliverCriterion criterion = params::default_values_for_mesh_3::default_sliver_criterion(c3t3, 12.0);
  using Perturber = CGAL::Mesh_3::Sliver_perturber<Complex, Domain, SliverCriterion, PerturbationCheckPoint>;
  Perturber perturber(c3t3, domain, criterion);
  perturber.add_perturbation(new CGAL::Mesh_3::Sq_radius_perturbation<Complex, Domain, SliverCriterion>(40, 0.05));
  perturber.add_perturbation(new CGAL::Mesh_3::Volume_perturbation<Complex, Domain, SliverCriterion>(40, 0.05));
  perturber.add_perturbation(
      new CGAL::Mesh_3::Dihedral_angle_perturbation<Complex, Domain, SliverCriterion>(40, 0.05));
  const auto vertices = double(c3t3.triangulation().number_of_vertices());
  const auto budget = std::max(kRandomFailureFloor, std::size_t(std::ceil(kRandomFailureShare * vertices)));
  auto* random = new BudgetedRandomPerturbation(budget);  // owned by the perturber
  perturber.add_perturbation(random);
  perturber.set_time_limit(0);
  perturber(PerturbationCheckPoint{cancel});
  return {int(random->failures()), int(budget)};
}

}  // namespace

RawTetMesh mesh_polyhedral_volume(const TriangleSurface& surface,
                                  const std::vector<std::vector<Eigen::Vector3d>>& features,
                                  const MeshingOptions& options, const SizeField& size) {
  SurfaceMesh mesh = to_surface_mesh(surface);
  Domain domain(mesh);
  std::vector<std::vector<Point>> polylines;
  for (const auto& line : features) {
    std::vector<Point> points;
    for (const auto& x : line) {
      for (int k = 0; k < 3; ++k) require_representable(x(k), "a feature polyline coordinate");
      points.emplace_back(x.x(), x.y(), x.z());
    }
    polylines.push_back(std::move(points));
  }
  domain.add_features(polylines.begin(), polylines.end());

  const Criteria criteria = make_criteria(options, size);
  CGAL::get_default_random() = CGAL::Random(options.seed);
  // The refinement stops at CGAL's own check points once options.cancel is raised (CGAL only loads
  // the flag), and the perturbation at the end of each of its iterations; the optimisers run as
  // separate calls after the refinement: the same sequence, with the same random draws, as
  // make_mesh_3 with perturb and exude.
  Complex c3t3 = CGAL::make_mesh_3<Complex>(
      domain, criteria, params::no_perturb(), params::no_exude(),
      params::mesh_3_options(params::pointer_to_stop_atomic_boolean = const_cast<std::atomic<bool>*>(options.cancel)));
  check_cancelled(options.cancel, "meshing");

  RawTetMesh out;
  if (options.optimise) {
    // time_limit = 0 means no limit; left out, CGAL defaults it to the refinement's own wall time,
    // which makes the optimised mesh depend on the machine's load.
    std::tie(out.failed_random_perturbations, out.random_perturbation_budget) = perturb(c3t3, domain, options.cancel);
    CGAL::exude_mesh_3(c3t3, params::time_limit = 0, params::sliver_bound = 12);
    check_cancelled(options.cancel, "meshing");
  }

  std::unordered_map<Triangulation::Vertex_handle, int> index;
  std::vector<Eigen::Vector3d> points;
  auto vertex_id = [&](Triangulation::Vertex_handle v) {
    auto [it, inserted] = index.try_emplace(v, int(points.size()));
    if (inserted) {
      const auto& p = v->point();
      points.emplace_back(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
    }
    return it->second;
  };
  std::vector<Eigen::Vector4i> tets;
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c)
    tets.emplace_back(vertex_id(c->vertex(0)), vertex_id(c->vertex(1)), vertex_id(c->vertex(2)),
                      vertex_id(c->vertex(3)));
  std::vector<Eigen::Vector3i> facets;
  std::vector<Eigen::Vector3d> opposite;
  for (auto f = c3t3.facets_in_complex_begin(); f != c3t3.facets_in_complex_end(); ++f) {
    auto cell = f->first;
    int i = f->second;
    if (!c3t3.is_in_complex(cell)) {
      auto mirror = c3t3.triangulation().mirror_facet(*f);
      cell = mirror.first;
      i = mirror.second;
    }
    Eigen::Vector3i tri(vertex_id(cell->vertex((i + 1) & 3)), vertex_id(cell->vertex((i + 2) & 3)),
                        vertex_id(cell->vertex((i + 3) & 3)));
    facets.push_back(tri);
    opposite.push_back(Eigen::Vector3d(CGAL::to_double(cell->vertex(i)->point().x()),
                                       CGAL::to_double(cell->vertex(i)->point().y()),
                                       CGAL::to_double(cell->vertex(i)->point().z())));
  }
  out.V.resize(Eigen::Index(points.size()), 3);
  for (std::size_t k = 0; k < points.size(); ++k) out.V.row(Eigen::Index(k)) = points[k];
  out.T.resize(Eigen::Index(tets.size()), 4);
  for (std::size_t k = 0; k < tets.size(); ++k) {
    Eigen::Vector4i t = tets[k];
    const Eigen::Vector3d a = out.V.row(t[0]), b = out.V.row(t[1]), c = out.V.row(t[2]), d = out.V.row(t[3]);
    if ((b - a).cross(c - a).dot(d - a) < 0) std::swap(t[2], t[3]);
    out.T.row(Eigen::Index(k)) = t.transpose();
  }
  out.F.resize(Eigen::Index(facets.size()), 3);
  for (std::size_t k = 0; k < facets.size(); ++k) {
    Eigen::Vector3i tri = facets[k];
    const Eigen::Vector3d a = out.V.row(tri[0]), b = out.V.row(tri[1]), c = out.V.row(tri[2]);
    // Outward means pointing away from the vertex of the liquid cell opposite the facet.
    if ((b - a).cross(c - a).dot(a - opposite[k]) < 0) std::swap(tri[1], tri[2]);
    out.F.row(Eigen::Index(k)) = tri.transpose();
  }
  if (out.T.rows() == 0) throw NumericalError("CGAL Mesh_3 produced no tetrahedra (mesh.size too large?)");
  return out;
}

}  // namespace sloshfem
