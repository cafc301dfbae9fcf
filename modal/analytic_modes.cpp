#include "modal/analytic_modes.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

namespace sloshfem {
namespace {

double bessel_j_prime(int m, double x) {
  if (m == 0) return -std::cyl_bessel_j(1.0, x);
  return 0.5 * (std::cyl_bessel_j(double(m - 1), x) - std::cyl_bessel_j(double(m + 1), x));
}

}  // namespace

double bessel_prime_zero(int m, int n) {
  if (m < 0 || n < 1) throw std::invalid_argument("bessel_prime_zero: need m >= 0, n >= 1");
  // Zeros of J_m' are separated by about pi; a step of 0.05 cannot skip one.
  const double step = 0.05;
  double a = 1e-6, fa = bessel_j_prime(m, a);
  int found = 0;
  for (double b = a + step;; b += step) {
    const double fb = bessel_j_prime(m, b);
    if (fa != 0 && (fa < 0) != (fb < 0)) {
      if (++found == n) {
        double lo = a, hi = b, flo = fa;
        for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
          const double mid = 0.5 * (lo + hi), fm = bessel_j_prime(m, mid);
          if ((fm < 0) == (flo < 0)) {
            lo = mid;
            flo = fm;
          } else {
            hi = mid;
          }
        }
        return 0.5 * (lo + hi);
      }
    }
    a = b;
    fa = fb;
  }
}

double cylinder_lambda(int m, int n, double radius, double depth) {
  const double k = bessel_prime_zero(m, n);
  return k / radius * std::tanh(k * depth / radius);
}

double cylinder_slosh_mass_ratio(int n, double radius, double depth) {
  const double k = bessel_prime_zero(1, n);
  return 2.0 * radius * std::tanh(k * depth / radius) / (k * (k * k - 1.0) * depth);
}

double box_lambda(int i, int j, double a, double b, double depth) {
  const double k = M_PI * std::hypot(i / a, j / b);
  return k * std::tanh(k * depth);
}

Eigen::MatrixXd cylinder_mode_shapes(int m, int n, double radius, const Eigen::MatrixXd& local) {
  const double k = bessel_prime_zero(m, n);
  Eigen::MatrixXd shapes(local.rows(), m == 0 ? 1 : 2);
  for (Eigen::Index i = 0; i < local.rows(); ++i) {
    const double r = std::hypot(local(i, 0), local(i, 1)), phi = std::atan2(local(i, 1), local(i, 0));
    const double radial = std::cyl_bessel_j(double(m), k * r / radius);
    shapes(i, 0) = radial * std::cos(m * phi);
    if (m > 0) shapes(i, 1) = radial * std::sin(m * phi);
  }
  return shapes;
}

Eigen::MatrixXd box_mode_shape(int i, int j, double a, double b, const Eigen::MatrixXd& local) {
  Eigen::MatrixXd shape(local.rows(), 1);
  for (Eigen::Index p = 0; p < local.rows(); ++p)
    shape(p, 0) = std::cos(i * M_PI * local(p, 0) / a) * std::cos(j * M_PI * local(p, 1) / b);
  return shape;
}

std::pair<int, double> best_matching_mode(const Eigen::MatrixXd& zeta, const Eigen::SparseMatrix<double>& M_G,
                                          const Eigen::MatrixXd& shapes) {
  // Energy fraction of zeta_n in span(shapes): zeta^T M F (F^T M F)^-1 F^T M zeta (zeta M-unit).
  const Eigen::MatrixXd MF = M_G * shapes;
  const Eigen::LDLT<Eigen::MatrixXd> gram(shapes.transpose() * MF);
  const Eigen::MatrixXd projections = MF.transpose() * zeta;  // k x N
  int best = -1;
  double best_fraction = -1.0;
  for (Eigen::Index n = 0; n < zeta.cols(); ++n) {
    const double fraction = projections.col(n).dot(gram.solve(projections.col(n)));
    if (fraction > best_fraction) {
      best_fraction = fraction;
      best = int(n);
    }
  }
  return {best, best_fraction};
}

}  // namespace sloshfem
