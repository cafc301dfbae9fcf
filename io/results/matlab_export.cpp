#include "io/results/matlab_export.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <vector>

#include "fem/number_format.hpp"

namespace sloshfem {
namespace {

using json = nlohmann::json;

// Reads back to the same double; MATLAB spells the non-finite values NaN and Inf.
std::string number(double x) {
  if (std::isnan(x)) return "NaN";
  if (std::isinf(x)) return x > 0 ? "Inf" : "-Inf";
  return round_trip_number(x);
}

std::string quoted(const std::string& text) {
  std::string s = "'";
  bool joined = false;
  for (const char c : text) {
    if (c == '\'') s += "''";
    else if (c == '\n' || c == '\r' || c == '\t') {
      s += "' char(" + std::to_string(int(c)) + ") '";
      joined = true;
    } else s += c;
  }
  s += "'";
  return joined ? "[" + s + "]" : s;
}

// A valid MATLAB identifier (letters, digits, underscores; a letter first; at most 63 characters).
std::string identifier(const std::string& key) {
  std::string s;
  for (const char c : key) s += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  if (s.empty() || !std::isalpha(static_cast<unsigned char>(s[0]))) s = "x" + s;
  return s.substr(0, 63);
}

bool numeric_list(const json& v) {
  if (!v.is_array()) return false;
  for (const json& e : v)
    if (!e.is_number() && !e.is_null()) return false;
  return true;
}

std::string scalar(const json& v) { return v.is_null() ? "NaN" : number(v.get<double>()); }

std::string row_vector(const json& v, const std::string& separator = ", ") {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? separator : "") + scalar(v[i]);
  return s + "]";
}

std::string matrix(const Eigen::MatrixXd& m) {
  if (m.size() == 0) return "zeros(" + std::to_string(m.rows()) + ", " + std::to_string(m.cols()) + ")";
  std::string s = "[";
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    s += i ? ";\n  " : "";
    for (Eigen::Index j = 0; j < m.cols(); ++j) s += (j ? " " : "") + number(m(i, j));
  }
  return s + "]";
}

std::string cell_row(const std::vector<std::string>& names) {
  std::string s = "{";
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + quoted(names[i]);
  return s + "}";
}

// Lines "name = value;" with a heading comment.
void assign(std::string& out, const std::string& name, const std::string& value, const std::string& comment = "") {
  if (!comment.empty()) out += "% " + comment + "\n";
  out += name + " = " + value + ";\n";
}

// Per-mode vectors of the `modes` block (only keys whose values are numbers in every mode).
json mode_columns(const json& modes) {
  json columns = json::object();
  if (!modes.is_array() || modes.empty() || !modes[0].is_object()) return columns;
  for (auto it = modes[0].begin(); it != modes[0].end(); ++it) {
    if (!it.value().is_number()) continue;
    json column = json::array();
    for (const json& m : modes) {
      if (!m.is_object() || !m.contains(it.key()) || !m[it.key()].is_number()) {
        column = nullptr;
        break;
      }
      column.push_back(m[it.key()]);
    }
    if (!column.is_null()) columns[it.key()] = column;
  }
  return columns;
}

}  // namespace

std::string matlab_value(const json& v) {
  if (v.is_null()) return "NaN";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number()) return number(v.get<double>());
  if (v.is_string()) return quoted(v.get<std::string>());
  if (v.is_array()) {
    if (v.empty()) return "[]";
    if (numeric_list(v)) return row_vector(v);
    bool rows = v[0].is_array() && !v[0].empty();
    for (const json& e : v) rows = rows && numeric_list(e) && e.size() == v[0].size();
    if (rows) {
      std::string m = "[";
      for (std::size_t i = 0; i < v.size(); ++i) {
        const std::string r = row_vector(v[i], " ");
        m += (i ? "; " : "") + r.substr(1, r.size() - 2);
      }
      return m + "]";
    }
    std::string s = "{";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + matlab_value(v[i]);
    return s + "}";
  }
  if (v.empty()) return "struct()";
  // struct('k', {value}, ...): the braces keep a cell value from making a struct array.
  std::string s = "struct( ...\n";
  std::size_t i = 0;
  for (auto it = v.begin(); it != v.end(); ++it, ++i)
    s += "  '" + identifier(it.key()) + "', {" + matlab_value(it.value()) + "}" + (i + 1 < v.size() ? ", ...\n" : ")");
  return s;
}

namespace {

// A matrix of results.json (a list of rows) as Eigen, to print it like the solver's matrices.
Eigen::MatrixXd matrix_of_rows(const json& rows) {
  Eigen::MatrixXd m(Eigen::Index(rows.size()), Eigen::Index(rows.empty() ? 0 : rows[0].size()));
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) m(i, j) = rows.at(std::size_t(i)).at(std::size_t(j)).get<double>();
  return m;
}

