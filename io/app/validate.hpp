// `sloshfem validate`: the built-in analytic benchmark table (docs/validation.md).
#pragma once
#include <ostream>
#include <string>
#include <vector>

namespace sloshfem {

struct ValidationRow {
  std::string case_name, quantity;
  double exact = 0.0, computed = 0.0, relative_error = 0.0, tolerance = 0.0;
  double estimate = -1.0;  // eigenvalue rows: the mode's relative_error_estimate; < 0: none
  bool passed() const { return relative_error <= tolerance; }
};

// Runs the analytic cases (upright cylinder at h/R = 0.5, 1, 2, a rectangular box, cylinder
// slosh masses). quick: coarser meshes and correspondingly looser tolerances (< 1 minute).
std::vector<ValidationRow> run_validation(bool quick, bool show_progress);

// Table case / quantity / exact / computed / relative error / error estimate and its ratio to the
// error (eigenvalue rows) / tolerance / status.
void print_validation_table(const std::vector<ValidationRow>& rows, std::ostream& out);

}  // namespace sloshfem
