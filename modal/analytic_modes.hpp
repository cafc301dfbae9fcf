// Closed-form sloshing modes used as references (DESIGN.md section 6): the upright circular
// cylinder and the rectangular box with flat bottoms, and matching of computed modes to them by
// shape rather than by position in the sorted list.
#pragma once
#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace sloshfem {

// n-th positive zero (n >= 1) of J_m', by bracketing and bisection of (J_{m-1} - J_{m+1}) / 2.
double bessel_prime_zero(int m, int n);

// lambda_mn = (k/R) tanh(k h / R), k = bessel_prime_zero(m, n): cylinder radius R, depth h.
double cylinder_lambda(int m, int n, double radius, double depth);

// First-mode family lateral slosh mass ratio m_n / m_L = 2 R tanh(k h/R) / (k (k^2 - 1) h) of
// the (1, n) modes.
double cylinder_slosh_mass_ratio(int n, double radius, double depth);

// lambda_ij = k tanh(k h), k = pi sqrt((i/a)^2 + (j/b)^2): box a x b, depth h.
double box_lambda(int i, int j, double a, double b, double depth);

// Cylinder mode shapes J_m(k r/R) cos(m phi), J_m(k r/R) sin(m phi) (one column for m = 0) at
// surface points given in axis-local coordinates (local n_G x 2: x, y about the axis).
Eigen::MatrixXd cylinder_mode_shapes(int m, int n, double radius, const Eigen::MatrixXd& local);

// Box mode shape cos(i pi x/a) cos(j pi y/b) at points local n_G x 2 with x in [0, a], y in [0, b].
Eigen::MatrixXd box_mode_shape(int i, int j, double a, double b, const Eigen::MatrixXd& local);

// Index of the column of zeta (n_G x N, M_G-orthonormal) with the largest M_G-energy fraction in
// the span of `shapes` (n_G x k), and that fraction in [0, 1].
std::pair<int, double> best_matching_mode(const Eigen::MatrixXd& zeta, const Eigen::SparseMatrix<double>& M_G,
                                          const Eigen::MatrixXd& shapes);

}  // namespace sloshfem
