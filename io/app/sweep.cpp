#include "io/app/sweep.hpp"
#include "io/results/trusted_estimate.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "fem/number_format.hpp"
#include "fem/cancellation.hpp"
#include "fem/errors.hpp"
#include "io/pipeline/blas_info.hpp"
#include "io/results/matlab_export.hpp"
#include "io/results/output_files.hpp"
#include "io/pipeline/pipeline.hpp"
#include "io/report/pages.hpp"
#include "io/results/results_json.hpp"

namespace sloshfem {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kOscillators = 3;  // equivalent-model oscillators tabulated per level
constexpr int kOscillatorColumns = 11;  // SweepOscillator::values

SweepTable empty_table(const SweepOptions& options) {
  SweepTable t;
  auto add = [&](std::string name, std::string unit) {
    t.columns.push_back(std::move(name));
    t.units.push_back(std::move(unit));
  };
  add(options.by_fraction ? "fill_fraction" : "fill_height", options.by_fraction ? "-" : "m");
  add("fill_height_m", "m");
  add("liquid_mass", "kg");
  for (int k = 1; k <= kOscillators; ++k) {
    const std::string n = std::to_string(k);
    add("lateral_mode" + n + "_frequency", "Hz");
    add("lateral_mode" + n + "_relative_error_estimate", "-");
    add("slosh_mass" + n, "kg");
    add("slosh_mass" + n + "_height_above_bottom", "m");
    add("pendulum" + n + "_length", "m");
    add("pendulum" + n + "_hinge_above_bottom", "m");
    add("lateral_mode" + n + "_zeta_estimate", "-");  // damping ESTIMATES (docs/damping.md)
    add("damper" + n + "_c_estimate", "N s/m");
    // Shape-dependent error bars (coupling/equivalent_error.hpp); empty where none could be given.
    add("slosh_mass" + n + "_error", "kg");
    add("slosh_mass" + n + "_height_error", "m");
    add("pendulum" + n + "_hinge_error", "m");
  }
  add("fixed_mass", "kg");
  add("fixed_mass_height_above_bottom", "m");
  add("fixed_inertia_xx", "kg m^2");
  add("fixed_inertia_yy", "kg m^2");
  add("fixed_mass_error", "kg");
  add("fixed_mass_height_error", "m");
  add("I_l_xx", "kg m^2");
  add("I_l_yy", "kg m^2");
  add("I_l_zz", "kg m^2");
  add("frozen_inertia_xx", "kg m^2");
  add("lambda_error_estimate_max", "-");  // largest estimated relative eigenvalue error of the level
  for (double g : options.gravity_levels) add("lateral_mode1_frequency_at_g=" + csv_number(g), "Hz");
  return t;
}

}  // namespace

// Shape key of each oscillator, equal for the same mode family at every fill level. Tanks of
// revolution: azimuthal number and nodal circles of its first mode (the cos/sin partners of a pair
// that the fit did not merge share it). Other tanks: the direction of motion and the rank among the
// oscillators of that direction; within one symmetry class frequencies do not cross, so the rank
// follows the mode as the fill changes, whereas the rank among all oscillators does not.
// Oscillators below 1e-6 m_L (modes a mesh mixes into lateral ones) get no key: they never take a
// column nor a rank.
std::vector<std::string> oscillator_shapes(const EquivalentModel& model, const SloshModes& modes) {
  std::vector<std::string> shapes;
  std::map<std::string, int> rank;
  for (const EquivalentOscillator& o : model.oscillators) {
    if (o.mass < 1e-6 * model.liquid_mass) {
      shapes.emplace_back();
    } else if (modes.azimuthal) {
      const int n = o.modes.front();
      shapes.push_back("m=" + std::to_string(modes.azimuthal->m(n)) + ",circles=" +
                       std::to_string(modes.azimuthal->radial_index(n)));
    } else {
      shapes.push_back(o.direction + "#" + std::to_string(rank[o.direction]++));
    }
  }
  return shapes;
}

namespace {

// Raises `flag` once `seconds` have passed, unless destroyed first.
class Watchdog {
 public:
  Watchdog(double seconds, std::atomic<bool>& flag) {
    if (!(seconds < 1e9)) return;
    thread_ = std::thread([this, seconds, &flag] {
      std::unique_lock<std::mutex> lock(mutex_);
      if (!wake_.wait_for(lock, std::chrono::duration<double>(seconds), [this] { return stop_; })) flag = true;
    });
  }
  ~Watchdog() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
  }
  Watchdog(const Watchdog&) = delete;
  Watchdog& operator=(const Watchdog&) = delete;

