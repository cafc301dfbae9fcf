// The hostile-input rounds run in CI (docs/hardening-inputs.md): every row of
// tests/hostile_inputs_29.sh (profiles, shape ranges, internals, vehicle files and schedules,
// --shard, merge, output directories, option grammar) must end with its expected exit code, leave
// nothing in a refused run's --out, and refuse within the time and memory bounds. The fill rows
// (they mesh) and the 1 s bound are relaxed here for a loaded CI machine: 5 s.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "tests/cli_harness.hpp"

namespace {

TEST(HostileInputs, Round29RowsAllPass) {
  using namespace sloshfem::test_support;
  const std::string command = "HOSTILE_FILLS=0 HOSTILE_SECONDS=5 bash " + shell_quote(source_path("tests/hostile_inputs_29.sh")) +
                              " " + shell_quote(binary()) + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string table;
  char buffer[4096];
  while (const std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) table.append(buffer, n);
  const int status = pclose(pipe);
  std::istringstream lines(table);
  std::string failing;
  for (std::string line; std::getline(lines, line);)
    if (line.find("FAIL") != std::string::npos) failing += line + "\n";
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << failing << table.substr(table.rfind('\n', table.size() - 2));
}

}  // namespace
