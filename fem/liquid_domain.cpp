#include "fem/liquid_domain.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <numeric>
#include <optional>

#include "fem/cgal_boolean.hpp"
#include "fem/coaxial_section.hpp"
#include "fem/errors.hpp"
#include "fem/internals_limits.hpp"
#include "fem/liquid_domain_surfaces.hpp"
#include "fem/geometry/numerics.hpp"
#include "fem/geometry/polyhedron.hpp"
#include "fem/geometry/shapes.hpp"

namespace sloshfem {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using geometry::num;
using namespace domain_surfaces;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Largest distance between a tessellation's chord and the exact surface, as a fraction of the local
// mesh size, next to internals (LiquidDomain::tessellate).
constexpr double kFacetingTolerance = 0.025;

// Edge length of the tessellations behind the checks and the moments of the internals' wetted
// parts, as a fraction of the tank's bounding-box diagonal.
constexpr double kCheckSpacing = 0.015;

// One internal: its exact solid (annular profile or closed surface, extended past the wall where
// it reaches it) and, when it does, the faceted part of it inside the tank for the moments.
struct Part {
  std::unique_ptr<TankGeometry> solid;
  bool inside = true;     // wholly inside the tank: the solid's exact moments are the wetted part's
  TriangleSurface wetted;  // solid n tank, when not `inside`
  TriangleSurface surface;  // the solid tessellated at the check spacing
  double thickness = kInf;  // typical chord of the solid across its faces
  double bend_radius = 0.0;  // smallest radius of curvature of an annular solid's faces, 0 unknown
  std::unique_ptr<CoaxialWetted> coaxial;  // the wetted part's exact form, when not `inside` on a coaxial domain
};


// The tessellation of a part's solid at spacing h and its thickness.
void tessellate_part(Part& part, const TankGeometry& tank, double h) {
  part.surface = tessellation(*part.solid, h);
  const auto solid_implicit = [&part](const Vector3d& x) { return part.solid->implicit(x); };
  part.thickness = typical_chord(part.surface, solid_implicit, -1.0, h, 4.0 * tank.size_scale(),
                                 [](const Vector3d&) { return true; });
}

// The tank minus its internals. A coaxial domain (coaxial_section_applies) was checked on the
// meridian section and takes its moments and sections by axial planes in exact form; its
// tessellations and booleans are built on the first call that needs them (meshing it in 3-D, a
// plane across the axis), once, whichever thread asks.
class LiquidDomain final : public TankGeometry {
 public:
  LiquidDomain(std::unique_ptr<TankGeometry> tank, std::vector<Part> parts, TriangleSurface checked,
               std::optional<CoaxialFrame> coaxial = std::nullopt, std::vector<Internal> internals = {})
      : tank_(std::move(tank)), parts_(std::move(parts)), checked_(std::move(checked)), coaxial_(coaxial),
        internals_(std::move(internals)) {
    axisymmetric_ = tank_->axisymmetric();
  }
  void set_axisymmetric(bool value) { axisymmetric_ = value && tank_->axisymmetric(); }
  const TankGeometry& tank() const { return *tank_; }
  bool coaxial() const { return coaxial_.has_value(); }

  double implicit(const Vector3d& x) const override {
    double f = tank_->implicit(x);
    for (const Part& p : parts_) f = std::max(f, -p.solid->implicit(x));
    return f;
  }

