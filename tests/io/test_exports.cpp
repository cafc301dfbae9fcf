// The GNC exports in their real clients (issue 15, points 4 and 5; issue 17 for the vehicle), on
// coarse analyses: DIR/sloshfem_model.m run in GNU Octave (octave-cli) and
// examples/python/load_model.py run with /usr/bin/python3 (numpy, scipy). Each client reports
// the poles of A and C (i omega I - A)^-1 B + D at 5 frequencies, for the DAMPED model (the
// tanks have a liquid viscosity, so the exports carry the damping estimate) and the undamped one:
//  - damped: the poles of results.json's state_space_damped (-zeta_n omega_n +- i omega_n
//    sqrt(1 - zeta_n^2)) to 1e-9, and the damped D(omega) samples of results.json
//    (dynamic_mass.damped_samples, the pole-residue form of coupling/damping.hpp) to 1e-8 of the
//    largest entry;
//  - undamped: poles +-i omega_n, the retained sloshing frequencies of results.json, and the
//    dynamic mass D(omega) at omega = 0 (low_frequency_mass) and of the dynamic_mass.csv table at
//    4 of its frequencies, to 1e-8 of the largest entry.
// Octave also reads the equivalent models and the names. `sweep` writes lookup tables that Octave
// reads back equal to sweep.csv, damping columns included (the schedule's: test_vehicle_cli). The
// CSV exports carry the damping estimates of results.json. A missing octave-cli, numpy or scipy
// fails the tests.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "io/results/matlab_export.hpp"
#include "tests/export_test_support.hpp"
#include "tests/report_test_support.hpp"
#include "tests/cli_harness.hpp"

namespace {

namespace fs = std::filesystem;
using namespace sloshfem::report_test;
using namespace sloshfem::export_test;
using nlohmann::json;

const std::string kPython = "/usr/bin/python3";
const std::string kExample = kSourceDir + "/examples/python/load_model.py";

// What a client printed: "<pole_tag> <re> <im>" and "<response_tag> <k> <row> <col> <re> <im>" lines.
struct ClientOutput {
  std::vector<std::complex<double>> poles;
  std::map<int, Eigen::MatrixXcd> response;  // k (1-based frequency index) -> 6 x 6
  std::map<std::string, double> values;      // "value <name> <value>" lines
};

ClientOutput parse_client_output(const std::string& text, const std::string& pole_tag = "pole",
                                 const std::string& response_tag = "H") {
  ClientOutput out;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream in(line);
    std::string tag;
    in >> tag;
    if (tag == pole_tag) {
      double re = 0, im = 0;
      if (in >> re >> im) out.poles.emplace_back(re, im);
    } else if (tag == response_tag) {
      int k = 0, i = 0, j = 0;
      double re = 0, im = 0;
      if (!(in >> k >> i >> j >> re >> im) || i < 1 || i > 6 || j < 1 || j > 6) continue;
      auto& H = out.response[k];
      if (H.size() == 0) H = Eigen::MatrixXcd::Constant(6, 6, std::complex<double>(NAN, NAN));
      H(i - 1, j - 1) = {re, im};
    } else if (tag == "value") {
      std::string name;
      double v = 0;
      if (in >> name >> v) out.values[name] = v;
    }
  }
  return out;
}

Eigen::MatrixXd matrix_of(const json& rows) {
  Eigen::MatrixXd m(Eigen::Index(rows.size()), Eigen::Index(rows.empty() ? 0 : rows[0].size()));
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) m(i, j) = rows[std::size_t(i)][std::size_t(j)].get<double>();
  return m;
}

// Frequencies [rad/s] and row-major D of dynamic_mass.csv.
std::vector<std::pair<double, Eigen::MatrixXd>> read_dynamic_mass_csv(const std::string& path) {
  std::vector<std::pair<double, Eigen::MatrixXd>> rows;
  std::istringstream lines(read_file(path));
  std::string line;
  std::getline(lines, line);  // header
  while (std::getline(lines, line)) {
    std::vector<double> v;
    std::istringstream in(line);
    for (std::string cell; std::getline(in, cell, ',');) v.push_back(std::stod(cell));
    if (v.size() != 38) continue;
    Eigen::MatrixXd D(6, 6);
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) D(i, j) = v[std::size_t(2 + 6 * i + j)];
    rows.emplace_back(v[0], D);
  }
  return rows;
}

// The reference of the checks: frequencies, D(omega) there and the poles, from a run's outputs.
struct Reference {
  std::vector<double> omegas;                // the 5 frequencies [rad/s]
  std::vector<Eigen::MatrixXcd> D;           // D(omega) there
  std::vector<std::complex<double>> poles;   // of the state-space model
};