// A, B, C, D with their names and units, K_s, the reference point and `sys`. With `damped` (a
// state_space_damped block of results.json) A, B, C, D are the damped model's and the undamped A
// and C follow as A_undamped, C_undamped (B and D do not depend on the damping).
void state_space_section(std::string& out, const StateSpaceModel& ss, const json* damped) {
  if (damped) {
    out += "% DAMPED model: the damping is an ESTIMATE (2 zeta_n omega_n per modal coordinate, see\n"
           "% damping_ratio and docs/damping.md of sloshfem); A_undamped, C_undamped: the inviscid model.\n";
    assign(out, "A", matrix(matrix_of_rows(damped->at("A"))), "State matrix (" + std::to_string(ss.A.rows()) + " x " +
                                                         std::to_string(ss.A.cols()) + "), with the damping estimate");
    assign(out, "B", matrix(matrix_of_rows(damped->at("B"))));
    assign(out, "C", matrix(matrix_of_rows(damped->at("C"))));
    assign(out, "D", matrix(matrix_of_rows(damped->at("D"))));
    assign(out, "damping_ratio", matlab_value(damped->at("damping_ratio")), "zeta_n per modal coordinate (ESTIMATE)");
    assign(out, "A_undamped", matrix(ss.A), "The inviscid model (B and D are the same)");
    assign(out, "C_undamped", matrix(ss.C));
  } else {
    out += "% Undamped model (no liquid viscosity given: no damping estimate).\n";
    assign(out, "A", matrix(ss.A), "State matrix (" + std::to_string(ss.A.rows()) + " x " + std::to_string(ss.A.cols()) + ")");
    assign(out, "B", matrix(ss.B));
    assign(out, "C", matrix(ss.C));
    assign(out, "D", matrix(ss.D));
  }
  assign(out, "state_names", cell_row(ss.state_names));
  assign(out, "state_units", cell_row(ss.state_units));
  assign(out, "input_names", cell_row(ss.input_names));
  assign(out, "input_units", cell_row(ss.input_units));
  assign(out, "output_names", cell_row(ss.output_names));
  assign(out, "output_units", cell_row(ss.output_units));
  assign(out, "K_s", matrix(ss.static_stiffness), "Hydrostatic stiffness [N/m, N, N m/rad blocks], to add times (xi; theta)");
  assign(out, "reference_point", matrix(ss.reference_point.transpose()), "Force point, moment centre (body frame) [m]");
  out += "% A toolbox ss object with the names when one is available (MATLAB Control System Toolbox,\n"
         "% Octave control package once loaded); [] otherwise.\n"
         "sys = [];\n"
         "if exist('ss') == 2 || exist('ss') == 3 || exist('ss') == 5\n"
         "  try\n"
         "    sys = ss(A, B, C, D, 'StateName', state_names, 'InputName', input_names, 'OutputName', output_names);\n"
         "  catch\n"
         "    sys = [];\n"
         "  end\n"
         "end\n";
}

const json* damped_block(const json& parent) {
  return parent.contains("state_space_damped") ? &parent.at("state_space_damped") : nullptr;
}

constexpr const char* kStateSpaceHeader =
    "% Load with run('sloshfem_model.m') (MATLAB or GNU Octave; no toolbox needed).\n"
    "% State space x' = A x + B u, y = C x + D u: u the prescribed tank acceleration (xi'', theta'')\n"
    "% [m/s^2, rad/s^2] in body axes, y the inertial load the tank applies to the liquid: force at\n"
    "% reference_point [N], moment about it [N m]. Total load = y + K_s * (xi; theta); the liquid's\n"
    "% load on the tank is its opposite. States: free-surface modal amplitudes measured from the level\n"
    "% plane and their rates. Conventions: docs/conventions.md of sloshfem.\n";

// Lookup tables: `variable`.<column> (one column vector per table column) and `variable`_units;
// `nested` makes a column "a.b" the field variable.a.b.
std::string lookup_tables(const SweepTable& table, const std::string& variable, bool nested) {
  std::string out = variable + " = struct();\n" + variable + "_units = struct();\n";
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    std::string column = "[";
    for (std::size_t r = 0; r < table.rows.size(); ++r)
      column += (r ? "; " : "") + (c < table.rows[r].size() ? number(table.rows[r][c]) : std::string("NaN"));
    std::string name;
    const std::string& full = table.columns[c];
    for (std::size_t begin = 0; begin <= full.size();) {
      const std::size_t dot = nested ? full.find('.', begin) : std::string::npos;
      const std::size_t end = dot == std::string::npos ? full.size() : dot;
      name += (name.empty() ? "" : ".") + identifier(full.substr(begin, end - begin));
      begin = end + 1;
    }
    out += variable + "." + name + " = " + column + "];\n";
    out += variable + "_units." + name + " = " + quoted(c < table.units.size() ? table.units[c] : "") + ";\n";
  }
  assign(out, variable + "_columns", cell_row(table.columns), "Column names as in the CSV table");
  return out;
}

}  // namespace