  // Points go onto the nearest exact surface bounding the liquid: the tank wall where no internal
  // covers it, or the internal's own surface (annular profiles and solids of revolution are exact,
  // surface files are their own facets). Leaving them on an internal's facets biased the eigenvalues
  // by a constant that no mesh refinement or error estimate sees: the faceted rim of a ring baffle
  // 0.3 R wide made it wider, and lambda_1 was 5.9e-4 below the exactly placed value (docs/geometry.md,
  // "Curved P2"). A point outside the liquid near a wall-internal junction (a chord of
  // that sharp edge pushed outwards) has no wall point: alternating projections take it onto the
  // junction curve.
  Vector3d project_to_wall(const Vector3d& x) const override {
    const double tol = 1e-9 * tank_->size_scale();
    std::size_t nearest = 0;
    double internal_distance = kInf;
    Vector3d on_internal = x;
    for (std::size_t k = 0; k < parts_.size(); ++k) {
      const Vector3d y = parts_[k].solid->project_to_wall(x);
      const double d = (y - x).norm();
      if (d < internal_distance) {
        internal_distance = d;
        nearest = k;
        on_internal = y;
      }
    }
    const Vector3d on_wall = tank_->project_to_wall(x);
    bool covered = false;
    for (const Part& p : parts_) covered = covered || p.solid->implicit(on_wall) < -tol;
    // The internal's nearest point may be its part extended past the tank wall.
    const Vector3d internal_point = tank_->implicit(on_internal) <= tol ? on_internal : x;
    if (!covered) return (on_wall - x).norm() < internal_distance ? on_wall : internal_point;
    if (!(tank_->implicit(x) > tol)) return internal_point;
    Vector3d y = x;
    for (int it = 0; it < 200; ++it) {
      const Vector3d next = parts_[nearest].solid->project_to_wall(tank_->project_to_wall(y));
      const double step = (next - y).norm();
      y = next;
      if (step < 1e-14 * tank_->size_scale()) break;
    }
    return std::abs(tank_->implicit(y)) <= 1e3 * tol ? y : x;
  }

  void tessellate(double h, Eigen::MatrixX3d& V, Eigen::MatrixX3i& F) const override {
    // Mesh vertices are placed on these facets and then moved onto the exact surfaces (wall, rim,
    // internals), so a faceting that deviates from those surfaces by more than a small part of the
    // elements there folds them (docs/geometry.md, "Meshing thin
    // internals"). So the faceting deviates by at most kFacetingTolerance times the local mesh size:
    // the wall, tessellated at h, has its edges split where the internals' bound 2 s + distance
    // (internals_size_field without the gaps) is below h and the chord's midpoint lies farther than
    // that from the wall; an annular internal is tessellated at the spacing whose chords deviate that
    // little on its smallest radius, and at least 2 s (a closed surface, whose curvature is not known
    // here, at 2 s).
    build_surfaces();
    const auto near = [&](const Vector3d& x) {
      double size = h;
      for (const Part& p : parts_)
        size = std::min(size, kInternalSizeFraction * p.thickness +
                                  kInternalSizeGrowth * std::max(p.solid->implicit(x), 0.0));
      return size;
    };
    const auto wall = [&](const Vector3d& x) { return tank_->project_to_wall(x); };
    TriangleSurface liquid = refine_edges(
        tessellation(*tank_, h),
        [&](const Vector3d& a, const Vector3d& b) {
          const Vector3d mid = 0.5 * (a + b);
          const double size = near(mid);
          return size < h && (b - a).norm() > 0.5 * size && (wall(mid) - mid).norm() > kFacetingTolerance * size;
        },
        wall);
    for (const Part& p : parts_) {
      const double fine = kInternalSizeFraction * p.thickness;
      // A chord c on a circle of radius r deviates from it by c^2 / (8 r).
      const double spacing = p.bend_radius > 0.0
                                 ? std::max(fine, std::sqrt(8.0 * p.bend_radius * kFacetingTolerance * fine))
                                 : fine;
      liquid = boolean_difference(liquid, tessellation(*p.solid, std::min(h, spacing)));
    }
    V = std::move(liquid.V);
    F = std::move(liquid.F);
  }

  Moments clipped_moments(const SurfacePlane& plane) const override {
    Moments m = tank_->clipped_moments(plane);
    const double len = plane.up.norm();
    const Vector3d n = plane.up / len;
    const bool exact = coaxial_ && coaxial_->axial(plane);
    if (!exact) build_surfaces();
    for (const Part& p : parts_) {
      if (p.inside) {
        m = m - p.solid->clipped_moments(plane);
      } else if (exact) {
        m = m - p.coaxial->clipped_moments(*tank_, *coaxial_, plane);
      } else {
        const double top = (p.wetted.V * n).maxCoeff();
        m = m - geometry::polyhedron_moments(p.wetted.V, p.wetted.F, n, std::min(plane.offset / len, top));
      }
    }
    return m;
  }

