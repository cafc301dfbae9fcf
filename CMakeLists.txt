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
# modal/lowest_eigenpairs.cpp calls dsyevr_: the generic liblapack.so.3, OpenBLAS's LAPACK on
# Debian once libopenblas0 is installed, so OpenBLAS stays the one BLAS in the process.
find_package(LAPACK REQUIRED)
# fem/cholmod_factor.cpp sets the OpenMP thread count of CHOLMOD's regions (libgomp, which CHOLMOD links);
# only the library, not -fopenmp, so that Eigen's products stay single-threaded.
find_package(OpenMP REQUIRED COMPONENTS CXX)

# SuiteSparse 5.12 (Debian 12) ships no CMake config.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
find_path(SPECTRA_INCLUDE_DIR Spectra/SymEigsShiftSolver.h REQUIRED)

# One static library per layer, each linked only to the one below it (CONTRIBUTING.md, "Layers"):
# fem <- modal <- coupling <- io/formats <- io/pipeline <- io/results <- io/report <- io/app.
# tools/check_layers.py checks that the includes run the same way.
file(GLOB FEM_SOURCES CONFIGURE_DEPENDS fem/*.cpp fem/geometry/*.cpp)
add_library(sloshfem_fem STATIC ${FEM_SOURCES})
target_include_directories(sloshfem_fem PUBLIC ${CMAKE_SOURCE_DIR} ${CHOLMOD_INCLUDE_DIR} ${SPECTRA_INCLUDE_DIR})
target_link_libraries(sloshfem_fem PUBLIC Eigen3::Eigen CGAL::CGAL ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY}
  BLAS::BLAS Threads::Threads ${OpenMP_CXX_LIBRARIES} ${CMAKE_DL_LIBS})
target_compile_definitions(sloshfem_fem PUBLIC SLOSHFEM_VERSION="${PROJECT_VERSION}")

# sloshfem_add_layer(NAME BELOW GLOBS...): the library of one layer from its sources.
function(sloshfem_add_layer name below)
  file(GLOB sources CONFIGURE_DEPENDS ${ARGN})
  list(REMOVE_ITEM sources ${CMAKE_SOURCE_DIR}/io/app/main.cpp)
  add_library(${name} STATIC ${sources})
  target_link_libraries(${name} PUBLIC ${below})
endfunction()
sloshfem_add_layer(sloshfem_modal sloshfem_fem modal/*.cpp)
target_link_libraries(sloshfem_modal PUBLIC LAPACK::LAPACK)
sloshfem_add_layer(sloshfem_coupling sloshfem_modal coupling/*.cpp coupling/equivalent/*.cpp)
target_link_libraries(sloshfem_coupling PUBLIC Ceres::ceres)
sloshfem_add_layer(sloshfem_io_formats sloshfem_coupling io/formats/*.cpp)
target_link_libraries(sloshfem_io_formats PUBLIC yaml-cpp nlohmann_json::nlohmann_json)
sloshfem_add_layer(sloshfem_io_pipeline sloshfem_io_formats io/pipeline/*.cpp)
sloshfem_add_layer(sloshfem_io_results sloshfem_io_pipeline io/results/*.cpp)
sloshfem_add_layer(sloshfem_io_report sloshfem_io_results io/report/*.cpp)
sloshfem_add_layer(sloshfem_io_app sloshfem_io_report io/app/*.cpp)
# Everything: what the tests and the benchmarks link.
add_library(sloshfem_core INTERFACE)
target_link_libraries(sloshfem_core INTERFACE sloshfem_io_app)

add_executable(sloshfem io/app/main.cpp)
target_link_libraries(sloshfem PRIVATE sloshfem_io_app)

option(SLOSHFEM_TESTS "Build the test suite" ON)
if(SLOSHFEM_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  find_package(ZLIB REQUIRED)  # test_report_browser decodes Chromium's screenshot
  include(GoogleTest)
  # One folder per layer (tests/fem, tests/modal, tests/coupling, tests/io). ctest labels
  # (README.md, "Tests") come from the sources, not from a list: `cli` when the test includes
  # tests/cli_harness.hpp (the one way a test runs the sloshfem executable); `slow` when the file
  # says `// ctest label: slow` (it meshes real tanks with CGAL in-process); `unit` otherwise
  # (seconds; `ctest -L unit`).
  file(GLOB TEST_SOURCES CONFIGURE_DEPENDS tests/fem/test_*.cpp tests/modal/test_*.cpp tests/coupling/test_*.cpp
       tests/io/test_*.cpp)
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
    file(STRINGS ${src} harness REGEX "^#include \"tests/cli_harness\\.hpp\"")
    file(STRINGS ${src} slow REGEX "^// ctest label: slow")
    set(label unit)
    if(harness)
      set(label cli)
    elseif(slow)
      set(label slow)
    endif()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS ${label}
      ENVIRONMENT "SLOSHFEM_BIN=$<TARGET_FILE:sloshfem>")
  endforeach()

  # The house rules that a script can check: includes run down the layers, and every pointer of
  # docs/README.md resolves to a file and a symbol in it.
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME layering COMMAND Python3::Interpreter ${CMAKE_SOURCE_DIR}/tools/check_layers.py ${CMAKE_SOURCE_DIR})
  add_test(NAME doc_pointers COMMAND Python3::Interpreter ${CMAKE_SOURCE_DIR}/tools/check_doc_pointers.py
           ${CMAKE_SOURCE_DIR})
  set_tests_properties(layering doc_pointers PROPERTIES LABELS unit TIMEOUT 60)

  # Parser layer under ASan + UBSan and a short libFuzzer run of each target (docs/hardening.md):
  # a separate clang build in BUILD/fuzz; missing clang or libFuzzer fails fuzz_build, not skips it.
  set(FUZZ_RUN ${CMAKE_SOURCE_DIR}/tests/fuzz/run.sh)
  add_test(NAME fuzz_build COMMAND bash ${FUZZ_RUN} build ${CMAKE_BINARY_DIR}/fuzz)
  add_test(NAME sanitized_parser_tests COMMAND bash ${FUZZ_RUN} tests ${CMAKE_BINARY_DIR}/fuzz)
  add_test(NAME fuzz_tank_file COMMAND bash ${FUZZ_RUN} fuzz ${CMAKE_BINARY_DIR}/fuzz 10 tank_file)
  add_test(NAME fuzz_surface_file COMMAND bash ${FUZZ_RUN} fuzz ${CMAKE_BINARY_DIR}/fuzz 10 surface_file)
  add_test(NAME fuzz_profile_file COMMAND bash ${FUZZ_RUN} fuzz ${CMAKE_BINARY_DIR}/fuzz 10 profile_file)
  add_test(NAME fuzz_vehicle_file COMMAND bash ${FUZZ_RUN} fuzz ${CMAKE_BINARY_DIR}/fuzz 10 vehicle_file)
  add_test(NAME fuzz_shard_file COMMAND bash ${FUZZ_RUN} fuzz ${CMAKE_BINARY_DIR}/fuzz 10 shard_file)
  add_test(NAME fuzz_level_file COMMAND bash ${FUZZ_RUN} fuzz ${CMAKE_BINARY_DIR}/fuzz 10 level_file)
  set_tests_properties(fuzz_build PROPERTIES FIXTURES_SETUP fuzz_binaries TIMEOUT 900)
  set_tests_properties(sanitized_parser_tests fuzz_tank_file fuzz_surface_file fuzz_profile_file fuzz_vehicle_file
    fuzz_shard_file fuzz_level_file PROPERTIES
    FIXTURES_REQUIRED fuzz_binaries TIMEOUT 300)
endif()

file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS benchmarks/*.cpp)
foreach(src ${BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE sloshfem_core)
endforeach()
