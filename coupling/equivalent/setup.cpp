// Setup of the equivalent-model fit: frame and scales, the lateral and significant modes, the
// oscillators (one-direction or "xy" pairs) with their closed-form values, the fit's target D_rep
// and the closed-form J_0 (the start point of the fit; coupling/equivalent_model.hpp).
// GCC 12 -O2 false -Wmaybe-uninitialized in Eigen 3.4's dense kernels (see coupled_modes.cpp).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#pragma GCC diagnostic pop

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "coupling/equivalent/internal.hpp"
#include "fem/errors.hpp"

namespace sloshfem::equivalent_detail {

namespace {

// Closed-form values of one lateral mode: direction, mass, frequency, mass height from b_n, hinge
// height from w_n (heights along up and offsets along up x e, from x_F).
struct ModeValues {
  Eigen::Vector3d e;
  double mass, w2, L, mass_height, hinge_height, mass_offset, hinge_offset;
};
using Group = std::pair<Layout, std::vector<ModeValues>>;

// Frame, reference points and the length scale l: radius of gyration of I_l about x_F
// (parallel-axis rule, valid for I_l), else 1/lambda_1.
void init_context(Setup& s, const ReducedModel& r, const EquivalentModelOptions& opt) {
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
  const Eigen::Matrix3d Il = r.liquid_rigid_mass.bottomRightCorner<3, 3>();
  const Eigen::Matrix3d Ic =
      Il - c.mL * (r.ell0.squaredNorm() * Eigen::Matrix3d::Identity() - r.ell0 * r.ell0.transpose());
  const double imax = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(0.5 * (Ic + Ic.transpose())).eigenvalues().maxCoeff();
  c.ell = imax > 0.0 ? std::sqrt(imax / c.mL) : (r.num_modes > 0 ? r.g / (r.omega(0) * r.omega(0)) : 1.0);
  if (!(c.ell > 0.0) || !std::isfinite(c.ell)) c.ell = 1.0;
  c.wref2 = c.g / c.ell;
}

// Lateral modes (slosh mass above min_slosh_mass_fraction), significant poles and the modes with
// a significant pole but no lateral slosh mass.
void classify_modes(Setup& s, const ReducedModel& r, const EquivalentModelOptions& opt) {
  const Context& c = s.ctx;
  const int N = r.num_modes;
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
}

ModeValues mode_values(Setup& s, const ReducedModel& r, int n) {
  const Context& c = s.ctx;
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
  s.max_height_consistency = std::max(s.max_height_consistency, std::abs(v.hinge_height - v.L - v.mass_height) / c.ell);
  return v;
}

// Discretisation tolerance of the pair (n, m): eps_n + eps_m from the modes' error estimates, else
// options.pair_tolerance.
double pair_tolerance(const EquivalentModelOptions& opt, int n, int m) {
  const Eigen::VectorXd& eps = opt.mode_error_estimate;
  if (eps.size() <= std::max(n, m)) return opt.pair_tolerance;
  return std::abs(eps(n)) + std::abs(eps(m));
}

// Modes n and m (consecutive lateral modes) as one "xy" oscillator, when they are a degenerate
// cos/sin pair; false leaves them as one-direction oscillators.
bool try_pair(Setup& s, const ReducedModel& r, const EquivalentModelOptions& opt, int n, int m, const ModeValues& v,
              const ModeValues& u, std::vector<Group>& groups) {
  const Context& c = s.ctx;
  const double gap = std::abs(r.omega(m) - r.omega(n)) / r.omega(n);
  const double lambda_gap = std::abs(r.omega(m) * r.omega(m) - r.omega(n) * r.omega(n)) / (r.omega(n) * r.omega(n));
  const bool orthogonal = std::abs(u.e.dot(v.e)) <= 0.2;
  // One mass at one height stands for both members when their frequencies, masses and heights agree
  // within the discretisation error (mesh noise), else two one-direction oscillators (exact) are kept.
  const double tol = pair_tolerance(opt, n, m);
  const double mass_gap = std::abs(u.mass - v.mass) / std::max(u.mass, v.mass);
  const double height_gap = std::abs(u.mass_height - v.mass_height) / c.ell;
  const bool equal_mass = lambda_gap <= tol && mass_gap <= tol && height_gap <= tol;
  // A split pair keeps one frequency per direction, so its members must move along lateral_x
  // and lateral_y (to 1e-4 rad: the misalignment goes to the unrepresentable part of D, which
  // is reported); an exactly degenerate pair is isotropic and may point anywhere.
  const bool v_is_x = std::abs(v.e.dot(c.ex)) >= std::abs(v.e.dot(c.ey));
  const ModeValues& vx = v_is_x ? v : u;
  const ModeValues& vy = v_is_x ? u : v;
  const bool aligned = gap <= 1e-12 || (std::abs(vx.e.dot(c.ey)) <= 1e-4 && std::abs(vy.e.dot(c.ex)) <= 1e-4);
  if (!(gap <= opt.degenerate_tolerance && orthogonal && equal_mass && aligned)) return false;
  Layout lay;
  lay.pair = true;
  lay.modes = v_is_x ? std::vector<int>{n, m} : std::vector<int>{m, n};
  lay.dirs = {c.ex, c.ey};
  lay.label = "xy";
  if (gap > 0.0)
    s.notes.push_back(format("modes %d and %d form one \"xy\" oscillator with one frequency per direction: "
                             "omega %.9g and %.9g rad/s (relative gap %.2e), slosh masses %.9g and %.9g kg "
                             "(relative gap %.2e; one mass: their mean), height gap %.2e l; pair tolerance %.2e",
                             n + 1, m + 1, r.omega(n), r.omega(m), gap, v.mass, u.mass, mass_gap, height_gap, tol));
  groups.push_back({lay, {vx, vy}});
  return true;
}

// One oscillator per lateral mode, or per degenerate pair (options.merge_degenerate_pairs).
std::vector<Group> group_oscillators(Setup& s, const ReducedModel& r, const EquivalentModelOptions& opt) {
  const Context& c = s.ctx;
  std::vector<Group> groups;
  for (size_t i = 0; i < s.lateral.size(); ++i) {
    const int n = s.lateral[i];
    ModeValues v = mode_values(s, r, n);
    if (opt.merge_degenerate_pairs && i + 1 < s.lateral.size()) {
      const int m = s.lateral[i + 1];
      if (try_pair(s, r, opt, n, m, v, mode_values(s, r, m), groups)) {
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
  return groups;
}

// A pair has one mass at the mass-weighted mean height (and no offset); frequencies stay per direction.
struct GroupMass {
  double mass, height, offset;
};
GroupMass group_mass(const std::vector<ModeValues>& vals) {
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
}

// The fit's target: the reduced model restricted to what the oscillators can represent. A
// one-direction mode keeps the horizontal part of c_alpha (along its e) and the part of c_beta
// normal to e; the moment about e itself (roll about the force direction: zero where symmetry or
// the closed forms apply, mesh noise on a tank of revolution) is removed. A pair's members get the
// pair's mean mass and height and the directions lateral_x, lateral_y exactly. c_tilde is
// c_alpha x up / rho. Modes without lateral slosh mass are removed. Fitting D itself would let these
// parts (1e-7..1e-5 of D on FE meshes) pull every parameter away from the exact modal values.
DynamicMassModel representable_target(const Setup& s, const ReducedModel& r, const std::vector<Group>& groups) {
  const Context& c = s.ctx;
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
  return dynamic_mass_model(rep);
}

// Keeps the num_oscillators lowest groups; the others' slosh mass goes to the fixed part.
void drop_beyond(Setup& s, const EquivalentModelOptions& opt, std::vector<Group>& groups) {
  const int keep = opt.num_oscillators < 0 ? static_cast<int>(groups.size())
                                           : std::min<int>(opt.num_oscillators, static_cast<int>(groups.size()));
  for (int i = keep; i < static_cast<int>(groups.size()); ++i)
    for (int n : groups[i].first.modes) {
      s.dropped.push_back(n);
      s.dropped_mass += s.mode_mass[n];
    }
  groups.resize(keep);
}

// Dimensionless closed-form parameters (the layout of `physical`).
void closed_form_parameters(Setup& s, const std::vector<Group>& groups) {
  Context& c = s.ctx;
  for (const auto& [lay, vals] : groups) {
    const GroupMass gm = group_mass(vals);
    const ModeValues& first = vals.front();
    const ModeValues& second = vals.back();
    std::vector<double> p(lay.size());
    p[0] = gm.mass / c.mL;
    if (c.type == EquivalentModelType::spring_mass) {
      p[1] = std::sqrt(first.w2 / c.wref2);
      p[2] = gm.height / c.ell;
      p[3] = lay.pair ? std::sqrt(second.w2 / c.wref2) : gm.offset / c.ell;
    } else {
      p[1] = first.L / c.ell;
      p[2] = (gm.height + first.L) / c.ell;
      p[3] = lay.pair ? second.L / c.ell : first.hinge_offset / c.ell;
    }
    c.layout.push_back(lay);
    s.params.push_back(p);
  }
}

// J_0 from the rotation block of D_inf about x_F minus the oscillators' rigid rotation parts.
void closed_form_fixed_inertia(Setup& s) {
  const Context& c = s.ctx;
  const Matrix6d Dinf = s.A.transpose() * s.target.high_frequency_mass * s.A;
  Eigen::Matrix3d J0 = Dinf.bottomRightCorner<3, 3>();
  for (size_t i = 0; i < c.layout.size(); ++i) {
    const Phys<double> o = physical<double>(c, c.layout[i], s.params[i].data());
    J0 -= contribution<double>(c, c.layout[i], o, 0.0, true).bottomRightCorner<3, 3>();
  }
  J0 = 0.5 * (J0 + J0.transpose()) / (c.mL * c.ell * c.ell);
  s.j0 = {J0(0, 0), J0(1, 1), J0(2, 2), J0(0, 1), J0(0, 2), J0(1, 2)};
}

}  // namespace

Setup make_setup(const ReducedModel& r, const EquivalentModelOptions& opt) {
  if (!(r.liquid_mass > 0.0) || !(r.g > 0.0)) throw std::invalid_argument("equivalent model: reduced model has no liquid (m_L, g)");
  std::string error;
  if (!opt.is_valid(&error)) throw std::invalid_argument("equivalent model: " + error);
  Setup s;
  init_context(s, r, opt);
  classify_modes(s, r, opt);
  std::vector<Group> groups = group_oscillators(s, r, opt);
  s.target = representable_target(s, r, groups);
  drop_beyond(s, opt, groups);
  closed_form_parameters(s, groups);
  closed_form_fixed_inertia(s);
  return s;
}

}  // namespace sloshfem::equivalent_detail
