// Error types shared by every layer. InputError carries a one-line, user-facing
// message (file, field, what was expected) and maps to exit code 2 in main;
// NumericalError is a failure of an algorithm on valid input (exit code 3).
#pragma once
#include <stdexcept>
#include <string>

namespace sloshfem {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct NumericalError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace sloshfem
