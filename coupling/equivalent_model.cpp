// GCC 12 -O2 false -Wmaybe-uninitialized in Eigen 3.4's dense kernels (see coupled_modes.cpp); the
// pragma has to precede the first Eigen include, and Ceres includes Eigen.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <ceres/ceres.h>
#include <ceres/jet.h>
#pragma GCC diagnostic pop

#include "coupling/equivalent_model.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "fem/errors.hpp"

namespace sloshfem {

namespace {

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Mat3 = Eigen::Matrix<T, 3, 3>;
template <typename T>
using Mat6 = Eigen::Matrix<T, 6, 6>;

std::string format(const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  char buf[1024];
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  return buf;
}

template <typename T>
Mat3<T> cross_of(const Vec3<T>& v) {
  Mat3<T> m;
  m << T(0.0), -v.z(), v.y(), v.z(), T(0.0), -v.x(), -v.y(), v.x(), T(0.0);
  return m;
}

// The 21 entries (a <= b) of a symmetric 6 x 6 matrix.
struct Entry {
  int a, b;
};
const std::array<Entry, 21>& entries6() {
  static const std::array<Entry, 21> e = [] {
    std::array<Entry, 21> out{};
    int l = 0;
    for (int a = 0; a < 6; ++a)
      for (int b = a; b < 6; ++b) out[l++] = {a, b};
    return out;
  }();
  return e;
}
const std::array<Entry, 6>& entries3() {
  static const std::array<Entry, 6> e = {{{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}}};
  return e;
}
// J_0 parameters: xx, yy, zz, xy, xz, yz.
int j0_index(int a, int b) {
  if (a > b) std::swap(a, b);
  if (a == b) return a;
  if (a == 0) return b == 1 ? 3 : 4;
  return 5;
}
Eigen::Matrix3d j0_matrix(const double* p, double scale) {
  Eigen::Matrix3d J;
  J << p[0], p[3], p[4], p[3], p[1], p[5], p[4], p[5], p[2];
  return scale * J;
}

// Fixed structure of one oscillator (what the fit does not change).
struct Layout {
  bool pair = false;
  std::vector<int> modes;
  std::vector<Eigen::Vector3d> dirs;  // e (one) or (lateral_x, lateral_y)
  Eigen::Vector3d eperp = Eigen::Vector3d::Zero();  // up x e, offset direction (one-direction)
  std::string label;
  int size() const { return 4; }
};

struct Context {
  EquivalentModelType type = EquivalentModelType::kSpringMass;
  double mL = 0.0, g = 0.0, ell = 1.0, wref2 = 1.0;
  Eigen::Vector3d up, ex, ey, xF, xi;
  std::vector<Layout> layout;
};

// Physical values of an oscillator from its dimensionless parameters:
// spring-mass p = (m/m_L, omega/sqrt(g/l), h_mass/l, offset/l) (k = m omega^2 follows, positive with m
// and omega), pendulum p = (m/m_L, L/l, h_hinge/l, offset/l). A pair ("xy") has no offset; its p[3] is
// the frequency of the second direction (omega_y/sqrt(g/l) or L_y/l): a mesh splits the cos/sin
// partners of a tank of revolution slightly, and one mass with two springs (a pendulum on a gimbal
// whose two swing axes sit at heights L_x and L_y above the mass) keeps both frequencies exact. The
// frequency is a parameter of its own (not k with m) so that its bounds are box bounds: see the
// pole cells in fit_equivalent_model.
template <typename T>
struct Phys {
  T m;
  std::array<T, 2> w2, L;  // per direction of motion (one-direction: both the same)
  Vec3<T> r;               // mass rest position relative to x_F
};

template <typename T>
Phys<T> physical(const Context& c, const Layout& lay, const T* p) {
  Phys<T> o;
  o.m = p[0] * c.mL;
  const T h = p[2] * c.ell;
  Vec3<T> lateral = Vec3<T>::Zero();
  if (!lay.pair) lateral = lay.eperp.cast<T>() * (p[3] * c.ell);
  const T second = lay.pair ? p[3] : p[1];
  if (c.type == EquivalentModelType::kSpringMass) {
    o.w2 = {p[1] * p[1] * c.wref2, second * second * c.wref2};
    o.L = {c.g / o.w2[0], c.g / o.w2[1]};
    o.r = c.up.cast<T>() * h + lateral;
  } else {
    o.L = {p[1] * c.ell, second * c.ell};
    o.w2 = {c.g / o.L[0], c.g / o.L[1]};
    o.r = c.up.cast<T>() * (h - o.L[0]) + lateral;
  }
  return o;
}

// Contribution of one oscillator to D_mech about x_F, including its share of the fixed part
// (-m_n I in translation, +m_n [r_n x] in the first moment: m_0 = m_L - sum m_n, m_0 r_0 = -sum m_n r_n):
//   m [[-E, E [r x]], [-[r x] E, -[r x] P [r x]]] + m w2/(w2 - omega^2) sum_e V_e V_e^T,
//   E = sum_e e e^T, P = I - E, V_e = (e, (r + L up) x e). infinite: omega -> infinity (no pole term).
template <typename T>
Mat6<T> contribution(const Context& c, const Layout& lay, const Phys<T>& o, double omega2, bool infinite) {
  Eigen::Matrix3d E = Eigen::Matrix3d::Zero();
  for (const auto& e : lay.dirs) E += e * e.transpose();
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - E;
  const Mat3<T> X = cross_of<T>(o.r);
  const Mat3<T> Et = E.cast<T>();
  Mat6<T> C;
  C.template topLeftCorner<3, 3>() = -o.m * Et;
  C.template topRightCorner<3, 3>() = o.m * (Et * X);
  C.template bottomLeftCorner<3, 3>() = -o.m * (X * Et);
  C.template bottomRightCorner<3, 3>() = -o.m * (X * P.cast<T>() * X);
  if (!infinite)
    for (size_t k = 0; k < lay.dirs.size(); ++k) {
      const T f = o.m * o.w2[k] / (o.w2[k] - T(omega2));
      const Vec3<T> hinge = o.r + c.up.cast<T>() * o.L[k];
      Eigen::Matrix<T, 6, 1> V;
      V.template head<3>() = lay.dirs[k].cast<T>();
      V.template tail<3>() = hinge.cross(lay.dirs[k].cast<T>());
      C += f * (V * V.transpose());
    }
  return C;
}

// Free-surface stiffness of one oscillator: -m g L sum_e q_e q_e^T, q_e = e x up (rotation block).
template <typename T>
Mat3<T> static_contribution(const Context& c, const Layout& lay, const Phys<T>& o) {
  Mat3<T> K = Mat3<T>::Zero();
  for (size_t k = 0; k < lay.dirs.size(); ++k) {
    const Eigen::Vector3d q = lay.dirs[k].cross(c.up);
    K -= (o.m * c.g * o.L[k]) * (q * q.transpose()).cast<T>();
  }
  return K;
}

double entry_scale(const Context& c, int a, int b) {
  return c.mL * (a >= 3 ? c.ell : 1.0) * (b >= 3 ? c.ell : 1.0);
}

enum class RowKind { kFrequency, kHighFrequency, kStatic };

// One grid point (or limit) of the fit: weight * (D_mech - D) / scale entry-wise, 21 residuals
// (kStatic: the 6 entries of the rotation block of K_mech - K_s, scaled by m_L g l). Parameter
// blocks: one per oscillator, then J_0. Jacobians by forward-mode Jets per oscillator block (every
// residual is a sum of per-oscillator terms, so each block needs only its own 3-4 derivatives).
class GridResidual final : public ceres::CostFunction {
 public:
  GridResidual(const Context* ctx, RowKind kind, double omega2, const Matrix6d& target, double weight)
      : ctx_(ctx), kind_(kind), omega2_(omega2), target_(target), weight_(weight) {
    set_num_residuals(kind == RowKind::kStatic ? 6 : 21);
    for (const auto& lay : ctx->layout) mutable_parameter_block_sizes()->push_back(lay.size());
    mutable_parameter_block_sizes()->push_back(6);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    using J = ceres::Jet<double, 4>;
    const Context& c = *ctx_;
    const int nb = static_cast<int>(c.layout.size());
    const bool is_static = kind_ == RowKind::kStatic;
    const int nr = num_residuals();
    std::array<double, 21> value{};
    std::array<double, 21> scale{};
    for (int l = 0; l < nr; ++l) {
      const int a = is_static ? entries3()[l].a : entries6()[l].a;
      const int b = is_static ? entries3()[l].b : entries6()[l].b;
      scale[l] = is_static ? c.mL * c.g * c.ell : entry_scale(c, a, b);
      if (is_static) {
        value[l] = -target_(3 + a, 3 + b);
      } else {
        double constant = 0.0;
        if (a < 3 && a == b) constant = c.mL;
        if (a >= 3) constant = parameters[nb][j0_index(a - 3, b - 3)] * c.mL * c.ell * c.ell;
        value[l] = constant - target_(a, b);
      }
    }
    for (int i = 0; i < nb; ++i) {
      const Layout& lay = c.layout[i];
      const int size = lay.size();
      J p[4];
      for (int j = 0; j < size; ++j) p[j] = J(parameters[i][j], j);
      for (int j = size; j < 4; ++j) p[j] = J(0.0);
      const Phys<J> o = physical<J>(c, lay, p);
      if (!ceres::isfinite(o.w2[0]) || !ceres::isfinite(o.w2[1]) || !(o.m.a > 0.0)) return false;
      if (is_static) {
        const Mat3<J> K = static_contribution<J>(c, lay, o);
        for (int l = 0; l < nr; ++l) {
          const J& v = K(entries3()[l].a, entries3()[l].b);
          value[l] += v.a;
          if (jacobians && jacobians[i])
            for (int j = 0; j < size; ++j) jacobians[i][l * size + j] = weight_ * v.v[j] / scale[l];
        }
      } else {
        for (const J& w2 : o.w2)
          if (kind_ == RowKind::kFrequency && std::abs(w2.a - omega2_) <= 1e-14 * w2.a) return false;
        const Mat6<J> C = contribution<J>(c, lay, o, omega2_, kind_ == RowKind::kHighFrequency);
        for (int l = 0; l < nr; ++l) {
          const J& v = C(entries6()[l].a, entries6()[l].b);
          value[l] += v.a;
          if (jacobians && jacobians[i])
            for (int j = 0; j < size; ++j) jacobians[i][l * size + j] = weight_ * v.v[j] / scale[l];
        }
      }
    }
    for (int l = 0; l < nr; ++l) {
      residuals[l] = weight_ * value[l] / scale[l];
      if (!std::isfinite(residuals[l])) return false;
    }
    if (jacobians && jacobians[nb]) {
      std::fill(jacobians[nb], jacobians[nb] + std::ptrdiff_t(6) * nr, 0.0);
      if (!is_static)
        for (int l = 0; l < nr; ++l) {
          const int a = entries6()[l].a, b = entries6()[l].b;
          if (a >= 3) jacobians[nb][l * 6 + j0_index(a - 3, b - 3)] = weight_;  // scale = m_L l^2
        }
    }
    return true;
  }

