// The option table (io/app/cli_options.hpp): the usage text and the parser both come from it, every
// option's value is parsed into its typed field, the checks between options run at parse time, and
// only the options that can change a number take part in the run's input hash.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "fem/errors.hpp"
#include "io/app/cli_options.hpp"

namespace {

using sloshfem::CommandLine;
using sloshfem::InputError;

CommandLine parse(std::vector<std::string> words) {
  words.insert(words.begin(), "sloshfem");
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  return sloshfem::parse_command_line(int(argv.size()), argv.data());
}

TEST(OptionTable, TheUsageListsEveryOptionOnceWithItsValueAndHelp) {
  const std::string usage = sloshfem::options_usage();
  std::set<std::string_view> names;
  for (const auto& o : sloshfem::option_table()) {
    EXPECT_TRUE(names.insert(o.name).second) << o.name << " is declared twice";
    const std::string word = std::string(o.name) + (o.value.empty() ? "" : " " + std::string(o.value));
    EXPECT_NE(usage.find(word), std::string::npos) << word;
    EXPECT_NE(usage.find(std::string(o.help)), std::string::npos) << o.help;
    EXPECT_NE(o.set, nullptr) << o.name;
  }
}

TEST(OptionTable, EveryValuedOptionNeedsItsValue) {
  for (const auto& o : sloshfem::option_table()) {
    if (o.value.empty()) continue;
    try {
      parse({"analyze", "t.yaml", std::string(o.name)});
      ADD_FAILURE() << o.name << " accepted without a value";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), "command line: " + std::string(o.name) + " needs a value");
    }
  }
}

TEST(OptionTable, ValuesArriveTypedInTheirFields) {
  const CommandLine cl = parse({"sweep", "t.yaml", "--size", "0.25", "--order", "1", "--modes", "7", "--method",
                                "axisymmetric", "--fill", "0.2:0.6:0.2", "--gravity-levels", "1.6,3.7", "--shard",
                                "2/3", "--max-memory", "4G", "-q", "--out", "dir"});
  EXPECT_EQ(cl.command, "sweep");
  ASSERT_EQ(cl.positional.size(), 1u);
  EXPECT_DOUBLE_EQ(*cl.size, 0.25);
  EXPECT_EQ(*cl.order, 1);
  EXPECT_EQ(*cl.modes, 7);
  EXPECT_EQ(*cl.method, sloshfem::AnalysisMethod::axisymmetric);
  ASSERT_EQ(cl.fills->size(), 3u);
  EXPECT_DOUBLE_EQ((*cl.fills)[2], 0.6);
  EXPECT_TRUE(cl.by_fraction);
  EXPECT_EQ(cl.gravity_levels, (std::vector<double>{1.6, 3.7}));
  EXPECT_EQ(cl.shard->index, 2);
  EXPECT_EQ(cl.shard->count, 3);
  EXPECT_EQ(*cl.max_memory, 4ull << 30);
  EXPECT_TRUE(cl.quiet);
  EXPECT_EQ(*cl.out, "dir");
  EXPECT_FALSE(cl.fill_height);
  EXPECT_FALSE(cl.schedule);
}

TEST(OptionTable, BadValuesAreRefusedAtParseTimeNamingTheOption) {
  const std::vector<std::vector<std::string>> bad = {
      {"--size", "abc"}, {"--order", "5"}, {"--modes", "1.5"}, {"--method", "2d"}, {"--fill", "1:0:1"},
      {"--by", "depth"}, {"--shard", "4/3"}, {"--fill-fraction", "1.5"}, {"--accuracy", "1"}, {"--gravity-levels", "-1"}};
  for (const auto& words : bad) {
    try {
      parse({"analyze", "t.yaml", words[0], words[1]});
      ADD_FAILURE() << words[0] << " " << words[1] << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("command line: " + words[0]), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(parse({"analyze", "t.yaml", "--frobnicate"}), InputError);
}

TEST(OptionTable, ChecksBetweenOptionsRunAtParseTime) {
  EXPECT_THROW(parse({"mesh", "t.yaml", "--fill-height", "1", "--fill-fraction", "0.5"}), InputError);
  // --by height makes the --fill levels depths: 2 m is then fine, and 2 as a fraction is not.
  EXPECT_NO_THROW(parse({"sweep", "t.yaml", "--fill", "1:2:1", "--by", "height"}));
  EXPECT_THROW(parse({"sweep", "t.yaml", "--fill", "1:2:1"}), InputError);
}

TEST(OptionTable, TheInputHashIgnoresOutShardAndQuiet) {
  const std::string base = sloshfem::run_input_hash(parse({"sweep", "--fill", "0.2:0.4:0.2"}));
  EXPECT_EQ(base, sloshfem::run_input_hash(
                      parse({"sweep", "--fill", "0.2:0.4:0.2", "--out", "x", "--shard", "1/2", "--quiet"})));
  EXPECT_NE(base, sloshfem::run_input_hash(parse({"sweep", "--fill", "0.2:0.4:0.2", "--size", "0.5"})));
}

}  // namespace
