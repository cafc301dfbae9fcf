// The `excitation` and `simulation` blocks of a tank file (docs/file-formats.md): force
// histories R(t) at body points (`global-F`) and the integration settings of `simulate`.
#pragma once
#include <yaml-cpp/yaml.h>

#include <vector>

#include "coupling/excitation.hpp"
#include "io/formats/yaml_reader.hpp"

namespace sloshfem {

// What `simulate` reads besides the tank. Defaults: no excitation, dt = end_time = 0 (required
// by simulate), output every step, consistent gravity stiffness on (exact T + U + V
// conservation), modes = 0 meaning the default truncation (choose_num_modes).
struct SimulationSpec {
  std::vector<Excitation> excitations;
  double time_step = 0.0, end_time = 0.0;
  int output_every = 1;
  bool gravity_stiffness = true;
  int modes = 0;
};

// The `excitation` (one force or a list) and `simulation` blocks of the tank file's `root` map,
// checked strictly: a table file is read relative to the tank file, and an integration longer
// than limits::kMaxSteps steps or limits::kMaxOutputRows output rows is refused here.
SimulationSpec read_simulation_block(const yaml::Reader& reader, const YAML::Node& root);

}  // namespace sloshfem
