// OBJ and PLY tank surfaces (io/surface_formats): the same closed box written as OBJ (quads),
// ASCII PLY and binary PLY of both byte orders reads to the same welded surface as its OFF
// version, and malformed files are one-line InputErrors naming the file.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "fem/errors.hpp"
#include "io/formats/surface_file.hpp"
#include "tests/temp_dir.hpp"

namespace sloshfem {
namespace {

using test_support::TempDir;

// Unit cube corners and its six faces as quads, counter-clockwise seen from outside.
const std::vector<Eigen::Vector3d> kCorners = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                               {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
const std::vector<std::array<int, 4>> kQuads = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                                {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};

double volume(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  double v = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) v += V.row(F(f, 0)).dot(V.row(F(f, 1)).cross(V.row(F(f, 2)))) / 6.0;
  return v;
}

std::string obj_text() {
  std::string s = "# cube\no cube\n";
  for (const auto& p : kCorners)
    s += "v " + std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + "\n";
  s += "vn 0 0 1\n";
  for (const auto& q : kQuads)
    s += "f " + std::to_string(q[0] + 1) + "//1 " + std::to_string(q[1] + 1) + " " + std::to_string(q[2] + 1) + "/1 " +
         std::to_string(q[3] - 8) + "\n";  // last one as a negative (relative) index
  return s;
}

std::string ply_header(const std::string& format) {
  return "ply\nformat " + format +
         " 1.0\ncomment unit cube\nelement vertex 8\nproperty float x\nproperty float y\n"
         "property float z\nproperty uchar red\nelement face 6\nproperty list uchar int vertex_indices\nend_header\n";
}

template <class T>
void put(std::string& out, T value, bool big) {
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  if (big == (std::endian::native == std::endian::little)) std::reverse(raw, raw + sizeof(T));
  out.append(raw, sizeof(T));
}

std::string ply_binary(bool big) {
  std::string s = ply_header(big ? "binary_big_endian" : "binary_little_endian");
  for (const auto& p : kCorners) {
    for (int i = 0; i < 3; ++i) put<float>(s, static_cast<float>(p[i]), big);
    put<std::uint8_t>(s, 200, big);
  }
  for (const auto& q : kQuads) {
    put<std::uint8_t>(s, 4, big);
    for (int k : q) put<std::int32_t>(s, k, big);
  }
  return s;
}

std::string ply_ascii() {
  std::string s = ply_header("ascii");
  for (const auto& p : kCorners)
    s += std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + " 7\n";
  for (const auto& q : kQuads)
    s += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) + " " +
         std::to_string(q[3]) + "\n";
  return s;
}

std::string error_of(const std::string& path) {
  try {
    Eigen::MatrixX3d V;
    Eigen::MatrixX3i F;
    read_surface_file(path, V, F);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SurfaceFormats, ObjAndPlyReadLikeOff) {
  TempDir tmp("sloshfem_formats");
  std::string off = "OFF\n8 12 0\n";
  for (const auto& p : kCorners)
    off += std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + "\n";
  for (const auto& q : kQuads) {
    off += "3 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) + "\n";
    off += "3 " + std::to_string(q[0]) + " " + std::to_string(q[2]) + " " + std::to_string(q[3]) + "\n";
  }
  Eigen::MatrixX3d V0;
  Eigen::MatrixX3i F0;
  read_surface_file(tmp.write("cube.off", off), V0, F0);
  for (const auto& [name, bytes] :
       std::vector<std::pair<std::string, std::string>>{{"cube.obj", obj_text()},
                                                        {"cube_ascii.ply", ply_ascii()},
                                                        {"cube_le.ply", ply_binary(false)},
                                                        {"cube_be.ply", ply_binary(true)}}) {
    Eigen::MatrixX3d V;
    Eigen::MatrixX3i F;
    read_surface_file(tmp.write(name, bytes), V, F);
    EXPECT_EQ(V.rows(), V0.rows()) << name;
    EXPECT_EQ(F.rows(), F0.rows()) << name;
    EXPECT_EQ((V - V0).cwiseAbs().maxCoeff(), 0.0) << name;
    EXPECT_EQ((F - F0).cwiseAbs().maxCoeff(), 0) << name;
    EXPECT_NEAR(volume(V, F), 1.0, 1e-15) << name;
  }
}

TEST(SurfaceFormats, MalformedFilesAreOneLineErrors) {
  TempDir tmp("sloshfem_formats");
  struct Case {
    std::string name, bytes, needle;
  };
  std::string open_obj = obj_text();
  open_obj = open_obj.substr(0, open_obj.rfind("f "));  // drop the last face
  std::string truncated = ply_binary(false);
  truncated.resize(truncated.size() - 7);
  std::string bad_index = ply_ascii();
  bad_index.replace(bad_index.rfind("4 "), 3, "4 9");
  const std::vector<Case> cases = {
      {"bad_vertex.obj", "v 0 0 zero\nf 1 1 1\n", "line 1: malformed vertex"},
      {"undefined.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "line 4: vertex 4 is not defined"},
      {"statement.obj", "v 0 0 0\ncurv 0 1\n", "unknown OBJ statement \"curv\""},
      {"open.obj", open_obj, "surface is open"},
      {"truncated.ply", truncated, "PLY data ends early"},
      {"header.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float\nend_header\n0\n", "PLY header line"},
      {"noformat.ply", "ply\nelement vertex 0\nend_header\n", "no known format"},
      {"index.ply", bad_index, "uses vertex"},
      {"text.ply",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 0\nproperty list uchar int vertex_indices\nend_header\n0 zero 0\n",
       "is not a number"},
  };
  for (const Case& c : cases) {
    const std::string path = tmp.write(c.name, c.bytes);
    const std::string message = error_of(path);
    EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << c.name << ": " << message;
    EXPECT_NE(message.find(c.needle), std::string::npos) << c.name << ": " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << c.name;
  }
}

// Bytes this process has read through read(2) and its kin so far (/proc/self/io, rchar).
long long bytes_read_so_far() {
  std::ifstream io("/proc/self/io");
  std::string key;
  long long value = -1;
  while (io >> key >> value)
    if (key == "rchar:") return value;
  return -1;
}

TEST(SurfaceFormats, OffIsRefusedAtItsFirstLinePastTheCountsWithoutReadingTheRest) {
  TempDir tmp("sloshfem_formats");
  const std::string tetrahedron = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  std::string trailing = tetrahedron + "# a comment and an empty line do not count\n\n";
  trailing.reserve(trailing.size() + (24u << 20));
  for (int k = 0; k < (12 << 20); ++k) trailing += "1\n";
  const std::string path = tmp.write("trail.off", trailing);
  const long long before = bytes_read_so_far();
  ASSERT_GE(before, 0) << "/proc/self/io has no rchar";
  const std::string message = error_of(path);
  const long long read = bytes_read_so_far() - before;
  EXPECT_EQ(message, path + ": line 13: unexpected content after the last face (expected 4 vertices and 4 faces as "
                            "announced)");
  EXPECT_LT(read, 1 << 20) << "bytes read of a " << trailing.size() << "-byte file";

  // Lines across the pieces the file is read in (a very long comment line after the header, many
  // comment lines, a long comment on a face line, no newline at the end) read as the same surface as the compact file.
  Eigen::MatrixX3d V0, V;
  Eigen::MatrixX3i F0, F;
  read_surface_file(tmp.write("tetrahedron.off", tetrahedron), V0, F0);
  std::string spread = "OFF\n# " + std::string(200000, 'c') + "\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  for (int k = 0; k < 30000; ++k) spread += "# padding line " + std::to_string(k) + "\n";
  spread += "3 0 2 1\n3 0 1 3   # " + std::string(100000, 'x') + "\n3 0 3 2\n3 1 2 3";
  read_surface_file(tmp.write("spread.off", spread), V, F);
  ASSERT_EQ(V.rows(), V0.rows());
  ASSERT_EQ(F.rows(), F0.rows());
  EXPECT_TRUE(V == V0 && F == F0);
}

// A polygon that uses one vertex twice, faces past the triangle limit, element counts the bytes
// cannot hold and fractional PLY counts or indices are refused as they are read, with their own
// message, before a fan or a vertex array is built from them (issue 29: an OBJ face of 8e6 copies
// of one vertex took 5.7 s and 1.1 GB to be refused as degenerate triangles).
TEST(SurfaceFormats, CountsAndFaceAritiesAreBoundedBeforeAnythingIsBuilt) {
  TempDir tmp("sloshfem_formats");
  const std::string tet_vertices = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
  std::string same_vertex = tet_vertices + "f";
  for (int k = 0; k < 1'000'000; ++k) same_vertex += " 1";
  std::string many_faces = tet_vertices;
  for (int k = 0; k < 1'500'001; ++k) many_faces += "f 1 2 3\n";
  std::string binary = "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                       "property float z\nelement face 1\nproperty list int int vertex_indices\nend_header\n";
  for (int v = 0; v < 4; ++v)
    for (int d = 0; d < 3; ++d) put<float>(binary, d + 1 == v ? 1.0f : 0.0f, false);
  put<std::int32_t>(binary, 100'000, false);
  for (int k = 0; k < 100'000; ++k) put<std::int32_t>(binary, k % 3, false);
  const std::string ascii_head =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 4\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  struct Case {
    std::string name, bytes, needle;
  };
  const std::vector<Case> cases = {
      {"same_vertex.obj", same_vertex, "line 5: the face uses vertex 1 twice"},
      {"many_faces.obj", many_faces, "OBJ faces split into 1500001 triangles"},
      {"repeated.ply", binary, "PLY face 0 uses vertex 0 twice"},
      {"huge_element.ply",
       "ply\nformat ascii 1.0\nelement vertex 1000000000000000000\nproperty float x\nproperty float y\n"
       "property float z\nend_header\n0 0 0\n",
       "announces 1000000000000000000 items"},
      {"half_index.ply", ascii_head + "3 0 2 1.5\n3 0 1 3\n3 0 3 2\n3 1 2 3\n", "PLY vertex index 1.5"},
      {"fraction_count.ply", ascii_head + "3.5 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n", "PLY list of 3.5 items"},
  };
  for (const Case& c : cases) {
    const std::string path = tmp.write(c.name, c.bytes);
    const std::string message = error_of(path);
    EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << c.name << ": " << message;
    EXPECT_NE(message.find(c.needle), std::string::npos) << c.name << ": " << message;
  }
  // An element without properties holds no data, whatever its count: it is passed over at once.
  const std::string empty_element = "ply\nformat ascii 1.0\nelement junk 1000000000000000000\n" +
                                    ascii_head.substr(std::string("ply\nformat ascii 1.0\n").size()) +
                                    "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  read_surface_file(tmp.write("empty_element.ply", empty_element), V, F);
  EXPECT_EQ(F.rows(), 4);
}

// Cube [x, x + side]^3 as 12 OFF triangles, outward or inward (a cavity).
void add_cube(std::string& vertices, std::string& faces, int& nv, int& nf, const Eigen::Vector3d& x, double side,
              bool inward) {
  for (int i = 0; i < 8; ++i)
    vertices += std::to_string(x[0] + side * (i >> 2)) + " " + std::to_string(x[1] + side * ((i >> 1) & 1)) + " " +
                std::to_string(x[2] + side * (i & 1)) + "\n";
  const int cube[12][3] = {{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}, {0, 4, 5}, {0, 5, 1},
                           {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};
  for (const auto& t : cube)
    faces += "3 " + std::to_string(nv + t[0]) + " " + std::to_string(nv + (inward ? t[2] : t[1])) + " " +
             std::to_string(nv + (inward ? t[1] : t[2])) + "\n";
  nv += 8;
  nf += 12;
}

// The nesting check sums solid angles only over components whose box holds the probe, and looks
// at the outward components first: 10,000 cavities and a separate body were refused after 16 s
// (one pass over all triangles per component).
TEST(SurfaceFormats, ManyCavitiesAreCheckedInTimeLinearInTheirCount) {
  TempDir tmp("sloshfem_formats");
  std::string vertices, faces;
  int nv = 0, nf = 0;
  add_cube(vertices, faces, nv, nf, Eigen::Vector3d::Zero(), 10.0, false);
  for (int i = 0; i < 10'000; ++i)
    add_cube(vertices, faces, nv, nf, Eigen::Vector3d(0.3 + 0.44 * (i % 22), 0.3 + 0.44 * (i / 22 % 22), 0.3 + 0.44 * (i / 484)),
             0.2, true);
  const std::string cavities = vertices, cavity_faces = faces;
  const int cavity_nv = nv, cavity_nf = nf;
  add_cube(vertices, faces, nv, nf, Eigen::Vector3d(20, 0, 0), 1.0, false);
  const auto start = std::chrono::steady_clock::now();
  const std::string path = tmp.write("two_bodies.off", "OFF\n" + std::to_string(nv) + " " + std::to_string(nf) + " 0\n" + vertices + faces);
  EXPECT_NE(error_of(path).find("component 10002 do not touch"), std::string::npos) << error_of(path);
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  read_surface_file(tmp.write("cavities.off", "OFF\n" + std::to_string(cavity_nv) + " " + std::to_string(cavity_nf) +
                                                 " 0\n" + cavities + cavity_faces),
                    V, F);
  EXPECT_EQ(F.rows(), cavity_nf);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 10.0) << "three reads of 10,000 cavities";
}

}  // namespace
}  // namespace sloshfem
