// libFuzzer target: the revolution-profile reader and the simplification of long profiles on
// arbitrary text. Any outcome but points within the coordinate range or an InputError with a
// one-line message (an uncaught exception, a sanitizer report, a crash) is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fem/errors.hpp"
#include "io/formats/input_limits.hpp"
#include "io/formats/profile_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto points = sloshfem::parse_profile_text("fuzz.txt", text);
    if (points.empty()) std::abort();
    for (const auto& p : points)
      if (!(std::abs(p.x()) <= sloshfem::limits::kCoordinate.high) || !(std::abs(p.y()) <= sloshfem::limits::kCoordinate.high))
        std::abort();
    const auto kept = sloshfem::simplify_profile(points, 1e-3);
    if (kept.size() > points.size() || (points.size() >= 2 && kept.size() < 2)) std::abort();
  } catch (const sloshfem::InputError& e) {
    const std::string message = e.what();
    if (message.empty() || message.find('\n') != std::string::npos) std::abort();
  }
  return 0;
}
