// Command-line front end: `sloshfem <command> ...` (README.md, docs/file-formats.md). Returns the
// exit code: 0 success, 1 failed validation, 2 bad input (InputError), 3 numerical failure
// (NumericalError), 4 internal error (any other exception: a bug; fem/errors.hpp).
#pragma once

namespace sloshfem {

int run_cli(int argc, char** argv);

}  // namespace sloshfem
