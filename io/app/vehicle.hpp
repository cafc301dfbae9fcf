// `sloshfem vehicle` (docs/vehicle.md): every tank of a vehicle file analysed once in its own
// frame with the existing stages (mesh, FE, modes, coupling), its coupling placed in the body
// frame and moved to the body cg (coupling/vehicle_model.hpp), the tanks stacked into the
// vehicle's reduced model; outputs at the nominal point, and tables along a burn schedule.
#pragma once
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "coupling/coupled_modes.hpp"
#include "coupling/dynamic_mass.hpp"
#include "coupling/equivalent_model.hpp"
#include "coupling/state_space.hpp"
#include "coupling/vehicle_model.hpp"
#include "io/pipeline/pipeline.hpp"
#include "io/pipeline/progress.hpp"
#include "io/formats/vehicle_file.hpp"

namespace sloshfem {

struct VehicleTankAnalysis {
  TankAnalysis analysis;          // tank frame; gravity = R^T acceleration, no body, all modes kept
  LiquidCoupling placed;          // body frame, about the tank's own liquid cg
  LiquidCoupling at_reference;    // body frame, about the vehicle reference point (body cg)
  VehicleModeBlock block;         // its rows among the vehicle's modal dofs
  std::optional<EquivalentModelFit> spring_mass, pendulum;  // models carried to the body frame
};

struct VehicleAnalysis {
  std::vector<VehicleTankAnalysis> tanks;
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  // body frame
  LiquidCoupling coupling;         // stacked (stack_vehicle_coupling)
  ReducedModel reduced;            // gravity stiffness on, as `analyze`
  CoupledModes coupled_modes;
  std::optional<DynamicMassModel> dynamic_mass;  // at the body cg; none without sloshing modes
  std::optional<StateSpaceModel> state_space;
  // Damping ESTIMATE of every modal dof, each tank's own zeta_n (0 for a tank without a viscosity),
  // and the state space with it; empty / none when no tank has a viscosity (docs/damping.md).
  Eigen::VectorXd zeta;
  std::optional<StateSpaceModel> damped_state_space;
  std::map<std::string, double> timings;
};

// Analyses the vehicle with `fills` (one per tank) under `acceleration` (body frame). `mesh_lock`
// (may be null) serialises CGAL when several analyses run at once.
VehicleAnalysis analyse_vehicle(const VehicleSpec& spec, const std::vector<FillSpec>& fills,
                                const Eigen::Vector3d& acceleration, const ProgressFunction& progress,
                                std::mutex* mesh_lock = nullptr);

// The fills written in the tank entries.
std::vector<FillSpec> nominal_fills(const VehicleSpec& spec);

// results.json of a vehicle run (schema sloshfem.vehicle/1): body, per tank (placement, fill,
// liquid, modes, equivalent models in the body frame), vehicle (reduced model, coupled modes,
// D(omega) limits and static stiffness at the reference point), timings.
nlohmann::json vehicle_results_json(const VehicleSpec& spec, const VehicleAnalysis& analysis);

// Writes results.json, vehicle_report.html, coupled_modes.csv, dynamic_mass.csv,
// state_space_{A,B,C,D}.csv, equivalent_<tank>_{spring_mass,pendulum}.csv and sloshfem_model.m
// (io/results/matlab_export.hpp), staged in `out` for the caller's commit.
class OutputDirectory;
void write_vehicle_outputs(OutputDirectory& out, const VehicleSpec& spec, const VehicleAnalysis& analysis);

// One schedule point as a level payload: per tank a sweep level (io/app/sweep.hpp) and the vehicle
// values (first coupled oscillation frequencies, liquid mass and cg).
nlohmann::json schedule_point_json(const VehicleSpec& spec, const VehicleAnalysis& analysis, const SchedulePoint& point);

// What the schedule tables need besides the points: file, tank names, times, fill kinds.
nlohmann::json schedule_context(const VehicleSpec& spec);

// schedule.csv, schedule.json, schedule_report.html and sloshfem_model.m (lookup tables) from the
// payloads of all points, staged in `out` for the caller's commit.
void write_schedule_outputs(OutputDirectory& out, const std::vector<nlohmann::json>& points,
                            const nlohmann::json& context);

}  // namespace sloshfem
