#include "fem/assembly.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <future>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "fem/errors.hpp"

namespace sloshfem {

namespace {

// Reference basis tabulated at the points of a rule, fixed-size so that the element loops
// run on stack matrices (NL = 4, 10, 20 for P1, P2, P3 tetrahedra; 3, 6, 10 for triangles).
template <int NL, int D>
struct Table {
  std::vector<Eigen::Matrix<double, NL, 1>> N;
  std::vector<Eigen::Matrix<double, NL, D>> dN;
  std::vector<double> w;
};

template <int NL>
using TetTable = Table<NL, 3>;
template <int NF>
using TriangleTable = Table<NF, 2>;

// The order follows from the node count: 4 or 3 nodes are P1, 10 or 6 are P2, 20 or 10 are P3.
template <int NL, int D>
constexpr int order_of() {
  if constexpr (NL == D + 1) return 1;
  if constexpr ((D == 3 && NL == 10) || (D == 2 && NL == 6)) return 2;
  return 3;
}

template <int NL, int D, class Basis>
Table<NL, D> tabulate(const QuadratureRule& rule, const Basis& basis) {
  Table<NL, D> table;
  Eigen::VectorXd N;
  Eigen::MatrixXd dN;
  for (Eigen::Index q = 0; q < rule.points.rows(); ++q) {
    basis(order_of<NL, D>(), rule.points.row(q).transpose(), N, dN);
    table.N.emplace_back(N);
    table.dN.emplace_back(dN);
    table.w.push_back(rule.weights(q));
  }
  return table;
}

template <int NL>
TetTable<NL> tabulate_tetrahedron(const QuadratureRule& rule) {
  return tabulate<NL, 3>(rule, [](int order, const Eigen::Vector3d& xi, Eigen::VectorXd& N, Eigen::MatrixXd& dN) {
    tetrahedron_basis(order, xi, N, dN);
  });
}

template <int NF>
TriangleTable<NF> tabulate_triangle(const QuadratureRule& rule) {
  return tabulate<NF, 2>(rule, [](int order, const Eigen::Vector2d& uv, Eigen::VectorXd& N, Eigen::MatrixXd& dN) {
    triangle_basis(order, uv, N, dN);
  });
}

template <int NL>
const TetTable<NL>& tetrahedron_table(bool curved) {
  static const TetTable<NL> straight = tabulate_tetrahedron<NL>(straight_tetrahedron_rule(order_of<NL, 3>()));
  static const TetTable<NL> high = tabulate_tetrahedron<NL>(curved_tetrahedron_rule(order_of<NL, 3>()));
  return curved ? high : straight;
}

template <int NF>
const TriangleTable<NF>& triangle_table() {
  static const TriangleTable<NF> table = tabulate_triangle<NF>(facet_rule(order_of<NF, 2>()));
  return table;
}

// One element seen at its quadrature points in physical terms.
template <int NL>
struct ElementPoints {
  int element = 0;
  Eigen::Matrix<int, NL, 1> dofs;
  const TetTable<NL>* table = nullptr;              // N[q]: basis values
  std::vector<double> dx;                           // w_q det J(q)
  std::vector<Eigen::Matrix<double, NL, 3>> grad;   // row i = (J^-T grad^ phi_i)^T at point q
  std::vector<Eigen::Vector3d> x;                   // physical point q
  std::size_t count() const { return table->w.size(); }
};

// Visits the elements first..last-1 in order.
template <int NL, class Visit>
void for_each_element_in(const FeSpace& space, Eigen::Index first, Eigen::Index last, Visit&& visit) {
  const std::size_t max_points = tetrahedron_table<NL>(true).w.size();
  ElementPoints<NL> P;
  P.dx.resize(max_points);
  P.grad.resize(max_points);
  P.x.resize(max_points);
  Eigen::Matrix<double, NL, 3> X;
  for (Eigen::Index t = first; t < last; ++t) {
    P.element = static_cast<int>(t);
    for (int a = 0; a < NL; ++a) {
      P.dofs(a) = space.elements(t, a);
      X.row(a) = space.nodes.row(P.dofs(a));
    }
    P.table = &tetrahedron_table<NL>(space.element_curved[t] != 0);
    for (std::size_t q = 0; q < P.count(); ++q) {
      const Eigen::Matrix3d J = X.transpose() * P.table->dN[q];
      const double det = J.determinant();
      if (!(det > 0.0))
        throw NumericalError("assembly: element " + std::to_string(t) +
                             " has a non-positive Jacobian determinant (" + std::to_string(det) +
                             "); the mesh must be positively oriented");
      P.grad[q].noalias() = P.table->dN[q] * J.inverse();
      P.dx[q] = P.table->w[q] * det;
      P.x[q].noalias() = X.transpose() * P.table->N[q];
    }
    visit(P);
  }
}

template <int NL, class Visit>
void for_each_element(const FeSpace& space, Visit&& visit) {
  for_each_element_in<NL>(space, 0, space.elements.rows(), std::forward<Visit>(visit));
}

// One boundary facet at its quadrature points: x and the area-weighted normal x_u x x_v.
template <int NF>
struct FacetPoints {
  Eigen::Matrix<int, NF, 1> dofs;
  const TriangleTable<NF>* table = nullptr;
  std::vector<Eigen::Vector3d> x, n_dS;
  std::size_t count() const { return table->w.size(); }
};

bool selected(FacetSelection selection, int tag) {
  switch (selection) {
    case FacetSelection::wall: return tag == static_cast<int>(BoundaryTag::wall);
    case FacetSelection::free_surface: return tag == static_cast<int>(BoundaryTag::free_surface);
    case FacetSelection::all: return true;
  }
  return false;
}

template <int NF, class Visit>
void for_each_facet(const FeSpace& space, FacetSelection selection, Visit&& visit) {
  FacetPoints<NF> P;
  P.table = &triangle_table<NF>();
  P.x.resize(P.count());
  P.n_dS.resize(P.count());
  Eigen::Matrix<double, NF, 3> X;
  for (Eigen::Index f = 0; f < space.boundary_facets.rows(); ++f) {
    if (!selected(selection, space.facet_tags(f))) continue;
    for (int a = 0; a < NF; ++a) {
      P.dofs(a) = space.boundary_facets(f, a);
      X.row(a) = space.nodes.row(P.dofs(a));
    }
    for (std::size_t q = 0; q < P.count(); ++q) {
      const Eigen::Matrix<double, 3, 2> tangents = X.transpose() * P.table->dN[q];
      P.x[q].noalias() = X.transpose() * P.table->N[q];
      P.n_dS[q] = tangents.col(0).cross(tangents.col(1));
    }
    visit(P);
  }
}

// Runs f(std::integral_constant<int, n_local>) for the tetrahedron / triangle size of the space.
template <class F>
void with_element_size(const FeSpace& space, F&& f) {
  if (space.order == 1)
    f(std::integral_constant<int, 4>{});
  else if (space.order == 2)
    f(std::integral_constant<int, 10>{});
  else
    f(std::integral_constant<int, 20>{});
}

template <class F>
void with_facet_size(const FeSpace& space, F&& f) {
  if (space.order == 1)
    f(std::integral_constant<int, 3>{});
  else if (space.order == 2)
    f(std::integral_constant<int, 6>{});
  else
    f(std::integral_constant<int, 10>{});
}

void require_nodal(const FeSpace& space, const Eigen::VectorXd& u, const char* who) {
  if (u.size() != space.nodes.rows())
    throw std::invalid_argument(std::string(who) + ": field has " + std::to_string(u.size()) +
                                " values, the space has " + std::to_string(space.nodes.rows()) + " nodes");
}

// Triplets of M_G; `position` maps a node to its row (all nodes, or -1 / k on Gamma0).
std::vector<Eigen::Triplet<double>> surface_mass_triplets(const FeSpace& space, const std::vector<int>& position) {
  std::vector<Eigen::Triplet<double>> triplets;
  with_facet_size(space, [&](auto nf) {
    constexpr int NF = decltype(nf)::value;
    // (M_G)_ij = sum_{F in Gamma0} sum_q w_q |n_dS(x_q)| phi_i(x_q) phi_j(x_q)
    for_each_facet<NF>(space, FacetSelection::free_surface, [&](const FacetPoints<NF>& P) {
      Eigen::Matrix<double, NF, NF> K = Eigen::Matrix<double, NF, NF>::Zero();
      for (std::size_t q = 0; q < P.count(); ++q)
        K.noalias() += (P.table->w[q] * P.n_dS[q].norm()) * P.table->N[q] * P.table->N[q].transpose();
      for (int a = 0; a < NF; ++a)
        for (int b = 0; b < NF; ++b)
          triplets.emplace_back(position[P.dofs(a)], position[P.dofs(b)], K(a, b));
    });
  });
  return triplets;
}

// Stiffness of an affine element from reference parts: with the constant G = det J J^-1 J^-T,
//   K = sum_q w_q det J dN_q J^-1 J^-T dN_q^T = sum_{k,l} G_kl R_kl,  R_kl = sum_q w_q dN_q e_k e_l^T dN_q^T,
// which the straight rule integrates exactly (degree 2p - 2). S_kk = R_kk and S_kl = R_kl + R_lk
// (k < l) are symmetric bit for bit, hence so is K; K costs 6 NL^2 operations instead of a sum
// over the rule's points.
template <int NL>
struct AffineStiffnessParts {
  std::array<Eigen::Matrix<double, NL, NL>, 6> S;
  std::array<std::array<int, 2>, 6> kl;
};

template <int NL>
const AffineStiffnessParts<NL>& affine_stiffness_parts() {
  static const AffineStiffnessParts<NL> parts = [] {
    AffineStiffnessParts<NL> p;
    const TetTable<NL>& table = tetrahedron_table<NL>(false);
    int i = 0;
    for (int k = 0; k < 3; ++k)
      for (int l = k; l < 3; ++l, ++i) {
        Eigen::Matrix<double, NL, NL> R = Eigen::Matrix<double, NL, NL>::Zero();
        for (std::size_t q = 0; q < table.w.size(); ++q)
          R.noalias() += (table.w[q] * table.dN[q].col(k)) * table.dN[q].col(l).transpose();
        p.S[i] = k == l ? Eigen::Matrix<double, NL, NL>(0.5 * (R + R.transpose()))
                        : Eigen::Matrix<double, NL, NL>(R + R.transpose());
        p.kl[i] = {k, l};
      }
    return p;
  }();
  return parts;
}

[[noreturn]] void throw_folded_element(Eigen::Index t, double det) {
  throw NumericalError("assembly: element " + std::to_string(t) + " has a non-positive Jacobian determinant (" +
                       std::to_string(det) + "); the mesh must be positively oriented");
}

// Element stiffness matrices K_t (A_ij = sum_T int_T grad phi_i . grad phi_j) of the elements
// first..last-1, each at out + t NL^2, column-major, exactly symmetric. Affine elements from
// affine_stiffness_parts; curved ones as B B^T, the columns of B being sqrt(w_q det J(q)) times
// the physical gradients at the points of curved_tetrahedron_rule (one matrix product instead of
// a rank-3 update per point).
template <int NL>
void element_stiffness_range(const FeSpace& space, Eigen::Index first, Eigen::Index last, double* out) {
  const AffineStiffnessParts<NL>& parts = affine_stiffness_parts<NL>();
  const TetTable<NL>& curved = tetrahedron_table<NL>(true);
  const auto points = static_cast<Eigen::Index>(curved.w.size());
  Eigen::Matrix<double, NL, Eigen::Dynamic> B(NL, 3 * points);
  Eigen::Matrix<double, NL, 3> X;
  Eigen::Matrix<double, NL, NL> K;
  for (Eigen::Index t = first; t < last; ++t) {
    for (int a = 0; a < NL; ++a) X.row(a) = space.nodes.row(space.elements(t, a));
    if (space.element_curved[t] == 0) {
      Eigen::Matrix3d J;
      for (int k = 0; k < 3; ++k) J.col(k) = (X.row(k + 1) - X.row(0)).transpose();
      const double det = J.determinant();
      if (!(det > 0.0)) throw_folded_element(t, det);
      const Eigen::Matrix3d Jinv = J.inverse();
      const Eigen::Matrix3d G = det * Jinv * Jinv.transpose();
      K = G(0, 0) * parts.S[0];
      for (int i = 1; i < 6; ++i) K += G(parts.kl[i][0], parts.kl[i][1]) * parts.S[i];
    } else {
      for (Eigen::Index q = 0; q < points; ++q) {
        const Eigen::Matrix3d J = X.transpose() * curved.dN[q];
        const double det = J.determinant();
        if (!(det > 0.0)) throw_folded_element(t, det);
        B.template middleCols<3>(3 * q).noalias() = std::sqrt(curved.w[q] * det) * (curved.dN[q] * J.inverse());
      }
      K.noalias() = B * B.transpose();
      // Exact symmetry of A (bitwise) keeps the Schur complement and W symmetric to rounding.
      K = (0.5 * (K + K.transpose())).eval();
    }
    std::copy(K.data(), K.data() + NL * NL, out + static_cast<std::size_t>(NL * NL) * static_cast<std::size_t>(t));
  }
}

// Sum of element matrices A = sum_t P_t^T K_t P_t: element t's NL x NL column-major block K_t at
// values + t NL^2, its rows and columns the nodes elements.row(t). Built column by column from the
// node-to-element incidence (in element order): column j's rows are the nodes sharing an element
// with j, ascending, and each entry sums its contributions in element order, as setFromTriplets
// does, so the result does not depend on the split of the columns between the two threads.
Eigen::SparseMatrix<double> sum_element_matrices(const Eigen::MatrixXi& elements, int n, const double* values) {
  const auto count = static_cast<int>(elements.rows());
  const auto local = static_cast<int>(elements.cols());
  // incident[start[j] .. start[j+1]-1]: (element, local index) of node j, elements ascending.
  std::vector<int> start(std::size_t(n) + 1, 0);
  for (int a = 0; a < local; ++a)
    for (int t = 0; t < count; ++t) ++start[std::size_t(elements(t, a)) + 1];
  for (int i = 0; i < n; ++i) start[i + 1] += start[i];
  std::vector<std::pair<int, int>> incident(std::size_t(start[n]));
  {
    std::vector<int> next(start.begin(), start.end() - 1);
    for (int t = 0; t < count; ++t)
      for (int a = 0; a < local; ++a) incident[std::size_t(next[elements(t, a)]++)] = {t, a};
  }
  Eigen::SparseMatrix<double> A(n, n);
  int* outer = A.outerIndexPtr();
  // Columns first..last-1: their row counts (fill = false) or rows and values (fill = true).
  const auto columns = [&](int first, int last, bool fill) {
    std::vector<int> mark(std::size_t(n), -1), where(fill ? std::size_t(n) : 0);
    for (int j = first; j < last; ++j) {
      int* rows = fill ? A.innerIndexPtr() + outer[j] : nullptr;
      int size = 0;
      for (int k = start[j]; k < start[j + 1]; ++k)
        for (int a = 0; a < local; ++a) {
          const int i = elements(incident[k].first, a);
          if (mark[i] == j) continue;
          mark[i] = j;
          if (fill) rows[size] = i;
          ++size;
        }
      if (!fill) {
        outer[j + 1] = size;
        continue;
      }
      std::sort(rows, rows + size);
      for (int r = 0; r < size; ++r) where[rows[r]] = outer[j] + r;
      double* x = A.valuePtr();
      for (int r = 0; r < size; ++r) x[outer[j] + r] = 0.0;
      for (int k = start[j]; k < start[j + 1]; ++k) {
        const auto [t, b] = incident[k];
        const double* K = values + std::size_t(local) * (std::size_t(local) * std::size_t(t) + std::size_t(b));
        for (int a = 0; a < local; ++a) x[where[elements(t, a)]] += K[a];
      }
    }
  };
  // The split column: about half the incidences, hence half the work, on each side.
  const int half = int(std::lower_bound(start.begin(), start.end(), start[n] / 2) - start.begin());
  const auto both_halves = [&](bool fill) {
    auto right = std::async(std::launch::async, columns, half, n, fill);
    columns(0, half, fill);
    right.get();
  };
  outer[0] = 0;
  both_halves(false);
  for (int j = 0; j < n; ++j) outer[j + 1] += outer[j];
  A.resizeNonZeros(outer[n]);
  both_halves(true);
  return A;
}

}  // namespace

Eigen::SparseMatrix<double> stiffness_matrix(const FeSpace& space) {
  const auto n = static_cast<int>(space.nodes.rows());
  Eigen::SparseMatrix<double> A;
  with_element_size(space, [&](auto nl) {
    constexpr int NL = decltype(nl)::value;
    const Eigen::Index count = space.elements.rows();
    // Element t's matrix fills values t NL^2 .. (t + 1) NL^2 - 1, so the two halves of the mesh
    // run on two threads and A is the same, bit for bit, as from one.
    const std::unique_ptr<double[]> values(new double[static_cast<std::size_t>(NL * NL) * std::size_t(count)]);
    const auto compute = [&space, &values](Eigen::Index first, Eigen::Index last) {
      element_stiffness_range<NL>(space, first, last, values.get());
    };
    auto second_half = std::async(std::launch::async, compute, count / 2, count);
    compute(0, count / 2);
    second_half.get();
    Eigen::SparseMatrix<double> sum = sum_element_matrices(space.elements, n, values.get());
    A.swap(sum);
  });
  return A;
}

Eigen::SparseMatrix<double> free_surface_mass(const FeSpace& space) {
  const auto n = static_cast<int>(space.nodes.rows());
  std::vector<int> identity(n);
  for (int i = 0; i < n; ++i) identity[i] = i;
  const auto triplets = surface_mass_triplets(space, identity);
  Eigen::SparseMatrix<double> M(n, n);
  M.setFromTriplets(triplets.begin(), triplets.end());
  return M;
}

Eigen::SparseMatrix<double> free_surface_mass_restricted(const FeSpace& space) {
  const auto nG = static_cast<int>(space.surface_nodes.size());
  std::vector<int> position(space.nodes.rows(), -1);
  for (int k = 0; k < nG; ++k) position[space.surface_nodes(k)] = k;
  const auto triplets = surface_mass_triplets(space, position);
  Eigen::SparseMatrix<double> M(nG, nG);
  M.setFromTriplets(triplets.begin(), triplets.end());
  return M;
}

Eigen::VectorXd neumann_load(const FeSpace& space, FacetSelection selection, const NeumannData& g) {
  Eigen::VectorXd b = Eigen::VectorXd::Zero(space.nodes.rows());
  with_facet_size(space, [&](auto nf) {
    constexpr int NF = decltype(nf)::value;
    // b_i = sum_F sum_q w_q g(x_q, n_dS(x_q)) phi_i(x_q),  n_dS = x_u x x_v (outward)
    for_each_facet<NF>(space, selection, [&](const FacetPoints<NF>& P) {
      Eigen::Matrix<double, NF, 1> local = Eigen::Matrix<double, NF, 1>::Zero();
      for (std::size_t q = 0; q < P.count(); ++q) local += (P.table->w[q] * g(P.x[q], P.n_dS[q])) * P.table->N[q];
      for (int a = 0; a < NF; ++a) b(P.dofs(a)) += local(a);
    });
  });
  return b;
}

Moments volume_moments(const FeSpace& space) {
  Moments m;
  with_element_size(space, [&](auto nl) {
    constexpr int NL = decltype(nl)::value;
    // (|Omega|, int x, int x x^T) = sum_T sum_q w_q det J (1, x_q, x_q x_q^T)
    for_each_element<NL>(space, [&](const ElementPoints<NL>& P) {
      for (std::size_t q = 0; q < P.count(); ++q) {
        m.volume += P.dx[q];
        m.first += P.dx[q] * P.x[q];
        m.second.noalias() += P.dx[q] * P.x[q] * P.x[q].transpose();
      }
    });
  });
  return m;
}

Eigen::VectorXd volume_weights(const FeSpace& space) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(space.nodes.rows());
  with_element_size(space, [&](auto nl) {
    constexpr int NL = decltype(nl)::value;
    // w_i = sum_T sum_q w_q det J phi_i(x_q)
    for_each_element<NL>(space, [&](const ElementPoints<NL>& P) {
      Eigen::Matrix<double, NL, 1> local = Eigen::Matrix<double, NL, 1>::Zero();
      for (std::size_t q = 0; q < P.count(); ++q) local += P.dx[q] * P.table->N[q];
      for (int a = 0; a < NL; ++a) w(P.dofs(a)) += local(a);
    });
  });
  return w;
}

