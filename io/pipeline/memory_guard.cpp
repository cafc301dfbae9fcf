#include "io/pipeline/memory_guard.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "fem/errors.hpp"
#include "io/pipeline/machine_resources.hpp"

namespace sloshfem {
std::uint64_t available_memory_bytes() { return detect_resources().memory_bytes; }

std::uint64_t parse_memory_size(const std::string& option, const std::string& text) {
  std::size_t used = 0;
  double value = -1;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  double scale = 1.0;
  if (used > 0 && used + 1 == text.size()) {
    switch (text.back()) {
      case 'k': case 'K': scale = 1024.0; break;
      case 'm': case 'M': scale = 1024.0 * 1024; break;
      case 'g': case 'G': scale = 1024.0 * 1024 * 1024; break;
      case 't': case 'T': scale = 1024.0 * 1024 * 1024 * 1024; break;
      default: used = 0;
    }
    if (used > 0) ++used;
  }
  if (used == 0 || used != text.size() || !std::isfinite(value) || !(value > 0) || value * scale > 1e18)
    throw InputError("command line: " + option + ": '" + text + "' is not a memory size (expected e.g. 4G, 512M)");
  return std::uint64_t(value * scale);
}

double predicted_peak_bytes(double tetrahedra, double dofs, double surface_dofs, int modes) {
  // CGAL needs about 1.6 kB per tetrahedron while meshing. The solve: the CHOLMOD factor of the
  // graded P2 stiffness, 300 bytes times dofs^(5/4), plus the dense mode blocks and the mesh. Fitted
  // to the peaks (wait4) of 13 runs with the error estimate's coarse solve beside them (cylinders,
  // box, sphere, capsule, horizontal and STL cylinders; 41k to 382k dofs): prediction / peak 1.00
  // to 1.18, never below (docs/performance.md). The exponent is below the 4/3 of uniform 3-D
  // meshes because graded meshes are layer-like near the free surface.
  constexpr double kMeshingBytesPerTetrahedron = 1600.0, kFactorBytes = 300.0, kFactorExponent = 1.25;
  const double meshing = kMeshingBytesPerTetrahedron * tetrahedra;
  // The block Krylov basis on Gamma0 held about 7 (modes + 4) + 70 vectors for 4 to 40 modes.
  const double dense = 8.0 * (dofs * (3.0 * (modes + 4) + 12) + surface_dofs * (8.0 * (modes + 4) + 100));
  const double solve = kFactorBytes * std::pow(std::max(dofs, 1.0), kFactorExponent) + dense + 400.0 * tetrahedra;
  return std::max(meshing, solve);
}

std::string format_bytes(double bytes) {
  char text[32];
  if (bytes >= 1e9)
    std::snprintf(text, sizeof text, "%.3g GB", bytes / 1e9);
  else
    std::snprintf(text, sizeof text, "%.3g MB", bytes / 1e6);
  return text;
}

}  // namespace sloshfem
