// Plain description of a tank problem (docs/file-formats.md). io fills it from
// YAML/STL files; fem and the layers above only read it. SI units, body frame.
#pragma once
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace sloshfem {

enum class ShapeKind { cylinder, sphere, ellipsoid, box, capsule, surface, revolution, cone, torus };

enum class DomeKind { flat, hemispherical, ellipsoidal };

// End of a capsule barrel. height_ratio = dome height / radius (1 for hemispherical, 0 for flat).
struct Dome {
  DomeKind kind = DomeKind::flat;
  double height_ratio = 0.0;
};

// Interpolation of a revolution profile between its points: straight segments, or a
// Catmull-Rom cubic through them (a closed profile is periodic; an open one meets the axis at
// right angles, so its poles are smooth).
enum class ProfileInterpolation { linear, spline };

struct TankShape {
  ShapeKind kind = ShapeKind::cylinder;
  double radius = 0.0;                          // cylinder, sphere, capsule
  double length = 0.0;                          // cylinder, capsule: straight barrel length
  Eigen::Vector3d semi_axes = Eigen::Vector3d::Zero();  // ellipsoid, tank frame x, y, z
  Eigen::Vector3d size = Eigen::Vector3d::Zero();       // box full edge lengths, tank frame x, y, z
  Dome bottom, top;                             // capsule, cone (dome heights relative to the end radius)
  double top_radius = 0.0;                      // cone: radius at z = length (radius is the one at z = 0)
  double major_radius = 0.0;                    // torus: distance from the axis to the section centre
  Eigen::Vector2d minor_semi_axes = Eigen::Vector2d::Zero();  // torus section: radial, axial semi-axis
  // revolution: meridian profile points (z, r), r >= 0 the distance to the tank z axis; open
  // from the axis to the axis (first and last r = 0) or closed away from it (torus-like).
  std::vector<Eigen::Vector2d> profile;
  ProfileInterpolation interpolation = ProfileInterpolation::linear;
  // surface: closed, outward-oriented triangle surface, already in the TANK frame
  // (origin/axis are applied on top, like for the primitives).
  Eigen::MatrixX3d surface_vertices;            // #V x 3
  Eigen::MatrixX3i surface_triangles;           // #F x 3, counter-clockwise seen from outside
  std::string surface_file;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();    // body-frame position of the tank reference point
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();     // body-frame direction of the tank axis (unit)
};

// Solid hardware inside the tank (docs/geometry.md, "Internal hardware"); the liquid domain is the
// tank minus the internals. Lengths in the TANK frame: z along the tank axis from tank.origin, r
// the distance to that axis.
enum class InternalKind { ring_baffle, disc, tube, solid };

// The kind as messages name it ("ring baffle", "disc", "tube", "solid").
inline std::string internal_kind_name(InternalKind kind) {
  switch (kind) {
    case InternalKind::ring_baffle:
      return "ring baffle";
    case InternalKind::disc:
      return "disc";
    case InternalKind::tube:
      return "tube";
    case InternalKind::solid:
      return "solid";
  }
  return "internal";
}

struct Internal {
  InternalKind kind = InternalKind::ring_baffle;
  // ring_baffle, disc, tube: the annular solid inner_radius <= r <= outer_radius, bottom <= z <= top.
  // outer_radius infinite: it reaches the tank wall (ring baffle); bottom -infinite / top +infinite:
  // it runs through that end of the tank (tube).
  double inner_radius = 0.0;
  double outer_radius = 0.0;
  double bottom = 0.0, top = 0.0;
  // solid: closed, outward-oriented triangle surface in the tank frame.
  Eigen::MatrixX3d surface_vertices;  // #V x 3
  Eigen::MatrixX3i surface_triangles;  // #F x 3
  std::string surface_file;
};

struct FillSpec {
  bool by_fraction = false;  // true: value is a volume fraction in (0, 1]; false: a height
  double value = 0.0;
};

struct RigidBody {
  double mass = 0.0;
  Eigen::Vector3d cg = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about cg, body axes
};

// Tank files without mesh.size get the automatic graded sizing (graded, size 0, surface_size 0);
// mesh.size alone means a uniform mesh, as before grading existed (io/formats/tank_file.cpp).
// Which 3-D mesher takes a liquid: automatic (the layered mesher for thin layers, fem/thin_layer.hpp,
// Mesh_3 otherwise), or forced. The error estimate's second mesh is forced to the first one's kind:
// a layered and an isotropic mesh of one liquid have unrelated errors, and their difference
// under-read the error 12 to 20 times on a cylinder at h/R = 0.5.
enum class MeshStrategy { automatic, isotropic, layered };

struct MeshOptions {
  double size = 0.1;          // target edge length, the largest one when graded [m]; 0: automatic
  int order = 2;              // 1 or 2 (3-D path), 2..4 (meridian path); 0: auto, the tank-file default (P2 on the 3-D path)
  bool curved = true;         // P2 isoparametric wall edges
  bool graded = false;        // grade the size from the free surface (fem/mesh_sizing.hpp)
  double surface_size = 0.0;  // graded: edge length on the free surface [m]; 0: automatic
  double accuracy = 1e-4;     // automatic sizing: relative eigenvalue error aimed at (fem/mesh_sizing.hpp)
  // Graded: singular-edge grading from this many surface sizes (fem/singular_edges.hpp), 0 none, < 0
  // automatic: the internals' re-entrant rims (MeshingOptions::singular_edge_ratio).
  double singular_edge_ratio = -1.0;
  double internal_size_scale = 1.0;  // multiplies the size bound near internals (fem/liquid_domain.hpp)
  MeshStrategy strategy = MeshStrategy::automatic;  // not a tank-file key: set for the estimate's second mesh
  int thin_layer_layers = 0;  // not a tank-file key: the second mesh's layer count, 0 the mesher's own
};

// Which FE path runs: the 3-D volume mesh, or the meridian (azimuthal Fourier) problems of a
// tank of revolution whose axis is along gravity; automatic picks the meridian one when it applies.
enum class AnalysisMethod { automatic, three_d, axisymmetric };

struct TankProblem {
  std::string source_file;  // for messages
  TankShape shape;
  std::vector<Internal> internals;  // tank-file `internals:`, in the order given
  FillSpec fill;
  std::string fill_source;  // command-line option that set `fill` (empty: the tank file), for messages
  std::string modes_source;  // command-line option that set `modes` (empty: the tank file), for messages
  double density = 1000.0;
  std::string liquid_name;                    // liquid.name (io/formats/liquid_table.hpp), empty when not given
  std::optional<double> kinematic_viscosity;  // nu [m^2/s]: damping estimates (docs/damping.md)
  std::optional<double> surface_tension;      // sigma [N/m]: Bond number
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.81);  // apparent acceleration, body frame
  std::optional<RigidBody> body;
  MeshOptions mesh;
  int modes = 10;
  // auto: the meridian path for tanks of revolution along gravity, 3-D otherwise (docs/axisymmetric.md).
  AnalysisMethod method = AnalysisMethod::automatic;
};

}  // namespace sloshfem
