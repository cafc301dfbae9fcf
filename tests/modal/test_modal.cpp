// Sloshing modes on small structured P1 meshes assembled here, so that the modal layer is checked
// against closed forms (docs/validation.md) independently of the fem layer.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "fem/errors.hpp"
#include "modal/sloshing_modes.hpp"

namespace sloshfem {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;
using Method = SloshModeOptions::Method;
constexpr double pi = std::numbers::pi;

struct TetMesh {
  Eigen::MatrixXd nodes;  // #N x 3
  std::vector<std::array<int, 4>> tets;
  std::vector<std::array<int, 3>> top;  // free-surface triangles
};

// Box [0,a]x[0,b]x[0,c], free surface z = c. Each cell is cut into the 6 Kuhn tetrahedra, mirrored
// in odd cells along each axis: conforming, and for even nx, ny invariant under the reflections
// x -> a - x, y -> b - y (and x <-> y when a = b, nx = ny), so square boxes have exact pairs.
TetMesh box_mesh(double a, double b, double c, int nx, int ny, int nz) {
  TetMesh mesh;
  const auto id = [&](int i, int j, int k) { return i + (nx + 1) * (j + (ny + 1) * k); };
  mesh.nodes.resize((nx + 1) * (ny + 1) * (nz + 1), 3);
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) mesh.nodes.row(id(i, j, k)) << a * i / nx, b * j / ny, c * k / nz;
  const std::array<std::array<int, 3>, 6> orders = {{{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::array<int, 3> cell = {i, j, k}, mirrored = {i % 2, j % 2, k % 2};
        for (const auto& order : orders) {
          std::array<int, 3> offset = {0, 0, 0};
          std::array<int, 4> tet{};
          for (int v = 0; v < 4; ++v) {
            if (v > 0) offset[order[v - 1]] = 1;
            std::array<int, 3> corner{};
            for (int d = 0; d < 3; ++d) corner[d] = cell[d] + (mirrored[d] ? 1 - offset[d] : offset[d]);
            tet[v] = id(corner[0], corner[1], corner[2]);
          }
          mesh.tets.push_back(tet);
        }
      }
  const auto on_top = [&](int v) { return v >= id(0, 0, nz); };
  for (const auto& tet : mesh.tets)
    for (int skip = 0; skip < 4; ++skip) {
      std::array<int, 3> face{};
      for (int v = 0, f = 0; v < 4; ++v)
        if (v != skip) face[f++] = tet[v];
      if (on_top(face[0]) && on_top(face[1]) && on_top(face[2])) mesh.top.push_back(face);
    }
  return mesh;
}

// Upright cylinder radius R, depth h, free surface z = h: disk of rings of 6r nodes zipped
// together, extruded in nz layers. Prisms are cut by orienting each edge (inner ring to outer
// ring, then by position inside the 60-degree sector), which keeps the mesh invariant under
// 60-degree rotations: m = 1, 2, 4, 5 pairs are exact, m = 3 partners split (3% at 10 rings).
TetMesh cylinder_mesh(double R, double h, int rings, int nz) {
  std::vector<int> ring = {0}, slot = {0};
  std::vector<Eigen::Vector2d> disk = {Eigen::Vector2d::Zero()};
  std::vector<int> first = {0};
  for (int r = 1; r <= rings; ++r) {
    first.push_back(int(disk.size()));
    for (int j = 0; j < 6 * r; ++j) {
      const double phi = 2.0 * pi * j / (6.0 * r);
      disk.emplace_back(R * r / rings * std::cos(phi), R * r / rings * std::sin(phi));
      ring.push_back(r);
      slot.push_back(j);
    }
  }
  std::vector<std::array<int, 3>> triangles;
  for (int j = 0; j < 6; ++j) triangles.push_back({0, first[1] + j, first[1] + (j + 1) % 6});
  for (int r = 1; r < rings; ++r) {
    const int n_in = 6 * r, n_out = 6 * (r + 1);
    const auto in = [&](int p) { return first[r] + p % n_in; };
    const auto out = [&](int q) { return first[r + 1] + q % n_out; };
    for (int p = 0, q = 0; p < n_in || q < n_out;) {
      // Exact angle comparison (p+1)/n_in < (q+1)/n_out keeps the zipping identical in every sector.
      if (q == n_out || (p < n_in && (p + 1) * n_out < (q + 1) * n_in)) {
        triangles.push_back({in(p), in(p + 1), out(q)});
        ++p;
      } else {
        triangles.push_back({in(p), out(q), out(q + 1)});
        ++q;
      }
    }
  }
  const auto before = [&](int u, int v) {
    if (ring[u] != ring[v]) return ring[u] < ring[v];
    const int r = ring[u];
    if (r == 1) return slot[v] == (slot[u] + 1) % 6;
    return slot[u] % r < slot[v] % r;
  };
  const int n2 = int(disk.size());
  TetMesh mesh;
  mesh.nodes.resize(n2 * (nz + 1), 3);
  for (int k = 0; k <= nz; ++k)
    for (int v = 0; v < n2; ++v) mesh.nodes.row(v + n2 * k) << disk[v].x(), disk[v].y(), h * k / nz;
  for (auto t : triangles) {
    std::sort(t.begin(), t.end(), before);
    for (int k = 0; k < nz; ++k) {
      const int a = t[0] + n2 * k, b = t[1] + n2 * k, c = t[2] + n2 * k;
      const int a1 = a + n2, b1 = b + n2, c1 = c + n2;
      mesh.tets.push_back({a, b, c, c1});
      mesh.tets.push_back({a, b, b1, c1});
      mesh.tets.push_back({a, a1, b1, c1});
    }
    mesh.top.push_back({t[0] + n2 * nz, t[1] + n2 * nz, t[2] + n2 * nz});
  }
  return mesh;
}

struct Discrete {
  SparseMatrix A, B;              // #N x #N
  Eigen::VectorXi surface_nodes;  // n_G
  Eigen::MatrixXd nodes;          // #N x 3
  double volume = 0.0;
};

// P1 assembly: A_ij = sum_T |T| grad l_i . grad l_j, B_ij = sum_F |F| (1 + delta_ij) / 12.
Discrete assemble(const TetMesh& mesh) {
  const int n = int(mesh.nodes.rows());
  Discrete fem;
  fem.nodes = mesh.nodes;
  std::vector<Eigen::Triplet<double>> a, b;
  for (const auto& tet : mesh.tets) {
    Eigen::Matrix3d edges;
    for (int d = 0; d < 3; ++d) edges.col(d) = (mesh.nodes.row(tet[d + 1]) - mesh.nodes.row(tet[0])).transpose();
    const double volume = std::abs(edges.determinant()) / 6.0;
    EXPECT_GT(volume, 0.0);
    fem.volume += volume;
    Eigen::Matrix<double, 4, 3> grad;
    grad.bottomRows(3) = edges.inverse();
    grad.row(0) = -grad.bottomRows(3).colwise().sum();
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) a.emplace_back(tet[i], tet[j], volume * grad.row(i).dot(grad.row(j)));
  }
  std::vector<int> surface;
  for (const auto& face : mesh.top) {
    const Eigen::Vector3d p0 = mesh.nodes.row(face[0]), p1 = mesh.nodes.row(face[1]), p2 = mesh.nodes.row(face[2]);
    const double area = 0.5 * (p1 - p0).cross(p2 - p0).norm();
    for (int i = 0; i < 3; ++i) {
      surface.push_back(face[i]);
      for (int j = 0; j < 3; ++j) b.emplace_back(face[i], face[j], area * (i == j ? 2.0 : 1.0) / 12.0);
    }
  }
  std::sort(surface.begin(), surface.end());
  surface.erase(std::unique(surface.begin(), surface.end()), surface.end());
  fem.surface_nodes = Eigen::Map<Eigen::VectorXi>(surface.data(), Eigen::Index(surface.size()));
  fem.A.resize(n, n);
  fem.A.setFromTriplets(a.begin(), a.end());
  fem.B.resize(n, n);
  fem.B.setFromTriplets(b.begin(), b.end());
  return fem;
}

// S = A_GG - A_GI A_II^-1 A_IG, dense, computed independently of the modal code.
Eigen::MatrixXd schur_complement(const Discrete& fem) {
  const int n = int(fem.A.rows()), n_G = int(fem.surface_nodes.size());
  Eigen::VectorXi local = Eigen::VectorXi::Constant(n, -1);
  for (int i = 0; i < n_G; ++i) local(fem.surface_nodes(i)) = i;
  Eigen::VectorXi interior_index = Eigen::VectorXi::Constant(n, -1);
  int n_I = 0;
  for (int v = 0; v < n; ++v)
    if (local(v) < 0) interior_index(v) = n_I++;
  std::vector<Eigen::Triplet<double>> ii;
  Eigen::MatrixXd A_IG = Eigen::MatrixXd::Zero(n_I, n_G), A_GG = Eigen::MatrixXd::Zero(n_G, n_G);
  for (int c = 0; c < fem.A.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(fem.A, c); it; ++it) {
      const int r = int(it.row()), col = int(it.col());
      if (local(r) >= 0 && local(col) >= 0)
        A_GG(local(r), local(col)) += it.value();
      else if (local(r) < 0 && local(col) >= 0)
        A_IG(interior_index(r), local(col)) += it.value();
      else if (local(r) < 0 && local(col) < 0)
        ii.emplace_back(interior_index(r), interior_index(col), it.value());
    }
  SparseMatrix A_II(n_I, n_I);
  A_II.setFromTriplets(ii.begin(), ii.end());
  const Eigen::SimplicialLDLT<SparseMatrix> solver(A_II);
  const Eigen::MatrixXd S = A_GG - A_IG.transpose() * solver.solve(A_IG);
  return 0.5 * (S + S.transpose());
}

// RecordProperty value with enough digits to read tolerances off the XML output.
std::string scientific(double value) {
  std::ostringstream out;
  out << std::scientific << std::setprecision(3) << value;
  return out.str();
}

double box_lambda(double a, double b, double h, int i, int j) {
  const double k = pi * std::hypot(i / a, j / b);
  return k * std::tanh(k * h);
}

Eigen::MatrixXd surface_positions(const Discrete& fem) {
  Eigen::MatrixXd P(fem.surface_nodes.size(), 3);
  for (Eigen::Index i = 0; i < P.rows(); ++i) P.row(i) = fem.nodes.row(fem.surface_nodes(i));
  return P;
}

Eigen::MatrixXd trace(const Eigen::MatrixXd& U, const Discrete& fem) {
  Eigen::MatrixXd T(fem.surface_nodes.size(), U.cols());
  for (Eigen::Index i = 0; i < T.rows(); ++i) T.row(i) = U.row(fem.surface_nodes(i));
  return T;
}

SloshModeOptions options_for(Method method, int count) {
  SloshModeOptions options;
  options.method = method;
  options.count = count;
  return options;
}

TEST(SloshingModes, BoxEigenvaluesAndSloshMassMatchClosedForm) {
  const double a = 1.0, b = 0.7, h = 0.5;
  const Discrete fem = assemble(box_mesh(a, b, h, 24, 16, 10));
  SloshModeSummary summary;
  const SloshModes modes =
      solve_sloshing_modes(fem.A, fem.B, fem.surface_nodes, fem.nodes, options_for(Method::automatic, 4), &summary);
  EXPECT_EQ(summary.method_used, Method::dense_schur);
  ASSERT_EQ(modes.lambda.size(), 4);
  const double exact[4] = {box_lambda(a, b, h, 1, 0), box_lambda(a, b, h, 0, 1), box_lambda(a, b, h, 1, 1),
                           box_lambda(a, b, h, 2, 0)};
  for (int n = 0; n < 4; ++n) {
    const double error = std::abs(modes.lambda(n) - exact[n]) / exact[n];
    RecordProperty("lambda_rel_error_" + std::to_string(n), scientific(error));
    EXPECT_LT(error, n == 0 ? 1e-2 : 2e-2) << "mode " << n << ": " << modes.lambda(n) << " vs " << exact[n];
  }
  const ModalQuantities q =
      modal_quantities(modes, surface_positions(fem), surface_block(fem.B, fem.surface_nodes), 1000.0, 9.81);
  EXPECT_NEAR(q.surface_area, a * b, 1e-12);
  EXPECT_NEAR((q.surface_centroid - Eigen::Vector3d(a / 2, b / 2, h)).norm(), 0.0, 1e-12);
  // m_1 / m_L = 8 a tanh(pi h / a) / (pi^3 h) for the (1, 0) mode.
  const double liquid_mass = 1000.0 * fem.volume;
  const double expected = 8.0 * a * std::tanh(pi * h / a) / (pi * pi * pi * h);
  EXPECT_NEAR(q.slosh_mass(0, 0) / liquid_mass / expected, 1.0, 2e-2);
  EXPECT_LT(q.slosh_mass(0, 1), 1e-12 * liquid_mass);
  EXPECT_NEAR(q.omega(0), std::sqrt(9.81 * modes.lambda(0)), 1e-12);
  EXPECT_NEAR(q.modal_mass(0), 1000.0 / modes.lambda(0), 1e-9);
}

TEST(SloshingModes, DenseAndShiftInvertRoutesAgree) {
  const Discrete fem = assemble(box_mesh(1.0, 0.7, 0.5, 12, 8, 6));
  const Eigen::MatrixXd S = schur_complement(fem);
  const SparseMatrix M_G = surface_block(fem.B, fem.surface_nodes);
  SloshModeSummary dense_summary, given_summary, lanczos_summary;
  const SloshModes dense = solve_sloshing_modes(fem.A, fem.B, fem.surface_nodes, fem.nodes,
                                                options_for(Method::dense_schur, 8), &dense_summary);
  const SloshModes given = solve_sloshing_modes(fem.A, fem.B, fem.surface_nodes, fem.nodes,
                                                options_for(Method::dense_schur, 8), &given_summary, &S);
  const SloshModes lanczos = solve_sloshing_modes(fem.A, fem.B, fem.surface_nodes, fem.nodes,
                                                  options_for(Method::shift_invert, 8), &lanczos_summary);
  EXPECT_EQ(lanczos_summary.method_used, Method::shift_invert);
  SloshModeOptions automatic = options_for(Method::automatic, 8);
  automatic.dense_limit = int(fem.surface_nodes.size()) - 1;
  SloshModeSummary automatic_summary;
  solve_sloshing_modes(fem.A, fem.B, fem.surface_nodes, fem.nodes, automatic, &automatic_summary);
  EXPECT_EQ(automatic_summary.method_used, Method::shift_invert);
  ASSERT_EQ(dense.lambda.size(), 8);
  ASSERT_EQ(lanczos.lambda.size(), 8);
  ASSERT_EQ(given.lambda.size(), 8);
  const double lambda_gap = ((dense.lambda - lanczos.lambda).array() / dense.lambda.array()).abs().maxCoeff();
  const double given_gap = ((dense.lambda - given.lambda).array() / dense.lambda.array()).abs().maxCoeff();
  RecordProperty("lambda_rel_gap_dense_lanczos", scientific(lambda_gap));
  EXPECT_LT(lambda_gap, 1e-9);
  EXPECT_LT(given_gap, 1e-9);
  // Deterministic signs: the same shapes and potentials from both routes.
  RecordProperty("zeta_max_gap_dense_lanczos", scientific((dense.zeta - lanczos.zeta).cwiseAbs().maxCoeff()));
  RecordProperty("orthonormality_error_lanczos", scientific(lanczos_summary.max_orthonormality_error));
  RecordProperty("relative_residual_lanczos", scientific(lanczos_summary.max_relative_residual));
  RecordProperty("relative_residual_dense", scientific(dense_summary.max_relative_residual));
  EXPECT_LT((dense.zeta - lanczos.zeta).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((dense.potential - lanczos.potential).cwiseAbs().maxCoeff(), 1e-6);
  const Eigen::VectorXd mass_one = M_G * Eigen::VectorXd::Ones(M_G.rows());
  for (const SloshModes* modes : {&dense, &given, &lanczos}) {
    const Eigen::MatrixXd gram = modes->zeta.transpose() * (M_G * modes->zeta);
    EXPECT_LT((gram - Eigen::MatrixXd::Identity(8, 8)).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LT((mass_one.transpose() * modes->zeta).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((trace(modes->potential, fem) - modes->zeta).cwiseAbs().maxCoeff(), 1e-14);
    // Harmonic: A u vanishes off Gamma0 and equals lambda M_G zeta on it.
    const Eigen::MatrixXd residual = fem.A * modes->potential - fem.B * modes->potential * modes->lambda.asDiagonal();
    EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-9);
  }
  EXPECT_LT(dense_summary.max_relative_residual, 1e-9);
  EXPECT_LT(lanczos_summary.max_relative_residual, 1e-9);
  EXPECT_GT(lanczos_summary.operator_applications, 0);
  EXPECT_NE(lanczos_summary.full_report().find("shift_invert"), std::string::npos);
}

TEST(SloshingModes, SquareBoxPairAlignsWithBodyAxes) {
  const Discrete fem = assemble(box_mesh(1.0, 1.0, 0.5, 12, 12, 6));
  const SparseMatrix M_G = surface_block(fem.B, fem.surface_nodes);
  const Eigen::MatrixXd P = surface_positions(fem);
  SloshModes by_route[2];
  const Method routes[2] = {Method::dense_schur, Method::shift_invert};
  for (int route = 0; route < 2; ++route) {
    SloshModeSummary summary;
    const SloshModes modes =
        solve_sloshing_modes(fem.A, fem.B, fem.surface_nodes, fem.nodes, options_for(routes[route], 6), &summary);
    ASSERT_GE(modes.lambda.size(), 6);
    // (1,0)/(0,1) and (1,1)... : the first two modes are one exactly degenerate group.
    EXPECT_EQ(modes.group(0), modes.group(1));
    EXPECT_NE(modes.group(1), modes.group(2));
    EXPECT_GE(summary.degenerate_groups, 1);
    EXPECT_LT(std::abs(modes.lambda(0) - modes.lambda(1)) / modes.lambda(0), 1e-10);
    const ModalQuantities q = modal_quantities(modes, P, M_G, 1000.0, 9.81);
    const double x_of_x = q.coupling(0, 0), y_of_x = q.coupling(0, 1);
    const double x_of_y = q.coupling(1, 0), y_of_y = q.coupling(1, 1);
    RecordProperty(std::string("pair_cross_coupling_") + (route == 0 ? "dense" : "lanczos"),
                   scientific(std::max(std::abs(y_of_x / x_of_x), std::abs(x_of_y / y_of_y))));
    EXPECT_GT(x_of_x, 0.0);
    EXPECT_GT(y_of_y, 0.0);
    EXPECT_LT(std::abs(y_of_x), 1e-8 * x_of_x);
    EXPECT_LT(std::abs(x_of_y), 1e-8 * y_of_y);
    EXPECT_NEAR(x_of_x, y_of_y, 1e-9 * x_of_x);
    const Eigen::MatrixXd gram = modes.zeta.transpose() * (M_G * modes.zeta);
    EXPECT_LT((gram - Eigen::MatrixXd::Identity(gram.rows(), gram.cols())).cwiseAbs().maxCoeff(), 1e-10);
    by_route[route] = modes;
  }
  EXPECT_LT((by_route[0].zeta.leftCols(2) - by_route[1].zeta.leftCols(2)).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(SloshingModes, SloshMassesPositiveAndBelowLiquidMass) {
  const Discrete fem = assemble(box_mesh(1.0, 0.7, 0.5, 12, 8, 6));
  const SloshModes modes =
      solve_sloshing_modes(fem.A, fem.B, fem.surface_nodes, fem.nodes, options_for(Method::dense_schur, 40));
  const ModalQuantities q =
      modal_quantities(modes, surface_positions(fem), surface_block(fem.B, fem.surface_nodes), 1000.0, 9.81);
  const double liquid_mass = 1000.0 * fem.volume;
  EXPECT_GE(q.slosh_mass.minCoeff(), 0.0);
  // Gamma0 is the plane z = c, so nothing couples to vertical translation.
  EXPECT_LT(q.coupling.col(2).cwiseAbs().maxCoeff(), 1e-12 * q.coupling.cwiseAbs().maxCoeff());
  const Eigen::RowVector3d total = q.slosh_mass.colwise().sum();
  RecordProperty("slosh_mass_fraction_x", scientific(total(0) / liquid_mass));
  RecordProperty("slosh_mass_fraction_y", scientific(total(1) / liquid_mass));
  EXPECT_LT(total(0), liquid_mass);
  EXPECT_LT(total(1), liquid_mass);
  // The first (x) mode carries nearly all of the x slosh mass.
  EXPECT_GT(q.slosh_mass(0, 0), 0.9 * total(0));
  EXPECT_TRUE((q.lambda.array() > 0.0).all());
  EXPECT_NEAR(q.frequency_hz(3), q.omega(3) / (2.0 * pi), 1e-14);
}

TEST(SloshingModes, KernelLargerThanConstantsIsAnError) {
  // Two disjoint boxes: the constants on each piece are both in the kernel of A.
  const TetMesh one = box_mesh(1.0, 0.7, 0.5, 4, 4, 2);
  TetMesh two = one;
  const int n = int(one.nodes.rows());
  two.nodes.resize(2 * n, 3);
  two.nodes << one.nodes, one.nodes.rowwise() + Eigen::RowVector3d(2.0, 0.0, 0.0);
  for (const auto& t : one.tets) two.tets.push_back({t[0] + n, t[1] + n, t[2] + n, t[3] + n});
  for (const auto& f : one.top) two.top.push_back({f[0] + n, f[1] + n, f[2] + n});
  const Discrete fem = assemble(two);
  for (const Method method : {Method::dense_schur, Method::shift_invert})
    EXPECT_THROW(solve_sloshing_modes(fem.A, fem.B, fem.surface_nodes, fem.nodes, options_for(method, 4)),
                 NumericalError);
}

TEST(SloshingModes, InvalidInputIsRejected) {
  const Discrete fem = assemble(box_mesh(1.0, 0.7, 0.5, 4, 4, 2));
  SparseMatrix B = fem.B;
  B.coeffRef(0, 0) += 1.0;  // node 0 is on the bottom, not on Gamma0
  EXPECT_THROW(surface_block(B, fem.surface_nodes), std::invalid_argument);
  SloshModeOptions options = options_for(Method::automatic, 4);
  options.shift = 1.0;
  EXPECT_THROW(solve_sloshing_modes(fem.A, fem.B, fem.surface_nodes, fem.nodes, options), std::invalid_argument);
  EXPECT_THROW(solve_sloshing_modes(fem.A, fem.B, fem.surface_nodes, fem.nodes,
                                    options_for(Method::automatic, int(fem.surface_nodes.size()))),
               std::invalid_argument);
}

TEST(SloshingModes, CylinderModesClassifiedByAzimuthalNumber) {
  const double R = 1.0, h = 1.0;
  const Discrete fem = assemble(cylinder_mesh(R, h, 10, 8));
  const SparseMatrix M_G = surface_block(fem.B, fem.surface_nodes);
  SloshModeOptions options = options_for(Method::dense_schur, 12);
  options.axisymmetric = RevolutionAxis{};
  SloshModeSummary summary;
  const SloshModes modes = solve_sloshing_modes(fem.A, fem.B, fem.surface_nodes, fem.nodes, options, &summary);
  // Mode 12 completes the m = 5 pair cut by count = 12.
  ASSERT_EQ(modes.lambda.size(), 13);
  ASSERT_TRUE(modes.azimuthal.has_value());
  const AzimuthalClassification& az = *modes.azimuthal;
  const int m[13] = {1, 1, 2, 2, 0, 3, 3, 1, 1, 4, 4, 5, 5};
  const int radial[13] = {0, 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 0, 0};
  for (int n = 0; n < 13; ++n) {
    EXPECT_EQ(az.m(n), m[n]) << "mode " << n;
    EXPECT_EQ(az.radial_index(n), radial[n]) << "mode " << n;
    EXPECT_GT(az.fraction(n), 0.99) << "mode " << n;
  }
  // The mesh has 60-degree rotational symmetry: m = 1, 2, 4, 5 pairs are exact, m = 3 partners
  // split by the hexagonal mesh pattern (about 3%) and stay apart.
  EXPECT_EQ(summary.degenerate_groups, 5);
  EXPECT_EQ(modes.group(0), modes.group(1));
  EXPECT_NE(modes.group(5), modes.group(6));
  const ModalQuantities q = modal_quantities(modes, surface_positions(fem), M_G, 1000.0, 9.81);
  for (const int first : {0, 7}) {
    EXPECT_LT(std::abs(q.coupling(first, 1)), 1e-8 * q.coupling(first, 0));
    EXPECT_LT(std::abs(q.coupling(first + 1, 0)), 1e-8 * q.coupling(first + 1, 1));
  }
  // lambda_11 = k tanh(k h / R) / R with J_1'(k) = 0; m_1 / m_L = 2 R tanh(k h/R) / (k (k^2 - 1) h).
  const double k = 1.841184;
  const double exact = k / R * std::tanh(k * h / R);
  const double mass_ratio = 2.0 * R * std::tanh(k * h / R) / (k * (k * k - 1.0) * h);
  RecordProperty("cylinder_lambda_rel_error", scientific(modes.lambda(0) / exact - 1.0));
  RecordProperty("cylinder_slosh_mass_rel_error",
                 scientific(q.slosh_mass(0, 0) / (1000.0 * fem.volume) / mass_ratio - 1.0));
  EXPECT_NEAR(modes.lambda(0) / exact, 1.0, 2e-2);
  EXPECT_NEAR(q.slosh_mass(0, 0) / (1000.0 * fem.volume) / mass_ratio, 1.0, 2e-2);

  SloshModeOptions lanczos_options = options;
  lanczos_options.method = Method::shift_invert;
  const SloshModes lanczos = solve_sloshing_modes(fem.A, fem.B, fem.surface_nodes, fem.nodes, lanczos_options);
  ASSERT_EQ(lanczos.lambda.size(), 13);
  EXPECT_LT(((modes.lambda - lanczos.lambda).array() / modes.lambda.array()).abs().maxCoeff(), 1e-9);
  EXPECT_EQ(lanczos.azimuthal->m, az.m);
}

TEST(SloshingModes, SplitPairGroupedOnlyForDeclaredAxisymmetricTank) {
  // Stretching y by 2e-4 splits the m = 1 pair by about that much, as mesh asymmetry would.
  TetMesh mesh = cylinder_mesh(1.0, 1.0, 10, 8);
  mesh.nodes.col(1) *= 1.0 + 2e-4;
  const Discrete fem = assemble(mesh);
  const SparseMatrix M_G = surface_block(fem.B, fem.surface_nodes);
  const SloshModes plain =
      solve_sloshing_modes(fem.A, fem.B, fem.surface_nodes, fem.nodes, options_for(Method::dense_schur, 4));
  EXPECT_NE(plain.group(0), plain.group(1));
  SloshModeOptions options = options_for(Method::dense_schur, 4);
  options.axisymmetric = RevolutionAxis{};
  const SloshModes modes = solve_sloshing_modes(fem.A, fem.B, fem.surface_nodes, fem.nodes, options);
  EXPECT_EQ(modes.group(0), modes.group(1));
  const ModalQuantities q = modal_quantities(modes, surface_positions(fem), M_G, 1000.0, 9.81);
  RecordProperty("split_pair_cross_coupling", scientific(std::abs(q.coupling(0, 1) / q.coupling(0, 0))));
  EXPECT_LT(std::abs(q.coupling(0, 1)), 1e-6 * q.coupling(0, 0));
  EXPECT_LT(std::abs(q.coupling(1, 0)), 1e-12 * q.coupling(1, 1));
  // The rotation redistributes, but keeps, the pair's eigenvalues (Rayleigh quotients).
  EXPECT_NEAR(modes.lambda(0) + modes.lambda(1), plain.lambda(0) + plain.lambda(1), 1e-12);
  const Eigen::MatrixXd gram = modes.zeta.transpose() * (M_G * modes.zeta);
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(gram.rows(), gram.cols())).cwiseAbs().maxCoeff(), 1e-10);
}

}  // namespace
}  // namespace sloshfem