 private:
  const Context* ctx_;
  RowKind kind_;
  double omega2_;
  Matrix6d target_;
  double weight_;
};

// Positive fixed mass in each lateral plane: penalty * max(0, sum_n m_n (e_n . e)^2 / m_L - 1) for
// e = lateral_x, lateral_y (an "xy" oscillator counts fully in both). This is what D_inf > 0 asks
// of the translation block m_L I - sum_n m_n E_n; the 3-D m_0 = m_L - sum m_n may be negative when
// one-direction oscillators of both directions carry more than half of m_L each (a shallow box, or
// a pair the mesh split). Zero, hence harmless, while both plane masses are positive.
class PlaneMassPenalty final : public ceres::CostFunction {
 public:
  PlaneMassPenalty(const Context* ctx, double penalty) : ctx_(ctx), penalty_(penalty) {
    set_num_residuals(2);
    for (const auto& lay : ctx->layout) mutable_parameter_block_sizes()->push_back(lay.size());
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const Context& c = *ctx_;
    const int nb = static_cast<int>(c.layout.size());
    double sum[2] = {0.0, 0.0};
    for (int i = 0; i < nb; ++i)
      for (int k = 0; k < 2; ++k) sum[k] += parameters[i][0] * weight(c.layout[i], k);
    for (int k = 0; k < 2; ++k) residuals[k] = sum[k] > 1.0 ? penalty_ * (sum[k] - 1.0) : 0.0;
    if (jacobians)
      for (int i = 0; i < nb; ++i)
        if (jacobians[i]) {
          const int size = c.layout[i].size();
          std::fill(jacobians[i], jacobians[i] + std::ptrdiff_t(2) * size, 0.0);
          for (int k = 0; k < 2; ++k)
            jacobians[i][std::ptrdiff_t(k) * size] = sum[k] > 1.0 ? penalty_ * weight(c.layout[i], k) : 0.0;
        }
    return true;
  }

