// Burn-schedule tables (docs/vehicle.md): per tank the sweep columns (io/app/sweep.hpp) with the modes
// matched by shape along the schedule, then the vehicle's values, one row per schedule point.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "fem/errors.hpp"
#include "io/results/matlab_export.hpp"
#include "io/results/output_files.hpp"
#include "io/report/pages.hpp"
#include "io/app/sweep.hpp"
#include "io/app/vehicle.hpp"
#include "io/results/results_json.hpp"

namespace sloshfem {
namespace {

double number_or_nan(const nlohmann::json& j) {
  return j.is_number() ? j.get<double>() : std::numeric_limits<double>::quiet_NaN();
}

struct ScheduleTable {
  SweepTable table;                                  // columns: time, <tank>.<sweep column>..., vehicle.*
  std::vector<std::vector<std::string>> mode_shapes;  // per tank, the shapes of its lateral_mode columns
};

ScheduleTable tabulate_schedule(const std::vector<nlohmann::json>& points, const nlohmann::json& context) {
  const nlohmann::json& tanks = context.at("tanks");
  ScheduleTable s;
  s.table.columns = {"time", "acceleration_x", "acceleration_y", "acceleration_z", "acceleration_magnitude"};
  s.table.units = {"s", "m/s^2", "m/s^2", "m/s^2", "m/s^2"};
  s.table.rows.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    auto& row = s.table.rows[i];
    row.push_back(points[i].at("time").get<double>());
    double squared = 0.0;
    for (std::size_t a = 0; a < 3; ++a) {
      const double value = points[i].at("acceleration").at(a).get<double>();
      row.push_back(value);
      squared += value * value;
    }
    row.push_back(std::sqrt(squared));
  }
  for (std::size_t t = 0; t < tanks.size(); ++t) {
    const std::string name = tanks[t].at("name").get<std::string>();
    std::vector<SweepLevel> levels;
    SweepOptions options;
    options.by_fraction = tanks[t].at("by_fraction").get<bool>();
    for (std::size_t i = 0; i < points.size(); ++i) {
      levels.push_back(sweep_level_from_json(points[i].at("tanks").at(t), "schedule point " + std::to_string(i)));
      options.fills.push_back(levels.back().head.at(0));
    }
    TankProblem base;
    base.source_file = context.at("vehicle_file").get<std::string>();
    const SweepTable table = tabulate_sweep(levels, base, options);
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      s.table.columns.push_back(name + "." + table.columns[c]);
      s.table.units.push_back(table.units[c]);
    }
    for (std::size_t i = 0; i < points.size(); ++i)
      s.table.rows[i].insert(s.table.rows[i].end(), table.rows[i].begin(), table.rows[i].end());
    s.mode_shapes.push_back(table.mode_shapes);
  }
  auto add = [&](const std::string& name, const std::string& unit) {
    s.table.columns.push_back("vehicle." + name);
    s.table.units.push_back(unit);
  };
  add("liquid_mass", "kg");
  for (const char* axis : {"x", "y", "z"}) add(std::string("liquid_cg_") + axis, "m");
  // The rigid body (constant along the schedule) and body + frozen liquids: what a GNC table needs
  // beside the slosh parameters.
  const nlohmann::json& body = context.at("body");
  add("body_mass", "kg");
  for (const char* axis : {"x", "y", "z"}) add(std::string("body_cg_") + axis, "m");
  for (const char* axis : {"xx", "yy", "zz"}) add(std::string("body_inertia_") + axis, "kg m^2");
  add("total_mass", "kg");
  for (const char* axis : {"x", "y", "z"}) add(std::string("total_cg_") + axis, "m");
  const std::size_t frequencies = points.empty() ? 0 : points[0].at("vehicle").at("coupled_frequencies").size();
  for (std::size_t k = 1; k <= frequencies; ++k) add("coupled_frequency" + std::to_string(k), "Hz");
  for (std::size_t i = 0; i < points.size(); ++i) {
    const nlohmann::json& v = points[i].at("vehicle");
    auto& row = s.table.rows[i];
    const double liquid = v.at("liquid_mass").get<double>(), solid = body.at("mass").get<double>();
    row.push_back(liquid);
    for (std::size_t a = 0; a < 3; ++a) row.push_back(v.at("liquid_cg").at(a).get<double>());
    row.push_back(solid);
    for (std::size_t a = 0; a < 3; ++a) row.push_back(body.at("cg").at(a).get<double>());
    for (std::size_t a = 0; a < 3; ++a) row.push_back(body.at("inertia").at(a).at(a).get<double>());
    row.push_back(solid + liquid);
    for (std::size_t a = 0; a < 3; ++a)
      row.push_back((solid * body.at("cg").at(a).get<double>() + liquid * v.at("liquid_cg").at(a).get<double>()) /
                    (solid + liquid));
    for (const auto& f : v.at("coupled_frequencies")) row.push_back(number_or_nan(f));
  }
  return s;
}

nlohmann::json schedule_json(const ScheduleTable& s, const nlohmann::json& context) {
  nlohmann::json columns = nlohmann::json::object();
  for (std::size_t c = 0; c < s.table.columns.size(); ++c) {
    nlohmann::json values = nlohmann::json::array();
    for (const auto& row : s.table.rows) values.push_back(std::isfinite(row[c]) ? nlohmann::json(row[c]) : nlohmann::json());
    columns[s.table.columns[c]] = {{"unit", s.table.units[c]}, {"values", values}};
  }
  nlohmann::json tanks = nlohmann::json::array();
  for (std::size_t t = 0; t < s.mode_shapes.size(); ++t) {
    nlohmann::json shapes = nlohmann::json::object();
    for (std::size_t k = 0; k < s.mode_shapes[t].size(); ++k)
      shapes["lateral_mode" + std::to_string(k + 1)] = s.mode_shapes[t][k];
    tanks.push_back({{"name", context.at("tanks").at(t).at("name")}, {"mode_shapes", shapes}});
  }
  return {{"schema", "sloshfem.schedule/1"},
          {"vehicle_file", context.at("vehicle_file")},
          {"name", context.at("name")},
          {"mode_matching", "per tank, the equivalent-model oscillators are matched by shape along the schedule, as in "
                            "`sloshfem sweep`; heights are above the tank's lowest wetted point along its up; the "
                            "vehicle's coupled frequencies are listed by rank"},
          {"tanks", tanks},
          {"columns", columns}};
}

}  // namespace

void write_schedule_outputs(OutputDirectory& out, const std::vector<nlohmann::json>& points,
                            const nlohmann::json& context) {
  const std::string& directory = out.directory();
  ScheduleTable s;
  try {
    s = tabulate_schedule(points, context);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(directory + ": schedule levels: " + e.what() + " (expected the level files of a schedule run)");
  }
  out.write("schedule.csv", sweep_csv(s.table));
  out.write("schedule.json", json_text(schedule_json(s, context)));
  out.write("sloshfem_model.m", matlab_schedule_script(s.table, context.at("vehicle_file").get<std::string>()));
  out.write("schedule_report.html",
            schedule_report_html("Burn schedule: " + context.at("name").get<std::string>(), s.table.columns,
                                 s.table.units, s.table.rows));
}

}  // namespace sloshfem
