// Library failures inside a pipeline stage become one line naming the stage (issue 14): CGAL
// assertion exceptions, std::bad_alloc and raw exceptions, and CGAL warnings are counted, not
// printed as CGAL's multi-line text.
#include <gtest/gtest.h>

#include <CGAL/assertions.h>
#include <CGAL/exceptions.h>

#include <functional>
#include <new>
#include <stdexcept>
#include <string>

#include "fem/errors.hpp"
#include "io/pipeline/stage_guard.hpp"

namespace sloshfem {
namespace {

std::string numerical_failure(const std::function<void()>& stage) {
  try {
    run_guarded("meshing", stage, true);
  } catch (const NumericalError& e) {
    return e.what();
  }
  return "no NumericalError";
}

TEST(StageGuard, LibraryFailuresNameTheStage) {
  EXPECT_EQ(numerical_failure([] { throw std::bad_alloc(); }).rfind("meshing: out of memory", 0), 0u);
  EXPECT_EQ(numerical_failure([] { throw std::runtime_error("Unauthorized intersections of constraints"); }),
            "meshing: Unauthorized intersections of constraints");
  const std::string cgal = numerical_failure(
      [] { throw CGAL::Precondition_exception("CGAL", "!is_degenerate()", "/usr/include/CGAL/Ray_3.h", 42, ""); });
  EXPECT_EQ(cgal, "meshing: CGAL check failed: !is_degenerate() (Ray_3.h:42)");
  EXPECT_THROW(run_guarded("meshing", [] { throw InputError("t.yaml: fill: bad"); }, true), InputError);
}

TEST(StageGuard, CgalWarningsAreOneLine) {
  install_library_handlers();
  testing::internal::CaptureStderr();
  run_guarded("meshing", [] {
    for (int k = 0; k < 7; ++k) CGAL::warning_fail("check", "/usr/include/CGAL/Mesh_3/x.h", 7, "check violation!");
  }, false);
  const std::string printed = testing::internal::GetCapturedStderr();
  EXPECT_EQ(printed, "warning: meshing: 7 CGAL warnings, the first: check (x.h:7, check violation!)\n");
}

}  // namespace
}  // namespace sloshfem
