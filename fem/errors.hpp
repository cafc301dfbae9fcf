// The error types of every layer, all in this header (CONTRIBUTING.md, "Error types"; exit codes
// in README.md):
// - InputError: bad user input, a one-line message naming the file, the field and what was
//   expected. Thrown by io only, which owns the file formats and their field names; exit code 2.
// - DataError: data handed to fem, modal or coupling that they cannot use as it is (a dimension
//   that gives no solid, an internal that sticks out of the tank, an excitation that cannot be
//   evaluated), said without file names or keys, which those layers do not know. io catches it
//   where it knows the file and the key and rethrows an InputError naming them; one that reaches
//   the command line is still bad input, exit code 2. GeometryError and InternalError say which
//   field or internal.
// - NumericalError: an algorithm failed on valid input (no convergence, incompatible Neumann
//   data, a singular matrix); exit code 3.
// - Cancelled: a computation on another thread stopped at a check point because its owner gave it
//   up (fem/cancellation.hpp); caught by that owner, never seen by a user.
// - std::invalid_argument (std::logic_error for a call in the wrong state): a broken
//   precondition of a function below io, i.e. a bug in its caller. Never InputError, so that a
//   bug is not reported as bad input; the CLI says "internal error" and exits with code 4.
#pragma once
#include <stdexcept>
#include <string>
#include <string_view>

namespace sloshfem {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct DataError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct NumericalError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Thrown at a check point once the flag is raised; caught by whoever started the computation.
struct Cancelled : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The tank-description value a GeometryError is about. fem does not know how the user wrote it
// (tank-file key, command-line option): io maps the field to its own name (io/geometry_input).
enum class GeometryField {
  origin,
  axis,
  radius,
  top_radius,
  length,
  semi_axes,
  size,
  bottom_dome,
  top_dome,
  major_radius,
  minor_semi_axes,
  profile,
  surface,
  gravity,
  fill_height,
  fill_fraction,
};

// Plain-words name of a field ("radius", "fill height"), used in what().
std::string_view field_description(GeometryField field);

// Bad shape or fill data found by fem: the field and the problem ("-1 (expected a finite value
// > 0)"); what() is "<field description>: <problem>".
struct GeometryError : DataError {
  GeometryError(GeometryField field, const std::string& problem);
  GeometryField field;
  std::string problem;
};

// Bad internal found by fem: which internal (index into TankProblem::internals) and the problem
// ("sticks out of the tank (expected ...)"), -1 for the internals together; what() is
// "internal <index>: <problem>".
struct InternalError : DataError {
  InternalError(int index, const std::string& problem);
  int index;
  std::string problem;
};

}  // namespace sloshfem
