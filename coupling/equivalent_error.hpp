// Error bars of the shape-dependent parameters of the equivalent models (docs/gnc_summary.md, "Error
// bars"): the slosh mass m_n, its height h_n, the pendulum hinge height and Dodge's planar fixed part
// m_0, z_0, I_0 depend on the mode shapes, not on the eigenvalues alone. Their error is estimated by
// comparing the closed-form models (closed_form_equivalent_model: the modal values the Ceres fits
// converge to) of this discretisation and of a second one of the same liquid (a coarser 3-D mesh, or
// the order-raised meridian solve):
//   bar = |Q_other - Q_this| / divisor,
// divisor = |ratio^q - 1| for a Richardson comparison with a mesh `ratio` times coarser at order q,
// 1 for the order-raised solve (its error is a factor (k h) or more below, so the difference is the error).
#pragma once
#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "coupling/equivalent_model.hpp"
#include "coupling/liquid_coupling.hpp"

namespace sloshfem {

// Bars of one oscillator of the fitted model (same index), null with `reason` where none can be given.
struct OscillatorErrorBars {
  std::optional<double> mass, mass_height, hinge_height;  // [kg], [m], [m]
  std::string reason;                                      // why null (empty when the bars are set)
};
// Bars of one planar fixed part (lateral_x, lateral_y).
struct PlaneErrorBars {
  std::optional<double> mass, height, pitch_inertia;  // m_0 [kg], z_0 [m], I_0 [kg m^2]
  std::string reason;
};
struct EquivalentErrorBars {
  std::vector<OscillatorErrorBars> oscillators;
  std::array<PlaneErrorBars, 2> planes;
  std::string method;  // how the second discretisation was obtained, and the divisor's order
};

// The second discretisation of the comparison.
struct ShapeReference {
  LiquidCoupling liquid;                  // its liquid alone about its cg (all its computed modes)
  std::optional<Eigen::Vector3d> bottom;  // lowest wetted point below its cg, for heights above the bottom
  // Per mode of this discretisation, the matching mode (row of liquid) of the other, -1 when the
  // matching is ambiguous (with the reason in unmatched_reason).
  std::vector<int> mode_map;
  std::string unmatched_reason;
  double divisor = 1.0;
  std::string method;
};

// Bars of the N-mode closed-form spring-mass (m_n, h_n, planes) and pendulum (hinge) models of
// `liquid` (this discretisation's liquid about its cg; options as for the fits: bottom, pair
// tolerances) against those of `other` with its modes reordered by mode_map. An oscillator gets
// bars when its modes are matched and trusted (trusted[n], per mode) and the other model represents
// exactly the same modes (a degenerate pair compared as one oscillator: the pair's mean mass at its
// mass-weighted height, the mean hinge of its directions); the planes when every oscillator does.
// Heights are compared above the bottom when both models know it, else above the liquid cg.
EquivalentErrorBars equivalent_error_bars(const LiquidCoupling& liquid, int N, const EquivalentModelOptions& options,
                                          const ShapeReference& other, const std::vector<bool>& trusted);

// All bars null with `reason` for a fitted model of `oscillators` oscillators.
EquivalentErrorBars missing_error_bars(std::size_t oscillators, const std::string& reason);

}  // namespace sloshfem
