// results.json against schemas/results.schema.json (issue 7, deliverable 5), with
// /usr/bin/python3 -m jsonschema (python3-jsonschema, installed by tools/bootstrap.sh; its absence
// fails the tests): `sloshfem modes` (cylinder), `sloshfem mesh` (every data/tanks/*.yaml, with its
// own mesh settings) and `sloshfem analyze` (coarse cylinder; every data/tanks/*.yaml at three times
// its mesh.size) validate, and broken documents (no liquid.mass, wrong schema tag, NaN lambda, ...)
// are rejected.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/report/report_html.hpp"
#include "io/formats/tank_file.hpp"
#include "tests/report_test_support.hpp"
#include "tests/cli_harness.hpp"

namespace {

namespace fs = std::filesystem;
using namespace sloshfem::report_test;
using nlohmann::json;
using sloshfem::ReportGeometry;
using sloshfem::render_report_html;

const std::string kSchema = kSourceDir + "/schemas/results.schema.json";
const std::string kPython = "/usr/bin/python3";
const std::string kNoJsonschema = kPython + " has no jsonschema module: tools/bootstrap.sh installs python3-jsonschema";

bool have_jsonschema() {
  static const int status = std::system((kPython + " -c 'import jsonschema' >/dev/null 2>&1").c_str());
  return fs::exists(kPython) && status == 0;
}

// Exit status of the validator; its messages in `messages`.
int validate(const std::string& instance, const TempDir& tmp, std::string& messages) {
  const std::string log = tmp.file("jsonschema.log");
  const int status = run(kPython + " -m jsonschema -i " + quote(instance) + " " + quote(kSchema), log);
  messages = read_file(log);
  return status;
}

TEST(ResultsSchema, SchemaIsValidDraft202012) {
  ASSERT_TRUE(have_jsonschema()) << kNoJsonschema;
  TempDir tmp;
  const std::string log = tmp.file("check.log");
  const int status = run(kPython + " -c 'import json, sys, jsonschema; "
                                   "jsonschema.Draft202012Validator.check_schema(json.load(open(sys.argv[1])))' " +
                             quote(kSchema),
                         log);
  EXPECT_EQ(status, 0) << read_file(log);
}

TEST(ResultsSchema, ModesResultsValidateAndBrokenCopiesFail) {
  ASSERT_FALSE(binary().empty()) << "SLOSHFEM_BIN is not set (ctest sets it)";
  ASSERT_TRUE(have_jsonschema()) << kNoJsonschema;
  TempDir tmp;
  std::string messages;
  // `modes` on the default cylinder.
  {
    const std::string out = tmp.file("modes");
    const int status = run(quote(binary()) + " modes " + quote(kSourceDir + "/data/tanks/cylinder.yaml") +
                               " --size 0.15 --quiet --out " + quote(out),
                           tmp.file("modes.log"));
    ASSERT_EQ(status, 0) << read_file(tmp.file("modes.log"));
    const std::string results = out + "/results.json";
    EXPECT_EQ(validate(results, tmp, messages), 0) << "modes: " << messages;

    // The schema can fail: broken copies of a valid document are rejected.
    const json good = json::parse(read_file(results));
    ASSERT_TRUE(good.contains("modes"));
    std::vector<std::pair<std::string, json>> broken;
    json doc = good;
    doc["liquid"].erase("mass");
    broken.emplace_back("no liquid.mass", doc);
    doc = good;
    doc["schema"] = "sloshfem.results/0";
    broken.emplace_back("wrong schema tag", doc);
    doc = good;
    doc["modes"][0]["lambda"] = nullptr;  // what a NaN becomes
    broken.emplace_back("null lambda", doc);
    doc = good;
    doc["mesh"]["order"] = 4;
    broken.emplace_back("order 4", doc);
    doc = good;
    doc["free_surface"].erase("normal");
    broken.emplace_back("no free_surface.normal", doc);
    doc = good;
    doc["modes"][0]["slosh_mass"] = json::array({1.0, 2.0});
    broken.emplace_back("slosh_mass of 2 components", doc);
    doc = good;
    doc.erase("timings");
    broken.emplace_back("no timings", doc);
    doc = good;
    doc["liquid_inertia"] = {{"frozen_inertia", good["liquid"]["frozen_inertia"]}};
    broken.emplace_back("liquid_inertia without I_l", doc);
    for (const auto& [what, document] : broken) {
      const std::string path = tmp.write("broken.json", document.dump(2));
      EXPECT_NE(validate(path, tmp, messages), 0) << what << " was accepted";
    }
  }
}

// The 3-D path's P3 elements and its revolved mesh of a baffled tank write results.json files that
// validate (before the schema knew them, `mesh.order: 3` and `mesh.strategy: "revolved meridian"` were
// rejected), and the curved FE model's volume is the exact one where the straight tetrahedra's is not.
TEST(ResultsSchema, CubicAndRevolvedMeshResultsValidate) {
  ASSERT_FALSE(binary().empty()) << "SLOSHFEM_BIN is not set (ctest sets it)";
  ASSERT_TRUE(have_jsonschema()) << kNoJsonschema;
  TempDir tmp;
  const std::vector<std::pair<std::string, std::string>> runs = {
      {"cylinder.yaml", " --method 3d --order 3 --size 0.4"}, {"baffled_cylinder.yaml", " --method 3d --accuracy 1e-2"}};
  for (const auto& [tank, options] : runs) {
    const std::string out = tmp.file("modes_" + tank), log = tmp.file("modes.log");
    const int status =
        run(quote(binary()) + " modes " + quote(kSourceDir + "/data/tanks/" + tank) + options + " --quiet --out " + quote(out), log);
    ASSERT_EQ(status, 0) << tank << ": " << read_file(log);
    std::string messages;
    EXPECT_EQ(validate(out + "/results.json", tmp, messages), 0) << tank << ": " << messages;
    const json mesh = json::parse(read_file(out + "/results.json")).at("mesh");
    EXPECT_EQ(mesh.at("order").get<int>(), 3) << tank;
    EXPECT_LT(mesh.at("fe_volume_relative_error").get<double>(), 1e-4) << tank;
    if (tank == "baffled_cylinder.yaml") {
      EXPECT_EQ(mesh.at("strategy").get<std::string>(), "revolved meridian");
      EXPECT_GT(mesh.at("volume_relative_error").get<double>(), 10 * mesh.at("fe_volume_relative_error").get<double>());
    }
  }
}

// `mesh` on every bundled tank, with the mesh settings of its own file.
std::vector<std::string> bundled_tanks() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(kSourceDir + "/data/tanks", ec))
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

