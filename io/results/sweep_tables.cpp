#include "io/results/sweep_tables.hpp"

#include <cmath>
#include <sstream>

#include "fem/number_format.hpp"

namespace sloshfem {

std::string csv_number(double x) {
  if (!std::isfinite(x)) return "";
  return format_number(x, 10);
}

std::string sweep_csv(const SweepTable& table) {
  std::ostringstream out;
  for (std::size_t c = 0; c < table.columns.size(); ++c)
    out << (c ? "," : "") << table.columns[c] << " [" << table.units[c] << "]";
  out << "\n";
  for (const auto& row : table.rows) {
    for (std::size_t c = 0; c < row.size(); ++c) out << (c ? "," : "") << csv_number(row[c]);
    out << "\n";
  }
  return out.str();
}

nlohmann::json sweep_json(const SweepTable& table, const TankProblem& base, const SweepOptions& options) {
  nlohmann::json shapes = nlohmann::json::object();
  for (std::size_t k = 0; k < table.mode_shapes.size(); ++k)
    shapes["lateral_mode" + std::to_string(k + 1)] = table.mode_shapes[k];
  nlohmann::json columns = nlohmann::json::object();
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    nlohmann::json values = nlohmann::json::array();
    for (const auto& row : table.rows) values.push_back(std::isfinite(row[c]) ? nlohmann::json(row[c]) : nlohmann::json());
    columns[table.columns[c]] = {{"unit", table.units[c]}, {"values", values}};
  }
  nlohmann::json skipped = nlohmann::json::array();
  for (const auto& [fill, why] : table.skipped) skipped.push_back({{"fill", fill}, {"reason", why}});
  return {{"schema", "sloshfem.sweep/1"},
          {"tank", base.source_file},
          {"by", options.by_fraction ? "fraction" : "height"},
          {"gravity", base.gravity.norm()},
          {"g_scaling", "frequencies scale as sqrt(g); masses, heights and pendulum lengths do not"},
          {"mode_matching", "columns follow the equivalent-model oscillators (lateral modes, non-zero slosh mass, "
                            "degenerate pairs merged) matched by shape across fill levels: azimuthal number and "
                            "nodal circles in a tank of revolution, otherwise direction of motion and rank among "
                            "the oscillators of that direction; columns are the first shapes of the lowest level"},
          {"mode_shapes", shapes},
          {"skipped_levels", skipped},
          {"columns", columns}};
}

}  // namespace sloshfem