  SectionProperties section(const SurfacePlane& plane) const override {
    const SectionProperties t = tank_->section(plane);
    double area = t.area;
    Vector3d first = t.area * t.centroid;
    const double len = plane.up.norm();
    const bool exact = coaxial_ && coaxial_->axial(plane);
    if (!exact) build_surfaces();
    for (const Part& p : parts_) {
      const SectionProperties s = p.inside ? p.solid->section(plane)
                                  : exact  ? p.coaxial->section(*tank_, *coaxial_, plane)
                                           : geometry::polyhedron_section(p.wetted.V, p.wetted.F, plane.up / len,
                                                                          plane.offset / len);
      area -= s.area;
      first -= s.area * s.centroid;
    }
    if (!(area > 1e-12 * t.area)) return {};
    return {area, first / area};
  }

  double support_min(const Vector3d& up) const override { return tank_->support_min(up); }
  double support_max(const Vector3d& up) const override { return tank_->support_max(up); }
  double size_scale() const override { return tank_->size_scale(); }
  bool axisymmetric() const override { return axisymmetric_; }
  int internal_count() const { return int(parts_.size()); }
  double distance_to_internals(const Vector3d& x) const {
    double d = kInf;
    for (const Part& p : parts_) d = std::min(d, std::abs(p.solid->implicit(x)));
    return d;
  }
  Vector3d axis_origin() const override { return tank_->axis_origin(); }
  Vector3d axis_direction() const override { return tank_->axis_direction(); }

  // Edge-length bound of internals_size_field: each internal's local feature size is the smaller of
  // its thickness and the typical liquid gap from its wetted faces (below the plane, inside the
  // tank) across the liquid.
  SizeField size_field(const SurfacePlane& plane, bool has_free_surface) const {
    std::vector<std::pair<const TankGeometry*, double>> limits;
    const std::vector<double> near = near_sizes(plane, has_free_surface);
    for (std::size_t k = 0; k < parts_.size(); ++k) limits.emplace_back(parts_[k].solid.get(), near[k]);
    return [limits](const Vector3d& x) {
      double size = kInf;
      for (const auto& [solid, near] : limits)
        size = std::min(size, near + kInternalSizeGrowth * std::max(solid->implicit(x), 0.0));
      return size;
    };
  }

