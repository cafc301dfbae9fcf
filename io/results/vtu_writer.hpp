// ParaView VTU (XML UnstructuredGrid, ASCII) output of the liquid mesh and of nodal fields.
#pragma once
#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "fem/liquid_mesh.hpp"

namespace sloshfem {

// Named point fields, each #V (vertex values); written as PointData arrays.
using PointFields = std::vector<std::pair<std::string, Eigen::VectorXd>>;

// Tetrahedra (cell data region = 1) plus boundary triangles (cell data boundary_tag 1 wall,
// 2 free surface), point data boundary_tag (0 interior, 1 wall, 2 free surface, 3 rim) and the
// given fields. Numbers in shortest round-trip form, so equal meshes give identical bytes.
std::string mesh_to_vtu(const LiquidMesh& mesh, const PointFields& fields = {});

}  // namespace sloshfem