 private:
  double weight(const Layout& lay, int k) const {
    if (lay.pair) return 1.0;
    const double d = lay.dirs[0].dot(k == 0 ? ctx_->ex : ctx_->ey);
    return d * d;
  }
  const Context* ctx_;
  double penalty_;
};

// u_xi = A u_c for the moment point c = x_F: D_c = A^T D_xi A, A = [[I, [ell0 x]], [0, I]].
Matrix6d shift_matrix(const Eigen::Vector3d& d) {
  Matrix6d A = Matrix6d::Identity();
  A.topRightCorner<3, 3>() = cross_matrix(d);
  return A;
}

Matrix6d scaled(const Context& c, const Matrix6d& D) {
  Matrix6d S = D;
  S.topRightCorner<3, 3>() /= c.ell;
  S.bottomLeftCorner<3, 3>() /= c.ell;
  S.bottomRightCorner<3, 3>() /= c.ell * c.ell;
  return S / c.mL;
}

// Everything the closed form, the fit and the report share.
struct Setup {
  Context ctx;
  DynamicMassModel dm;                   // D of the reduced model
  DynamicMassModel target;               // its part point-mass lateral oscillators can carry (the fit's target)
  Matrix6d A = Matrix6d::Identity();     // to the cg
  std::vector<double> pole_omega;        // significant poles of D, ascending
  std::vector<int> lateral, nonlateral;  // mode indices
  std::vector<int> dropped;
  double dropped_mass = 0.0;
  std::vector<double> mode_mass;         // |c_alpha_h|^2 / mu per mode
  std::vector<std::vector<double>> params;  // closed-form dimensionless parameters per oscillator
  std::array<double, 6> j0{};
  double max_height_consistency = 0.0;
  std::vector<std::string> notes;
};

Eigen::Vector3d lateral_axis(const Eigen::Vector3d& up) {
  Eigen::Vector3d ex = Eigen::Vector3d::UnitX() - up.x() * up;
  if (ex.norm() < 0.5) ex = Eigen::Vector3d::UnitY() - up.y() * up;
  return ex.normalized();
}

Matrix6d about_cg(const Setup& s, const DynamicMassModel& dm, double omega) {
  return s.A.transpose() * dynamic_mass(dm, omega) * s.A;
}
Matrix6d reference_about_cg(const Setup& s, double omega) { return about_cg(s, s.target, omega); }

// The lateral and pitch entries of a 6 x 6 matrix about x_F, the ones Dodge's models carry: in the
// frame (lateral_x, lateral_y, up), D_xx, D_yy, D_x,theta_y, D_y,theta_x (both triangles),
// D_theta_x theta_x, D_theta_y theta_y; the other entries of that 4 x 4 block couple the two
// lateral planes (zero by symmetry for tanks of revolution and boxes).
Eigen::Matrix4d lateral_pitch_entries(const Context& c, const Matrix6d& D) {
  Eigen::Matrix<double, 6, 4> P = Eigen::Matrix<double, 6, 4>::Zero();
  P.block<3, 1>(0, 0) = c.ex;
  P.block<3, 1>(0, 1) = c.ey;
  P.block<3, 1>(3, 2) = c.ex;
  P.block<3, 1>(3, 3) = c.ey;
  Eigen::Matrix4d mask = Eigen::Matrix4d::Identity();
  mask(0, 3) = mask(3, 0) = mask(1, 2) = mask(2, 1) = 1.0;
  return (P.transpose() * D * P).cwiseProduct(mask);
}

double pole_weight(const Setup& s, double omega) {
  double w = 1.0;
  for (double p : s.pole_omega) w = std::min(w, std::abs(p * p - omega * omega) / (p * p));
  return w;
}

// The horizontal part of mode n's force coupling c_alpha_n (normal to up) [kg/m].
Eigen::Vector3d lateral_coupling(const ReducedModel& r, int n, const Eigen::Vector3d& up) {
  const Eigen::Vector3d ca = r.c_alpha.row(n).transpose();
  return ca - ca.dot(up) * up;
}

Setup make_setup(const ReducedModel& r, const EquivalentModelOptions& opt) {
  if (!(r.liquid_mass > 0.0) || !(r.g > 0.0)) throw InputError("equivalent model: reduced model has no liquid (m_L, g)");
  if (opt.num_oscillators < -1) throw InputError("equivalent model: num_oscillators must be >= -1");
  if (opt.points_per_interval < 1) throw InputError("equivalent model: points_per_interval must be >= 1");
  if (!(opt.band_high > 1.0) || !(opt.band_low >= 0.0) || !(opt.band_low < 1.0))
    throw InputError("equivalent model: band_low must be in [0, 1) and band_high > 1");
  Setup s;
  Context& c = s.ctx;
  c.type = opt.type;
  c.mL = r.liquid_mass;
  c.g = r.g;
  c.up = r.up.normalized();
  c.ex = lateral_axis(c.up);
  c.ey = c.up.cross(c.ex);
  c.xi = r.xi;
  c.xF = r.xi + r.ell0;
  s.dm = dynamic_mass_model(r);
  s.A = shift_matrix(r.ell0);
  const int N = r.num_modes;

  // Length scale: radius of gyration of I_l about x_F (parallel-axis rule, valid for I_l).
  const Eigen::Matrix3d Il = r.liquid_rigid_mass.bottomRightCorner<3, 3>();
  const Eigen::Matrix3d Ic =
      Il - c.mL * (r.ell0.squaredNorm() * Eigen::Matrix3d::Identity() - r.ell0 * r.ell0.transpose());
  const double imax = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(0.5 * (Ic + Ic.transpose())).eigenvalues().maxCoeff();
  c.ell = imax > 0.0 ? std::sqrt(imax / c.mL) : (N > 0 ? r.g / (r.omega(0) * r.omega(0)) : 1.0);
  if (!(c.ell > 0.0) || !std::isfinite(c.ell)) c.ell = 1.0;
  c.wref2 = c.g / c.ell;

  // Significant poles and lateral modes.
  s.mode_mass.assign(N, 0.0);
  std::vector<double> sig_poles;
  for (int n = 0; n < N; ++n) {
    s.mode_mass[n] = lateral_coupling(r, n, c.up).squaredNorm() / r.modal_mass(n);
    const Vector6d wc = s.A.transpose() * s.dm.pole_vectors.col(n);
    const double residue = (wc.head<3>().squaredNorm() + wc.tail<3>().squaredNorm() / (c.ell * c.ell)) /
                           (r.modal_mass(n) * c.mL);
    const bool lateral = s.mode_mass[n] >= opt.min_slosh_mass_fraction * c.mL;
    const bool significant = residue >= opt.min_pole_residue;
    if (significant || lateral) sig_poles.push_back(r.omega(n));
    if (lateral)
      s.lateral.push_back(n);
    else if (significant)
      s.nonlateral.push_back(n);
  }
  std::sort(sig_poles.begin(), sig_poles.end());
  s.pole_omega = sig_poles;
  std::stable_sort(s.lateral.begin(), s.lateral.end(), [&](int a, int b) { return r.omega(a) < r.omega(b); });

  // Closed-form values per mode: direction, mass height from b_n, hinge height from w_n.
  struct ModeValues {
    Eigen::Vector3d e;
    double mass, w2, L, mass_height, hinge_height, mass_offset, hinge_offset;
  };
  auto mode_values = [&](int n) {
    ModeValues v;
    const Eigen::Vector3d cah = lateral_coupling(r, n, c.up);
    const double a = cah.norm();
    v.e = cah / a;
    v.mass = s.mode_mass[n];
    v.w2 = r.omega(n) * r.omega(n);
    v.L = c.g / v.w2;
    const Eigen::Vector3d eperp = c.up.cross(v.e);
    const Eigen::Vector3d rb = v.e.cross(Eigen::Vector3d(r.c_beta.row(n).transpose()) / a) - r.ell0;
    const Eigen::Vector3d Mw = (r.c_beta.row(n) - r.modal_mass(n) * r.c_tilde.row(n)).transpose() / a;
    const Eigen::Vector3d rw = v.e.cross(Mw) - r.ell0;
    v.mass_height = c.up.dot(rb);
    v.mass_offset = eperp.dot(rb);
    v.hinge_height = c.up.dot(rw);
    v.hinge_offset = eperp.dot(rw);
    s.max_height_consistency =
        std::max(s.max_height_consistency, std::abs(v.hinge_height - v.L - v.mass_height) / c.ell);
    return v;
  };

  // Group into oscillators.
  std::vector<std::pair<Layout, std::vector<ModeValues>>> groups;
  for (size_t i = 0; i < s.lateral.size(); ++i) {
    const int n = s.lateral[i];
    ModeValues v = mode_values(n);
    if (opt.merge_degenerate_pairs && i + 1 < s.lateral.size()) {
      const int m = s.lateral[i + 1];
      const ModeValues u = mode_values(m);
      const double gap = std::abs(r.omega(m) - r.omega(n)) / r.omega(n);
      const bool orthogonal = std::abs(u.e.dot(v.e)) <= 0.2;
      // One mass at one height stands for both members: only when they agree to 1e-6, else two
      // one-direction oscillators (exact) are kept.
      const bool equal_mass = std::abs(u.mass - v.mass) <= 1e-6 * std::max(u.mass, v.mass) &&
                              std::abs(u.mass_height - v.mass_height) <= 1e-6 * c.ell;
      // A split pair keeps one frequency per direction, so its members must move along lateral_x
      // and lateral_y (to 1e-4 rad: the misalignment goes to the unrepresentable part of D, which
      // is reported); an exactly degenerate pair is isotropic and may point anywhere.
      const bool v_is_x = std::abs(v.e.dot(c.ex)) >= std::abs(v.e.dot(c.ey));
      const ModeValues& vx = v_is_x ? v : u;
      const ModeValues& vy = v_is_x ? u : v;
      const bool aligned = gap <= 1e-12 || (std::abs(vx.e.dot(c.ey)) <= 1e-4 && std::abs(vy.e.dot(c.ex)) <= 1e-4);
      if (gap <= opt.degenerate_tolerance && orthogonal && equal_mass && aligned) {
        Layout lay;
        lay.pair = true;
        lay.modes = v_is_x ? std::vector<int>{n, m} : std::vector<int>{m, n};
        lay.dirs = {c.ex, c.ey};
        lay.label = "xy";
        if (gap > 0.0)
          s.notes.push_back(format("modes %d and %d form one \"xy\" oscillator with one frequency per direction: "
                                   "omega %.9g and %.9g rad/s (relative gap %.2e), slosh masses %.9g and %.9g kg "
                                   "(one mass: their mean)",
                                   n + 1, m + 1, r.omega(n), r.omega(m), gap, v.mass, u.mass));
        groups.push_back({lay, {vx, vy}});
        ++i;
        continue;
      }
    }
    Layout lay;
    const bool is_x = std::abs(v.e.dot(c.ex)) >= std::abs(v.e.dot(c.ey));
    const double sign = (is_x ? v.e.dot(c.ex) : v.e.dot(c.ey)) < 0.0 ? -1.0 : 1.0;
    v.e *= sign;  // offsets flip with e
    v.mass_offset *= sign;
    v.hinge_offset *= sign;
    lay.modes = {n};
    lay.dirs = {v.e};
    lay.eperp = c.up.cross(v.e);
    lay.label = is_x ? "x" : "y";
    groups.push_back({lay, {v}});
  }
  // A pair has one mass at the mass-weighted mean height (and no offset); frequencies stay per direction.
  struct GroupMass {
    double mass, height, offset;
  };
  auto group_mass = [](const std::vector<ModeValues>& vals) {
    GroupMass g{0.0, 0.0, 0.0};
    double msum = 0.0;
    for (const auto& v : vals) {
      msum += v.mass;
      g.height += v.mass * v.mass_height;
      g.offset += v.mass * v.mass_offset;
    }
    g.mass = msum / vals.size();
    g.height /= msum;
    g.offset /= msum;
    return g;
  };

  // The fit's target: the reduced model restricted to what the oscillators can represent. A
  // one-direction mode keeps the horizontal part of c_alpha (along its e) and the part of c_beta
  // normal to e; the moment about e itself (roll about the force direction: zero where symmetry or
  // the closed forms apply, mesh noise on a tank of revolution) is removed. A pair's members get the
  // pair's mean mass and height and the directions lateral_x, lateral_y exactly. c_tilde is
  // c_alpha x up / rho. Modes without lateral slosh mass are removed. Fitting D itself would let these
  // parts (1e-7..1e-5 of D on FE meshes) pull every parameter away from the exact modal values.
  {
    ReducedModel rep = r;
    rep.c_alpha.setZero();
    rep.c_beta.setZero();
    rep.c_tilde.setZero();
    for (const auto& [lay, vals] : groups) {
      const GroupMass gm = group_mass(vals);
      for (size_t k = 0; k < lay.modes.size(); ++k) {
        const int n = lay.modes[k];
        const Eigen::Vector3d e = lay.dirs[k];
        Eigen::Vector3d ca, cb;
        if (lay.pair) {
          const double a = std::sqrt(gm.mass * r.modal_mass(n));
          ca = a * e;
          cb = a * (r.ell0 + gm.height * c.up).cross(e);
        } else {
          ca = lateral_coupling(r, n, c.up);
          cb = r.c_beta.row(n).transpose();
          cb -= cb.dot(e) * e;
        }
        rep.c_alpha.row(n) = ca.transpose();
        rep.c_beta.row(n) = cb.transpose();
        rep.c_tilde.row(n) = (ca.cross(c.up) / r.density).transpose();
      }
    }
    s.target = dynamic_mass_model(rep);
  }

  const int keep = opt.num_oscillators < 0 ? static_cast<int>(groups.size())
                                           : std::min<int>(opt.num_oscillators, static_cast<int>(groups.size()));
  for (int i = keep; i < static_cast<int>(groups.size()); ++i)
    for (int n : groups[i].first.modes) {
      s.dropped.push_back(n);
      s.dropped_mass += s.mode_mass[n];
    }
  groups.resize(keep);

  // Dimensionless closed-form parameters.
  for (auto& [lay, vals] : groups) {
    const GroupMass gm = group_mass(vals);
    const double m = gm.mass, hm = gm.height, om = gm.offset;
    const ModeValues& first = vals.front();
    const ModeValues& second = vals.back();
    std::vector<double> p(lay.size());
    p[0] = m / c.mL;
    if (c.type == EquivalentModelType::kSpringMass) {
      p[1] = std::sqrt(first.w2 / c.wref2);
      p[2] = hm / c.ell;
      p[3] = lay.pair ? std::sqrt(second.w2 / c.wref2) : om / c.ell;
    } else {
      p[1] = first.L / c.ell;
      p[2] = (hm + first.L) / c.ell;
      p[3] = lay.pair ? second.L / c.ell : first.hinge_offset / c.ell;
    }
    c.layout.push_back(lay);
    s.params.push_back(p);
  }

  // J_0 from the rotation block of D_inf about x_F minus the oscillators' rigid rotation parts.
  const Matrix6d Dinf = s.A.transpose() * s.target.high_frequency_mass * s.A;
  Eigen::Matrix3d J0 = Dinf.bottomRightCorner<3, 3>();
  for (size_t i = 0; i < c.layout.size(); ++i) {
    const Phys<double> o = physical<double>(c, c.layout[i], s.params[i].data());
    J0 -= contribution<double>(c, c.layout[i], o, 0.0, true).bottomRightCorner<3, 3>();
  }
  J0 = 0.5 * (J0 + J0.transpose()) / (c.mL * c.ell * c.ell);
  s.j0 = {J0(0, 0), J0(1, 1), J0(2, 2), J0(0, 1), J0(0, 2), J0(1, 2)};
  return s;
}

EquivalentModel build_model(const Setup& s, const ReducedModel& r, const EquivalentModelOptions& opt,
                            const std::vector<std::vector<double>>& params, const std::array<double, 6>& j0) {
  const Context& c = s.ctx;
  EquivalentModel m;
  m.type = c.type;
  m.liquid_mass = c.mL;
  m.g = c.g;
  m.up = c.up;
  m.lateral_x = c.ex;
  m.lateral_y = c.ey;
  m.liquid_cg = c.xF;
  if (opt.bottom) m.cg_above_bottom = c.up.dot(c.xF - *opt.bottom);
  m.load_point = c.xi;
  m.gravity_stiffness = r.gravity_stiffness;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // sum m_n r_n about x_F
  double msum = 0.0;
  for (size_t i = 0; i < c.layout.size(); ++i) {
    const Layout& lay = c.layout[i];
    const Phys<double> o = physical<double>(c, lay, params[i].data());
    EquivalentOscillator osc;
    osc.direction = lay.label;
    osc.modes = lay.modes;
    osc.axis = lay.dirs[0];
    osc.mass = o.m;
    osc.omega = std::sqrt(o.w2[0]);
    osc.stiffness = o.m * o.w2[0];
    osc.length = o.L[0];
    osc.mass_height = c.up.dot(o.r);
    osc.hinge_height = osc.mass_height + o.L[0];
    osc.lateral_offset = lay.pair ? 0.0 : lay.eperp.dot(o.r);
    osc.mass_position = c.xF + o.r;
    osc.hinge_position = osc.mass_position + o.L[0] * c.up;
    osc.omega_y = std::sqrt(o.w2[1]);
    osc.stiffness_y = o.m * o.w2[1];
    osc.length_y = o.L[1];
    osc.hinge_height_y = osc.mass_height + o.L[1];
    osc.hinge_position_y = osc.mass_position + o.L[1] * c.up;
    moment += o.m * o.r;
    msum += o.m;
    m.oscillators.push_back(osc);
  }
  m.fixed_mass = c.mL - msum;
  m.plane_fixed_mass = Eigen::Vector2d::Constant(c.mL);
  for (const auto& o : m.oscillators)
    for (int k = 0; k < 2; ++k) {
      const double d = o.direction == "xy" ? 1.0 : o.axis.dot(k == 0 ? c.ex : c.ey);
      m.plane_fixed_mass(k) -= o.mass * d * d;
    }
  m.fixed_inertia_about_cg = j0_matrix(j0.data(), c.mL * c.ell * c.ell);
  const Eigen::Vector3d p0 = -moment;  // m_0 r_0
  if (std::abs(m.fixed_mass) > 1e-12 * c.mL) {
    const Eigen::Vector3d r0 = p0 / m.fixed_mass;
    m.fixed_position = c.xF + r0;
    m.fixed_inertia =
        m.fixed_inertia_about_cg - m.fixed_mass * (r0.squaredNorm() * Eigen::Matrix3d::Identity() - r0 * r0.transpose());
  } else {
    m.fixed_position = c.xF;
    m.fixed_inertia = m.fixed_inertia_about_cg;
  }
  m.fixed_height = c.up.dot(m.fixed_position - c.xF);
  return m;
}

// Deterministic +- pattern for initial_perturbation.
double pattern(int k) {
  static const double p[] = {0.9, -0.6, 0.75, -1.0, 0.5, -0.8, 1.0, -0.45, 0.65, -0.7};
  return p[k % 10];
}

}  // namespace

const char* to_string(EquivalentModelType type) {
  return type == EquivalentModelType::kSpringMass ? "spring_mass" : "pendulum";
}

double EquivalentModel::total_mass() const {
  double m = fixed_mass;
  for (const auto& o : oscillators) m += o.mass;
  return m;
}

std::optional<double> EquivalentModel::above_bottom(double height_above_cg) const {
  if (!cg_above_bottom) return std::nullopt;
  return height_above_cg + *cg_above_bottom;
}

namespace {

Matrix6d point_mass(double m, const Eigen::Vector3d& r, const Eigen::Matrix3d& proj) {
  Eigen::Matrix<double, 3, 6> T;
  T.leftCols<3>() = Eigen::Matrix3d::Identity();
  T.rightCols<3>() = -cross_matrix(r);
  return m * T.transpose() * proj * T;
}

Matrix6d rigid_parts(const EquivalentModel& model, const Eigen::Vector3d& point) {
  Matrix6d D = point_mass(model.fixed_mass, model.fixed_position - point, Eigen::Matrix3d::Identity());
  D.bottomRightCorner<3, 3>() += model.fixed_inertia;
  for (const auto& o : model.oscillators) {
    Eigen::Matrix3d E = o.axis * o.axis.transpose();
    if (o.direction == "xy") E = Eigen::Matrix3d::Identity() - model.up * model.up.transpose();
    D += point_mass(o.mass, o.mass_position - point, Eigen::Matrix3d::Identity() - E);
  }
  return D;
}

// One direction of motion of an oscillator: its unit direction, frequency, length and hinge.
struct Swing {
  Eigen::Vector3d e;
  double omega, length;
  Eigen::Vector3d hinge;
};

std::vector<Swing> swings(const EquivalentModel& model, const EquivalentOscillator& o) {
  if (o.direction == "xy")
    return {{model.lateral_x, o.omega, o.length, o.hinge_position},
            {model.lateral_y, o.omega_y, o.length_y, o.hinge_position_y}};
  return {{o.axis, o.omega, o.length, o.hinge_position}};
}

}  // namespace

Matrix6d mechanical_high_frequency_mass(const EquivalentModel& model, const Eigen::Vector3d& point) {
  return rigid_parts(model, point);
}

Matrix6d mechanical_dynamic_mass(const EquivalentModel& model, double omega, const Eigen::Vector3d& point) {
  if (!std::isfinite(omega)) throw InputError("mechanical dynamic mass: omega must be finite");
  const double w2 = omega * omega;
  Matrix6d D = rigid_parts(model, point);
  for (size_t n = 0; n < model.oscillators.size(); ++n) {
    const auto& o = model.oscillators[n];
    for (const Swing& swing : swings(model, o)) {
      const double p2 = swing.omega * swing.omega;
      if (std::abs(p2 - w2) <= 1e-12 * p2)
        throw NumericalError("mechanical dynamic mass: omega = " + std::to_string(omega) +
                             " rad/s is a frequency of oscillator " + std::to_string(n + 1));
      Vector6d V;
      V << swing.e, (swing.hinge - point).cross(swing.e);
      D += (o.mass * p2 / (p2 - w2)) * (V * V.transpose());
    }
  }
  return D;
}

Matrix6d mechanical_static_stiffness(const EquivalentModel& model) {
  Matrix6d K = Matrix6d::Zero();
  if (model.gravity_stiffness) {
    Eigen::Vector3d moment = model.fixed_mass * (model.fixed_position - model.load_point);
    for (const auto& o : model.oscillators) moment += o.mass * (o.mass_position - model.load_point);
    K.bottomRightCorner<3, 3>() = gravity_rotation_stiffness(1.0, -model.g * model.up, moment);
  }
  for (const auto& o : model.oscillators)
    for (const Swing& swing : swings(model, o)) {
      const Eigen::Vector3d q = swing.e.cross(model.up);
      K.bottomRightCorner<3, 3>() -= o.mass * model.g * swing.length * q * q.transpose();
    }
  return K;
}

EquivalentModel closed_form_equivalent_model(const ReducedModel& reduced, const EquivalentModelOptions& options) {
  const Setup s = make_setup(reduced, options);
  return build_model(s, reduced, options, s.params, s.j0);
}

EquivalentModelFit fit_equivalent_model(const LiquidCoupling& coupling, const EquivalentModelOptions& options) {
  const int N = options.num_modes < 0 ? static_cast<int>(coupling.lambda.size()) : options.num_modes;
  return fit_equivalent_model(build_reduced_model(coupling, N, options.gravity_stiffness), options);
}

EquivalentModelFit fit_equivalent_model(const ReducedModel& reduced, const EquivalentModelOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  Setup s = make_setup(reduced, options);
  const Context& c = s.ctx;
  EquivalentModelFit out;
  EquivalentModelSummary& sum = out.summary;
  sum.type = options.type;
  sum.reduced_modes = reduced.num_modes;
  sum.lateral_modes = static_cast<int>(s.lateral.size());
  sum.oscillators = static_cast<int>(c.layout.size());
  for (const auto& lay : c.layout) sum.pairs += lay.pair ? 1 : 0;
  sum.dropped_modes = s.dropped;
  sum.dropped_mass = s.dropped_mass;
  sum.nonlateral_modes = s.nonlateral;
  sum.length_scale = c.ell;
  sum.max_height_consistency = s.max_height_consistency;
  sum.fixed_frequencies = options.fix_frequencies;
  sum.notes = s.notes;
  out.closed_form = build_model(s, reduced, options, s.params, s.j0);

  // Band and grid: interior points of the intervals between consecutive significant poles.
  double wlo = 0.0, whi = 0.0;
  if (!c.layout.empty()) {
    wlo = options.band_low * out.closed_form.oscillators.front().omega;
    whi = options.band_high * out.closed_form.oscillators.back().omega;
  } else if (!s.pole_omega.empty()) {
    wlo = options.band_low * s.pole_omega.front();
    whi = options.band_high * s.pole_omega.front();
  } else {
    whi = options.band_high * std::sqrt(c.g / c.ell);
  }
  sum.band_low = wlo;
  sum.band_high = whi;
  std::vector<double> knots = {wlo};
  for (double p : s.pole_omega)
    if (p > wlo && p < whi && p > knots.back() * (1.0 + 1e-12)) knots.push_back(p);
  knots.push_back(whi);
  std::vector<double> grid;
  for (size_t k = 0; k + 1 < knots.size(); ++k) {
    const double a = knots[k], b = knots[k + 1];
    if (b - a < options.min_interval * b) continue;
    for (int j = 1; j <= options.points_per_interval; ++j)
      grid.push_back(a + (b - a) * j / (options.points_per_interval + 1.0));
  }
  sum.fit_omegas = grid;
  sum.frequencies = static_cast<int>(grid.size()) + (options.include_limits ? 2 : 0);

  // Parameters (with the optional perturbation of the start).
  std::vector<std::vector<double>> params = s.params;
  std::array<double, 6> j0 = s.j0;
  if (options.initial_perturbation != 0.0) {
    const double d = options.initial_perturbation;
    int k = 0;
    for (size_t i = 0; i < params.size(); ++i) {
      auto& p = params[i];
      p[0] *= 1.0 + d * pattern(k++);
      p[1] *= 1.0 + d * pattern(k++);
      p[2] += d * pattern(k++);
      if (c.layout[i].pair)
        p[3] *= 1.0 + d * pattern(k++);
      else
        p[3] += d * pattern(k++);
    }
    const double jscale = std::abs(j0[0]) + std::abs(j0[1]) + std::abs(j0[2]);
    for (auto& v : j0) v += d * jscale * pattern(k++) / 3.0;
  }

  // Pole cells: (largest grid frequency below the oscillator's lowest mode, smallest above its highest).
  std::vector<std::pair<double, double>> cells;
  for (const auto& lay : c.layout) {
    double plo = reduced.omega(lay.modes.front()), phi = plo;
    for (int n : lay.modes) {
      plo = std::min(plo, reduced.omega(n));
      phi = std::max(phi, reduced.omega(n));
    }
    double lo = 0.0, hi = std::numeric_limits<double>::infinity();
    for (double w : grid) {
      if (w < plo) lo = std::max(lo, w);
      if (w > phi) hi = std::min(hi, w);
    }
    cells.push_back({lo, hi});
  }
  sum.frequency_cells = cells;
  std::vector<std::pair<double, double>> bounds;  // of p[1], per oscillator

  if (options.fit) {
    ceres::Problem problem;
    std::vector<double*> blocks;
    blocks.reserve(params.size() + 1);
    for (auto& p : params) blocks.push_back(p.data());
    blocks.push_back(j0.data());
    auto add_row = [&](RowKind kind, double omega, const Matrix6d& target, double weight) {
      problem.AddResidualBlock(new GridResidual(&c, kind, omega * omega, target, weight), nullptr, blocks);
    };
    for (double w : grid) add_row(RowKind::kFrequency, w, reference_about_cg(s, w), pole_weight(s, w));
    if (options.include_limits) {
      add_row(RowKind::kFrequency, 0.0, reference_about_cg(s, 0.0), 1.0);
      add_row(RowKind::kHighFrequency, 0.0, s.A.transpose() * s.target.high_frequency_mass * s.A, 1.0);
    }
    if (options.static_weight > 0.0) {
      // Target: the free-surface part of K_s (its K_tt part is reproduced by construction).
      Matrix6d target = s.target.static_stiffness;
      target.bottomRightCorner<3, 3>() -= reduced.rotation_stiffness;
      add_row(RowKind::kStatic, 0.0, target, options.static_weight);
    }
    if (!c.layout.empty()) {
      std::vector<double*> osc_blocks(blocks.begin(), blocks.end() - 1);
      problem.AddResidualBlock(new PlaneMassPenalty(&c, 1e4), nullptr, osc_blocks);
    }
    // Bounds: m_n / m_L in [min_mass_fraction, 1]; omega_n (spring-mass) or L_n = g / omega_n^2
    // (pendulum) inside the pole cell of the oscillator, the open interval between the fit
    // frequencies adjacent to its mode(s). The residual is singular on the grid wherever an
    // oscillator pole sits, so the cell is where the fit can move the pole continuously; it also
    // keeps every oscillator on the sloshing mode it stands for (a pole of D_mech away from the
    // poles of D would be a resonance the liquid does not have).
    for (size_t i = 0; i < params.size(); ++i) {
      const auto& [cell_lo, cell_hi] = cells[i];
      const Phys<double> start = physical<double>(c, c.layout[i], s.params[i].data());
      const double wc_lo = std::sqrt(std::min(start.w2[0], start.w2[1]));
      const double wc_hi = std::sqrt(std::max(start.w2[0], start.w2[1]));
      const double wmin = std::max(cell_lo + 1e-3 * (wc_lo - cell_lo), 1e-9 * wc_lo);
      const double wmax = std::isfinite(cell_hi) ? cell_hi - 1e-3 * (cell_hi - wc_hi) : 1e9 * wc_hi;
      double lo = 0.0, hi = 0.0;
      if (c.type == EquivalentModelType::kSpringMass) {
        lo = wmin / std::sqrt(c.wref2);
        hi = wmax / std::sqrt(c.wref2);
      } else {
        lo = c.g / (wmax * wmax) / c.ell;
        hi = c.g / (wmin * wmin) / c.ell;
      }
      params[i][0] = std::clamp(params[i][0], options.min_mass_fraction, 1.0);
      problem.SetParameterLowerBound(blocks[i], 0, options.min_mass_fraction);
      problem.SetParameterUpperBound(blocks[i], 0, 1.0);
      std::vector<int> frequency_params = {1};
      if (c.layout[i].pair) frequency_params.push_back(3);
      for (int j : frequency_params) {
        params[i][j] = std::clamp(params[i][j], lo, hi);
        problem.SetParameterLowerBound(blocks[i], j, lo);
        problem.SetParameterUpperBound(blocks[i], j, hi);
        if (options.fix_frequencies) params[i][j] = s.params[i][j];
      }
      bounds.push_back({lo, hi});
      if (options.fix_frequencies)
        problem.SetManifold(blocks[i], new ceres::SubsetManifold(c.layout[i].size(), frequency_params));
    }

    ceres::Solver::Options so;
    so.minimizer_type = ceres::TRUST_REGION;
    so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = options.max_iterations;
    so.function_tolerance = options.function_tolerance;
    so.gradient_tolerance = options.gradient_tolerance;
    so.parameter_tolerance = options.parameter_tolerance;
    so.logging_type = ceres::SILENT;
    so.minimizer_progress_to_stdout = false;
    so.num_threads = 1;
    ceres::Solver::Summary cs;
    ceres::Solve(so, &problem, &cs);
    if (cs.termination_type == ceres::FAILURE && cs.iterations.empty())
      throw NumericalError("equivalent model fit: Ceres failed at the start: " + cs.message);
    sum.fitted = true;
    sum.termination = std::string(ceres::TerminationTypeToString(cs.termination_type)) + ": " + cs.message;
    sum.converged = cs.termination_type == ceres::CONVERGENCE;
    sum.iterations = static_cast<int>(cs.iterations.size()) - 1;
    sum.initial_cost = cs.initial_cost;
    sum.final_cost = cs.final_cost;
    sum.parameters = cs.num_parameters;
    sum.residuals = cs.num_residuals;
    if (cs.termination_type != ceres::CONVERGENCE)
      sum.warnings.push_back("Ceres did not report convergence (" + sum.termination + ")");

    // Final Jacobian: condition number and sensitivities.
    double cost = 0.0;
    ceres::CRSMatrix crs;
    ceres::Problem::EvaluateOptions eo;
    eo.parameter_blocks = blocks;
    problem.Evaluate(eo, &cost, nullptr, nullptr, &crs);
    Eigen::MatrixXd Jm = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
    for (int row = 0; row < crs.num_rows; ++row)
      for (int k = crs.rows[row]; k < crs.rows[row + 1]; ++k) Jm(row, crs.cols[k]) = crs.values[k];
    const Eigen::VectorXd colnorm = Jm.colwise().norm().transpose();
    Eigen::MatrixXd Jn = Jm;
    for (int j = 0; j < Jn.cols(); ++j)
      if (colnorm(j) > 0.0) Jn.col(j) /= colnorm(j);
    const Eigen::JacobiSVD<Eigen::MatrixXd> svn(Jn);
    const Eigen::VectorXd& sv = svn.singularValues();
    sum.jacobian_condition = sv.size() && sv(sv.size() - 1) > 0.0 ? sv(0) / sv(sv.size() - 1)
                                                                   : std::numeric_limits<double>::infinity();
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Jm, Eigen::ComputeThinV);
    const Eigen::VectorXd& s2 = svd.singularValues();
    Eigen::VectorXd inv = Eigen::VectorXd::Zero(s2.size());
    for (int k = 0; k < s2.size(); ++k)
      if (s2(k) > 1e-14 * s2(0)) inv(k) = 1.0 / (s2(k) * s2(k));
    const Eigen::MatrixXd& V = svd.matrixV();
    const Eigen::VectorXd cov_diag = (V * inv.asDiagonal() * V.transpose()).diagonal();
    const int dof = std::max(1, crs.num_rows - crs.num_cols);
    const double sigma = std::sqrt(2.0 * cost / dof);

    // Parameter table in physical units (a held omega_n has no Jacobian column).
    int col = 0;
    const bool spring = c.type == EquivalentModelType::kSpringMass;
    for (size_t i = 0; i < params.size(); ++i) {
      const std::string id = std::to_string(i + 1);
      const bool pair = c.layout[i].pair;
      const double frequency_scale = spring ? std::sqrt(c.wref2) : c.ell;
      const double scales[4] = {c.mL, frequency_scale, c.ell, pair ? frequency_scale : c.ell};
      const char* frequency = spring ? "omega_" : "L_";
      const char* names[4] = {"m_", frequency, spring ? "h_" : "H_",
                              pair ? (spring ? "omega_y_" : "L_y_") : "offset_"};
      const char* units[4] = {"kg", spring ? "rad/s" : "m", "m", pair && spring ? "rad/s" : "m"};
      for (size_t j = 0; j < params[i].size(); ++j) {
        const bool is_frequency = j == 1 || (pair && j == 3);
        const bool held = options.fix_frequencies && is_frequency;
        EquivalentParameter ep;
        ep.name = names[j] + id;
        ep.unit = units[j];
        ep.value = params[i][j] * scales[j];
        ep.initial = s.params[i][j] * scales[j];
        ep.sensitivity = held ? 0.0 : scales[j] * std::sqrt(cov_diag(col++));
        ep.standard_error = ep.sensitivity * sigma;
        ep.held = held;
        const double v = params[i][j];
        ep.at_bound = (j == 0 && (v <= options.min_mass_fraction * (1 + 1e-9) || v >= 1.0 - 1e-12)) ||
                      (is_frequency && !held &&
                       (v <= bounds[i].first * (1 + 1e-9) || v >= bounds[i].second * (1 - 1e-9)));
        if (ep.at_bound) sum.warnings.push_back("parameter " + ep.name + " is at its bound (" + format("%.6g", ep.value) + " " + ep.unit + ")");
        sum.parameter_table.push_back(ep);
      }
    }
    static const char* jn[6] = {"J0_xx", "J0_yy", "J0_zz", "J0_xy", "J0_xz", "J0_yz"};
    for (int j = 0; j < 6; ++j, ++col) {
      EquivalentParameter ep;
      ep.name = jn[j];
      ep.unit = "kg m^2";
      const double sc = c.mL * c.ell * c.ell;
      ep.value = j0[j] * sc;
      ep.initial = s.j0[j] * sc;
      ep.sensitivity = sc * std::sqrt(cov_diag(col));
      ep.standard_error = ep.sensitivity * sigma;
      sum.parameter_table.push_back(ep);
    }
  }
  out.model = options.fit ? build_model(s, reduced, options, params, j0) : out.closed_form;