  // internals_refinement_integral. Around a polyhedral solid, the points within distance t of it are
  // the columns over its faces, the wedges at its edges (angle = the exterior angle, negative at a
  // concave edge) and the fans at its vertices (Steiner); the fans' share, of relative order
  // s / (the internal's extent), is left out. Mesh_3 protects the sharp curves of the liquid boundary
  // on an internal (its rims, its junctions with the wall) with balls that do not reach the
  // neighbouring curve, about s / 2 away on a thin plate: around each such curve, over the liquid's
  // angle there, the density of the field s / 2 + r is added. A column, a wedge or a fan stops where
  // its ray leaves the liquid, half-way when it ends on an internal (the other half belongs to the
  // other side).
  double refinement_integral(const SurfacePlane& plane, bool has_free_surface, const SizeField& outer) const {
    const double tol = 1e-9 * tank_->size_scale(), entry = kCheckSpacing * tank_->size_scale();
    const auto above = [&](const Vector3d& x) { return has_free_surface ? plane.up.dot(x) - plane.offset : -kInf; };
    const auto liquid = [&](const Vector3d& x) { return std::max(implicit(x), above(x)); };
    const auto wetted = [&](const Vector3d& x) { return tank_->implicit(x) < -tol && above(x) < 0.0; };
    const auto on_internal = [&](const Vector3d& x) {
      return distance_to_internals(x) <= std::max(std::abs(tank_->implicit(x)), std::abs(above(x)));
    };
    const std::vector<double> near = near_sizes(plane, has_free_surface);
    // Excess density along the ray from x0 along n, for the field s + t, weighted by t^weight_power.
    const auto layer = [&](double s, const Vector3d& x0, const Vector3d& n, int weight_power) {
      const std::optional<double> chord = chord_length(liquid, x0, n, entry, 4.0 * tank_->size_scale(), 1e-4 * entry);
      if (!chord) return 0.0;
      const double length = on_internal(x0 + *chord * n) ? 0.5 * *chord : *chord;
      return layer_integral(s, length, weight_power, [&](double t) { return outer ? outer(x0 + t * n) : kInf; });
    };
    double total = 0.0;
    build_surfaces();
    for (std::size_t k = 0; k < parts_.size(); ++k) {
      const TriangleSurface& s = parts_[k].surface;
      const std::vector<Vector3d> normal = face_normals(s);
      for (Eigen::Index f = 0; f < s.F.rows(); ++f) {
        const Vector3d a = s.V.row(s.F(f, 0)), b = s.V.row(s.F(f, 1)), c = s.V.row(s.F(f, 2));
        const double area = 0.5 * (b - a).cross(c - a).norm();
        if (area > 0.0 && wetted((a + b + c) / 3.0)) total += area * layer(near[k], (a + b + c) / 3.0, normal[f], 0);
      }
      for (const SurfaceEdge& e : surface_edges(s, normal)) {
        const Vector3d bisector = e.n1 + e.n2;
        if (e.angle > 1e-9 && bisector.norm() > 1e-9 && wetted(e.mid))
          total += (e.convex ? 1.0 : -1.0) * e.angle * e.length * layer(near[k], e.mid, bisector.normalized(), 1);
      }
    }
    for (const SurfaceEdge& e : surface_edges(checked_, face_normals(checked_))) {
      if (!(e.angle > geometry::kPi / 3.0) || !(above(e.mid) < 0.0)) continue;
      std::size_t k = parts_.size();
      double nearest = 0.25 * entry;  // the tessellation's chords lie within a sagitta of the rims
      for (std::size_t j = 0; j < parts_.size(); ++j)
        if (const double d = std::abs(parts_[j].solid->implicit(e.mid)); d < nearest) {
          nearest = d;
          k = j;
        }
      if (k == parts_.size()) continue;
      // The liquid boundary's normals point out of the liquid; the liquid lies across -(n1 + n2).
      const double liquid_angle = e.convex ? geometry::kPi - e.angle : geometry::kPi + e.angle;
      total += liquid_angle * e.length * layer(0.5 * near[k], e.mid, -(e.n1 + e.n2).normalized(), 1);
    }
    return total;
  }

  // Index of the internal whose removal alone leaves the liquid below `plane` in pieces, -1 when
  // the liquid is in one piece, parts_.size() when only the internals together separate it.
  int separating_internal(const SurfacePlane& plane, int& pieces) const {
    if (plane.offset >= tank_->support_max(plane.up)) return -1;
    if (coaxial_ && coaxial_->axial(plane)) {
      const CoaxialSplit split = coaxial_split(*tank_, *coaxial_, internals_, coaxial_->height(plane),
                                               plane.up.dot(coaxial_->axis()) > 0.0);
      pieces = split.total;
      return split.index;
    }
    build_surfaces();
    const double h = kCheckSpacing * tank_->size_scale();
    TriangleSurface below = clip_below_plane(checked_, plane);
    pieces = outer_shell_count(below);
    if (pieces <= 1) return -1;
    for (std::size_t k = 0; k < parts_.size(); ++k) {
      const TriangleSurface alone =
          clip_below_plane(boolean_difference(tessellation(*tank_, h), tessellation(*parts_[k].solid, h)), plane);
      if (outer_shell_count(alone) > 1) return int(k);
    }
    return int(parts_.size());
  }