Eigen::Matrix3Xd integrate_gradients(const FeSpace& space, const Eigen::MatrixXd& U) {
  if (U.rows() != space.nodes.rows()) throw std::invalid_argument("integrate_gradients: U must have one row per node");
  Eigen::Matrix3Xd total = Eigen::Matrix3Xd::Zero(3, U.cols());
  with_element_size(space, [&](auto nl) {
    constexpr int NL = decltype(nl)::value;
    // int grad u = sum_T sum_q w_q det J sum_i u_i grad phi_i(x_q); one pass over the elements for
    // every column, since the element geometry at the quadrature points is the costly part.
    for_each_element<NL>(space, [&](const ElementPoints<NL>& P) {
      const Eigen::Matrix<double, NL, Eigen::Dynamic> ue = U(P.dofs, Eigen::all);
      for (std::size_t q = 0; q < P.count(); ++q) total.noalias() += P.dx[q] * (P.grad[q].transpose() * ue);
    });
  });
  return total;
}

Eigen::Matrix3Xd integrate_cross_gradients(const FeSpace& space, const Eigen::MatrixXd& U, const Eigen::Vector3d& xi) {
  if (U.rows() != space.nodes.rows())
    throw std::invalid_argument("integrate_cross_gradients: U must have one row per node");
  Eigen::Matrix3Xd total = Eigen::Matrix3Xd::Zero(3, U.cols());
  with_element_size(space, [&](auto nl) {
    constexpr int NL = decltype(nl)::value;
    // int (x - xi) x grad u = sum_T sum_q w_q det J (x_q - xi) x grad u(x_q)
    for_each_element<NL>(space, [&](const ElementPoints<NL>& P) {
      const Eigen::Matrix<double, NL, Eigen::Dynamic> ue = U(P.dofs, Eigen::all);
      for (std::size_t q = 0; q < P.count(); ++q) {
        const Eigen::Matrix3Xd grad_u = P.grad[q].transpose() * ue;
        const Eigen::Vector3d r = P.x[q] - xi;
        for (Eigen::Index c = 0; c < U.cols(); ++c) total.col(c) += P.dx[q] * r.cross(grad_u.col(c));
      }
    });
  });
  return total;
}

