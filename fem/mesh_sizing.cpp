#include "fem/mesh_sizing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fem/errors.hpp"
#include "fem/mesh_error_model.hpp"

namespace sloshfem {

double weyl_wavenumber(int n, double area, double perimeter) {
  if (n < 1 || !(area > 0) || !(perimeter > 0))
    throw NumericalError("Weyl estimate needs n >= 1 and a free surface of positive area and perimeter");
  // Positive root of A k^2 + P k - 4 pi (n + 1) = 0.
  const double c = 4.0 * std::numbers::pi * (n + 1);
  return (-perimeter + std::sqrt(perimeter * perimeter + 4.0 * area * c)) / (2.0 * area);
}

double contact_line_weight(double omega) { return std::min(1.0, 0.5 * std::numbers::pi / omega); }

double surface_size_times_wavenumber(double accuracy, int order) {
  if (!(accuracy > 0)) throw NumericalError("mesh sizing needs a positive eigenvalue accuracy");
  const GradedErrorModel model = graded_error_model(order);
  return std::pow(kAccuracyMargin * accuracy / model.coefficient, 1.0 / model.order);
}

DepthGrading depth_grading(int modes, double area, double perimeter, double bulk_size, double surface_size,
                           double accuracy, int order) {
  DepthGrading g;
  g.bulk_size = bulk_size;
  g.k_min = weyl_wavenumber(1, area, perimeter);
  g.k_max = weyl_wavenumber(std::max(modes, 1), area, perimeter);
  const double automatic = surface_size_times_wavenumber(accuracy, order) / g.k_max;
  g.surface_size = std::min(bulk_size, surface_size > 0 ? surface_size : automatic);
  return g;
}

double graded_size(const DepthGrading& g, double depth) {
  const double d = std::max(depth, 0.0);
  // log of (k_max / k) exp(k d / 4) is convex in k with its minimum at k = 4 / d.
  const double k = d > 0 ? std::clamp(4.0 / d, g.k_min, g.k_max) : g.k_max;
  return std::min(g.bulk_size, g.surface_size * (g.k_max / k) * std::exp(0.25 * k * d));
}

double automatic_bulk_size(double size_scale, double liquid_depth) {
  return std::min(0.05 * size_scale, 0.25 * liquid_depth);
}

}  // namespace sloshfem
