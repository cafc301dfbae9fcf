// Error estimate of the meridian eigenvalues (the covering loop of the meridian path): every mode
// of the order-p section is compared with the same (m, radial index) mode of the order-(p + 1)
// solve on the same triangulation (fem/meridian_mesh.hpp meridian_mesh_of_order),
//   estimate = |lambda_p - lambda_(p+1)| / lambda_p.
// On a mesh in the asymptotic range, graded towards its singular corners for order p + 1, the
// error of the raised solve is a factor (k h)^2 or more below that of order p, so the estimate is
// the error of lambda_p to within that factor, whatever the order observed between meshes (the
// Richardson estimate of three nested meshes needs the order, which singular corners and the
// pre-asymptotic high modes change). Where this cannot hold the mode is marked untrusted with
// the reason, and callers report that instead of a number.
#pragma once
#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "fem/geometry.hpp"
#include "fem/meridian_mesh.hpp"
#include "modal/axisymmetric_modes.hpp"

namespace sloshfem {

struct MeridianErrorEstimate {
  Eigen::VectorXd relative_error;   // per meridian mode (column of MeridianModes); NaN: no partner
  std::vector<char> trusted;        // per meridian mode
  std::vector<std::string> reason;  // per meridian mode: why it is not trusted (empty when trusted)
  MeridianMesh raised;              // the order-(p + 1) mesh
  MeridianModes raised_modes;       // its eigenvalues, column for column with the fine modes
  static constexpr const char* method = "order-raised solve (p -> p + 1 on the same triangulation)";
};

// Estimates of every mode of `modes` (solved on `mesh`): the raised solve computes the same
// (m, radial index) families (solve_meridian_families). A mode is untrusted when it has no
// partner, or when the mesh has a singular corner of exponent below
// p + 1 that was not graded for p + 1 (the raised solve then converges no faster than order p).
// m1_loads, when given, makes the node loads of the raised mesh whose unshifted m = 1 solutions
// raised_modes.m1_solutions then holds (MeridianModeOptions::m1_loads).
MeridianErrorEstimate estimate_meridian_errors(
    const TankGeometry& geometry, const MeridianMesh& mesh, const MeridianModes& modes, int graded_order,
    const std::function<Eigen::MatrixXd(const MeridianMesh&)>& m1_loads = {});

}  // namespace sloshfem
