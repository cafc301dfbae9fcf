// Vehicle-file parser (docs/vehicle.md): a rigid body, the tanks it carries (each a tank file or
// an inline tank, placed in the body frame, with its own fill), one apparent acceleration, and an
// optional burn schedule. Strict like tank files: unknown keys, wrong types and out-of-range values
// are InputError "<file>: <key path>: <problem> (expected <what>)", the key path naming the tank
// entry ("tanks[1] (fuel).position").
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "coupling/vehicle_model.hpp"
#include "fem/tank.hpp"

namespace sloshfem {

struct VehicleTank {
  std::string name;            // unique within the vehicle
  std::string tank_file;       // resolved path, empty for an inline tank
  TankProblem problem;         // the tank in its own frame; gravity and body not set here (see vehicle.hpp)
  TankPlacement placement;     // tank frame -> body frame
  std::vector<std::string> input_files;  // files whose bytes define the tank (tank file, surface file)
};

struct SchedulePoint {
  double time = 0.0;                    // [s], strictly increasing along the schedule
  std::vector<FillSpec> fills;          // one per tank, in the order of VehicleSpec::tanks
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  // apparent, body frame [m/s^2]
};

struct VehicleSpec {
  std::string source_file;
  std::string name;            // vehicle.name, default: the file's stem
  RigidBody body;              // the vehicle reference point is body.cg
  Eigen::Vector3d acceleration = Eigen::Vector3d(0, 0, -9.81);  // apparent, body frame
  std::vector<VehicleTank> tanks;
  std::vector<SchedulePoint> schedule;  // empty without a `schedule:` block
  std::uint64_t memory_limit = 0;  // --max-memory for every tank's analysis; 0: what is available
};

// Reads and validates the vehicle file. Tank entries: {name, file | tank, position, axis |
// rotation, fill}; `file` is relative to the vehicle file; an inline `tank` holds the keys of a
// tank file except fill, gravity, body, excitation and simulation. A referenced tank file's fill,
// gravity and body are not used (the entry's fill, the vehicle's acceleration and body replace them).
// Placement: position [0, 0, 0] and identity by default; `axis` = body direction of the tank z
// axis (smallest rotation), `rotation` = 3x3 proper rotation whose columns are the tank axes.
// Schedule rows: {time, fill: {<tank name>: {height | fraction}, ...} for every tank,
// acceleration (default: the vehicle's)}.
VehicleSpec read_vehicle_file(const std::string& path);
// The same on the file's text (`path` names it in messages and anchors relative tank files).
VehicleSpec parse_vehicle_text(const std::string& path, const std::string& text);

}  // namespace sloshfem