// Undamped: D(0) and 4 rows of dynamic_mass.csv; poles +-i omega_n.
Reference undamped_reference(const json& dm, const std::string& out) {
  Reference ref;
  ref.omegas.push_back(0.0);
  ref.D.push_back(matrix_of(dm.at("low_frequency_mass")).cast<std::complex<double>>());
  const auto table = read_dynamic_mass_csv(out + "/" + dm.at("csv").get<std::string>());
  EXPECT_GE(table.size(), 100u);
  for (const double at : {0.1, 0.35, 0.6, 0.9}) {
    const auto& [omega, D] = table[std::size_t(at * double(table.size() - 1))];
    ref.omegas.push_back(omega);
    ref.D.push_back(D.cast<std::complex<double>>());
  }
  for (const json& w : dm.at("pole_omega")) {
    ref.poles.emplace_back(0.0, w.get<double>());
    ref.poles.emplace_back(0.0, -w.get<double>());
  }
  return ref;
}

// Damped: the damped_samples of the dynamic_mass block and the poles of state_space_damped.
Reference damped_reference(const json& dm, const json& damped_state_space) {
  Reference ref;
  const json& samples = dm.at("damped_samples");
  EXPECT_TRUE(samples.at("estimate").get<bool>());
  for (std::size_t k = 0; k < samples.at("omega").size(); ++k) {
    ref.omegas.push_back(samples.at("omega").at(k).get<double>());
    Eigen::MatrixXcd D(6, 6);
    D.real() = matrix_of(samples.at("D_real").at(k));
    D.imag() = matrix_of(samples.at("D_imag").at(k));
    ref.D.push_back(D);
  }
  EXPECT_EQ(ref.omegas.size(), 5u);
  for (const json& p : damped_state_space.at("poles")) ref.poles.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
  return ref;
}

std::string omega_list(const Reference& ref, const std::string& separator) {
  std::ostringstream s;
  s.precision(17);
  for (std::size_t k = 0; k < ref.omegas.size(); ++k) s << (k ? separator : "") << ref.omegas[k];
  return s.str();
}

// The checks shared by both clients: each reference pole has its own client pole within 1e-9 of
// its modulus, none unstable; the responses to 1e-8 of the largest entry.
void expect_matches(const ClientOutput& client, const Reference& ref, const std::string& who) {
  SCOPED_TRACE(who);
  ASSERT_EQ(client.poles.size(), ref.poles.size());
  std::vector<bool> used(client.poles.size(), false);
  double worst = 0.0;
  for (const auto& p : ref.poles) {
    std::size_t best = client.poles.size();
    for (std::size_t i = 0; i < client.poles.size(); ++i)
      if (!used[i] && (best == client.poles.size() || std::abs(client.poles[i] - p) < std::abs(client.poles[best] - p)))
        best = i;
    ASSERT_LT(best, client.poles.size());
    used[best] = true;
    worst = std::max(worst, std::abs(client.poles[best] - p) / std::abs(p));
    EXPECT_LE(std::abs(client.poles[best] - p), 1e-9 * std::abs(p)) << "pole " << p << " vs " << client.poles[best];
    EXPECT_LE(client.poles[best].real(), 1e-9 * std::abs(p)) << "unstable pole " << client.poles[best];
  }
  std::printf("%s: %zu poles, max |p - p_ref| / |p_ref| = %.3g\n", who.c_str(), ref.poles.size(), worst);
  for (std::size_t k = 0; k < ref.omegas.size(); ++k) {
    const auto it = client.response.find(int(k + 1));
    ASSERT_NE(it, client.response.end()) << "no response at omega " << ref.omegas[k];
    const Eigen::MatrixXcd& H = it->second;
    const double scale = ref.D[k].cwiseAbs().maxCoeff();
    const double error = (H - ref.D[k]).cwiseAbs().maxCoeff() / scale;
    std::printf("%s: omega %.6g rad/s, max |H - D| / max |D| = %.3g\n", who.c_str(), ref.omegas[k], error);
    EXPECT_LE(error, 1e-8) << "omega " << ref.omegas[k];
  }
}

// Octave lines that print the poles of `a` and c (i w I - a)^-1 B + D at the frequencies of `ref`.
std::string octave_checks(const std::string& a, const std::string& c, const Reference& ref, const std::string& pole_tag,
                          const std::string& response_tag) {
  return "p = eig(" + a + ");\n"
         "for k = 1:numel(p), fprintf('" + pole_tag + " %.17g %.17g\\n', real(p(k)), imag(p(k))); end\n"
         "w = [" + omega_list(ref, " ") + "];\n"
         "for k = 1:numel(w)\n"
         "  H = " + c + " * ((1i * w(k) * eye(size(" + a + ", 1)) - " + a + ") \\ B) + D;\n"
         "  for i = 1:size(H, 1), for j = 1:size(H, 2)\n"
         "    fprintf('" + response_tag + " %d %d %d %.17g %.17g\\n', k, i, j, real(H(i, j)), imag(H(i, j)));\n"
         "  end, end\n"
         "end\n";
}