 private:
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;
};

SweepLevel skipped_level(double fill, const std::string& why) {
  SweepLevel level;
  level.head = {fill, kNaN, kNaN};
  level.tail.assign(11, kNaN);
  level.skipped = why;
  return level;
}

}  // namespace

SweepLevel run_sweep_level(const TankProblem& base, bool by_fraction, double fill, std::mutex* mesh_lock,
                           double budget_seconds, std::uint64_t memory_limit) {
  TankAnalysis a;
  a.memory_limit = memory_limit;
  a.problem = base;
  a.problem.fill = {by_fraction, fill};
  a.estimate_errors = true;
  a.picture_mesh = false;
  a.complete_coupling_modes = true;
  a.time_limit = budget_seconds;
  std::atomic<bool> out_of_time{false};
  a.cancel = &out_of_time;
  try {
    const Watchdog watchdog(budget_seconds, out_of_time);
    AnalysisRun run;
    run.mesh_lock = mesh_lock;
    run_analysis(a, Stage::coupling, run);
  } catch (const OverTimeLimit& e) {
    return skipped_level(fill, e.what());
  } catch (const Cancelled&) {
    if (!out_of_time) throw;
    return skipped_level(fill, "still running after the per-level time budget of " + format_number(budget_seconds) +
                                   " s (--level-time)");
  }
  return sweep_level_of(a, fill);
}

SweepLevel sweep_level_of(const TankAnalysis& a, double fill) {
  SweepLevel level;
  level.head = {fill, a.plane.offset - a.geometry->support_min(a.plane.up), a.stokes_zhukovsky.liquid_mass};
  const double bottom = a.geometry->support_min(a.plane.up);
  const double cg_height = a.plane.up.dot(a.stokes_zhukovsky.frozen_cg) - bottom;
  if (a.spring_mass) {
    const auto shapes = oscillator_shapes(a.spring_mass->model, a.modes);
    for (std::size_t k = 0; k < a.spring_mass->model.oscillators.size(); ++k) {
      const EquivalentOscillator& s = a.spring_mass->model.oscillators[k];
      const EquivalentOscillator& p = a.pendulum->model.oscillators[k];
      double estimate = 0.0;
      for (const int n : s.modes) {
        if (n < 0 || n >= a.lambda_error_estimate.size()) continue;
        const double e = trusted_error_estimate(a, n);  // NaN: not trusted, and so the oscillator's
        estimate = std::isnan(e) ? kNaN : std::max(estimate, e);
      }
      const double zeta = s.zeta.value_or(kNaN);
      const OscillatorErrorBars none;
      const OscillatorErrorBars& bar =
          a.equivalent_errors && k < a.equivalent_errors->oscillators.size() ? a.equivalent_errors->oscillators[k] : none;
      level.oscillators.push_back({shapes[k],
                                   {s.omega / (2 * M_PI), estimate, s.mass, cg_height + s.mass_height, p.length,
                                    cg_height + p.hinge_height, zeta, 2.0 * zeta * s.mass * s.omega,
                                    bar.mass.value_or(kNaN), bar.mass_height.value_or(kNaN), bar.hinge_height.value_or(kNaN)}});
    }
    const EquivalentModel& m = a.spring_mass->model;
    level.tail = {m.fixed_mass, cg_height + m.fixed_height, m.fixed_inertia(0, 0), m.fixed_inertia(1, 1)};
    // The bars are the planar m_0's and z_0's: the 3-D fixed mass is that one when every oscillator
    // is an "xy" pair (a tank of revolution), otherwise the columns stay empty.
    const bool planar = std::all_of(m.oscillators.begin(), m.oscillators.end(),
                                    [](const EquivalentOscillator& o) { return o.direction == "xy"; });
    const PlaneErrorBars* plane = a.equivalent_errors && planar ? &a.equivalent_errors->planes[0] : nullptr;
    level.tail.push_back(plane ? plane->mass.value_or(kNaN) : kNaN);
    level.tail.push_back(plane ? plane->height.value_or(kNaN) : kNaN);
  } else {
    level.tail.assign(6, kNaN);
  }
  // About the liquid cg whatever the reference point (the body cg when the tank file has a body), so
  // that a sweep and a vehicle schedule of the same tank agree: I(x_F) = I(xi) + m_L [ell0 x]^2.
  const StokesZhukovsky& sz = a.stokes_zhukovsky;
  const Eigen::Matrix3d steiner = sz.liquid_mass * cross_matrix(sz.ell0) * cross_matrix(sz.ell0);
  const Eigen::Matrix3d I = sz.liquid_inertia + steiner;
  level.tail.insert(level.tail.end(), {I(0, 0), I(1, 1), I(2, 2), (sz.frozen_inertia + steiner)(0, 0)});
  double worst = a.lambda_error_estimate.size() ? 0.0 : kNaN;
  for (Eigen::Index n = 0; n < a.lambda_error_estimate.size() && !std::isnan(worst); ++n)
    worst = std::isnan(trusted_error_estimate(a, n)) ? kNaN : std::max(worst, a.lambda_error_estimate[n]);
  level.tail.push_back(worst);
  return level;
}

