// A posteriori error estimate of the sloshing eigenvalues by Richardson extrapolation between the
// analysis mesh and a coarser one (every edge length times `ratio`): for an error C h^p,
// lambda_H - lambda_h = (ratio^p - 1) C h^p, so e_h = |lambda_H - lambda_h| / (ratio^p - 1).
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

namespace sloshfem {

// Asymptotic order of the eigenvalue error: 2 for P1; 2p = 4 for P2 and 6 for P3 on exact
// geometry (flat walls, or isoparametric curved walls: P2's mid-edge interpolation error has zero
// mean, P3's wall nodes are shifted so that the cubic's mean offset vanishes, fem/fe_space.hpp);
// 3 for straight-sided P2 or P3 on a curved wall, whose geometric error dominates (measured on
// boxes and cylinders: docs/performance.md, "P3").
double eigenvalue_error_order(int order, bool exact_geometry);
// The smooth order of isoparametric elements of order p >= 2 on a curved wall of an unstructured
// mesh: p + 2, capped at 2p. The wall nodes lie on the wall and the mean offset of every curved edge
// and wall facet vanishes (fem/fe_space.hpp), so the wall is O(h^(p+1)) off with zero mean on each
// facet; the eigenvalue follows that offset weighted by a smooth function of the mode, whose
// variation over a facet leaves O(h) of it: O(h^(p+2)). That is 4 = 2p for P2, and 5 for P3 (not
// 6: measured on unstructured graded meshes at ratio 2, the second mesh's P3 error is 10 to 68 times
// the first's on the cylinder, the half-full sphere, the capsule and the sphere filled above its
// equator, lowest on the lowest modes, whose error lives deepest, in the largest cells; on a
// structured cylinder mesh the offsets' symmetry restores 6, tests/modal/test_p3_modes.cpp).
double curved_wall_error_order(int order);
// The same on a liquid whose boundary has singular edges of smallest exponent pi / omega =
// `singular_exponent` (+infinity: none; fem/singular_edges.hpp): the smaller of the smooth order and
// 2 min(order, singular_exponent). Since the conforming eigenvalue errors of the smooth part and
// of the edges add with one sign, extrapolating with the smaller order bounds the error from above:
// the estimate is at most (ratio^p_smooth - 1) / (ratio^p - 1) times the true error.
double eigenvalue_error_order(int order, bool exact_geometry, double singular_exponent);

// Relative error estimates |lambda_h - lambda| / lambda_h of the fine eigenvalues (N, ascending
// except inside degenerate groups; `group` N indices, consecutive members share one) from the
// other mesh's (at least N, ascending; `ratio` = its edge length / this one's, coarser or finer).
// Modes are matched by rank. Neighbours closer than the
// coarse-fine shifts, or in one group, form a cluster whose ranks the two meshes may order
// differently; a cluster gets one estimate from its mean eigenvalues. Throws std::invalid_argument
// when there are fewer other than fine eigenvalues, ratio <= 0 or ratio == 1.
Eigen::VectorXd richardson_error_estimates(const Eigen::VectorXd& fine, const Eigen::VectorXi& group,
                                           const Eigen::VectorXd& coarse, double ratio, double error_order);
// The same on a liquid whose error is the sum of a part at singular edges, of order edge_order in the
// edges' element size, and a bulk part of order bulk_order in the bulk's, from two other meshes (at
// least N eigenvalues each): `coarse`, bulk `bulk_ratio` and edges `edge_ratio` times the fine's
// sizes, and `edges_fine`, bulk `bulk_ratio_edges_fine` times coarser with the edges nearly as fine
// (`edge_ratio_edges_fine` about 1). Per cluster (of either pair) the two unknown parts a, b of the
// fine error solve lambda_i - lambda_fine = a (s_i^edge_order - 1) + b (r_i^bulk_order - 1) for
// both meshes; the estimate is (|a| + |b|) / lambda_fine, which bounds the error whatever the two
// parts' signs, each with its own order (one order for both would be loose by up to 15 when the bulk
// dominates, or too small when the edges do). Throws std::invalid_argument on fewer eigenvalues, or
// when the ratios do not separate the parts (the 2 x 2 system is near singular).
Eigen::VectorXd split_error_estimates(const Eigen::VectorXd& fine, const Eigen::VectorXi& group, const Eigen::VectorXd& coarse,
                                      double bulk_ratio, double edge_ratio, const Eigen::VectorXd& edges_fine,
                                      double bulk_ratio_edges_fine, double edge_ratio_edges_fine, double edge_order,
                                      double bulk_order);
// Per fine mode of a degenerate group that is a cluster of its own (two or more consecutive modes
// sharing `group`, none closer to a neighbour than the coarse-fine shifts): the spread (largest
// minus smallest) of the other mesh's eigenvalues at the group's ranks over |their mean - the fine
// group's mean|, the shift the estimate extrapolates; 0 for every other mode. A degenerate group has
// one exact eigenvalue, so that spread is an error of the other mesh that does not follow C h^p (the
// asymmetry of its unstructured mesh): when it is not small against the shift, the shift is not the
// asymptotic (ratio^p - 1) C h^p either (the lowest modes of the P3 cylinder: spread 0.6 to 1.4
// times the shift, estimates 0.13 to 0.25 of the true error). Same arguments as richardson_clusters.
Eigen::VectorXd partner_group_spread(const Eigen::VectorXd& fine, const Eigen::VectorXi& group, const Eigen::VectorXd& coarse);
// partner_group_spread above which a mode's estimate is not trusted.
inline constexpr double kPartnerSpreadLimit = 0.3;
// The same on a revolved mesh (fem/revolved_mesh.hpp), whose error is the sum of a part from the
// meridian section and a part from the sectors, from a partner mesh (`coarse`, at least N
// eigenvalues) with `sector_ratio` times larger sectors and a coarser section: per fine mode,
// section_error (N) is the section part's relative estimate, found apart (on the section alone),
// and section_shift (N) the relative change (lambda_section(partner) - lambda_section(fine)) /
// lambda_fine that the partner's coarser section makes. The partner's eigenvalues less that shift
// give the sectors' part by Richardson at sector_order; the estimate is the sum of both parts, which
// have one sign (conforming Galerkin errors). Throws std::invalid_argument on wrong sizes.
Eigen::VectorXd revolved_error_estimates(const Eigen::VectorXd& fine, const Eigen::VectorXi& group, const Eigen::VectorXd& coarse,
                                         const Eigen::VectorXd& section_error, const Eigen::VectorXd& section_shift,
                                         double sector_ratio, double sector_order);
// The clusters of that estimate: per fine mode a 0-based cluster index (consecutive modes share it).
Eigen::VectorXi richardson_clusters(const Eigen::VectorXd& fine, const Eigen::VectorXi& group, const Eigen::VectorXd& coarse);
// Per fine mode the matching mode of the other mesh, for comparing mode-shape quantities: by rank
// inside a cluster that is one degenerate group (or a single mode); in a cluster of several groups
// by rank among the modes of the same azimuthal number when both meshes classify them (fine_m, N,
// and coarse_m, at least N; empty otherwise) and the cluster holds as many of that number on both;
// else -1, and *reason (when not null and still empty) says which modes could not be matched.
std::vector<int> match_modes_by_rank(const Eigen::VectorXd& fine, const Eigen::VectorXi& group, const Eigen::VectorXd& coarse,
                                     const Eigen::VectorXi& fine_m, const Eigen::VectorXi& coarse_m, std::string* reason);

}  // namespace sloshfem
