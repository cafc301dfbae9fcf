cmake_minimum_required(VERSION 3.20)
project(sloshfem VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# Release keeps assertions: the tests rely on Eigen's and our own asserts.
set(CMAKE_CXX_FLAGS_RELEASE "-O2")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_compile_options(-Wall -Wextra)
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# CGAL's module path shadows Eigen's config; ask for the config package first.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
# BLAS/LAPACK through the generic interface (the libblas.so.3 / liblapack.so.3 alternatives, which
# Debian points at OpenBLAS once it is installed). Debian's Ceres target also names ATLAS's own
# libf77blas/libatlas, which would put a second BLAS in the process: drop them.
set(BLA_VENDOR Generic)
find_package(Ceres REQUIRED)
get_target_property(ceres_link_libraries Ceres::ceres INTERFACE_LINK_LIBRARIES)
list(FILTER ceres_link_libraries EXCLUDE REGEX "f77blas|atlas")
set_target_properties(Ceres::ceres PROPERTIES INTERFACE_LINK_LIBRARIES "${ceres_link_libraries}")
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
find_package(BLAS REQUIRED)  # fem/restricted_solve.cpp calls dgemm_ / dtrsm_ itself

# SuiteSparse 5.12 (Debian 12) ships no CMake config.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
find_path(SPECTRA_INCLUDE_DIR Spectra/SymEigsShiftSolver.h REQUIRED)

file(GLOB FEM_SOURCES CONFIGURE_DEPENDS fem/*.cpp fem/geometry/*.cpp)
file(GLOB MODAL_SOURCES CONFIGURE_DEPENDS modal/*.cpp)
file(GLOB COUPLING_SOURCES CONFIGURE_DEPENDS coupling/*.cpp coupling/equivalent/*.cpp)
file(GLOB IO_SOURCES CONFIGURE_DEPENDS io/*.cpp io/report/*.cpp)
list(REMOVE_ITEM IO_SOURCES ${CMAKE_SOURCE_DIR}/io/main.cpp)

add_library(sloshfem_core STATIC ${FEM_SOURCES} ${MODAL_SOURCES} ${COUPLING_SOURCES} ${IO_SOURCES})
target_include_directories(sloshfem_core PUBLIC ${CMAKE_SOURCE_DIR} ${CHOLMOD_INCLUDE_DIR} ${SPECTRA_INCLUDE_DIR})
target_link_libraries(sloshfem_core PUBLIC Eigen3::Eigen CGAL::CGAL Ceres::ceres yaml-cpp nlohmann_json::nlohmann_json
  ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY} BLAS::BLAS Threads::Threads ${CMAKE_DL_LIBS})
target_compile_definitions(sloshfem_core PUBLIC SLOSHFEM_VERSION="${PROJECT_VERSION}")

add_executable(sloshfem io/main.cpp)
target_link_libraries(sloshfem PRIVATE sloshfem_core)

option(SLOSHFEM_TESTS "Build the test suite" ON)
if(SLOSHFEM_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  find_package(ZLIB REQUIRED)  # test_report_browser decodes Chromium's screenshot
  include(GoogleTest)
  file(GLOB TEST_SOURCES CONFIGURE_DEPENDS tests/test_*.cpp)
  # ctest labels (README.md, "Tests"): `cli` runs the sloshfem executable, `slow` meshes real
  # tanks with CGAL in-process, `unit` is everything else (seconds; `ctest -L unit`).
  set(SLOSHFEM_CLI_TESTS test_cli test_commands test_progress test_report_html test_report_schema
      test_report_browser test_sweep test_blas test_memory_guard test_exports test_hardening_cli
      test_vehicle_cli test_internals_cli test_hostile_inputs)
  set(SLOSHFEM_SLOW_TESTS test_box_modes test_coupled_operators test_equivalent_fe test_liquid_mesh
      test_mesh_regressions test_stokes_zhukovsky test_validate_quick test_error_estimate test_thin_layers
      test_axisymmetric_cross_check test_axisymmetric_damping test_internals test_shape_validation
      test_internals_meshing)
  foreach(src ${TEST_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE sloshfem_core GTest::gtest GTest::gtest_main)
    # Only the tests need the source tree; keeping it off the library lets ccache share objects
    # between checkouts.
    target_compile_definitions(${name} PRIVATE SLOSHFEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    if(name STREQUAL "test_report_browser")
      target_link_libraries(${name} PRIVATE ZLIB::ZLIB)
    endif()
    set(label unit)
    if(name IN_LIST SLOSHFEM_CLI_TESTS)
      set(label cli)
    elseif(name IN_LIST SLOSHFEM_SLOW_TESTS)
      set(label slow)
    endif()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS ${label}
      ENVIRONMENT "SLOSHFEM_BIN=$<TARGET_FILE:sloshfem>")
  endforeach()

  # Parser layer under ASan + UBSan and a short libFuzzer run of each target (docs/hardening.md):
  # a separate clang build in BUILD/fuzz; missing clang or libFuzzer fails fuzz_build, not skips it.
  set(FUZZ_RUN ${CMAKE_SOURCE_DIR}/tests/fuzz/run.sh)
  add_test(NAME fuzz_build COMMAND bash ${FUZZ_RUN} build ${CMAKE_BINARY_DIR}/fuzz)
  add_test(NAME sanitized_parser_tests COMMAND bash ${FUZZ_RUN} tests ${CMAKE_BINARY_DIR}/fuzz)
  add_test(NAME fuzz_tank_file COMMAND bash ${FUZZ_RUN} fuzz ${CMAKE_BINARY_DIR}/fuzz 10 tank_file)
  add_test(NAME fuzz_surface_file COMMAND bash ${FUZZ_RUN} fuzz ${CMAKE_BINARY_DIR}/fuzz 10 surface_file)
  add_test(NAME fuzz_profile_file COMMAND bash ${FUZZ_RUN} fuzz ${CMAKE_BINARY_DIR}/fuzz 10 profile_file)
  add_test(NAME fuzz_vehicle_file COMMAND bash ${FUZZ_RUN} fuzz ${CMAKE_BINARY_DIR}/fuzz 10 vehicle_file)
  set_tests_properties(fuzz_build PROPERTIES FIXTURES_SETUP fuzz_binaries TIMEOUT 900)
  set_tests_properties(sanitized_parser_tests fuzz_tank_file fuzz_surface_file fuzz_profile_file fuzz_vehicle_file PROPERTIES
    FIXTURES_REQUIRED fuzz_binaries TIMEOUT 300)
endif()

file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS benchmarks/*.cpp)
foreach(src ${BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE sloshfem_core)
endforeach()