  // Quality of the final model (public evaluation, independent of the fit's parameterisation).
  const EquivalentModel& m = out.model;
  double num = 0.0, den = 0.0;
  // Relative mismatch |S (D_mech - D) S|_F / |S D S|_F at omega; accumulates the pole-weighted sums.
  auto mismatch = [&](double w, bool accumulate) {
    const Matrix6d D = scaled(c, reference_about_cg(s, w));
    const Matrix6d Dm = scaled(c, mechanical_dynamic_mass(m, w, c.xF));
    if (accumulate) {
      const double pw = pole_weight(s, w);
      num += pw * pw * (Dm - D).squaredNorm();
      den += pw * pw * D.squaredNorm();
    }
    return (Dm - D).norm() / D.norm();
  };
  auto off_poles = [&](double w) {
    for (const auto& o : m.oscillators)
      if (std::abs(o.omega - w) <= 1e-9 * o.omega || std::abs(o.omega_y - w) <= 1e-9 * o.omega_y) return false;
    for (double p : s.pole_omega)
      if (std::abs(p - w) <= 1e-9 * p) return false;
    return true;
  };
  for (double w : grid)
    if (off_poles(w)) sum.max_grid_error = std::max(sum.max_grid_error, mismatch(w, true));
  sum.relative_residual = den > 0.0 ? std::sqrt(num / den) : 0.0;
  // Check frequencies: evenly spread, each kept at least 0.2 % from every pole of D (also the
  // poles of modes too small to have an oscillator, 1e-9 m_L and below, which would otherwise
  // dominate the comparison within a hair of their pole).
  std::vector<double> checks;
  for (int j = 0; j < options.check_points; ++j) {
    double w = wlo + (whi - wlo) * (j + 0.381966011250105) / options.check_points;
    for (int pass = 0; pass < 3; ++pass)
      for (Eigen::Index n = 0; n < s.dm.pole_omega.size(); ++n) {
        const double p = s.dm.pole_omega(n);
        if (std::abs(w - p) < 2e-3 * p) w = p * (w >= p ? 1.0 + 2e-3 : 1.0 - 2e-3);
      }
    if (off_poles(w)) checks.push_back(w);
  }
  for (double w : checks) sum.max_check_error = std::max(sum.max_check_error, mismatch(w, false));
  for (double w : checks) {
    bool clear = true;
    for (const auto& o : out.closed_form.oscillators)
      clear = clear && std::abs(o.omega - w) > 1e-9 * o.omega && std::abs(o.omega_y - w) > 1e-9 * o.omega_y;
    if (!clear) continue;
    const Matrix6d D = scaled(c, reference_about_cg(s, w));
    const Matrix6d Dm = scaled(c, mechanical_dynamic_mass(out.closed_form, w, c.xF));
    sum.closed_form_check_error = std::max(sum.closed_form_check_error, (Dm - D).norm() / D.norm());
  }
  // Against D itself: what the representable part leaves out, and the model's error on all entries
  // and on the lateral and pitch entries.
  for (double w : checks) {
    const Matrix6d D = scaled(c, about_cg(s, s.dm, w));
    const Matrix6d Dt = scaled(c, reference_about_cg(s, w));
    const Matrix6d Dm = scaled(c, mechanical_dynamic_mass(m, w, c.xF));
    sum.unrepresentable_fraction = std::max(sum.unrepresentable_fraction, (Dt - D).norm() / D.norm());
    sum.max_check_error_full = std::max(sum.max_check_error_full, (Dm - D).norm() / D.norm());
    const Eigen::Matrix4d B = lateral_pitch_entries(c, D);
    sum.max_check_error_lateral_pitch =
        std::max(sum.max_check_error_lateral_pitch, (lateral_pitch_entries(c, Dm) - B).norm() / B.norm());
  }
  {
    const Matrix6d Dinf = scaled(c, s.A.transpose() * s.target.high_frequency_mass * s.A);
    const Matrix6d Dm = scaled(c, mechanical_high_frequency_mass(m, c.xF));
    sum.high_frequency_error = (Dm - Dinf).norm() / Dinf.norm();
    sum.static_error = (mechanical_static_stiffness(m) - s.target.static_stiffness).norm() / (c.mL * c.g * c.ell);
  }

