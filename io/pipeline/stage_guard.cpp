#include "io/pipeline/stage_guard.hpp"

#include "io/formats/geometry_input.hpp"

#include <CGAL/config.h>  // before the others: defines CGAL_HEADER_ONLY, which brings the handlers' definitions
#include <CGAL/assertions.h>
#include <CGAL/assertions_behaviour.h>
#include <CGAL/exceptions.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <iostream>
#include <new>

#include "fem/cancellation.hpp"
#include "fem/errors.hpp"
#include "fem/geometry.hpp"
#include "fem/thin_layer.hpp"
#include "io/formats/input_limits.hpp"
#include "io/pipeline/pipeline.hpp"
#include "io/pipeline/analysis_route.hpp"

namespace sloshfem {
namespace {

struct LibraryWarnings {
  int count = 0;
  std::string first;
};

LibraryWarnings& warnings() {
  // Per thread: a sweep runs guarded stages on several threads at once.
  thread_local LibraryWarnings w;
  return w;
}

void record_cgal_warning(const char* /*type*/, const char* expression, const char* file, int line, const char* message) {
  LibraryWarnings& w = warnings();
  if (w.count++ == 0)
    w.first = std::string(expression ? expression : "") + " (" + std::filesystem::path(file ? file : "").filename().string() +
              ":" + std::to_string(line) + (message && *message ? std::string(", ") + message : std::string()) + ")";
}

// "<file>: fill.height: <problem>" from the geometry becomes "command line: --fill-height: <problem>"
// when the option set the fill.
[[noreturn]] void blame_fill(const TankProblem& problem, const std::string& message) {
  if (problem.fill_source.empty()) throw InputError(message);
  const std::string key = problem.fill.by_fraction ? "fill.fraction: " : "fill.height: ";
  const auto at = message.find(key);
  throw InputError("command line: " + problem.fill_source + ": " +
                   (at == std::string::npos ? message : message.substr(at + key.size())));
}

// Length of the line where the free-surface plane cuts the wall, from a tessellation at `spacing`:
// the sum over triangles of the segment between their two edge crossings (a vertex on the plane
// counts as above it, so that a wall edge lying in the plane is counted once).
double rim_length(const TankGeometry& geometry, const SurfacePlane& plane, double spacing) {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  geometry.tessellate(spacing, V, F);
  const Eigen::VectorXd d = (V * plane.up).array() - plane.offset;
  double length = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    Eigen::Vector3d crossing[2];
    int n = 0;
    for (int k = 0; k < 3 && n < 2; ++k) {
      const int i = F(f, k), j = F(f, (k + 1) % 3);
      if ((d[i] >= 0) == (d[j] >= 0)) continue;
      crossing[n++] = V.row(i).transpose() + d[i] / (d[i] - d[j]) * (V.row(j) - V.row(i)).transpose();
    }
    if (n == 2) length += (crossing[1] - crossing[0]).norm();
  }
  return length;
}

}  // namespace

std::string modes_blame(const TankProblem& problem) {
  if (!problem.modes_source.empty()) return "command line: " + problem.modes_source + ": ";
  return problem.source_file + ": analysis.modes: ";
}

void check_before_meshing(const TankProblem& problem) { check_before_meshing(problem, *tank_geometry(problem)); }

void check_before_meshing(const TankProblem& problem, const TankGeometry& tank) {
  const TankGeometry* geometry = &tank;
  const SurfacePlane plane = tank_free_surface(problem, *geometry);
  const double depth = plane.offset - geometry->support_min(plane.up);
  const MeshOptions& mesh = problem.mesh;
  double minimum = limits::kLength.low;
  std::string why = "the smallest supported length";
  if (!mesh.graded && mesh.size > minimum) {
    minimum = mesh.size;
    why = "mesh.size, the edge length of the uniform mesh";
  } else if (mesh.graded && mesh.surface_size > minimum) {
    minimum = mesh.surface_size;
    why = "mesh.surface_size, the edge length at the free surface";
  }
  // The layered mesher of thin layers (fem/thin_layer.hpp) needs no cells across the depth.
  if (depth < minimum && depth >= limits::kLength.low && depth > 0) {
    MeshingOptions options;
    options.size = mesh.size > 0 ? mesh.size : 0.05 * geometry->size_scale();
    options.graded_modes = mesh.graded ? kAccuracyModes : 0;
    options.surface_size = mesh.surface_size;
    options.accuracy = mesh.accuracy;
    if (thin_layer_plan(*geometry, plane, plane.offset < geometry->support_max(plane.up), options)) return;
  }
  if (depth < minimum) {
    const std::string key = problem.fill.by_fraction ? "fill.fraction" : "fill.height";
    blame_fill(problem, problem.source_file + ": " + key + ": " + format_number(problem.fill.value) +
                            " gives a liquid depth of " + format_number(depth) + " m along gravity, thinner than " +
                            format_number(minimum) + " m (" + why +
                            ") (expected a deeper fill or a finer mesh: the minimum depth for this mesh is " +
                            format_number(minimum) + " m)");
  }
}

