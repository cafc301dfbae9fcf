// Blocks of results.json (schema `sloshfem.results/1`, docs/file-formats.md).
#pragma once
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "fem/geometry.hpp"
#include "fem/liquid_mesh.hpp"
#include "fem/tank.hpp"
#include "io/pipeline/pipeline.hpp"
#include "io/results/eigen_json.hpp"
#include "io/results/vtu_writer.hpp"

namespace sloshfem {

// Schema tag, software version and the echoed input.
nlohmann::json results_header(const TankProblem& problem);
// The text of a JSON output file: invalid UTF-8 in a string (a file name, vehicle.name) is written as
// U+FFFD instead of making the writer throw; indent < 0: one line.
std::string json_text(const nlohmann::json& json, int indent = 2);
// What detect_resources found (io/machine_resources.hpp): results.json software.resources.
struct DetectedResources;
nlohmann::json resources_json(const DetectedResources& resources);

// `liquid`, `free_surface` and `mesh` blocks: mesh-based values beside the exact ones.
void add_liquid_blocks(nlohmann::json& results, const TankProblem& problem, const TankGeometry& geometry,
                       const SurfacePlane& plane, const LiquidMesh& mesh, const MeshingSummary& summary);

// `modes` block: per mode index, lambda, omega, frequency_hz, modal mass, slosh masses per body
// axis, degenerate group and (axisymmetric tanks) azimuthal number; plus `modal_solver`.
void add_modes_block(nlohmann::json& results, const TankAnalysis& analysis);

// `liquid_inertia`, `stokes_zhukovsky`, `reduced_model`, `coupled_modes`, `dynamic_mass` and
// `state_space` blocks of `analyze`.
void add_coupling_blocks(nlohmann::json& results, const TankAnalysis& analysis);

// `flow_regime` and `damping` blocks (io/results/results_damping.cpp; damping only with a viscosity).
void add_damping_blocks(nlohmann::json& results, const TankAnalysis& analysis);
// `state_space_damped`, the damping of `dynamic_mass` and the dampers of the equivalent models.
void add_damped_model_blocks(nlohmann::json& results, const TankAnalysis& analysis);
// The damped parts shared with `sloshfem vehicle` (docs/damping.md): into a dynamic_mass block its
// damping_ratio, damped_convention and damped_samples (damped_dynamic_mass at 5 frequencies:
// D_real, D_imag); and the state_space_damped block, with the poles -zeta_n omega_n +- i omega_n
// sqrt(1 - zeta_n^2) of every mode of `model`.
void add_damped_dynamic_mass(nlohmann::json& dynamic_mass, const DynamicMassModel& model, const Eigen::VectorXd& zeta);
nlohmann::json damped_state_space_json(const StateSpaceModel& damped, const DynamicMassModel& model,
                                       const Eigen::VectorXd& zeta);

// results.json additions of the meridian route (io/results/results_meridian.cpp): the `meridian` block (mesh sizes, counts, angles)
// and the liquid block's volume, mass, cg and frozen inertia from the meridian integrals instead
// of the picture mesh.
void add_meridian_blocks(nlohmann::json& results, const TankAnalysis& a);

// modes.csv: one row per sloshing mode.
std::string modes_csv(const TankAnalysis& analysis);

// Log-spaced frequency grid [rad/s] around the retained sloshing frequencies (poles avoided).
std::vector<double> dynamic_mass_grid(const DynamicMassModel& model, int points);

// Per mode: the potential on the mesh vertices and the free-surface elevation (0 off Gamma0).
PointFields mode_fields(const TankAnalysis& analysis);

}  // namespace sloshfem
