#include "io/cli.hpp"

int main(int argc, char** argv) { return sloshfem::run_cli(argc, argv); }
