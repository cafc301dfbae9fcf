#include "io/formats/geometry_input.hpp"

#include "fem/liquid_domain.hpp"
#include "io/formats/internals_file.hpp"

namespace sloshfem {

std::string tank_file_key(GeometryField field) {
  switch (field) {
    case GeometryField::origin:
      return "tank.origin";
    case GeometryField::axis:
      return "tank.axis";
    case GeometryField::radius:
      return "tank.radius";
    case GeometryField::top_radius:
      return "tank.top_radius";
    case GeometryField::length:
      return "tank.length";
    case GeometryField::semi_axes:
      return "tank.semi_axes";
    case GeometryField::size:
      return "tank.size";
    case GeometryField::bottom_dome:
      return "tank.domes.bottom";
    case GeometryField::top_dome:
      return "tank.domes.top";
    case GeometryField::major_radius:
      return "tank.major_radius";
    case GeometryField::minor_semi_axes:
      return "tank.minor_radius";
    case GeometryField::profile:
      return "tank.profile";
    case GeometryField::surface:
      return "tank.file";
    case GeometryField::gravity:
      return "gravity";
    case GeometryField::fill_height:
      return "fill.height";
    case GeometryField::fill_fraction:
      return "fill.fraction";
  }
  return "tank";
}

std::unique_ptr<TankGeometry> tank_geometry(const TankProblem& problem, bool meridian) {
  std::unique_ptr<TankGeometry> tank;
  try {
    tank = TankGeometry::create(problem.shape);
  } catch (const GeometryError& e) {
    std::string where = problem.source_file + ": " + tank_file_key(e.field);
    if (e.field == GeometryField::surface && !problem.shape.surface_file.empty())
      where += ": " + problem.shape.surface_file;
    throw InputError(where + ": " + e.problem);
  }
  std::optional<Eigen::Vector3d> up;
  if (meridian && problem.method != AnalysisMethod::three_d) up = -problem.gravity;
  try {
    return make_liquid_domain(std::move(tank), problem.shape, problem.internals, up);
  } catch (const InternalError& e) {
    throw InputError(problem.source_file + ": " + internal_key(e.index) + ": " + e.problem);
  }
}

SurfacePlane tank_free_surface(const TankProblem& problem, const TankGeometry& geometry) {
  try {
    const SurfacePlane plane = free_surface_plane(geometry, problem.gravity, problem.fill);
    check_liquid_connected(geometry, plane);
    return plane;
  } catch (const InternalError& e) {
    throw InputError(problem.source_file + ": " + internal_key(e.index) + ": " + e.problem);
  } catch (const GeometryError& e) {
    const bool fill = e.field == GeometryField::fill_height || e.field == GeometryField::fill_fraction;
    if (fill && !problem.fill_source.empty())
      throw InputError("command line: " + problem.fill_source + ": " + e.problem);
    throw InputError(problem.source_file + ": " + tank_file_key(e.field) + ": " + e.problem);
  }
}

}  // namespace sloshfem