namespace {

// The table row of a level: its oscillators in the columns given by `columns` (-1: NaN), then
// the extra-gravity frequencies of mode 1.
std::vector<double> table_row(const SweepLevel& level, const std::vector<int>& columns, const TankProblem& base,
                              const SweepOptions& options) {
  std::vector<double> row = level.head;
  for (int index : columns) {
    if (index < 0)
      row.insert(row.end(), kOscillatorColumns, kNaN);
    else
      row.insert(row.end(), level.oscillators[index].values.begin(), level.oscillators[index].values.end());
  }
  row.insert(row.end(), level.tail.begin(), level.tail.end());
  // omega^2 = g lambda with lambda purely geometric: frequencies scale as sqrt(g), masses,
  // heights and lengths L = g / omega^2 do not.
  const double f1 = row[level.head.size()];
  for (double g : options.gravity_levels) row.push_back(f1 * std::sqrt(g / base.gravity.norm()));
  return row;
}

// Tells options.progress that `done` of the fill levels are complete.
void report_levels(const SweepOptions& options, std::size_t done) {
  const std::size_t total = options.fills.size();
  options.progress("sweep: " + std::to_string(done) + " of " + std::to_string(total) + " fill levels done",
                   total ? double(done) / double(total) : 1.0);
}

}  // namespace

std::vector<std::vector<int>> match_oscillators_by_shape(const std::vector<std::vector<std::string>>& shapes,
                                                         int columns) {
  // Shapes in the order they first appear, level after level: a family that the lowest levels do
  // not reach (the (1,2) pair of a nearly empty dome) still gets a column where it exists.
  std::vector<std::string> column_shapes;
  for (const auto& level : shapes)
    for (const std::string& shape : level)
      if (!shape.empty() && int(column_shapes.size()) < columns &&
          std::find(column_shapes.begin(), column_shapes.end(), shape) == column_shapes.end())
        column_shapes.push_back(shape);
  std::vector<std::vector<int>> matched;
  for (const auto& level : shapes) {
    matched.emplace_back(columns, -1);
    for (std::size_t c = 0; c < column_shapes.size(); ++c) {
      const auto at = std::find(level.begin(), level.end(), column_shapes[c]);  // the first of a split pair
      if (at != level.end()) matched.back()[c] = int(at - level.begin());
    }
  }
  return matched;
}

void run_in_parallel(const std::vector<std::size_t>& indices, int threads, const std::function<void(std::size_t)>& run,
                     const std::function<void(std::size_t)>& done) {
  std::mutex error_lock, done_lock;
  std::atomic<std::size_t> next{0};
  std::size_t completed = 0;
  std::exception_ptr failure;
  auto worker = [&] {
    for (std::size_t k = next++; k < indices.size(); k = next++) {
      try {
        run(indices[k]);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_lock);
        if (!failure) failure = std::current_exception();
        next = indices.size();
      }
      if (done) {
        // Under a lock so that the counts reach the display in order.
        const std::lock_guard<std::mutex> lock(done_lock);
        done(++completed);
      }
    }
  };
  set_blas_threads_unless_fixed(default_blas_threads(threads));
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, threads); ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

SweepTable tabulate_sweep(const std::vector<SweepLevel>& levels, const TankProblem& base, const SweepOptions& options) {
  SweepTable table = empty_table(options);
  std::vector<std::vector<std::string>> shapes;
  for (const SweepLevel& level : levels) {
    shapes.emplace_back();
    for (const SweepOscillator& o : level.oscillators) shapes.back().push_back(o.shape);
  }
  const auto columns = match_oscillators_by_shape(shapes, kOscillators);
  // The shapes of the columns, read back from the levels that have them.
  for (int c = 0; c < kOscillators; ++c)
    for (std::size_t i = 0; i < levels.size(); ++i)
      if (columns[i][c] >= 0) {
        table.mode_shapes.push_back(shapes[i][columns[i][c]]);
        break;
      }
  for (std::size_t i = 0; i < levels.size(); ++i) {
    table.rows.push_back(table_row(levels[i], columns[i], base, options));
    if (!levels[i].skipped.empty()) table.skipped.emplace_back(levels[i].head.at(0), levels[i].skipped);
  }
  return table;
}

