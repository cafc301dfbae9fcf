#include "modal/meridian_estimate.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>


namespace sloshfem {
namespace {

// Why the corners of `mesh` make the raised estimate unreliable (empty when they do not).
std::string corner_doubt(const MeridianMesh& mesh, int graded_order) {
  for (const MeridianCorner& c : mesh.corners)
    if (c.exponent < mesh.order + 1 && graded_order < mesh.order + 1) {
      std::ostringstream s;
      s << "a singular " << c.kind << " corner at (r, z) = (" << c.point.x() << ", " << c.point.y()
        << ") (interior angle " << c.angle * 180.0 / std::numbers::pi << " deg, exponent " << c.exponent
        << ") is not graded for order " << mesh.order + 1;
      return s.str();
    }
  return {};
}

}  // namespace

MeridianErrorEstimate estimate_meridian_errors(const TankGeometry& geometry, const MeridianMesh& mesh,
                                               const MeridianModes& modes, int graded_order,
                                               const std::function<Eigen::MatrixXd(const MeridianMesh&)>& m1_loads) {
  MeridianErrorEstimate e;
  e.raised = meridian_mesh_of_order(geometry, mesh, mesh.order + 1);
  e.raised_modes = solve_meridian_families(e.raised, modes, m1_loads ? m1_loads(e.raised) : Eigen::MatrixXd());
  const Eigen::Index K = modes.lambda.size();
  e.relative_error = Eigen::VectorXd::Constant(K, std::numeric_limits<double>::quiet_NaN());
  e.trusted.assign(std::size_t(K), 0);
  e.reason.assign(std::size_t(K), {});
  const std::string corners = corner_doubt(mesh, graded_order);
  for (Eigen::Index k = 0; k < K; ++k) {
    if (!std::isfinite(e.raised_modes.lambda[k])) {
      e.reason[std::size_t(k)] = "the order-raised solve has no partner for this mode";
      continue;
    }
    e.relative_error[k] = std::abs(modes.lambda[k] - e.raised_modes.lambda[k]) / modes.lambda[k];
    e.reason[std::size_t(k)] = corners;
    e.trusted[std::size_t(k)] = corners.empty();
  }
  return e;
}

}  // namespace sloshfem