Eigen::Vector3d integrate_gradient(const FeSpace& space, const Eigen::VectorXd& u) {
  require_nodal(space, u, "integrate_gradient");
  return integrate_gradients(space, u);
}

Eigen::Vector3d integrate_cross_gradient(const FeSpace& space, const Eigen::VectorXd& u,
                                         const Eigen::Vector3d& xi) {
  require_nodal(space, u, "integrate_cross_gradient");
  return integrate_cross_gradients(space, u, xi);
}

double surface_integral(const FeSpace& space, const Eigen::VectorXd& u) {
  require_nodal(space, u, "surface_integral");
  double total = 0.0;
  with_facet_size(space, [&](auto nf) {
    constexpr int NF = decltype(nf)::value;
    // int_Gamma0 u = sum_{F in Gamma0} sum_q w_q |n_dS(x_q)| sum_i u_i phi_i(x_q)
    for_each_facet<NF>(space, FacetSelection::free_surface, [&](const FacetPoints<NF>& P) {
      const Eigen::Matrix<double, NF, 1> ue = u(P.dofs);
      for (std::size_t q = 0; q < P.count(); ++q) total += P.table->w[q] * P.n_dS[q].norm() * P.table->N[q].dot(ue);
    });
  });
  return total;
}

}  // namespace sloshfem
