// The P3 error estimate on the 3-D path (issue 27): order 6 where the cubic wall is exact, and "not
// trusted" where curved wall edges were pulled back towards their chords (fold-back), since there
// the geometry is O(h^2) off and the two meshes of the estimate do not pull back alike.
// ctest label: slow
#include <gtest/gtest.h>

#include <string>

#include "io/formats/tank_file.hpp"
#include "io/pipeline/pipeline.hpp"

namespace sloshfem {
namespace {

// The half-full sphere in curved P3 on a uniform mesh of edge length `size`, with the error estimate.
TankAnalysis sphere_p3(double size) {
  TankAnalysis a;
  a.problem = read_tank_file(std::string(SLOSHFEM_SOURCE_DIR) + "/data/tanks/sphere.yaml");
  a.problem.method = AnalysisMethod::three_d;
  a.problem.mesh.order = 3;
  a.problem.mesh.size = size;
  a.problem.mesh.graded = false;
  a.picture_mesh = false;
  a.estimate_errors = true;
  run_analysis(a, Stage::modes);
  return a;
}

// Coarse meshes of a curved wall fold P3 wall edges back towards their chords. Before, such runs
// printed trusted estimates: the half-full sphere's layered mesh at mesh.accuracy 1e-4 (16 edges
// pulled back) read 0.01 to 0.07 of true errors that reached 1.9e-4. Which coarse sizes fold back
// depends on the mesher, so the test takes several and needs at least one.
TEST(P3Estimate, PulledBackWallEdgesAreNotTrusted) {
  int folded = 0;
  for (const double size : {0.5, 0.6, 0.8}) {
    const TankAnalysis a = sphere_p3(size);
    if (a.space.partially_curved_edges == 0) continue;
    ++folded;
    ASSERT_FALSE(a.lambda_error_trusted.empty());
    for (const bool trusted : a.lambda_error_trusted) EXPECT_FALSE(trusted) << "size " << size;
    EXPECT_NE(a.lambda_error_note.find("not trusted"), std::string::npos) << a.lambda_error_note;
  }
  EXPECT_GT(folded, 0) << "no coarse size folds back any more: pick others";
}

}  // namespace
}  // namespace sloshfem
