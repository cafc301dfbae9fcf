// GeometryError: bad shape or fill data, named by field so that io can use its own key names.
#include <string>
#include <string_view>

#include "fem/errors.hpp"

namespace sloshfem {

std::string_view field_description(GeometryField field) {
  switch (field) {
    case GeometryField::origin:
      return "tank origin";
    case GeometryField::axis:
      return "tank axis";
    case GeometryField::radius:
      return "radius";
    case GeometryField::top_radius:
      return "top radius";
    case GeometryField::length:
      return "length";
    case GeometryField::semi_axes:
      return "semi-axes";
    case GeometryField::size:
      return "box size";
    case GeometryField::bottom_dome:
      return "bottom dome";
    case GeometryField::top_dome:
      return "top dome";
    case GeometryField::major_radius:
      return "major radius";
    case GeometryField::minor_semi_axes:
      return "section semi-axes";
    case GeometryField::profile:
      return "meridian profile";
    case GeometryField::surface:
      return "tank surface";
    case GeometryField::gravity:
      return "gravity";
    case GeometryField::fill_height:
      return "fill height";
    case GeometryField::fill_fraction:
      return "fill fraction";
  }
  return "tank";
}

GeometryError::GeometryError(GeometryField field_, const std::string& problem_)
    : DataError(std::string(field_description(field_)) + ": " + problem_), field(field_), problem(problem_) {}

}  // namespace sloshfem