std::string matlab_model_script(const StateSpaceModel& ss, const json& results) {
  std::string out = "% sloshfem_model.m - liquid sloshing model written by sloshfem analyze.\n";
  out += kStateSpaceHeader;
  state_space_section(out, ss, damped_block(results));
  json model = json::object();
  if (results.contains("modes")) model["modes"] = mode_columns(results["modes"]);
  if (results.contains("liquid") && results["liquid"].is_object())
    for (const char* key : {"mass", "density", "cg"})
      if (results["liquid"].contains(key)) model["liquid"][key] = results["liquid"][key];
  if (results.contains("equivalent_model")) model["equivalent_model"] = results["equivalent_model"];
  assign(out, "sloshfem", matlab_value(model),
         "Sloshing modes (one vector per quantity) and the equivalent mechanical models (spring_mass, "
         "pendulum;\n% heights above the liquid cg along up, positions in the body frame; dampers: ESTIMATES)");
  return out;
}

std::string matlab_vehicle_script(const StateSpaceModel& ss, const json& results) {
  std::string out = "% sloshfem_model.m - vehicle sloshing model written by sloshfem vehicle.\n";
  out += kStateSpaceHeader;
  out += "% Vehicle: the states are the sloshing coordinates of all tanks, tank after tank\n"
         "% (sloshfem.tanks{i}.modal_dofs); the reference point is the body cg.\n";
  const json& vehicle = results.at("vehicle");
  state_space_section(out, ss, damped_block(vehicle));
  json model = json::object();
  for (const char* key : {"name", "body", "acceleration"})
    if (results.contains(key)) model[key] = results[key];
  json tanks = json::array();
  for (const json& t : results.at("tanks")) {
    json tank = json::object();
    for (const char* key : {"name", "placement", "fill", "density", "liquid_mass", "liquid_cg", "modal_dofs",
                            "equivalent_model"})
      if (t.contains(key)) tank[key] = t[key];
    if (t.contains("modes")) tank["modes"] = mode_columns(t["modes"]);
    tanks.push_back(tank);
  }
  model["tanks"] = tanks;
  for (const char* key : {"liquid_mass", "liquid_cg"})
    if (vehicle.contains(key)) model["vehicle"][key] = vehicle[key];
  if (vehicle.contains("coupled_modes")) model["vehicle"]["coupled_modes"] = mode_columns(vehicle["coupled_modes"]);
  assign(out, "sloshfem", matlab_value(model),
         "Body, tanks (placement; modes; equivalent models in the BODY frame, dampers: ESTIMATES) and the\n"
         "% vehicle's coupled modes");
  return out;
}

std::string matlab_sweep_script(const SweepTable& table, const TankProblem& base, const SweepOptions& options) {
  std::string out =
      "% sloshfem_model.m - parameter tables versus fill level written by sloshfem sweep.\n"
      "% Load with run('sloshfem_model.m'); look a parameter up with interp1, e.g.\n"
      "%   interp1(sweep." + identifier(table.columns.empty() ? "fill" : table.columns[0]) +
      ", sweep.slosh_mass1, x)\n"
      "% NaN: not defined at that level (no free surface, or no such oscillator). SI units (sweep_units).\n"
      "% *_zeta_estimate, *_c_estimate: damping ESTIMATES (docs/damping.md). Conventions: docs/conventions.md.\n";
  out += lookup_tables(table, "sweep", false);
  assign(out, "sweep_tank", quoted(base.source_file));
  assign(out, "sweep_by", quoted(options.by_fraction ? "fraction" : "height"));
  return out;
}

std::string matlab_schedule_script(const SweepTable& table, const std::string& vehicle_file) {
  std::string out =
      "% sloshfem_model.m - parameter tables along a burn schedule written by sloshfem vehicle --schedule.\n"
      "% Load with run('sloshfem_model.m'); look a parameter up at time t with interp1, e.g.\n"
      "%   interp1(schedule.time, schedule.<tank>.lateral_mode1_frequency, t)\n"
      "% Per tank schedule.<tank>.* (modes matched by shape), schedule.vehicle.*: the vehicle's values.\n"
      "% NaN: not defined at that point. SI units (schedule_units). *_zeta_estimate, *_c_estimate: damping\n"
      "% ESTIMATES (docs/damping.md). Conventions: docs/conventions.md of sloshfem.\n";
  out += lookup_tables(table, "schedule", true);
  assign(out, "schedule_vehicle_file", quoted(vehicle_file));
  return out;
}

}  // namespace sloshfem