std::string analyze(const TempDir& tmp, const std::string& tank) {
  const std::string out = tmp.file(tank), log = tmp.file(tank + ".log");
  const int status = run(quote(binary()) + " analyze " + quote(kSourceDir + "/data/tanks/" + tank + ".yaml") +
                             " --size 0.25 --modes 6 --quiet --out " + quote(out),
                         log);
  EXPECT_EQ(status, 0) << read_file(log);
  return out;
}

// The Octave script: the damped model (A, C) and the undamped one (A_undamped, C_undamped).
std::string octave_model_script(const std::string& model, const Reference& damped, const Reference& undamped) {
  return "run(" + quote(model) + ");\n" + octave_checks("A", "C", damped, "pole", "H") +
         octave_checks("A_undamped", "C_undamped", undamped, "upole", "U") +
         "fprintf('value states %d\\nvalue inputs %d\\nvalue outputs %d\\n', numel(state_names), numel(input_names), "
         "numel(output_names));\n"
         "fprintf('value input1_is_xi_x_ddot %d\\n', strcmp(input_names{1}, 'xi_x_ddot'));\n"
         "fprintf('value damping_ratios %d\\n', numel(damping_ratio));\n";
}

// The client checks of one run: Octave on both models, then the Python example on both.
ClientOutput check_clients(const TempDir& tmp, const std::string& out, const json& block, const std::string& what,
                           const std::string& extra_octave) {
  const Reference undamped = undamped_reference(block.at("dynamic_mass"), out);
  const Reference damped = damped_reference(block.at("dynamic_mass"), block.at("state_space_damped"));
  int status = 0;
  const std::string octave_log =
      octave(tmp, octave_model_script(out + "/sloshfem_model.m", damped, undamped) + extra_octave, status);
  EXPECT_EQ(status, 0) << octave_log;
  expect_matches(parse_client_output(octave_log), damped, what + " damped, in Octave");
  expect_matches(parse_client_output(octave_log, "upole", "U"), undamped, what + " undamped, in Octave");
  const ClientOutput values = parse_client_output(octave_log);
  EXPECT_EQ(values.values.at("damping_ratios"), double(block.at("state_space_damped").at("damping_ratio").size()));
  for (const bool damping : {true, false}) {
    const Reference& ref = damping ? damped : undamped;
    const std::string python_log = tmp.file("python.log");
    EXPECT_EQ(run(kPython + " " + quote(kExample) + (damping ? "" : " --undamped") + " " + quote(out + "/results.json") +
                      " " + omega_list(ref, " "),
                  python_log),
              0)
        << read_file(python_log);
    expect_matches(parse_client_output(read_file(python_log)), ref,
                   what + (damping ? " damped" : " undamped") + ", in Python");
  }
  return values;
}

void require_clients() {
  ASSERT_FALSE(binary().empty()) << "SLOSHFEM_BIN is not set (ctest sets it)";
  ASSERT_TRUE(fs::exists(kOctave)) << kOctave << " is missing: tools/bootstrap.sh installs Debian's octave";
  ASSERT_EQ(run(kPython + " -c 'import numpy, scipy.signal'", "/dev/null"), 0)
      << kPython << " lacks numpy or scipy: tools/bootstrap.sh installs python3-numpy and python3-scipy";
}

