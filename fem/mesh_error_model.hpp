// Error model of the graded meshes of fem/mesh_sizing.hpp, measured on the meshes themselves
// (docs/performance.md): the worst relative eigenvalue error of the first N sloshing modes is
// coefficient (k_N h_s)^order, h_s the free-surface edge length and k_N the Weyl estimate of the
// N-th wavenumber (weyl_wavenumber).
#pragma once

namespace sloshfem {

struct GradedErrorModel {
  double coefficient = 0.0;
  double order = 0.0;
};

// P2: fitted on upright cylinders at h/R = 0.5, 1, 2 (0.0153 to 0.0162) and a 2 x 1 box (0.0102),
// surface sizes 0.023 to 0.047: the largest coefficient, and the order observed between three
// cylinder meshes (P2 on exact geometry).
inline constexpr double kGradedErrorCoefficient = 0.0165;
inline constexpr double kGradedErrorOrder = 4.0;
// P3 (curved, with the mean-offset shift of the wall nodes, fem/fe_space.hpp): order 6, as on flat
// walls (P3Modes.CylinderEigenvaluesConvergeAtOrderSix). Coefficient measured on the cylinder
// R = h = 1 (benchmarks/convergence_p3_cylinder.py, worst error over the first ten modes against
// (k/R) tanh(k h/R), k_N = 5.708): 3.3e-4 at h_s = 0.0946 (27,992 dofs, 8.1e-6) and 4.2e-4 at
// h_s = 0.0532 (106,869 dofs, 3.3e-7); the largest, rounded up.
inline constexpr double kGradedErrorCoefficientP3 = 4.5e-4;
inline constexpr double kGradedErrorOrderP3 = 6.0;
// The sizing aims at this fraction of the target: the mesh-to-mesh scatter of unstructured meshes
// is a few %, and tanks off the calibration set may sit a little above it.
inline constexpr double kAccuracyMargin = 0.85;

// The model of an element order (1 and 2 share P2's: P1 meshes are sized as P2 ones).
constexpr GradedErrorModel graded_error_model(int order) {
  return order == 3 ? GradedErrorModel{kGradedErrorCoefficientP3, kGradedErrorOrderP3}
                    : GradedErrorModel{kGradedErrorCoefficient, kGradedErrorOrder};
}

}  // namespace sloshfem
