// Vehicle-file parser (issue 17): the bundled example parses into the expected placements and
// schedule; bad input is a one-line InputError naming the file and the tank entry.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "fem/errors.hpp"
#include "io/app/sweep_shards.hpp"
#include "io/formats/vehicle_file.hpp"
#include "tests/temp_dir.hpp"

namespace {

using namespace sloshfem;
using TempDir = sloshfem::test_support::TempDir;

const std::string kTanks =
    "tanks:\n"
    "  - name: a\n"
    "    tank: {tank: {shape: box, size: [1, 1, 1]}, liquid: {density: 1000}}\n"
    "    position: [1, 0, 0]\n"
    "    fill: {height: 0.4}\n";
const std::string kBody = "body: {mass: 10, cg: [0, 0, 0], inertia: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}\n";

std::string error_of(const std::string& text) {
  TempDir dir("vehicle_file");
  const std::string path = dir.write("v.yaml", text);
  try {
    read_vehicle_file(path);
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_EQ(message.rfind(path, 0), 0u) << message;
    return message;
  }
  ADD_FAILURE() << "no error for\n" << text;
  return "";
}

TEST(VehicleFile, BundledExample) {
  const VehicleSpec v = read_vehicle_file(std::string(SLOSHFEM_SOURCE_DIR) + "/data/vehicles/upper_stage.yaml");
  ASSERT_EQ(v.tanks.size(), 2u);
  EXPECT_EQ(v.name, "upper_stage");
  EXPECT_EQ(v.tanks[0].name, "lox");
  EXPECT_EQ(v.tanks[0].problem.shape.kind, ShapeKind::capsule);
  EXPECT_FALSE(v.tanks[0].problem.body) << "the tank file's body is replaced by the vehicle's";
  EXPECT_EQ(v.tanks[1].problem.shape.kind, ShapeKind::sphere);
  EXPECT_TRUE(v.tanks[1].tank_file.empty());
  // axis [1, 0, 0]: the tank z axis along the body x.
  EXPECT_LT((v.tanks[0].placement.rotation * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitX()).norm(), 1e-15);
  EXPECT_NEAR(v.tanks[1].problem.fill.value, 0.7, 0);
  ASSERT_EQ(v.schedule.size(), 5u);
  EXPECT_EQ(v.schedule[2].fills.size(), 2u);
  EXPECT_NEAR(v.schedule[4].acceleration.x(), -43.0, 0);
}

TEST(VehicleFile, ErrorsNameTheEntry) {
  EXPECT_NE(error_of(kBody + kTanks + "    colour: red\n").find("tanks[0] (a).colour: unknown key"), std::string::npos);
  EXPECT_NE(error_of(kBody + "tanks:\n  - name: a\n    fill: {height: 1}\n").find("tanks[0] (a): neither file nor tank"),
            std::string::npos);
  EXPECT_NE(error_of(kBody + kTanks + "    rotation: [[1, 0, 0], [0, 1, 0], [0, 0, -1]]\n")
                .find("tanks[0] (a).rotation: not a proper rotation"),
            std::string::npos);
  EXPECT_NE(error_of(kBody + kTanks + "  - name: a\n    file: x.yaml\n    fill: {height: 1}\n").find("used twice"),
            std::string::npos);
  EXPECT_NE(error_of(kBody + "tanks:\n  - name: b\n    file: missing.yaml\n    fill: {height: 1}\n")
                .find("tanks[0] (b).file: "),
            std::string::npos);
  EXPECT_NE(error_of(kTanks).find("body: missing"), std::string::npos);
  EXPECT_NE(error_of(kBody + kTanks + "schedule:\n  - {time: 0, fill: {}}\n").find("schedule[0].fill.a: missing"),
            std::string::npos);
  EXPECT_NE(error_of(kBody + kTanks + "schedule:\n  - {time: 1, fill: {a: {height: 0.3}}}\n"
                                      "  - {time: 1, fill: {a: {height: 0.2}}}\n")
                .find("schedule[1].time"),
            std::string::npos);
  EXPECT_NE(error_of(kBody + kTanks + "schedule:\n  - {time: 0, fill: {a: {height: 0.3}}}\n"
                                      "  - {time: 1, fill: {a: {fraction: 0.2}}}\n")
                .find("schedule[1].fill.a: a fraction here"),
            std::string::npos);
  EXPECT_NE(error_of(kBody + "tanks:\n  - name: a\n    tank: {tank: {shape: box, size: [1, 1, 1]}, "
                             "liquid: {density: 1000}, gravity: [0, 0, -1]}\n    fill: {height: 0.4}\n")
                .find("tanks[0] (a).tank.gravity: not allowed"),
            std::string::npos);
  EXPECT_NE(error_of(kBody + kTanks + "acceleration: [0, 0, 0]\n").find("acceleration: zero vector"), std::string::npos);
}

// The vehicle file goes through the tank file's reader: the same grammar, ranges and limits.
TEST(VehicleFile, SharesTheTankFileChecks) {
  EXPECT_NE(error_of(kBody + kTanks + "body: {}\n").find("body: duplicate key"), std::string::npos);
  EXPECT_NE(error_of("body: {mass: 0x10, cg: [0, 0, 0], inertia: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}\n" + kTanks)
                .find("body.mass: 0x10 is not a number"),
            std::string::npos);
  EXPECT_NE(error_of(kBody + kTanks + "acceleration: [0, 0, 1e300]\n").find("acceleration: [0, 0, 1e300] has length"),
            std::string::npos);
  EXPECT_NE(error_of(kBody + "tanks:\n  - name: a\n    tank: {tank: {shape: box, size: [1, 1, 1]}, liquid: "
                             "{density: 1000}}\n    position: [1e9, 0, 0]\n    fill: {height: 0.4}\n")
                .find("tanks[0] (a).position[0]"),
            std::string::npos);
  EXPECT_NE(error_of(kBody + kTanks + "\x0c").find("control character 0x0c"), std::string::npos);
  EXPECT_NE(error_of("").find("file is empty"), std::string::npos);
  EXPECT_NE(error_of(kBody + kTanks + "---\n" + kBody).find("more than one YAML document"), std::string::npos);
}

TEST(SweepShards, DeterministicDisjointCover) {
  EXPECT_EQ(shard_levels(10, {2, 3}), (std::vector<std::size_t>{1, 4, 7}));
  EXPECT_TRUE(shard_levels(2, {3, 3}).empty());
  for (int n : {1, 2, 3, 7}) {
    std::multiset<std::size_t> all;
    for (int k = 1; k <= n; ++k)
      for (std::size_t i : shard_levels(11, {k, n})) all.insert(i);
    ASSERT_EQ(all.size(), 11u) << n;
    for (std::size_t i = 0; i < 11; ++i) EXPECT_EQ(all.count(i), 1u) << n << " " << i;
  }
  EXPECT_EQ(parse_shard("2/5").index, 2);
  EXPECT_EQ(parse_shard("2/5").count, 5);
  for (const char* bad : {"0/3", "4/3", "1/0", "1", "a/b", "1/3x", "-1/3"}) EXPECT_THROW(parse_shard(bad), InputError) << bad;
  EXPECT_EQ(content_hash({"ab", "c"}), content_hash({"ab", "c"}));
  EXPECT_NE(content_hash({"ab", "c"}), content_hash({"a", "bc"})) << "parts are length-prefixed";
}

}  // namespace