SweepTable run_sweep(const TankProblem& base, const SweepOptions& options) {
  std::vector<SweepLevel> levels(options.fills.size());
  std::vector<std::size_t> all(options.fills.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  std::mutex mesh_lock;
  if (options.progress) report_levels(options, 0);
  run_in_parallel(
      all, options.threads,
      [&](std::size_t i) {
        levels[i] = run_sweep_level(base, options.by_fraction, options.fills[i], &mesh_lock, options.level_seconds,
                                    options.memory_limit);
      },
      options.progress ? std::function<void(std::size_t)>([&](std::size_t done) { report_levels(options, done); })
                       : std::function<void(std::size_t)>());
  return tabulate_sweep(levels, base, options);
}

namespace {

nlohmann::json numbers_json(const std::vector<double>& values) {
  nlohmann::json out = nlohmann::json::array();
  for (double v : values) out.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json());
  return out;
}

std::vector<double> numbers_from_json(const nlohmann::json& json, const std::string& what) {
  if (!json.is_array()) throw InputError(what + ": expected an array of numbers");
  std::vector<double> out;
  for (const auto& v : json) {
    if (v.is_null()) {
      out.push_back(kNaN);
    } else if (v.is_number()) {
      out.push_back(v.get<double>());
    } else {
      throw InputError(what + ": expected numbers or null");
    }
  }
  return out;
}

}  // namespace

nlohmann::json sweep_level_json(const SweepLevel& level) {
  nlohmann::json oscillators = nlohmann::json::array();
  for (const SweepOscillator& o : level.oscillators)
    oscillators.push_back({{"shape", o.shape}, {"values", numbers_json(o.values)}});
  nlohmann::json j = {{"head", numbers_json(level.head)}, {"tail", numbers_json(level.tail)}, {"oscillators", oscillators}};
  if (!level.skipped.empty()) j["skipped"] = level.skipped;
  return j;
}

SweepLevel sweep_level_from_json(const nlohmann::json& json, const std::string& what) {
  if (!json.is_object() || !json.contains("head") || !json.contains("tail") || !json.contains("oscillators") ||
      !json["oscillators"].is_array())
    throw InputError(what + ": expected a level {head, tail, oscillators}");
  SweepLevel level;
  // The counts sweep_level_of writes: fill, depth, liquid mass; fixed mass, its height, two fixed
  // inertias, the bars of the fixed mass and its height, three liquid inertias, the frozen one, the
  // largest error estimate; eleven per oscillator.
  constexpr std::size_t kHead = 3, kTail = 11, kOscillatorValues = kOscillatorColumns;
  const auto sized = [&](std::vector<double> values, std::size_t count, const std::string& field) {
    if (values.size() != count)
      throw InputError(what + ": " + field + ": " + std::to_string(values.size()) + " numbers (expected " +
                       std::to_string(count) + ")");
    return values;
  };
  level.head = sized(numbers_from_json(json["head"], what + ": head"), kHead, "head");
  if (json.contains("skipped")) {
    if (!json["skipped"].is_string()) throw InputError(what + ": skipped: expected the reason as a string");
    level.skipped = json["skipped"].get<std::string>();
  }
  level.tail = sized(numbers_from_json(json["tail"], what + ": tail"), kTail, "tail");
  for (const auto& o : json["oscillators"]) {
    if (!o.is_object() || !o.contains("shape") || !o["shape"].is_string() || !o.contains("values"))
      throw InputError(what + ": oscillators: expected {shape, values}");
    level.oscillators.push_back({o["shape"].get<std::string>(),
                                 sized(numbers_from_json(o["values"], what + ": oscillators"), kOscillatorValues,
                                       "oscillators: values")});
  }
  return level;
}

void write_sweep_outputs(OutputDirectory& out, const SweepTable& table, const TankProblem& base,
                         const SweepOptions& options) {
  out.write("sweep.csv", sweep_csv(table));
  out.write("sweep_report.html", sweep_report_html(table, base, options));
  out.write("sweep.json", json_text(sweep_json(table, base, options)));
  out.write("sloshfem_model.m", matlab_sweep_script(table, base, options));
}

}  // namespace sloshfem
