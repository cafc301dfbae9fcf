// Strict reading of the YAML input files (tank and vehicle files): every failure is one
// InputError line "<file>: <key path>: <problem> (expected <what>)", with values quoted as the
// user wrote them and every physical number checked against its supported range.
#pragma once
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "io/formats/input_limits.hpp"

namespace sloshfem::yaml {

using Keys = std::vector<std::string_view>;

// The keys joined by `separator`, for "one of ..." messages.
std::string join(const Keys& keys, std::string_view separator = ", ");

// The key path of `key` below `path` ("tank" + "radius" -> "tank.radius").
std::string child(const std::string& path, std::string_view key);

// The key path of list item i below `path` ("body.cg" + 1 -> "body.cg[1]").
std::string element(const std::string& path, std::size_t i);

bool contains(const Keys& keys, std::string_view key);

// Only untagged plain scalars are numbers or booleans: "1.0" in quotes is a string in YAML.
bool is_plain(const YAML::Node& node);

// A value as the user wrote it, kept on one short line for messages.
std::string describe(const YAML::Node& node);

// A list of scalars written back in flow style, for messages about the whole vector.
std::string flow(const YAML::Node& list);

// The checks every input file shares, each naming the file and the key path on failure.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  const std::string& file() const { return file_; }

  [[noreturn]] void fail(const std::string& path, const std::string& problem, const std::string& expected) const;

  // Exactly one YAML document of printable text; `root_expected` says what an empty file lacks.
  YAML::Node load(const std::string& text, const std::string& root_expected) const;

  // Checks that `node` is a map whose keys are names from `allowed`, each given once.
  void check_map(const YAML::Node& node, const std::string& path, const Keys& allowed,
                 const std::string& expected) const;
  YAML::Node required(const YAML::Node& map, const std::string& path, std::string_view key,
                      const std::string& expected) const;

  double number(const YAML::Node& node, const std::string& path, const std::string& expected) const;
  double positive(const YAML::Node& node, const std::string& path,
                  const std::string& expected = "a number > 0") const;
  double non_negative(const YAML::Node& node, const std::string& path, const std::string& expected) const;
  // A number whose magnitude lies in the supported range of q (docs/hardening.md).
  double in_range(const YAML::Node& node, const std::string& path, const Quantity& q,
                  const std::string& expected) const;
  double positive_in_range(const YAML::Node& node, const std::string& path, const Quantity& q,
                           const std::string& expected) const;
  long long integer(const YAML::Node& node, const std::string& path, const std::string& expected) const;
  bool boolean(const YAML::Node& node, const std::string& path) const;
  std::string name(const YAML::Node& node, const std::string& path, const std::string& expected) const;

  Eigen::Vector3d vector3(const YAML::Node& node, const std::string& path,
                          const std::string& expected = "a list of 3 numbers [x, y, z]") const;
  // A position [x, y, z] with every coordinate within limits::kCoordinate.
  Eigen::Vector3d point(const YAML::Node& node, const std::string& path) const;
  // Three lengths, each > 0 and within limits::kLength.
  Eigen::Vector3d positive_vector3(const YAML::Node& node, const std::string& path) const;
  Eigen::Matrix3d matrix3(const YAML::Node& node, const std::string& path, const std::string& expected) const;

 private:
  void check_printable(const std::string& text) const;

  std::string file_;
};

}  // namespace sloshfem::yaml
