// check_boundary_manifold (fem/liquid_mesh.hpp) on hand-made boundaries: its message says what is
// broken and what to do, without assuming a mesh.size was given (issue 29).
#include <gtest/gtest.h>

#include <string>

#include "fem/errors.hpp"
#include "fem/liquid_mesh.hpp"

namespace sloshfem {
namespace {

// The four outward faces of the tetrahedron (o, o + x, o + y, o + z), vertices from `first`.
void add_tetrahedron(LiquidMesh& m, int first, const Eigen::Vector3d& o) {
  const Eigen::Index v = m.vertices.rows(), f = m.facets.rows();
  m.vertices.conservativeResize(v + 4, 3);
  m.vertices.row(v) = o;
  m.vertices.row(v + 1) = o + Eigen::Vector3d::UnitX();
  m.vertices.row(v + 2) = o + Eigen::Vector3d::UnitY();
  m.vertices.row(v + 3) = o + Eigen::Vector3d::UnitZ();
  m.facets.conservativeResize(f + 4, 3);
  m.facets.row(f) << first, first + 2, first + 1;
  m.facets.row(f + 1) << first, first + 1, first + 3;
  m.facets.row(f + 2) << first, first + 3, first + 2;
  m.facets.row(f + 3) << first + 1, first + 2, first + 3;
}

std::string failure(const LiquidMesh& m) {
  try {
    check_boundary_manifold(m);
  } catch (const NumericalError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(BoundaryManifold, ClosedSurfaceIsAccepted) {
  LiquidMesh m;
  add_tetrahedron(m, 0, Eigen::Vector3d::Zero());
  EXPECT_EQ(failure(m), "accepted");
}

TEST(BoundaryManifold, MessagesNameTheDefectAndTheCure) {
  const std::string cure =
      "); the liquid is probably thinner than the mesh edges somewhere (a thin layer, or a narrow gap next to an "
      "internal): set mesh.size below the thinnest part of the liquid";
  const std::string head = "the liquid boundary mesh is not a closed manifold surface (";
  // Two tetrahedra sharing only a vertex: each edge is fine, the fan around the vertex is not.
  LiquidMesh pinched;
  add_tetrahedron(pinched, 0, Eigen::Vector3d::Zero());
  add_tetrahedron(pinched, 4, -Eigen::Vector3d::Ones());
  pinched.facets = pinched.facets.unaryExpr([](int v) { return v == 4 + 3 ? 0 : v; }).eval();
  EXPECT_EQ(failure(pinched), head + "a non-manifold vertex" + cure);
  LiquidMesh open;
  add_tetrahedron(open, 0, Eigen::Vector3d::Zero());
  open.facets.conservativeResize(3, 3);
  EXPECT_EQ(failure(open), head + "an open edge" + cure);
  LiquidMesh doubled;
  add_tetrahedron(doubled, 0, Eigen::Vector3d::Zero());
  doubled.facets.conservativeResize(5, 3);
  doubled.facets.row(4) = doubled.facets.row(0);
  EXPECT_EQ(failure(doubled), head + "an edge is used twice in the same direction" + cure);
  // No "reduce mesh.size": the advice holds whether or not the tank file gave a size.
  EXPECT_EQ(failure(pinched).find("reduce"), std::string::npos);
}

}  // namespace
}  // namespace sloshfem