void check_mode_count(const TankAnalysis& a) {
  const ModeCapacity capacity = a.route->mode_capacity(a);
  const long long n_G = capacity.surface_dofs, limit = capacity.max_modes;
  if (a.problem.modes <= limit) return;
  throw InputError(modes_blame(a.problem) + std::to_string(a.problem.modes) +
                   " modes need more free-surface unknowns than this mesh has (" + std::to_string(n_G) +
                   ") (expected at most " + std::to_string(limit) + " modes for this mesh, or a finer mesh)");
}

void check_estimated_mode_count(const TankAnalysis& a, const MeshEstimate& estimate, const std::string& sizing) {
  const double needed = a.problem.modes + 2.0;
  if (a.mesh_only || !a.has_free_surface || needed <= kSurfaceDofsMargin * estimate.surface_dofs) return;
  // Free-surface dofs grow like the inverse square of the free-surface edge length.
  const double edge = estimate.surface_size * std::sqrt(estimate.surface_dofs / needed);
  const long long about = std::llround(estimate.surface_dofs);
  throw InputError(modes_blame(a.problem) + std::to_string(a.problem.modes) + " modes need " +
                   std::to_string(a.problem.modes + 2) + " free-surface unknowns, but the mesh of " + sizing +
                   " is estimated to have about " + std::to_string(about) + " (expected at most about " +
                   std::to_string(std::max(1LL, about - 2)) + " modes for this mesh, or one of edge length about " +
                   format_number(edge) + " m on the free surface; more than " + format_number(kSurfaceDofsMargin) +
                   " times the estimate is refused before meshing)");
}

void check_free_surface_width(const TankAnalysis& a, double surface_size, const std::string& sizing) {
  if (a.mesh_only || !a.has_free_surface || !(surface_size > 0)) return;
  const double area = free_surface_section(*a.geometry, a.plane).area;
  const double scale = a.geometry->size_scale();
  // 2 A / P <= sqrt(A / pi) (isoperimetric); and a section inside the bounding box, convex or an
  // annulus, has P <= 2 pi diagonal, so 2 A / P >= A / (pi diagonal): then no tessellation is needed.
  if (area / (std::numbers::pi * scale) >= 0.25 * surface_size) return;
  double width = std::sqrt(area / std::numbers::pi);
  if (width >= 0.25 * surface_size) {
    // Inscribed chords shorten the rim, which widens 2 A / P: the test errs towards accepting.
    const double spacing = std::max(std::min(0.5 * surface_size, 0.25 * width), 0.01 * scale);
    const double perimeter = rim_length(*a.geometry, a.plane, spacing);
    if (perimeter > 0) width = 2 * area / perimeter;
  }
  if (width >= 0.25 * surface_size) return;
  const TankProblem& problem = a.problem;
  const std::string key = problem.fill.by_fraction ? "fill.fraction" : "fill.height";
  blame_fill(problem, problem.source_file + ": " + key + ": " + format_number(problem.fill.value) +
                          " leaves a free surface about " + format_number(width) +
                          " m wide (twice its area over its perimeter), narrower than a quarter of its mesh edge " +
                          "length " + format_number(surface_size) + " m (" + sizing +
                          ") (expected a fill with a wider free surface, or a free-surface edge length of at most " +
                          format_number(4 * width) + " m, e.g. mesh.surface_size)");
}

void install_library_handlers() {
  CGAL::set_warning_handler(record_cgal_warning);
  CGAL::set_warning_behaviour(CGAL::CONTINUE);
}

void run_guarded(const std::string& stage, const std::function<void()>& run, bool quiet) {
  warnings() = {};
  const auto report_warnings = [&] {
    if (warnings().count > 0 && !quiet)
      std::cerr << "warning: " << stage << ": " << warnings().count << " CGAL warning"
                << (warnings().count > 1 ? "s" : "") << ", the first: " << escape_for_message(warnings().first) << "\n";
  };
  try {
    run();
  } catch (const InputError&) {
    throw;
  } catch (const DataError&) {
    throw;
  } catch (const NumericalError&) {
    throw;
  } catch (const Cancelled&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw NumericalError(stage + ": out of memory (the problem is too large for this machine: use a coarser mesh "
                                 "or fewer modes)");
  } catch (const CGAL::Failure_exception& e) {
    throw NumericalError(stage + ": CGAL check failed: " + e.expression() + " (" +
                         std::filesystem::path(e.filename()).filename().string() + ":" +
                         std::to_string(e.line_number()) + (e.message().empty() ? "" : ", " + e.message()) +
                         (warnings().count > 0 ? "; after the CGAL warning " + warnings().first : "") + ")");
  } catch (const std::exception& e) {
    throw NumericalError(stage + ": " + e.what());
  }
  report_warnings();
}

}  // namespace sloshfem
