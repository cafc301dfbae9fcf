// libFuzzer target: the STL/OFF reader (format detection, parsing, welding, topology and
// self-intersection checks) on arbitrary bytes. Accepted surfaces must be index-consistent.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fem/errors.hpp"
#include "io/formats/surface_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  try {
    sloshfem::parse_surface("fuzz.stl", bytes, V, F);
    if (F.rows() < 4 || !V.allFinite() || F.minCoeff() < 0 || F.maxCoeff() >= V.rows()) std::abort();
  } catch (const sloshfem::InputError& e) {
    if (std::string(e.what()).empty()) std::abort();
  }
  return 0;
}