double relative(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

class ExportedModel : public ::testing::TestWithParam<std::string> {};

TEST_P(ExportedModel, OctaveAndPythonReproduceResults) {
  require_clients();
  TempDir tmp;
  const std::string out = analyze(tmp, GetParam());
  ASSERT_TRUE(fs::exists(out + "/sloshfem_model.m"));
  const json results = json::parse(read_file(out + "/results.json"));
  ASSERT_TRUE(results.contains("state_space_damped")) << "the bundled tanks name their liquid: damping expected";
  const json& sm = results.at("equivalent_model").at("spring_mass");
  const std::string extra =
      "fprintf('value fixed_mass %.17g\\n', sloshfem.equivalent_model.spring_mass.fixed.mass);\n"
      "fprintf('value first_stiffness %.17g\\n', sloshfem.equivalent_model.spring_mass.oscillators{1}.stiffness);\n"
      "fprintf('value first_damper %.17g\\n', sloshfem.equivalent_model.spring_mass.oscillators{1}.damper_c_estimate);\n"
      "fprintf('value first_mode_omega %.17g\\n', sloshfem.modes.omega(1));\n";
  const ClientOutput octave_values = check_clients(tmp, out, results, GetParam(), extra);
  const auto value = [&](const std::string& name) {
    const auto it = octave_values.values.find(name);
    return it == octave_values.values.end() ? NAN : it->second;
  };
  const double states = double(results.at("dynamic_mass").at("pole_omega").size());
  EXPECT_EQ(value("states"), 2.0 * states);
  EXPECT_EQ(value("inputs"), 6.0);
  EXPECT_EQ(value("outputs"), 6.0);
  EXPECT_EQ(value("input1_is_xi_x_ddot"), 1.0);
  EXPECT_EQ(value("fixed_mass"), sm.at("fixed").at("mass").get<double>());
  EXPECT_EQ(value("first_stiffness"), sm.at("oscillators").at(0).at("stiffness").get<double>());
  EXPECT_EQ(value("first_damper"), sm.at("dampers").at("oscillators").at(0).at("c").get<double>());
  EXPECT_EQ(value("first_mode_omega"), results.at("modes").at(0).at("omega").get<double>());
  // Each retained frequency is a sloshing mode of results.json.
  for (const json& w : results.at("dynamic_mass").at("pole_omega")) {
    double nearest = INFINITY;
    for (const json& m : results.at("modes")) nearest = std::min(nearest, std::abs(m.at("omega").get<double>() - w.get<double>()));
    EXPECT_LE(nearest, 1e-12 * w.get<double>()) << "pole omega " << w << " is not a mode of results.json";
  }

  // The CSV exports carry the damping estimates of results.json.
  const auto modes = read_csv_columns(out + "/modes.csv");
  ASSERT_TRUE(modes.count("zeta_estimate [-]") && modes.count("zeta_method [-]")) << "modes.csv lacks the damping columns";
  const json& damping = results.at("damping").at("modes");
  ASSERT_EQ(modes.at("zeta_estimate [-]").size(), damping.size());
  for (std::size_t n = 0; n < damping.size(); ++n) {
    EXPECT_LE(relative(std::stod(modes.at("zeta_estimate [-]")[n]), damping[n].at("zeta").get<double>()), 1e-10);
    EXPECT_EQ(modes.at("zeta_method [-]")[n], damping[n].at("method").get<std::string>());
  }
  const auto springs = read_csv_columns(out + "/equivalent_spring_mass.csv");
  const json& dampers = sm.at("dampers").at("oscillators");
  ASSERT_EQ(springs.at("damper_c_estimate [N s/m]").size(), dampers.size() + 2);  // + the two fixed-part rows
  for (std::size_t i = 0; i < dampers.size(); ++i) {
    EXPECT_LE(relative(std::stod(springs.at("zeta_estimate [-]")[i]), dampers[i].at("zeta").get<double>()), 1e-10);
    EXPECT_LE(relative(std::stod(springs.at("damper_c_estimate [N s/m]")[i]), dampers[i].at("c").get<double>()), 1e-10);
  }
}

INSTANTIATE_TEST_SUITE_P(Tanks, ExportedModel, ::testing::Values("cylinder", "capsule"),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

// sweep: the lookup tables of sloshfem_model.m equal sweep.csv, damping columns included.
TEST(ExportedSweep, OctaveReadsTheTablesOfSweepCsv) {
  ASSERT_FALSE(binary().empty()) << "SLOSHFEM_BIN is not set (ctest sets it)";
  ASSERT_TRUE(fs::exists(kOctave)) << kOctave << " is missing: tools/bootstrap.sh installs Debian's octave";
  TempDir tmp;
  const std::string out = tmp.file("sweep"), log = tmp.file("sweep.log");
  ASSERT_EQ(run(quote(binary()) + " sweep " + quote(kSourceDir + "/data/tanks/cylinder.yaml") +
                    " --fill 0.3:0.6:0.3 --size 0.3 --modes 4 --gravity-levels 1.62 --quiet --out " + quote(out),
                log),
            0)
      << read_file(log);
  expect_damping_columns(out + "/sweep.csv", "");
  expect_octave_tables_equal_csv(tmp, out, "sweep.csv", "sweep");
}

// vehicle: the bundled upper stage at coarse settings. The exported vehicle model (damped, with
// each tank's damping estimate, and undamped) reproduces the vehicle results.json in Octave and
// Python; the per-tank equivalent models in the body frame carry their dampers.
TEST(ExportedVehicle, OctaveAndPythonReproduceVehicleResults) {
  require_clients();
  TempDir tmp;
  const std::string out = tmp.file("vehicle"), log = tmp.file("vehicle.log");
  ASSERT_EQ(run(quote(binary()) + " vehicle " + quote(kSourceDir + "/data/vehicles/upper_stage.yaml") +
                    " --size 0.35 --modes 4 --quiet --out " + quote(out),
                log),
            0)
      << read_file(log);
  ASSERT_TRUE(fs::exists(out + "/sloshfem_model.m"));
  const json results = json::parse(read_file(out + "/results.json"));
  const json& vehicle = results.at("vehicle");
  ASSERT_TRUE(vehicle.contains("state_space_damped"));
  const json& tank2 = results.at("tanks").at(1);
  const std::string extra =
      "fprintf('value tanks %d\\n', numel(sloshfem.tanks));\n"
      "fprintf('value tank1_is_lox %d\\n', strcmp(sloshfem.tanks{1}.name, 'lox'));\n"
      "fprintf('value tank2_first_dof %.17g\\n', sloshfem.tanks{2}.modal_dofs.first);\n"
      "fprintf('value tank2_mass_position_x %.17g\\n', "
      "sloshfem.tanks{2}.equivalent_model.spring_mass.oscillators{1}.mass_position(1));\n"
      "fprintf('value tank2_damper %.17g\\n', sloshfem.tanks{2}.equivalent_model.spring_mass.oscillators{1}.damper_c_estimate);\n";
  const ClientOutput values = check_clients(tmp, out, vehicle, "vehicle", extra);
  EXPECT_EQ(values.values.at("tanks"), 2.0);
  EXPECT_EQ(values.values.at("tank1_is_lox"), 1.0);
  const json& o = tank2.at("equivalent_model").at("spring_mass").at("oscillators").at(0);
  EXPECT_EQ(values.values.at("tank2_first_dof"), tank2.at("modal_dofs").at("first").get<double>());
  EXPECT_EQ(values.values.at("tank2_mass_position_x"), o.at("mass_position").at(0).get<double>());
  EXPECT_EQ(values.values.at("tank2_damper"), o.at("damper_c_estimate").get<double>());
  // Each modal dof keeps its tank's zeta_n: the damped poles are the tanks' own.
  const json& zeta = vehicle.at("state_space_damped").at("damping_ratio");
  for (const json& tank : results.at("tanks")) {
    const int first = tank.at("modal_dofs").at("first").get<int>() - 1;
    for (std::size_t n = 0; n < tank.at("modes").size(); ++n)
      EXPECT_EQ(zeta.at(std::size_t(first) + n).get<double>(), tank.at("modes").at(n).at("zeta_estimate").get<double>());
  }
  const auto springs = read_csv_columns(out + "/equivalent_hydrazine_spring_mass.csv");
  ASSERT_TRUE(springs.count("damper_c_estimate [N s/m]"));
  // The tank's own error bars travel with its placed model (they were left out before).
  ASSERT_TRUE(springs.count("mass_error [kg]"));
  EXPECT_EQ(springs.at("mass_error [kg]").size(), springs.at("mass [kg]").size());
  EXPECT_LE(relative(std::stod(springs.at("damper_c_estimate [N s/m]")[0]), o.at("damper_c_estimate").get<double>()), 1e-10);
}

// matlab_value: the MATLAB text of JSON values (keys made identifiers, quotes doubled, a cell
// value wrapped so that struct() does not make a struct array).
TEST(MatlabValue, WritesValidExpressions) {
  using sloshfem::matlab_value;
  EXPECT_EQ(matlab_value(json(nullptr)), "NaN");
  EXPECT_EQ(matlab_value(json(true)), "true");
  EXPECT_EQ(matlab_value(json(0.1)), "0.1");  // shortest text that reads back to the same double
  EXPECT_EQ(matlab_value(json("it's")), "'it''s'");
  EXPECT_EQ(matlab_value(json("a\nb")), "['a' char(10) 'b']");
  EXPECT_EQ(matlab_value(json::array({1, nullptr, 3})), "[1, NaN, 3]");
  EXPECT_EQ(matlab_value(json::array({json::array({1, 2}), json::array({3, 4})})), "[1 2; 3 4]");
  EXPECT_EQ(matlab_value(json::array({"x", "y"})), "{'x', 'y'}");
  EXPECT_EQ(matlab_value(json::object()), "struct()");
  EXPECT_EQ(matlab_value(json{{"2 a=b", json::array({"x"})}}), "struct( ...\n  'x2_a_b', {{'x'}})");
}

}  // namespace
