#include "io/app/cli.hpp"

int main(int argc, char** argv) { return sloshfem::run_cli(argc, argv); }