 private:
  // Per internal, the edge length of internals_size_field on its surface.
  std::vector<double> near_sizes(const SurfacePlane& plane, bool has_free_surface) const {
    const double h = kCheckSpacing * tank_->size_scale(), tol = 1e-9 * tank_->size_scale();
    const auto above = [&](const Vector3d& x) { return has_free_surface ? plane.up.dot(x) - plane.offset : -kInf; };
    const auto liquid = [&](const Vector3d& x) { return std::max(implicit(x), above(x)); };
    const auto wetted = [&](const Vector3d& x) { return tank_->implicit(x) < -tol && above(x) < 0.0; };
    build_surfaces();
    std::vector<double> near;
    for (const Part& p : parts_) {
      const double gap = typical_chord(p.surface, liquid, 1.0, h, 4.0 * tank_->size_scale(), wetted);
      near.push_back(kInternalSizeFraction * std::min(p.thickness, gap));
    }
    return near;
  }

  // A coaxial domain's tessellations, wetted parts and liquid boundary (the other domains have them
  // from make_liquid_domain).
  void build_surfaces() const {
    if (!coaxial_) return;
    std::call_once(surfaces_built_, [this] {
      const double h = kCheckSpacing * tank_->size_scale();
      const TriangleSurface tank_surface = tessellation(*tank_, h);
      checked_ = tank_surface;
      for (Part& p : parts_) {
        tessellate_part(p, *tank_, h);
        if (!p.inside) p.wetted = boolean_intersection(p.surface, tank_surface);
        checked_ = boolean_difference(checked_, p.surface);
      }
    });
  }

