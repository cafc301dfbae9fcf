// Named liquids and propellants for `liquid.name` in the tank file: kinematic viscosity and
// surface tension at a stated state, each with its source (table and sources in docs/damping.md).
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace sloshfem {

struct LiquidProperties {
  std::string name;
  double kinematic_viscosity = 0.0;  // nu [m^2/s]
  double surface_tension = 0.0;      // sigma [N/m]
  std::string state;                 // temperature and pressure of the values
  std::string source;
};

// The entry called `name` (lower case, as listed in docs/damping.md), or empty.
std::optional<LiquidProperties> find_liquid(const std::string& name);
// Every entry, in table order.
const std::vector<LiquidProperties>& liquid_table();

}  // namespace sloshfem