  // Warnings and notes: bad fits are reported, never hidden.
  const double worst = std::max({sum.relative_residual, sum.max_check_error, sum.high_frequency_error});
  if (worst > options.warning_residual)
    sum.warnings.push_back(format("fit residual %.3e (relative; check grid %.3e, D_inf %.3e) exceeds %.1e: the model "
                                  "does not reproduce D(omega) on [%.4g, %.4g] rad/s%s",
                                  sum.relative_residual, sum.max_check_error, sum.high_frequency_error,
                                  options.warning_residual, wlo, whi,
                                  s.dropped.empty() && s.nonlateral.empty()
                                      ? " (modes not representable by point-mass oscillators?)"
                                      : " (too few oscillators / modes not representable)"));
  if (sum.unrepresentable_fraction > options.warning_residual)
    sum.warnings.push_back(format("%.3e of D(omega) (relative, at the check frequencies) is not representable by "
                                  "point-mass lateral oscillators (moments about the force direction, modes without "
                                  "lateral slosh mass): the model's error against D is %.3e",
                                  sum.unrepresentable_fraction, sum.max_check_error_full));
  if (!s.dropped.empty()) {
    std::string list;
    for (int n : s.dropped) list += (list.empty() ? "" : ", ") + std::to_string(n + 1);
    const std::string msg = format("%zu lateral mode(s) not represented (modes %s): slosh mass %.6g kg = %.3g%% of m_L "
                                   "moved to the fixed part",
                                   s.dropped.size(), list.c_str(), s.dropped_mass, 100.0 * s.dropped_mass / c.mL);
    if (s.dropped_mass > options.warning_residual * c.mL)
      sum.warnings.push_back(msg);
    else
      sum.notes.push_back(msg);
  }
  for (int n : s.nonlateral) {
    const double w = reduced.omega(n);
    const std::string msg =
        format("mode %d (omega %.6g rad/s) couples to the rotation without lateral slosh mass: not representable by "
               "the lateral oscillators",
               n + 1, w);
    if (w >= wlo && w <= whi)
      sum.warnings.push_back(msg + ", and its pole lies in the band");
    else
      sum.notes.push_back(msg);
  }
  for (size_t i = 0; i < m.oscillators.size(); ++i)
    if (m.oscillators[i].mass < 1e-6 * c.mL)
      sum.notes.push_back(format("oscillator %zu carries %.3g m_L: a mode the mesh mixed into a lateral one (or a "
                                 "nearly symmetric one); kept so that D is reproduced near its pole, negligible in a "
                                 "flight model",
                                 i + 1, m.oscillators[i].mass / c.mL));
  if (std::abs(m.fixed_mass) < 1e-6 * c.mL)
    sum.warnings.push_back(format("fixed mass m_0 = %.6g kg is (nearly) zero: its position and I_0 are undefined", m.fixed_mass));
  else if (m.fixed_mass < 0.0)
    sum.notes.push_back(format("m_0 = %.6g kg < 0: one-direction oscillators of both lateral directions count in the 3-D "
                               "mass; what moves rigidly with the tank in each lateral plane is %.6g kg (x) and %.6g kg (y)",
                               m.fixed_mass, m.plane_fixed_mass.x(), m.plane_fixed_mass.y()));
  if (c.layout.empty()) sum.warnings.push_back("no lateral sloshing mode: the model is the fixed part only");
  if (sum.fitted && sum.jacobian_condition > 1e10)
    sum.warnings.push_back(format("Jacobian condition number %.3e: some parameters are poorly identified", sum.jacobian_condition));
  if (s.max_height_consistency > 1e-6)
    sum.notes.push_back(format("closed-form heights from c_beta (b_n) and from w_n disagree by %.3e l: c_tilde is "
                               "not c_alpha x up / rho",
                               s.max_height_consistency));
  {
    const Eigen::Matrix3d I0 = 0.5 * (m.fixed_inertia + m.fixed_inertia.transpose());
    const double emin = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I0).eigenvalues().minCoeff();
    if (emin < -1e-9 * std::max(1.0, I0.norm()))
      sum.notes.push_back(format("I_0 has a negative eigenvalue (%.6g kg m^2): allowed, only D_inf must be positive", emin));
  }
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

