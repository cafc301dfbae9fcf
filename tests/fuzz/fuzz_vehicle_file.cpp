// libFuzzer target: the vehicle-file parser (tanks, placements, schedules) on arbitrary text. Any
// outcome but a VehicleSpec or an InputError with a one-line message is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fem/errors.hpp"
#include "io/formats/input_limits.hpp"
#include "io/formats/vehicle_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const sloshfem::VehicleSpec spec = sloshfem::parse_vehicle_text(SLOSHFEM_FUZZ_FIXTURES "/fuzz_vehicle.yaml", text);
    if (spec.tanks.empty() || spec.schedule.size() > sloshfem::limits::kMaxLevels) std::abort();
    for (const auto& point : spec.schedule)
      if (point.fills.size() != spec.tanks.size()) std::abort();
  } catch (const sloshfem::InputError& e) {
    if (std::string(e.what()).empty()) std::abort();
  }
  return 0;
}
