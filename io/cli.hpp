// Command-line front end: `sloshfem <command> ...` (DESIGN.md section 5). Returns the exit
// code: 0 success, 1 failed validation, 2 bad input, 3 numerical failure.
#pragma once

namespace sloshfem {

int run_cli(int argc, char** argv);

}  // namespace sloshfem