  std::unique_ptr<TankGeometry> tank_;
  // Mutable for build_surfaces only: a coaxial domain's parts get their tessellations on first use.
  mutable std::vector<Part> parts_;
  mutable TriangleSurface checked_;  // liquid boundary at the check spacing
  std::optional<CoaxialFrame> coaxial_;
  std::vector<Internal> internals_;  // of a coaxial domain, for its section checks
  mutable std::once_flag surfaces_built_;
  bool axisymmetric_ = false;
};

[[noreturn]] void fail(std::size_t index, const std::string& problem) { throw InternalError(int(index), problem); }

// Exact solid of an annular internal, with an infinite outer radius or end replaced by one past
// the tank; its sizes were checked by check_internals_up_front.
std::unique_ptr<TankGeometry> annular_solid(const Internal& in, const TankExtent& e, const Vector3d& origin,
                                            const Eigen::Matrix3d& rot) {
  const double r0 = in.inner_radius;
  const double r1 = std::isinf(in.outer_radius) ? e.radius + e.margin : in.outer_radius;
  const double z0 = std::isinf(in.bottom) ? e.bottom - e.margin : in.bottom;
  const double z1 = std::isinf(in.top) ? e.top + e.margin : in.top;
  std::vector<Vector2d> zr;
  if (r0 > 0.0)
    zr = {{z0, r0}, {z0, r1}, {z1, r1}, {z1, r0}};
  else
    zr = {{z0, 0.0}, {z0, r1}, {z1, r1}, {z1, 0.0}};
  return geometry::make_revolution(zr, false, origin, rot);
}

// The exact solid of internal k, its tessellation and thickness, checked to lie inside the tank
// where it must: everything about it that needs no boolean with the tank or the other internals.
// On a coaxial domain, the solid alone (check_coaxial_inside checks it).
Part make_part(const TankGeometry& tank, const Internal& in, std::size_t k, const TankExtent& extent,
               const Vector3d& origin, const Eigen::Matrix3d& rot, double h, bool coaxial) {
  Part part;
  const double tol = 1e-9 * tank.size_scale();
  if (in.kind == InternalKind::solid) {
    try {
      part.solid = geometry::make_surface(in.surface_vertices, in.surface_triangles, origin, rot);
    } catch (const GeometryError& error) {
      fail(k, in.surface_file + ": " + error.problem);
    }
  } else {
    part.solid = annular_solid(in, extent, origin, rot);
    part.bend_radius = in.inner_radius > 0.0 ? in.inner_radius : std::isfinite(in.outer_radius) ? in.outer_radius : 0.0;
    part.inside = std::isfinite(in.outer_radius) && std::isfinite(in.bottom) && std::isfinite(in.top);
  }
  if (coaxial) return part;
  tessellate_part(part, tank, h);
  if (part.inside)
    for (Eigen::Index v = 0; v < part.surface.V.rows(); ++v)
      if (!(tank.implicit(part.surface.V.row(v).transpose()) < -tol))
        refuse_sticking_out(int(k), in.kind, part.surface.V.row(v));
  return part;
}

// The wetted part of a part that reaches outside the tank (a ring baffle through the wall, a
// tube through an end). A closed solid must lie inside the tank, and its vertices inside do not
// show that: a bar through a torus's hole has them all in the liquid, and subtracting its whole
// volume gave a wrong liquid volume. Its intersection with the tank must be the whole of it, to
// 1e-3 of its volume (the tank's facets may clip a solid that comes within their sagitta of the wall).
void set_wetted(Part& part, const Internal& in, std::size_t k, const TriangleSurface& tank_surface) {
  if (in.kind != InternalKind::solid) {
    if (!part.inside) part.wetted = boolean_intersection(part.surface, tank_surface);
    return;
  }
  const double whole = enclosed_volume(part.surface);
  const double outside = whole - enclosed_volume(boolean_intersection(part.surface, tank_surface));
  if (outside > 1e-3 * whole)
    fail(k, "the solid sticks out of the tank between its vertices: " + num(100.0 * outside / whole) +
                " % of its volume lies outside (expected it inside the tank)");
}

// The liquid domain of a coaxial tank (coaxial_section_applies), its internals checked on the
// meridian section: check_internals_up_front has refused overlapping ones (the booleans' overlap
// and clearance checks only ever refuse a closed solid there), check_coaxial_inside those that
// stick out, coaxial_split those that cut the liquid into pieces.
std::unique_ptr<TankGeometry> coaxial_liquid_domain(std::unique_ptr<TankGeometry> tank, const TankShape& shape,
                                                    const std::vector<Internal>& internals) {
  const CoaxialFrame frame{shape.origin, tank_frame_rotation(shape.axis)};
  const TankExtent extent = tank_extent(*tank, frame.origin, frame.rot);
  const double h = kCheckSpacing * tank->size_scale();
  std::vector<Part> parts;
  for (std::size_t k = 0; k < internals.size(); ++k)
    parts.push_back(make_part(*tank, internals[k], k, extent, frame.origin, frame.rot, h, true));
  check_coaxial_inside(*tank, frame, internals, 0.25 * h);
  const CoaxialSplit split = coaxial_split(*tank, frame, internals, kInf, true);
  if (split.index >= 0)
    fail(std::size_t(split.index), "the " + internal_kind_name(internals[std::size_t(split.index)].kind) +
                                       " cuts the liquid into " + std::to_string(split.pieces) +
                                       " separate pieces (expected a liquid domain in one piece: leave a gap or an "
                                       "opening)");
  for (std::size_t k = 0; k < internals.size(); ++k)
    if (!parts[k].inside) parts[k].coaxial = std::make_unique<CoaxialWetted>(internals[k], extent, frame);
  return std::make_unique<LiquidDomain>(std::move(tank), std::move(parts), TriangleSurface{}, frame, internals);
}

}  // namespace

InternalError::InternalError(int index_, const std::string& problem_)
    : DataError(index_ < 0 ? problem_ : "internal " + std::to_string(index_) + ": " + problem_),
      index(index_), problem(problem_) {}

