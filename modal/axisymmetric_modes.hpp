// Sloshing modes of a tank of revolution with its axis along gravity, by azimuthal number m
// (`sloshing-classique` separated in theta): for each m the meridian Steklov problem
// a_m(u, v) = lambda int_Gamma0 u v r dr (fem/meridian_fe.hpp), merged and sorted, and their
// 3-D modal quantities (docs/theory.md, section 2) with the theta integrals done analytically. A mode
// with m >= 1 is the exact pair u(r, z) (cos(m theta), sin(m theta)).
#pragma once
#include <Eigen/Core>

#include "fem/meridian_mesh.hpp"
#include "modal/sloshing_modes.hpp"

namespace sloshfem {

// Options (defaults in brackets).
struct MeridianModeOptions {
  int count = 10;            // 3-D modes wanted besides the constant, a cos/sin pair counting 2 [10]
  int max_m = 200;           // largest azimuthal number tried [200]
  // Azimuthal numbers solved at once, each with factors of its own: 1, or 2 and more for two (the
  // modes do not depend on it) [2].
  int threads = 2;
  // #N x k node loads f for the unshifted m = 1 problem a_1(u, v) = f(v) on the nodes off the
  // axis, solved with the m = 1 factor of the eigen-solve (MeridianModes::m1_solutions) [none].
  Eigen::MatrixXd m1_loads;
};

// Distinct meridian modes, ascending in lambda.
struct MeridianModes {
  Eigen::VectorXd lambda;        // K, omega^2 / g [1/m]
  Eigen::VectorXi m;             // K azimuthal numbers
  Eigen::VectorXi radial_index;  // K: 0 for the lowest mode of its m, 1 for the next, ...
  Eigen::MatrixXd u;             // #N x K meridian potentials, int_Gamma0 u^2 r dr = 1, 0 on the axis for m >= 1
  double max_relative_residual = 0.0;  // max |A u - lambda B u| / (lambda |B u|) over the modes
  int operator_applications = 0;     // factorisations, one per azimuthal number
  // #N x k solutions of a_1(u, v) = f(v) for the columns f of MeridianModeOptions::m1_loads (zero on
  // the axis); empty when none were asked for or m = 1 was not solved.
  Eigen::MatrixXd m1_solutions;
};

// Lowest modes of every m needed for options.count 3-D modes (the last pair completed).
// Throws NumericalError when a surface eigenproblem fails or m = 0 has no exact constant mode.
MeridianModes solve_meridian_modes(const MeridianMesh& mesh, const MeridianModeOptions& options);

// The eigenvalues of `mesh` for the (m, radial index) families of `like`, column for column (NaN
// where the mesh holds fewer modes of that m) and their potentials u (zero columns there). The
// partner solve of the error estimate, whose shapes also give the shape-dependent bars (modal/meridian_estimate.hpp).
// m1_loads as MeridianModeOptions::m1_loads; threads as MeridianModeOptions::threads.
MeridianModes solve_meridian_families(const MeridianMesh& mesh, const MeridianModes& like,
                                      const Eigen::MatrixXd& m1_loads = {}, int threads = 2);

// Number of 3-D modes of the meridian modes: 1 per m = 0 mode, 2 per m >= 1 mode.
int three_d_mode_count(const MeridianModes& modes);

// The 3-D modes of the meridian modes, in the order of SloshModes (a pair: cos then sin), with
// their modal quantities in body axes: c_alpha = rho int_Gamma0 zeta alpha, alpha = x - x0
// (x0 on the axis at Gamma0), nonzero only for m = 1 (along e1 for cos, e2 for sin).
// Zeta is normalised in 3-D: int_Gamma0 zeta^2 = 1.
struct MeridianModeExpansion {
  Eigen::VectorXi meridian_index;  // N 3-D modes -> column of MeridianModes
  Eigen::VectorXi sine;            // N: 0 cos(m theta), 1 sin(m theta)
  Eigen::VectorXd amplitude;       // N: factor c_m on u (1/sqrt(2 pi) for m = 0, 1/sqrt(pi) else)
  Eigen::VectorXd first_moment;    // N: int_Gamma0 u r^2 dr of the meridian mode (m = 1 coupling)
  SloshModes modes;                // lambda, group, azimuthal; zeta and potential left empty
  ModalQuantities quantities;
};
MeridianModeExpansion expand_meridian_modes(const MeridianModes& modes, const MeridianMesh& mesh, double rho, double g);

}  // namespace sloshfem
