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

TankAnalysis sphere_p3(double accuracy) {
  TankAnalysis a;
  a.problem = read_tank_file(std::string(SLOSHFEM_SOURCE_DIR) + "/data/tanks/sphere.yaml");
  a.problem.method = AnalysisMethod::three_d;
  a.problem.mesh.order = 3;
  a.problem.mesh.accuracy = accuracy;
  a.picture_mesh = false;
  a.estimate_errors = true;
  run_analysis(a, Stage::modes);
  return a;
}

// The half-full sphere at 1e-4 meshes in layers, and 16 of its P3 wall edges fold back. Before,
// its estimates read 0.01 to 0.07 of the true errors (which reached 1.9e-4) and were printed as
// trusted.
TEST(P3Estimate, PulledBackWallEdgesAreNotTrusted) {
  const TankAnalysis a = sphere_p3(1e-4);
  ASSERT_GT(a.space.partially_curved_edges, 0) << "this case no longer folds back: pick another";
  ASSERT_FALSE(a.lambda_error_trusted.empty());
  for (const bool trusted : a.lambda_error_trusted) EXPECT_FALSE(trusted);
  EXPECT_NE(a.lambda_error_note.find("not trusted"), std::string::npos) << a.lambda_error_note;
}

}  // namespace
}  // namespace sloshfem
