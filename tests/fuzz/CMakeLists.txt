# Fuzz targets and the sanitized parser tests (docs/hardening.md): a separate project built with
# clang, because libFuzzer and the sanitizer runtimes come with clang (Debian libclang-rt-14-dev).
# Only the parser layer is compiled here (io/formats and the checks it calls), so the build and
# the sanitized tests stay within a couple of minutes. tests/fuzz/run.sh drives it.
cmake_minimum_required(VERSION 3.20)
project(sloshfem_fuzz LANGUAGES CXX)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "tests/fuzz needs clang++ (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()
get_filename_component(SLOSHFEM_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(GTest REQUIRED)

set(SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
add_compile_options(-g -O1 -Wall -Wextra ${SANITIZE})
add_link_options(${SANITIZE})

# The whole io/formats room, and the few files below io its parsers call (the surface checks, the
# number formatter, the excitation grammar): a parser added to io/formats is fuzz-built with no edit here.
# Plus the shard.json and level-file checks of io/app, which need nothing else of io/app.
file(GLOB SLOSHFEM_FORMATS_SOURCES CONFIGURE_DEPENDS ${SLOSHFEM_ROOT}/io/formats/*.cpp)
add_library(sloshfem_parsers STATIC ${SLOSHFEM_FORMATS_SOURCES}
  ${SLOSHFEM_ROOT}/coupling/excitation.cpp ${SLOSHFEM_ROOT}/fem/surface_checks.cpp
  ${SLOSHFEM_ROOT}/fem/geometry/closed_surface.cpp ${SLOSHFEM_ROOT}/fem/geometry/geometry_error.cpp
  ${SLOSHFEM_ROOT}/fem/number_format.cpp ${SLOSHFEM_ROOT}/io/app/shard_files.cpp)
target_include_directories(sloshfem_parsers PUBLIC ${SLOSHFEM_ROOT})
target_link_libraries(sloshfem_parsers PUBLIC Eigen3::Eigen CGAL::CGAL yaml-cpp)
# Coverage instrumentation for libFuzzer's guidance, without its main (the tests link it too).
target_compile_options(sloshfem_parsers PRIVATE -fsanitize=fuzzer-no-link)

foreach(target fuzz_tank_file fuzz_surface_file fuzz_profile_file fuzz_vehicle_file fuzz_shard_file fuzz_level_file)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${target} PRIVATE sloshfem_parsers)
  target_compile_definitions(${target} PRIVATE SLOSHFEM_FUZZ_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
endforeach()

# The parser-layer unit tests under ASan + UBSan.
add_executable(sanitized_parser_tests ${SLOSHFEM_ROOT}/tests/io/test_tank_file.cpp ${SLOSHFEM_ROOT}/tests/io/test_input_limits.cpp)
target_link_libraries(sanitized_parser_tests PRIVATE sloshfem_parsers GTest::gtest GTest::gtest_main)
target_link_options(sanitized_parser_tests PRIVATE -fsanitize=fuzzer-no-link)
target_compile_definitions(sanitized_parser_tests PRIVATE SLOSHFEM_SOURCE_DIR="${SLOSHFEM_ROOT}")
