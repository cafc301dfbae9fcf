#include "io/formats/liquid_table.hpp"

namespace sloshfem {

const std::vector<LiquidProperties>& liquid_table() {
  static const std::vector<LiquidProperties> table = {
      {"water", 1.00e-6, 0.0728, "20 C, 1 atm", "NIST Chemistry WebBook (IAPWS-95); CRC Handbook"},
      {"ethanol", 1.52e-6, 0.0223, "20 C, 1 atm", "CRC Handbook of Chemistry and Physics"},
      {"lox", 1.72e-7, 0.0132, "90 K, 1 atm", "NIST Chemistry WebBook (oxygen)"},
      {"lh2", 1.96e-7, 0.0019, "20.3 K, 1 atm", "NIST Chemistry WebBook (para-hydrogen)"},
      {"lch4", 2.8e-7, 0.0134, "111.7 K, 1 atm", "NIST Chemistry WebBook (methane)"},
      {"rp1", 2.2e-6, 0.025, "20 C (typical kerosene)", "CPIA / USAF propellant handbooks"},
      {"mmh", 9.8e-7, 0.034, "20 C", "USAF Propellant Handbook: Hydrazine Fuels"},
      {"hydrazine", 9.6e-7, 0.066, "20 C", "USAF Propellant Handbook: Hydrazine Fuels"},
      {"nto", 2.9e-7, 0.027, "20 C", "USAF Propellant Handbook: Nitric Acid / Nitrogen Tetroxide"},
  };
  return table;
}

std::optional<LiquidProperties> find_liquid(const std::string& name) {
  for (const auto& l : liquid_table())
    if (l.name == name) return l;
  return std::nullopt;
}

}  // namespace sloshfem
