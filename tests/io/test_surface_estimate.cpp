// The 3-D error estimate on tanks from surface files (issue 27): the facets are the geometry, and
// where the mesh cuts across facet edges it does not follow, the discrete liquid is not the file's.
// That geometric error does not converge at the element's order, so a mode whose estimate is below
// the discrete liquid's relative volume defect is not trusted; a file whose edges the mesh follows
// (a box) keeps its estimates, within a factor three of the true errors.
// ctest label: slow
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "io/formats/tank_file.hpp"
#include "io/pipeline/pipeline.hpp"
#include "modal/analytic_modes.hpp"
#include "tests/temp_dir.hpp"

namespace sloshfem {
namespace {

TankAnalysis modes_with_estimate(const std::string& tank_file) {
  TankAnalysis a;
  a.problem = read_tank_file(tank_file);
  a.problem.method = AnalysisMethod::three_d;
  a.picture_mesh = false;
  a.estimate_errors = true;
  run_analysis(a, Stage::modes);
  return a;
}

// Every trusted estimate within a factor three of its mode's error against `exact` (ascending, with
// repeats); returns the number of trusted modes.
int expect_trusted_estimates_honest(const TankAnalysis& a, const std::vector<double>& exact, const std::string& name) {
  int trusted = 0;
  for (Eigen::Index n = 0; n < a.modes.lambda.size(); ++n) {
    const double error = std::abs(a.modes.lambda(n) - exact[std::size_t(n)]) / exact[std::size_t(n)];
    const bool mode_trusted = a.lambda_error_trusted[std::size_t(n)];
    std::printf("%s mode %ld: error %.2e estimate %.2e%s\n", name.c_str(), long(n + 1), error,
                a.lambda_error_estimate(n), mode_trusted ? "" : " (not trusted)");
    if (!mode_trusted || error < 1e-8) continue;
    ++trusted;
    EXPECT_GE(a.lambda_error_estimate(n) / error, 1.0 / 3.0) << name << " mode " << n + 1;
    EXPECT_LE(a.lambda_error_estimate(n) / error, 3.0) << name << " mode " << n + 1;
  }
  return trusted;
}

// The bundled 128-facet cylinder (R = 1 at the vertices, filled to 1), default accuracy 1e-4, P2.
// Its exact eigenvalues are those of the circular cylinder of the polygon's area to O((pi/N)^4) =
// 4e-7: a facet offset of zero mean moves an eigenvalue only at second order. Before, its first
// four modes erred by -2.0e-4 against trusted estimates of 3.9e-5 and 6.4e-5 (0.19 to 0.33): the
// mesh cuts the facets' edges and its volume is 1.4e-3 short.
TEST(SurfaceEstimate, TheFacetedCylinderIsNotTrustedWhereItsMeshCutsTheFacets) {
  const TankAnalysis a = modes_with_estimate(std::string(SLOSHFEM_SOURCE_DIR) + "/data/tanks/stl_cylinder.yaml");
  const double N = 128.0;
  const double radius = std::sqrt(N * std::sin(2.0 * std::numbers::pi / N) / (2.0 * std::numbers::pi));
  std::vector<double> exact;
  for (int m = 0; m <= 8; ++m)
    for (int n = 1; n <= 3; ++n) {
      exact.push_back(cylinder_lambda(m, n, radius, 1.0));
      if (m > 0) exact.push_back(exact.back());  // the cos / sin pair
    }
  std::sort(exact.begin(), exact.end());
  const int trusted = expect_trusted_estimates_honest(a, exact, "128-facet cylinder");
  if (trusted < int(a.modes.lambda.size())) {
    EXPECT_NE(a.lambda_error_note.find("facet edges"), std::string::npos) << a.lambda_error_note;
  }
}

// A box 2 x 1 x 1 m as an ASCII STL, filled to 0.5: the mesh follows its edges (the volume is exact),
// so the estimates stay trusted and honest against k tanh(k h).
TEST(SurfaceEstimate, ABoxFileMeshedAlongItsEdgesKeepsItsEstimates) {
  const test_support::TempDir dir("surface_estimate");
  const double size[3] = {2.0, 1.0, 1.0};
  const int quads[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
  const auto corner = [&](int c) {  // bit 2: x, bit 1: y, bit 0: z
    char text[96];
    std::snprintf(text, sizeof text, "   vertex %g %g %g\n", size[0] * ((c >> 2) & 1), size[1] * ((c >> 1) & 1),
                  size[2] * (c & 1));
    return std::string(text);
  };
  std::string stl = "solid box\n";
  for (const auto& q : quads)
    for (const auto& t : {std::array<int, 3>{q[0], q[1], q[2]}, std::array<int, 3>{q[0], q[2], q[3]}}) {
      stl += " facet normal 0 0 0\n  outer loop\n";
      for (const int c : t) stl += corner(c);
      stl += "  endloop\n endfacet\n";
    }
  stl += "endsolid box\n";
  dir.write("box.stl", stl);
  const std::string tank = dir.write("box.yaml",
                                     "tank: {shape: surface, file: box.stl}\nfill: {height: 0.5}\nliquid: {density: "
                                     "1000.0}\ngravity: [0, 0, -9.81]\nanalysis: {modes: 6}\n");
  const TankAnalysis a = modes_with_estimate(tank);
  std::vector<double> exact;
  for (int i = 0; i <= 6; ++i)
    for (int j = 0; j <= 6; ++j) {
      if (i == 0 && j == 0) continue;
      const double k = std::numbers::pi * std::hypot(i / size[0], j / size[1]);
      exact.push_back(k * std::tanh(k * 0.5));
    }
  std::sort(exact.begin(), exact.end());
  EXPECT_EQ(expect_trusted_estimates_honest(a, exact, "box file"), int(a.modes.lambda.size())) << a.lambda_error_note;
}

}  // namespace
}  // namespace sloshfem
