#include "io/formats/body_block.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>

#include "fem/number_format.hpp"
#include "io/formats/input_limits.hpp"

namespace sloshfem {

RigidBody read_body_block(const yaml::Reader& r, const YAML::Node& node) {
  const std::string expected = "a map {mass, cg, inertia}";
  r.check_map(node, "body", {"mass", "cg", "inertia"}, expected);
  RigidBody b;
  b.mass = r.positive_in_range(r.required(node, "body", "mass", "a mass > 0 in kg"), "body.mass", limits::kMass,
                               "a mass > 0 in kg");
  b.cg = r.point(r.required(node, "body", "cg", "a list of 3 numbers [x, y, z]"), "body.cg");
  const std::string spd = "a symmetric positive definite 3x3 matrix [[...], [...], [...]] in kg m^2";
  const YAML::Node rows = r.required(node, "body", "inertia", spd);
  const Eigen::Matrix3d inertia = r.matrix3(rows, "body.inertia", spd);
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j)
      r.in_range(rows[i][j], yaml::element(yaml::element("body.inertia", i), j), limits::kInertia,
                 "an inertia entry in kg m^2");
  // Hand-typed tensors repeat the same digits: allow only rounding-level asymmetry.
  const double scale = inertia.cwiseAbs().maxCoeff();
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j)
      if (std::abs(inertia(i, j) - inertia(j, i)) > 1e-9 * scale)
        r.fail("body.inertia",
               "the matrix is not symmetric: [" + std::to_string(i) + "][" + std::to_string(j) +
                   "] = " + yaml::describe(rows[i][j]) + " but [" + std::to_string(j) + "][" + std::to_string(i) +
                   "] = " + yaml::describe(rows[j][i]),
               spd);
  b.inertia = 0.5 * (inertia + inertia.transpose());
  const double smallest = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(b.inertia, Eigen::EigenvaluesOnly)
                              .eigenvalues()
                              .minCoeff();
  if (smallest <= 1e-12 * scale) {
    r.fail("body.inertia", "the matrix is not positive definite: smallest eigenvalue " + format_number(smallest),
           spd);
  }
  return b;
}

}  // namespace sloshfem