std::string EquivalentModelSummary::BriefReport() const {
  return format("Equivalent %s model: %d oscillator(s) (%d pair(s)), %s, residual %.3e, check %.3e, cond %.3e, %d "
                "iterations, %.3f s%s",
                to_string(type), oscillators, pairs, fitted ? (converged ? "converged" : "NOT converged") : "closed form",
                relative_residual, max_check_error, jacobian_condition, iterations, seconds,
                warnings.empty() ? "" : format(", %zu warning(s)", warnings.size()).c_str());
}

std::string EquivalentModelSummary::FullReport() const {
  std::string r;
  r += format("Equivalent mechanical model fit (%s)\n", to_string(type));
  r += format("  Reduced model modes          %d (lateral %d)\n", reduced_modes, lateral_modes);
  r += format("  Oscillators                  %d (%d isotropic pair(s))\n", oscillators, pairs);
  if (!dropped_modes.empty())
    r += format("  Dropped lateral modes        %zu, slosh mass %.6g kg (in m_0)\n", dropped_modes.size(), dropped_mass);
  r += format("  Band                         [%.6g, %.6g] rad/s, %d frequencies (%zu grid + limits)\n", band_low,
              band_high, frequencies, fit_omegas.size());
  r += format("  Length scale l               %.6g m\n", length_scale);
  if (fitted) {
    r += format("  Parameters / residuals       %d / %d\n", parameters, residuals);
    r += format("  Ceres                        %s\n", termination.c_str());
    r += format("  Iterations                   %d\n", iterations);
    r += format("  Cost                         %.6e -> %.6e\n", initial_cost, final_cost);
    r += format("  Jacobian condition           %.6e (column-equilibrated)\n", jacobian_condition);
  } else {
    r += "  Fit                          not run (closed-form model)\n";
  }
  r += format("  Relative residual (grid)     %.6e\n", relative_residual);
  r += format("  Max relative error (grid)    %.6e\n", max_grid_error);
  r += format("  Max relative error (check)   %.6e\n", max_check_error);
  r += format("  D_inf relative error         %.6e\n", high_frequency_error);
  r += format("  K_s error / (m_L g l)        %.6e\n", static_error);
  r += format("  Closed form, check error     %.6e (the initial guess)\n", closed_form_check_error);
  r += format("  Not representable in D       %.6e (moments about the force direction, non-lateral poles)\n",
              unrepresentable_fraction);
  r += format("  Error against D (check)      %.6e all entries, %.6e lateral and pitch entries\n",
              max_check_error_full, max_check_error_lateral_pitch);
  r += format("  Closed-form height check     %.6e l (mass height from b_n vs hinge from w_n minus L_n)\n",
              max_height_consistency);
  for (size_t i = 0; i < frequency_cells.size(); ++i)
    r += format("  omega_%zu bounded to          (%.6g, %.6g) rad/s%s\n", i + 1, frequency_cells[i].first,
                frequency_cells[i].second, fixed_frequencies ? " [held at the sloshing frequency]" : "");
  r += format("  Time                         %.3f s\n", seconds);
  if (!parameter_table.empty()) {
    r += "  Parameters (physical units):\n";
    r += format("    %-10s %-7s %20s %20s %14s %14s\n", "name", "unit", "fitted", "closed form", "sensitivity", "std error");
    for (const auto& p : parameter_table)
      r += format("    %-10s %-7s %20.12g %20.12g %14.4e %14.4e%s\n", p.name.c_str(), p.unit.c_str(), p.value,
                  p.initial, p.sensitivity, p.standard_error, p.at_bound ? "  [at bound]" : p.held ? "  [held]" : "");
  }
  for (const auto& n : notes) r += "  Note: " + n + "\n";
  for (const auto& w : warnings) r += "  WARNING: " + w + "\n";
  return r;
}

}  // namespace sloshfem
