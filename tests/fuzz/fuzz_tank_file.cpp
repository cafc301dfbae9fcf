// libFuzzer target: the tank-file parser on arbitrary text. Any outcome but a TankProblem or an
// InputError with a one-line message (an uncaught exception, a sanitizer report, a crash) is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fem/errors.hpp"
#include "io/formats/tank_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const sloshfem::TankProblem problem = sloshfem::parse_tank_text(SLOSHFEM_FUZZ_FIXTURES "/fuzz.yaml", text);
    if (!(problem.density > 0) || problem.modes < 1) std::abort();
  } catch (const sloshfem::InputError& e) {
    if (std::string(e.what()).empty()) std::abort();
  }
  return 0;
}