class MeshResults : public ::testing::TestWithParam<std::string> {};

TEST_P(MeshResults, ValidateAgainstTheSchema) {
  ASSERT_FALSE(binary().empty()) << "SLOSHFEM_BIN is not set (ctest sets it)";
  ASSERT_TRUE(have_jsonschema()) << kNoJsonschema;
  TempDir tmp;
  const std::string name = GetParam();
  const std::string out = tmp.file("mesh"), log = tmp.file("mesh.log");
  const int status = run(quote(binary()) + " mesh " + quote(kSourceDir + "/data/tanks/" + name + ".yaml") +
                             " --quiet --out " + quote(out),
                         log);
  ASSERT_EQ(status, 0) << "sloshfem mesh data/tanks/" << name << ".yaml: " << read_file(log);
  std::string messages;
  EXPECT_EQ(validate(out + "/results.json", tmp, messages), 0) << name << ": " << messages;
}

INSTANTIATE_TEST_SUITE_P(BundledTanks, MeshResults, ::testing::ValuesIn(bundled_tanks()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

// `analyze` on every bundled tank at a coarse mesh (three times its file's mesh.size, so the suite
// stays fast) writes a results.json that validates, with the modes and coupling blocks.
class AnalyzeResults : public ::testing::TestWithParam<std::string> {};

TEST_P(AnalyzeResults, ValidateAgainstTheSchema) {
  ASSERT_FALSE(binary().empty()) << "SLOSHFEM_BIN is not set (ctest sets it)";
  ASSERT_TRUE(have_jsonschema()) << kNoJsonschema;
  TempDir tmp;
  const std::string tank = kSourceDir + "/data/tanks/" + GetParam() + ".yaml";
  // A file on the automatic (graded) sizing has no mesh.size: a loose --accuracy is as coarse, and
  // scales with the tank (a fixed size is too coarse for the torus's tube).
  const double file_size = sloshfem::read_tank_file(tank).mesh.size;
  const std::string sizing =
      file_size > 0.0 ? " --size " + std::to_string(3 * file_size) : std::string(" --accuracy 1e-2");
  const std::string out = tmp.file("analyze"), log = tmp.file("analyze.log");
  const int status = run(quote(binary()) + " analyze " + quote(tank) + sizing + " --quiet --out " + quote(out), log);
  ASSERT_EQ(status, 0) << "sloshfem analyze data/tanks/" << GetParam() << ".yaml: " << read_file(log);
  std::string messages;
  EXPECT_EQ(validate(out + "/results.json", tmp, messages), 0) << GetParam() << ": " << messages;
  const json results = json::parse(read_file(out + "/results.json"));
  for (const char* block : {"modes", "liquid_inertia", "reduced_model", "dynamic_mass", "equivalent_model", "timings"})
    EXPECT_TRUE(results.contains(block)) << GetParam() << ": no " << block;
  for (const char* stage : {"mesh", "assembly", "modes", "stokes_zhukovsky", "reduced_model"})
    EXPECT_TRUE(results["timings"].contains(stage)) << GetParam() << ": no timing of " << stage;
}

INSTANTIATE_TEST_SUITE_P(BundledTanks, AnalyzeResults, ::testing::ValuesIn(bundled_tanks()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(ResultsSchema, EveryBundledTankIsListed) { EXPECT_GE(bundled_tanks().size(), 5u); }

// `analyze` (coarse) validates too, and its report is well formed with every analyze section filled.
TEST(ResultsSchema, AnalyzeResultsValidate) {
  ASSERT_FALSE(binary().empty()) << "SLOSHFEM_BIN is not set (ctest sets it)";
  ASSERT_TRUE(have_jsonschema()) << kNoJsonschema;
  TempDir tmp;
  const std::string out = tmp.file("analyze"), log = tmp.file("analyze.log");
  const int status = run(quote(binary()) + " analyze " + quote(kSourceDir + "/data/tanks/cylinder.yaml") +
                             " --size 0.2 --quiet --out " + quote(out),
                         log);
  ASSERT_EQ(status, 0) << read_file(log);
  std::string messages;
  EXPECT_EQ(validate(out + "/results.json", tmp, messages), 0) << messages;
  const json results = json::parse(read_file(out + "/results.json"));
  const std::string html = render_report_html(results, ReportGeometry());
  EXPECT_TRUE(well_formed(html));
  EXPECT_EQ(html.find("could not be rendered"), std::string::npos);
  const std::vector<std::pair<std::string, std::string>> sections = {{"liquid_inertia", "Not computed: the liquid inertia"},
                                                                     {"reduced_model", "Not computed: the reduced coupled model"},
                                                                     {"dynamic_mass", "Not computed: the dynamic mass"},
                                                                     {"state_space", "Not computed: the state-space model"}};
  for (const auto& [block, missing] : sections)
    if (results.contains(block)) {
      EXPECT_EQ(html.find(missing), std::string::npos) << block;
    }
}


}  // namespace