std::unique_ptr<TankGeometry> make_liquid_domain(std::unique_ptr<TankGeometry> tank, const TankShape& shape,
                                                 const std::vector<Internal>& internals,
                                                 const std::optional<Eigen::Vector3d>& meridian_up) {
  if (internals.empty()) return tank;
  const Eigen::Matrix3d rot = tank_frame_rotation(shape.axis);
  const Vector3d& origin = shape.origin;
  // Every internal's own checks first, so that a bad last one is refused before any boolean.
  check_internals_up_front(*tank, origin, rot, internals);
  if (meridian_up && coaxial_section_applies(*tank, shape, internals, *meridian_up))
    return coaxial_liquid_domain(std::move(tank), shape, internals);
  const TankExtent extent = tank_extent(*tank, origin, rot);
  const double h = kCheckSpacing * tank->size_scale();
  std::vector<Part> parts;
  for (std::size_t k = 0; k < internals.size(); ++k)
    parts.push_back(make_part(*tank, internals[k], k, extent, origin, rot, h, false));
  const TriangleSurface tank_surface = tessellation(*tank, h);
  bool all_annular = true;
  TriangleSurface liquid = tank_surface;
  for (std::size_t k = 0; k < internals.size(); ++k) {
    Part& part = parts[k];
    all_annular = all_annular && internals[k].kind != InternalKind::solid;
    set_wetted(part, internals[k], k, tank_surface);
    for (std::size_t j = 0; j < k; ++j) {
      const TriangleSurface& a = parts[j].inside ? parts[j].surface : parts[j].wetted;
      const TriangleSurface& b = part.inside ? part.surface : part.wetted;
      if (enclosed_volume(boolean_intersection(a, b)) > 1e-12 * std::pow(tank->size_scale(), 3))
        fail(k, "the " + internal_kind_name(internals[k].kind) + " overlaps internal " + std::to_string(j) +
                    " (expected separate internals)");
      check_clearance(*tank, internals, j, k, *parts[j].solid, parts[j].surface.V, *part.solid, part.surface.V);
    }
    liquid = boolean_difference(liquid, part.surface);
    const int pieces = outer_shell_count(liquid);
    if (pieces > 1)
      fail(k, "the " + internal_kind_name(internals[k].kind) + " cuts the liquid into " + std::to_string(pieces) +
                  " separate pieces (expected a liquid domain in one piece: leave a gap or an opening)");
  }
  auto domain = std::make_unique<LiquidDomain>(std::move(tank), std::move(parts), std::move(liquid));
  domain->set_axisymmetric(all_annular);
  return domain;
}

void check_liquid_connected(const TankGeometry& geometry, const SurfacePlane& plane) {
  const auto* domain = dynamic_cast<const LiquidDomain*>(&geometry);
  if (!domain) return;
  int pieces = 0;
  const int k = domain->separating_internal(plane, pieces);
  if (k < 0) return;
  const bool together = k == domain->internal_count();
  throw InternalError(together ? -1 : k, std::string(together ? "together and with the free surface, they cut"
                                                              : "with the free surface, it cuts") +
                                             " the liquid into " + std::to_string(pieces) +
                                             " separate pieces (expected a liquid domain in one piece)");
}

SizeField internals_size_field(const TankGeometry& geometry, const SurfacePlane& plane, bool has_free_surface) {
  const auto* domain = dynamic_cast<const LiquidDomain*>(&geometry);
  return domain ? domain->size_field(plane, has_free_surface) : SizeField();
}

bool is_coaxial_domain(const TankGeometry& geometry) {
  const auto* domain = dynamic_cast<const LiquidDomain*>(&geometry);
  return domain && domain->coaxial();
}

const TankGeometry& bare_tank(const TankGeometry& geometry) {
  const auto* domain = dynamic_cast<const LiquidDomain*>(&geometry);
  return domain ? domain->tank() : geometry;
}

double distance_to_internals(const TankGeometry& geometry, const Eigen::Vector3d& x) {
  const auto* domain = dynamic_cast<const LiquidDomain*>(&geometry);
  return domain ? domain->distance_to_internals(x) : std::numeric_limits<double>::infinity();
}

double internals_refinement_integral(const TankGeometry& geometry, const SurfacePlane& plane, bool has_free_surface,
                                     const SizeField& outer) {
  const auto* domain = dynamic_cast<const LiquidDomain*>(&geometry);
  return domain ? domain->refinement_integral(plane, has_free_surface, outer) : 0.0;
}

}  // namespace sloshfem
