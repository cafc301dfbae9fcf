// Internal hardware (fem/liquid_domain, io/internals_file): the `internals:` list is parsed
// strictly, the liquid domain is the tank minus the internals (volumes, projections, errors naming
// the internal), and ring baffles act on the sloshing modes as they should (docs/geometry.md).
// ctest label: slow
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "coupling/baffle_damping.hpp"
#include "fem/liquid_domain.hpp"
#include "io/formats/geometry_input.hpp"
#include "io/pipeline/pipeline.hpp"
#include "io/formats/tank_file.hpp"
#include "tests/temp_dir.hpp"
#include "tests/tank_shapes.hpp"

namespace sloshfem {
namespace {

using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

const std::string kCylinder = "tank: {shape: cylinder, radius: 1.0, length: 2.0}\nfill: {height: 1.5}\n"
                              "liquid: {density: 1000}\n";

TankProblem parse(const std::string& internals, const std::string& head = kCylinder) {
  return parse_tank_text("tank.yaml", head + "internals:\n" + internals);
}

std::string parse_error(const std::string& internals) {
  try {
    parse(internals);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// The message of the InputError building the liquid domain (and its free surface) throws.
std::string domain_error(const std::string& internals, const std::string& head = kCylinder) {
  try {
    const TankProblem p = parse(internals, head);
    const auto g = tank_geometry(p);
    tank_free_surface(p, *g);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

Internal ring(double z, double inner, double thickness, double outer = kInf) {
  Internal in;
  in.kind = InternalKind::ring_baffle;
  in.inner_radius = inner;
  in.outer_radius = outer;
  in.bottom = z - 0.5 * thickness;
  in.top = z + 0.5 * thickness;
  return in;
}

TEST(InternalsFile, ParsesEveryType) {
  const TankProblem p = parse(
      "  - {type: ring_baffle, height: 1.0, inner_radius: 0.8, thickness: 0.02}\n"
      "  - {type: disc, height: 0.5, thickness: 0.01, outer_radius: 0.4, inner_radius: 0.1}\n"
      "  - {type: tube, outer_radius: 0.1, top: 0.3}\n");
  ASSERT_EQ(p.internals.size(), 3u);
  EXPECT_EQ(p.internals[0].kind, InternalKind::ring_baffle);
  EXPECT_DOUBLE_EQ(p.internals[0].bottom, 0.99);
  EXPECT_DOUBLE_EQ(p.internals[0].top, 1.01);
  EXPECT_TRUE(std::isinf(p.internals[0].outer_radius));
  EXPECT_DOUBLE_EQ(p.internals[1].inner_radius, 0.1);
  EXPECT_DOUBLE_EQ(p.internals[1].outer_radius, 0.4);
  EXPECT_TRUE(std::isinf(p.internals[2].bottom) && p.internals[2].bottom < 0);
  EXPECT_DOUBLE_EQ(p.internals[2].top, 0.3);
}

TEST(InternalsFile, BadEntriesNameTheField) {
  struct Case {
    std::string yaml, expected;
  };
  const std::vector<Case> cases = {
      {"  - {type: ring_baffle, height: 1, inner_radius: 0.8, thickness: 0.02, width: 3}\n",
       "tank.yaml: internals[0].width: unknown key for type ring_baffle"},
      {"  - {type: ring_baffle, height: 1, thickness: 0.02}\n", "tank.yaml: internals[0].inner_radius: missing"},
      {"  - {type: ring_baffle, height: 1, inner_radius: 0.8, thickness: -1}\n",
       "tank.yaml: internals[0].thickness: -1 is not positive"},
      {"  - {type: ring_baffle, height: one, inner_radius: 0.8, thickness: 0.1}\n",
       "tank.yaml: internals[0].height: one is not a number"},
      {"  - {type: disc, height: 1, thickness: 0.02}\n", "tank.yaml: internals[0].outer_radius: missing"},
      {"  - {type: disc, height: 1, thickness: 0.02, outer_radius: 0.3, inner_radius: 0.5}\n",
       "tank.yaml: internals[0].inner_radius: 0.5 is not below outer_radius 0.3"},
      {"  - {type: tube, outer_radius: 0.1, bottom: 1, top: 0.5}\n",
       "tank.yaml: internals[0].top: 0.5 is not above bottom 1"},
      {"  - {type: baffle}\n", "tank.yaml: internals[0].type: baffle is not an internal type"},
      {"  - {height: 1}\n", "tank.yaml: internals[0].type: missing"},
      {"  - {type: solid, file: nowhere.stl}\n", "tank.yaml: internals[0].file: "},
      {"  - {type: tube, outer_radius: 0.1}\n  - 3\n", "tank.yaml: internals[1]: 3 is not a map"},
      {"  {type: tube}\n", "tank.yaml: internals: a map is not a list of internals"},
  };
  for (const Case& c : cases) EXPECT_NE(parse_error(c.yaml).find(c.expected), std::string::npos) << parse_error(c.yaml);
}

TEST(InternalsDomain, BadInternalsNameTheInternal) {
  struct Case {
    std::string yaml, expected;
  };
  const std::vector<Case> cases = {
      {"  - {type: ring_baffle, height: 1, inner_radius: 0.5, thickness: 0.05, outer_radius: 1.2}\n",
       "tank.yaml: internals[0]: the ring baffle sticks out of the tank"},
      {"  - {type: tube, outer_radius: 0.2}\n"
       "  - {type: ring_baffle, height: 3, inner_radius: 0.5, thickness: 0.05}\n",
       "tank.yaml: internals[1]: the ring baffle's edge at"},
      {"  - {type: ring_baffle, height: 1, inner_radius: 0.5, thickness: 0.1}\n"
       "  - {type: disc, height: 1.02, thickness: 0.1, outer_radius: 0.6}\n",
       "tank.yaml: internals[1]: the disc overlaps internal 0"},
      // A tube through both ends with a bore: the bore's liquid is cut off from the rest.
      {"  - {type: tube, outer_radius: 0.3, inner_radius: 0.2}\n",
       "tank.yaml: internals[0]: the tube cuts the liquid into 2 separate pieces"},
      // An inverted cup: the bore joins the rest only above the free surface (z = 1.5).
      {"  - {type: tube, outer_radius: 0.3, inner_radius: 0.2, top: 1.7}\n",
       "tank.yaml: internals[0]: with the free surface, it cuts the liquid into 2 separate pieces"},
      // A tube through the bottom capped by a floating ring resting on it (docs/geometry.md: internals
      // that touch are refused, before the free surface through the ring would cut the liquid).
      {"  - {type: tube, outer_radius: 0.4, inner_radius: 0.3, top: 1.49}\n"
       "  - {type: ring_baffle, height: 1.5, inner_radius: 0.25, thickness: 0.02, outer_radius: 0.9}\n",
       "tank.yaml: internals[1]: the ring baffle touches internal 0"},
  };
  for (const Case& c : cases) {
    const std::string message = domain_error(c.yaml);
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
  }
}

TEST(InternalsDomain, InconsistentInternalsAreInternalErrors) {
  TankShape shape = test_support::cylinder(1.0, 2.0);
  const auto message = [&](const Internal& in) {
    try {
      make_liquid_domain(TankGeometry::create(shape), shape, {ring(1.0, 0.5, 0.1), in});
    } catch (const InternalError& e) {
      EXPECT_EQ(e.index, 1);
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(ring(0.5, -0.1, 0.1)).find("internal 1: inner radius -0.1"), std::string::npos);
  EXPECT_NE(message(ring(0.5, 0.5, 0.1, 0.4)).find("internal 1: outer radius 0.4"), std::string::npos);
  EXPECT_NE(message(ring(0.5, 0.5, -0.1)).find("internal 1: top"), std::string::npos);
  Internal whole = ring(0.5, 0.0, 0.1);
  whole.bottom = -kInf;
  whole.top = kInf;
  EXPECT_NE(message(whole).find("it fills the whole tank"), std::string::npos);
  Internal open;
  open.kind = InternalKind::solid;
  open.surface_file = "plate.stl";
  open.surface_vertices = (Eigen::MatrixX3d(3, 3) << 0, 0, 0.5, 0.1, 0, 0.5, 0, 0.1, 0.5).finished();
  open.surface_triangles = (Eigen::MatrixX3i(1, 3) << 0, 1, 2).finished();
  EXPECT_NE(message(open).find("internal 1: plate.stl: "), std::string::npos) << message(open);
}

TEST(InternalsDomain, VolumesAreTheTankMinusTheInternals) {
  TankShape shape = test_support::cylinder(1.0, 2.0);
  const double R = 1.0, L = 2.0;
  const SurfacePlane top{Vector3d::UnitZ(), 10.0};
  // A floating annular disc: exact.
  {
    const auto g = make_liquid_domain(TankGeometry::create(shape), shape, {ring(0.7, 0.2, 0.1, 0.6)});
    const double expected = kPi * R * R * L - kPi * (0.36 - 0.04) * 0.1;
    EXPECT_LT(std::abs(g->clipped_moments(top).volume - expected) / expected, 1e-12);
    // Cut through the disc: the disc's slice is missing from the free surface.
    const SectionProperties s = g->section({Vector3d::UnitZ(), 0.7});
    EXPECT_LT(std::abs(s.area - kPi * (1.0 - 0.32)) / kPi, 1e-9);
  }
  // A ring baffle on the wall: its wetted part is faceted, to about 1e-3 of its own volume.
  {
    const auto g = make_liquid_domain(TankGeometry::create(shape), shape, {ring(1.0, 0.8, 0.02)});
    const double baffle = kPi * (1.0 - 0.64) * 0.02, expected = kPi * R * R * L - baffle;
    EXPECT_LT(std::abs(g->clipped_moments(top).volume - expected), 2e-3 * baffle);
    const double below = g->clipped_moments({Vector3d::UnitZ(), 0.5}).volume;
    EXPECT_LT(std::abs(below - kPi * 0.5) / (kPi * 0.5), 1e-12) << "below the baffle: the bare cylinder";
  }
}

// A cube of half-edge `half` centred at `centre`, outward triangles, as an OFF file's text.
std::string cube_off(const Vector3d& centre, double half) {
  std::string off = "OFF\n8 12 0\n";
  for (int i = 0; i < 8; ++i)
    off += std::to_string(centre.x() + ((i & 1) ? half : -half)) + " " + std::to_string(centre.y() + ((i & 2) ? half : -half)) +
           " " + std::to_string(centre.z() + ((i & 4) ? half : -half)) + "\n";
  for (const char* face : {"0 2 3 1", "4 5 7 6", "0 1 5 4", "2 6 7 3", "0 4 6 2", "1 3 7 5"}) {
    int a, b, c, d;
    std::sscanf(face, "%d %d %d %d", &a, &b, &c, &d);
    off += "3 " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + "\n3 " + std::to_string(a) +
           " " + std::to_string(c) + " " + std::to_string(d) + "\n";
  }
  return off;
}

TEST(InternalsDomain, SolidFromASurfaceFile) {
  // A cube of edge 0.4 centred at (0.2, 0, 0.8).
  test_support::TempDir tmp("sloshfem_internals");
  tmp.write("cube.off", cube_off({0.2, 0.0, 0.8}, 0.2));
  const std::string tank = tmp.write("tank.yaml", kCylinder + "internals:\n  - {type: solid, file: cube.off}\n");
  const TankProblem p = read_tank_file(tank);
  const auto g = tank_geometry(p);
  const double expected = kPi * 2.0 - 0.064;
  EXPECT_LT(std::abs(g->clipped_moments({Vector3d::UnitZ(), 10.0}).volume - expected) / expected, 1e-12);
  EXPECT_FALSE(g->axisymmetric());
  // Moved into the wall, it sticks out.
  Internal moved = p.internals[0];
  moved.surface_vertices.col(0).array() += 0.7;
  try {
    make_liquid_domain(TankGeometry::create(p.shape), p.shape, {moved});
    ADD_FAILURE() << "no error";
  } catch (const InternalError& e) {
    EXPECT_NE(std::string(e.what()).find("the solid sticks out of the tank"), std::string::npos) << e.what();
  }
}

// A solid resting on a ring baffle, or closer to it than the feature limit, is refused as two
// annular internals are (issue 29: the boolean overlap volume alone let touching solids through).
TEST(InternalsDomain, SolidTouchingARingIsRefused) {
  test_support::TempDir tmp("sloshfem_internals");
  tmp.write("cube.off", cube_off({0.2, 0.0, 0.8}, 0.2));  // bottom face at z = 0.6, out to r = 0.45
  const auto error = [&](double ring_top) {
    const std::string ring = "  - {type: ring_baffle, height: " + std::to_string(ring_top - 0.015) +
                             ", inner_radius: 0.3, thickness: 0.03}\n";
    const std::string tank = tmp.write("tank.yaml", kCylinder + "internals:\n  - {type: solid, file: cube.off}\n" + ring);
    try {
      tank_geometry(read_tank_file(tank));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string touching = error(0.6), near = error(0.599);
  EXPECT_NE(touching.find("tank.yaml: internals[1]: the ring baffle touches internal 0 (expected separate internals, "
                          "at least 0.00346"),
            std::string::npos)
      << touching;
  EXPECT_NE(near.find("tank.yaml: internals[1]: the ring baffle comes within 0.001"), std::string::npos) << near;
  EXPECT_NE(near.find(" m of internal 0 (expected separate internals"), std::string::npos) << near;
  EXPECT_EQ(error(0.55), "no error");
}

// The count, the smallest feature next to the tank's size and the gaps between annular internals
// are decided before any tessellation or boolean (fem/internals_limits.hpp), and the edge circles
// of every internal are checked before the first is tessellated (issue 29: 100 rings with the last
// above the top took 25 s, 300 discs did not finish, a 1e-4 m ring in an R = 1e4 m tank took 63 s
// and 3 GB, touching ring baffles were accepted, a disc 1e-5 m from the wall ended in exit 3).
TEST(InternalsDomain, LimitsAreDecidedBeforeAnyBoolean) {
  std::string many;
  for (int k = 0; k < 40; ++k)
    many += "  - {type: disc, height: " + std::to_string(0.04 * (k + 1)) + ", outer_radius: 0.5, thickness: 0.01}\n";
  std::string last_above;
  for (int k = 0; k < 20; ++k)
    last_above += "  - {type: ring_baffle, height: " + std::to_string(0.09 * (k + 1)) +
                  ", inner_radius: 0.8, thickness: 0.01}\n";
  last_above += "  - {type: ring_baffle, height: 5, inner_radius: 0.8, thickness: 0.01}\n";
  struct Case {
    std::string yaml, expected, head = kCylinder;
  };
  const std::vector<Case> cases = {
      {many, "tank.yaml: internals: 40 internals (expected at most 32)"},
      {last_above, "tank.yaml: internals[20]: the ring baffle's edge at"},
      {"  - {type: ring_baffle, height: 5000, inner_radius: 8000, thickness: 1e-4}\n",
       "internals[0]: the ring baffle's thickness 0.0001 m is too small next to the tank",
       "tank: {shape: cylinder, radius: 10000, length: 20000}\nfill: {height: 10000}\nliquid: {density: 1000}\n"},
      {"  - {type: ring_baffle, height: 0.5, inner_radius: 0.8, thickness: 0.03}\n"
       "  - {type: ring_baffle, height: 0.53, inner_radius: 0.8, thickness: 0.03}\n",
       "internals[1]: the ring baffle touches internal 0"},
      {"  - {type: disc, height: 0.5, outer_radius: 0.99999, thickness: 0.03}\n",
       "internals[0]: the disc's gap to the tank wall is 1e-05 m"},
      {"  - {type: ring_baffle, height: 0.5, inner_radius: 0.999, thickness: 0.03}\n",
       "internals[0]: the ring baffle's gap to the tank wall is 0.001 m"},
  };
  for (const Case& c : cases) {
    const auto start = std::chrono::steady_clock::now();
    const std::string message = domain_error(c.yaml, c.head);
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 3.0) << message;
  }
}

// A bar through a torus's hole has every vertex in the liquid but its middle outside the tank: it
// is refused as sticking out, where its whole volume used to be subtracted (liquid volume wrong).
TEST(InternalsDomain, SolidThroughATorusHoleSticksOut) {
  test_support::TempDir tmp("sloshfem_internals");
  std::string off = "OFF\n8 12 0\n";
  for (int i = 0; i < 8; ++i)
    off += std::to_string((i & 1) ? 1.3 : -1.3) + " " + std::to_string((i & 2) ? 0.05 : -0.05) + " " +
           std::to_string((i & 4) ? 0.05 : -0.05) + "\n";
  for (const char* face : {"0 2 3 1", "4 5 7 6", "0 1 5 4", "2 6 7 3", "0 4 6 2", "1 3 7 5"}) {
    int a, b, c, d;
    std::sscanf(face, "%d %d %d %d", &a, &b, &c, &d);
    off += "3 " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + "\n3 " + std::to_string(a) +
           " " + std::to_string(c) + " " + std::to_string(d) + "\n";
  }
  tmp.write("bar.off", off);
  const std::string tank = tmp.write("tank.yaml",
                                     "tank: {shape: torus, major_radius: 1.2, minor_radius: 0.3}\nfill: {fraction: 0.5}\n"
                                     "liquid: {density: 1000}\ninternals:\n  - {type: solid, file: bar.off}\n");
  try {
    tank_geometry(read_tank_file(tank));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("internals[0]: the solid sticks out of the tank between its vertices"),
              std::string::npos)
        << e.what();
  }
}

TEST(InternalsDomain, ProjectionPutsBafflePointsOnTheExactBaffle) {
  TankShape shape = test_support::cylinder(1.0, 2.0);
  const auto g = make_liquid_domain(TankGeometry::create(shape), shape, {ring(1.0, 0.8, 0.02)});
  // On the baffle's top face near the wall: stays there (not onto the wall 0.05 away).
  const Vector3d on_top(0.95, 0.0, 1.01);
  EXPECT_EQ(g->project_to_wall(on_top), on_top);
  // On a chord of the inner edge face, inside the hole: onto the exact face r = 0.8. Before, points
  // on an internal stayed on its facets.
  const Vector3d inner = g->project_to_wall(Vector3d(0.0, 0.799, 1.0));
  EXPECT_NEAR((inner - Vector3d(0.0, 0.8, 1.0)).norm(), 0.0, 1e-12);
  // On the wall above the baffle: the wall.
  const Vector3d wall = g->project_to_wall(Vector3d(0.0, 0.999, 1.3));
  EXPECT_NEAR(std::hypot(wall.x(), wall.y()), 1.0, 1e-12);
  // Pushed outwards from the junction of the baffle's top face and the wall: onto the junction.
  const Vector3d junction = g->project_to_wall(Vector3d(1.002, 0.0, 1.008));
  EXPECT_LT((junction - Vector3d(1.0, 0.0, 1.01)).norm(), 1e-9);
}

// Largest distance from the exact tube (radii 0.3 and 0.35, bottom 0.4) of the P2 nodes of the
// boundary facets that lie on it, in an upright cylinder R = 1 filled to 1.
double tube_node_offset(const TankAnalysis& a) {
  double worst = 0.0;
  for (Eigen::Index f = 0; f < a.space.boundary_facets.rows(); ++f) {
    if (a.space.facet_tags(f) != static_cast<int>(BoundaryTag::wall)) continue;
    for (Eigen::Index k = 0; k < a.space.boundary_facets.cols(); ++k) {
      const Vector3d x = a.space.nodes.row(a.space.boundary_facets(f, k));
      const double r = std::hypot(x.x(), x.y());
      if (r > 0.37 || r < 0.28 || x.z() < 0.38) continue;
      const double to_faces = std::min(std::abs(r - 0.3), std::abs(r - 0.35));
      worst = std::max(worst, x.z() < 0.4 + 1e-9 ? std::min(to_faces, std::abs(x.z() - 0.4)) : to_faces);
    }
  }
  return worst;
}

TEST(InternalsMesh, TubeNodesLieOnTheExactTube) {
  // A tube through the free surface: its inner column's area sets the first (m = 0) mode. On the
  // tube's facets (chords of its circles) that area was 1.8 % short at the default mesh, and the
  // eigenvalues carried a bias no refinement removed: lambda_1 = 1.3136 on the 3-D path at
  // --accuracy 3e-4 and 1e-4 against 1.31234 on the meridian path (docs/geometry.md).
  TankAnalysis a;
  a.problem.source_file = "test";
  a.problem.shape = test_support::cylinder(1.0, 2.0);
  a.problem.internals = {test_support::tube(0.3, 0.35, 0.4)};
  a.problem.fill = FillSpec{false, 1.0};
  a.problem.mesh.size = 0.2;
  a.problem.mesh.graded = false;
  a.problem.method = AnalysisMethod::three_d;
  run_analysis(a, Stage::fe);
  const double offset = tube_node_offset(a);
  std::printf("tube: %d tetrahedra, %d edges pulled back, largest node offset from the tube %.3e\n",
              a.mesh_summary.tetrahedra, a.space.partially_curved_edges, offset);
  EXPECT_EQ(a.space.partially_curved_edges, 0);
  EXPECT_LT(offset, 1e-9);
}

// First sloshing eigenvalues of an upright cylinder R = 1 filled to h with the given internals,
// P2 curved on a uniform mesh of edge length `size`.
Eigen::VectorXd cylinder_lambdas(double length, double h, const std::vector<Internal>& internals, double size,
                                 int modes = 3) {
  TankAnalysis a;
  a.problem.source_file = "test";
  a.problem.shape.kind = ShapeKind::cylinder;
  a.problem.shape.radius = 1.0;
  a.problem.shape.length = length;
  a.problem.internals = internals;
  a.problem.fill = FillSpec{false, h};
  a.problem.mesh.size = size;
  a.problem.mesh.graded = false;
  a.problem.modes = modes;
  run_analysis(a, Stage::modes);
  std::printf("  %zu internals: %d tetrahedra, lambda_1 = %.8f\n", internals.size(), a.mesh_summary.tetrahedra,
              a.quantities.lambda(0));
  return a.quantities.lambda;
}

TEST(InternalsPhysics, DeepBaffleLeavesTheFirstFrequency) {
  // 2.2 R below the free surface: the first mode's potential is exp(-1.84 * 2.2) ~ 2 % there.
  const double h = 3.0;
  const Eigen::VectorXd bare = cylinder_lambdas(3.4, h, {}, 0.2);
  const Eigen::VectorXd baffled = cylinder_lambdas(3.4, h, {ring(h - 2.2, 0.8, 0.02)}, 0.2);
  const double exact = 1.841184 * std::tanh(1.841184 * h);
  std::printf("bare %.8f (exact %.8f), baffled %.8f\n", bare(0), exact, baffled(0));
  EXPECT_LT(std::abs(std::sqrt(baffled(0) / bare(0)) - 1.0), 1e-3) << "frequency ratio";
}

TEST(InternalsPhysics, ShallowBaffleLowersTheFrequencyMoreWhenWider) {
  const double h = 1.2, depth = 0.15;
  const double bare = cylinder_lambdas(1.5, h, {}, 0.25)(0);
  double previous = bare;
  for (const double width : {0.1, 0.2}) {
    const double lambda = cylinder_lambdas(1.5, h, {ring(h - depth, 1.0 - width, 0.02)}, 0.25)(0);
    std::printf("w/R = %.2f, d/R = %.2f: omega/omega_0 = %.5f\n", width, depth, std::sqrt(lambda / bare));
    EXPECT_LT(lambda, previous) << "width " << width;
    previous = lambda;
  }
}

TEST(InternalsPhysics, FreeSurfaceThroughABaffle) {
  // The surface lies inside the baffle's thickness: Gamma0 is the opening, a disc of radius
  // a = 0.7. The liquid contains the column r < a of the same depth and lies in the half-space
  // under a lid with that hole, so (a larger domain has larger sloshing eigenvalues) lambda_1 lies
  // between the column's (k/a) tanh(k h/a) and the ice-fishing value 2.7547/a (Henrici, Troesch &
  // Wuytack 1970, the first antisymmetric mode of a half-space through a circular aperture).
  const double h = 1.0, a = 0.7;
  const Eigen::VectorXd lambda = cylinder_lambdas(1.5, h, {ring(h, a, 0.06)}, 0.25);
  const double column = 1.841184 / a * std::tanh(1.841184 * h / a), half_space = 2.7547 / a;
  std::printf("surface through the baffle: lambda_1 = %.6f in (%.6f, %.6f)\n", lambda(0), column, half_space);
  EXPECT_GT(lambda(0), column);
  EXPECT_LT(lambda(0), half_space);
}

TEST(InternalsDamping, MilesCorrelation) {
  // beta = 1 - 0.8^2 = 0.36, d/R = 0.2, eta/R = 0.1.
  const double zeta = miles_ring_baffle_damping(0.2, 0.2, 1.0, 0.1);
  EXPECT_NEAR(zeta, 2.83 * std::exp(-0.92) * std::pow(0.36, 1.5) * std::sqrt(0.1), 1e-15);
  EXPECT_EQ(miles_ring_baffle_damping(0.2, -0.1, 1.0, 0.1), 0.0);
  EXPECT_LT(miles_ring_baffle_damping(0.2, 0.5, 1.0, 0.1), zeta);
  EXPECT_GT(miles_ring_baffle_damping(0.3, 0.2, 1.0, 0.1), zeta);
  EXPECT_TRUE(miles_validity_note(0.2, 0.2, 1.0, 0.1).empty());
  EXPECT_NE(miles_validity_note(0.2, 0.05, 1.0, 0.1).find("depth"), std::string::npos);
  EXPECT_NE(miles_validity_note(0.5, 0.2, 1.0, 0.1).find("width"), std::string::npos);
  EXPECT_THROW(miles_ring_baffle_damping(1.5, 0.2, 1.0, 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace sloshfem
