// Internal shared pieces of the equivalent-model fit (coupling/equivalent_model.hpp): the
// dimensionless parameterisation of an oscillator, its contribution to D_mech, and the Setup the
// closed form, the fit stages and the diagnostics share. Not a public header.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "coupling/equivalent_model.hpp"
#include "fem/lateral_axis.hpp"

namespace ceres {
class CostFunction;
}

namespace sloshfem::equivalent_detail {

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Mat3 = Eigen::Matrix<T, 3, 3>;
template <typename T>
using Mat6 = Eigen::Matrix<T, 6, 6>;


// printf-style formatting into a std::string (messages and reports).
std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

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
inline const std::array<Entry, 21>& entries6() {
  static const std::array<Entry, 21> e = [] {
    std::array<Entry, 21> out{};
    int l = 0;
    for (int a = 0; a < 6; ++a)
      for (int b = a; b < 6; ++b) out[l++] = {a, b};
    return out;
  }();
  return e;
}
inline const std::array<Entry, 6>& entries3() {
  static const std::array<Entry, 6> e = {{{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}}};
  return e;
}
// J_0 parameters: xx, yy, zz, xy, xz, yz.
inline int j0_index(int a, int b) {
  if (a > b) std::swap(a, b);
  if (a == b) return a;
  if (a == 0) return b == 1 ? 3 : 4;
  return 5;
}
inline Eigen::Matrix3d j0_matrix(const double* p, double scale) {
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
  EquivalentModelType type = EquivalentModelType::spring_mass;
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
  if (c.type == EquivalentModelType::spring_mass) {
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

inline double entry_scale(const Context& c, int a, int b) {
  return c.mL * (a >= 3 ? c.ell : 1.0) * (b >= 3 ? c.ell : 1.0);
}

// u_xi = A u_c for the moment point c = x_F: D_c = A^T D_xi A, A = [[I, [ell0 x]], [0, I]].
inline Matrix6d shift_matrix(const Eigen::Vector3d& d) {
  Matrix6d A = Matrix6d::Identity();
  A.topRightCorner<3, 3>() = cross_matrix(d);
  return A;
}

inline Matrix6d scaled(const Context& c, const Matrix6d& D) {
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

inline Matrix6d about_cg(const Setup& s, const DynamicMassModel& dm, double omega) {
  return s.A.transpose() * dynamic_mass(dm, omega) * s.A;
}
inline Matrix6d reference_about_cg(const Setup& s, double omega) { return about_cg(s, s.target, omega); }

// The lateral and pitch entries of a 6 x 6 matrix about x_F, the ones Dodge's models carry: in the
// frame (lateral_x, lateral_y, up), D_xx, D_yy, D_x,theta_y, D_y,theta_x (both triangles),
// D_theta_x theta_x, D_theta_y theta_y; the other entries of that 4 x 4 block couple the two
// lateral planes (zero by symmetry for tanks of revolution and boxes).
inline Eigen::Matrix4d lateral_pitch_entries(const Context& c, const Matrix6d& D) {
  Eigen::Matrix<double, 6, 4> P = Eigen::Matrix<double, 6, 4>::Zero();
  P.block<3, 1>(0, 0) = c.ex;
  P.block<3, 1>(0, 1) = c.ey;
  P.block<3, 1>(3, 2) = c.ex;
  P.block<3, 1>(3, 3) = c.ey;
  Eigen::Matrix4d mask = Eigen::Matrix4d::Identity();
  mask(0, 3) = mask(3, 0) = mask(1, 2) = mask(2, 1) = 1.0;
  return (P.transpose() * D * P).cwiseProduct(mask);
}

inline double pole_weight(const Setup& s, double omega) {
  double w = 1.0;
  for (double p : s.pole_omega) w = std::min(w, std::abs(p * p - omega * omega) / (p * p));
  return w;
}

// The horizontal part of mode n's force coupling c_alpha_n (normal to up) [kg/m].
inline Eigen::Vector3d lateral_coupling(const ReducedModel& r, int n, const Eigen::Vector3d& up) {
  const Eigen::Vector3d ca = r.c_alpha.row(n).transpose();
  return ca - ca.dot(up) * up;
}

// --- Stages (each in its own file under coupling/equivalent/).

enum class RowKind { frequency, high_frequency, static_limit };
// residuals.cpp: one grid point (or limit) of the fit, weight * (D_mech - D) / scale entry-wise over
// the 21 entries of the symmetric 6 x 6 (static_limit: the 6 rotation entries of K_mech - K_s over
// m_L g l). Parameter blocks: one per oscillator (4), then J_0 (6). `ctx` must outlive it.
ceres::CostFunction* new_grid_residual(const Context* ctx, RowKind kind, double omega2, const Matrix6d& target,
                                       double weight);
// residuals.cpp: penalty * max(0, oscillator mass moving in the plane / m_L - 1) per lateral plane.
ceres::CostFunction* new_plane_mass_penalty(const Context* ctx, double penalty);

// setup.cpp: the context (frame, scales), the lateral and significant modes, the oscillators and
// their closed-form parameters, the fit's target D_rep and the closed-form J_0.
Setup make_setup(const ReducedModel& r, const EquivalentModelOptions& opt);
// model_build.cpp: the public model from dimensionless parameters (m_0, x_0, I_0 follow from the
// liquid's mass and first moment).
EquivalentModel build_model(const Setup& s, const ReducedModel& r, const EquivalentModelOptions& opt,
                            const std::vector<std::vector<double>>& params, const std::array<double, 6>& j0);

}  // namespace sloshfem::equivalent_detail
