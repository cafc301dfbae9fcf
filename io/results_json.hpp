// Blocks of results.json (schema `sloshfem.results/1`, DESIGN.md section 5).
#pragma once
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "fem/geometry.hpp"
#include "fem/liquid_mesh.hpp"
#include "fem/tank.hpp"

namespace sloshfem {

nlohmann::json to_json(const Eigen::MatrixXd& m);  // vectors as lists, matrices as lists of rows

// Schema tag, software version and the echoed input.
nlohmann::json results_header(const TankProblem& problem);

// `liquid`, `free_surface` and `mesh` blocks: mesh-based values beside the exact ones.
void add_liquid_blocks(nlohmann::json& results, const TankProblem& problem, const TankGeometry& geometry,
                       const SurfacePlane& plane, const LiquidMesh& mesh, const MeshingSummary& summary);

}  // namespace sloshfem
