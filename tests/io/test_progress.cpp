// Progress on stderr (issue 7, point 4):
//  (a) progress_bar_text's layout; ProgressDisplay in each style writing to a file: bar redraws with
//      "\r" ending at 100 % on its own line, one line per stage without "\r", nothing when quiet,
//      never backwards, and well-formed bars when eight threads update at once;
//  (b) the executable under a pseudo-terminal (forkpty) draws the bar for `modes` and `sweep`, with a
//      pipe it prints plain stage lines only, and with --quiet it prints nothing at all.
#include <gtest/gtest.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "io/pipeline/progress.hpp"
#include "tests/cli_harness.hpp"

namespace {

using sloshfem::ProgressDisplay;
using sloshfem::ProgressStyle;
using TempDir = sloshfem::test_support::TempDir;

const std::string kSourceDir = SLOSHFEM_SOURCE_DIR;

using sloshfem::test_support::binary;
using sloshfem::test_support::shell_quote;
using sloshfem::test_support::slurp;

std::size_t count(const std::string& haystack, char c) { return std::size_t(std::count(haystack.begin(), haystack.end(), c)); }

// What a display in `style` writes for `drive`.
template <class Drive>
std::string display_output(ProgressStyle style, Drive drive) {
  std::FILE* f = std::tmpfile();
  {
    ProgressDisplay display(style, f);
    drive(display);
  }
  std::fflush(f);
  std::rewind(f);
  std::string text;
  for (int c; (c = std::fgetc(f)) != EOF;) text += char(c);
  std::fclose(f);
  return text;
}

// The "\r"-separated redraws of a bar line, trailing blanks removed.
std::vector<std::string> redraws(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, '\r');) {
    while (!part.empty() && (part.back() == ' ' || part.back() == '\n')) part.pop_back();
    if (!part.empty()) parts.push_back(part);
  }
  return parts;
}

const std::regex kBarLine(R"(^\[[#.]{20}\] +[0-9]{1,3}%  .+  [0-9]+\.[0-9] s$)");

TEST(ProgressBar, Layout) {
  EXPECT_EQ(sloshfem::progress_bar_text(0.5, "meshing", 12.34), "[##########..........]  50%  meshing  12.3 s");
  EXPECT_EQ(sloshfem::progress_bar_text(0.0, "a", 0.0), "[....................]   0%  a  0.0 s");
  EXPECT_EQ(sloshfem::progress_bar_text(1.0, "done", 3.0), "[####################] 100%  done  3.0 s");
  EXPECT_EQ(sloshfem::progress_bar_text(7.0, "x", 0.0, 4), "[####] 100%  x  0.0 s");  // clamped
  EXPECT_EQ(sloshfem::progress_bar_text(-1.0, "x", 0.0, 4), "[....]   0%  x  0.0 s");
}

TEST(ProgressDisplay, BarRedrawsAndEndsAtHundredPercent) {
  const std::string text = display_output(ProgressStyle::bar, [](ProgressDisplay& d) {
    d.update("meshing: a very long stage name that a later redraw must blank out", 0.1);
    d.update("assembly", 0.4);
    d.update("back", 0.2);  // never backwards
    d.finish();
    d.update("after finish", 0.5);  // ignored
  });
  EXPECT_GE(count(text, '\r'), 4u) << text;
  ASSERT_EQ(count(text, '\n'), 1u) << text;
  EXPECT_EQ(text.back(), '\n');
  const auto parts = redraws(text);
  ASSERT_GE(parts.size(), 4u);
  for (const auto& p : parts) {
    EXPECT_TRUE(std::regex_match(p, kBarLine)) << p;
    if (p.find("assembly") != std::string::npos || p.find("back") != std::string::npos) {
      EXPECT_NE(p.find("]  40%  "), std::string::npos) << p;  // "back" does not move the bar to 20 %
    }
  }
  EXPECT_NE(parts.back().find("100%  done"), std::string::npos) << parts.back();
  EXPECT_EQ(text.find("after finish"), std::string::npos);
  // Raw redraws: the one after the long first bar is padded to its width.
  std::vector<std::string> raw;
  std::stringstream in(text.substr(1));
  for (std::string part; std::getline(in, part, '\r');) raw.push_back(part);
  ASSERT_GE(raw.size(), 2u);
  EXPECT_GE(raw[1].size(), raw[0].size()) << "a shorter bar left characters of the longer one behind";
}

TEST(ProgressDisplay, UnfinishedBarEndsItsLine) {
  const std::string text = display_output(ProgressStyle::bar, [](ProgressDisplay& d) { d.update("meshing", 0.3); });
  EXPECT_EQ(text.back(), '\n') << "an error message after a failed run would share the bar's line";
}

TEST(ProgressDisplay, LinesAndQuiet) {
  const auto drive = [](ProgressDisplay& d) {
    d.update("meshing", 0.0);
    d.update("meshing", 0.1);  // same stage: no new line
    if (const auto part = d.span(0.5, 1.0)) part("eigen-solve", 0.5);  // empty when quiet, as callers check
    d.finish();
  };
  const std::string lines = display_output(ProgressStyle::lines, drive);
  EXPECT_EQ(count(lines, '\r'), 0u);
  EXPECT_EQ(count(lines, '\n'), 2u) << lines;
  EXPECT_TRUE(std::regex_search(lines, std::regex(R"(^\[ *[0-9]+\.[0-9]{2} s\] meshing\n\[ *[0-9]+\.[0-9]{2} s\] eigen-solve\n$)")))
      << lines;
  EXPECT_EQ(display_output(ProgressStyle::quiet, drive), "");
  ProgressDisplay quiet(ProgressStyle::quiet);
  EXPECT_FALSE(quiet.span(0, 1)) << "a quiet display hands out empty progress functions";
}

TEST(ProgressDisplay, ConcurrentUpdatesGiveWholeBars) {
  const std::string text = display_output(ProgressStyle::bar, [](ProgressDisplay& d) {
    std::vector<std::thread> threads;
    for (int t = 0; t < 8; ++t)
      threads.emplace_back([&d, t] {
        for (int k = 0; k < 200; ++k) d.update("case " + std::to_string(t), (t * 200 + k) / 1600.0);
      });
    for (auto& th : threads) th.join();
    d.finish();
  });
  const auto parts = redraws(text);
  EXPECT_GE(parts.size(), 1600u);
  for (const auto& p : parts) ASSERT_TRUE(std::regex_match(p, kBarLine)) << p;
}

// ---------------------------------------------------------------------------------------------
// The executable on a terminal and on a pipe.

struct Captured {
  int status = -1;
  std::string output;  // stdout and stderr together (a terminal shows both)
};

// Runs the binary with `args` on a fresh pseudo-terminal and collects everything it writes.
Captured run_on_terminal(const std::vector<std::string>& args) {
  Captured r;
  std::string bin = binary();  // before the fork: a missing executable fails the test here
  int master = -1;
  const pid_t pid = forkpty(&master, nullptr, nullptr, nullptr);
  if (pid < 0) return r;
  if (pid == 0) {
    std::vector<char*> argv;
    argv.push_back(bin.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(bin.c_str(), argv.data());
    _exit(127);
  }
  char buffer[4096];
  for (;;) {
    const ssize_t n = read(master, buffer, sizeof buffer);
    if (n > 0) {
      r.output.append(buffer, std::size_t(n));
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      break;  // EIO once the child has closed its side
    }
  }
  close(master);
  int status = 0;
  waitpid(pid, &status, 0);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// Runs the binary with stderr (and stdout) on a pipe into a file.
Captured run_on_pipe(const std::vector<std::string>& args, const TempDir& tmp) {
  std::string command = shell_quote(binary());
  for (const auto& a : args) command += " " + shell_quote(a);
  const std::string log = tmp.file("pipe.log");
  const int status = sloshfem::test_support::run_shell(command + " 2>&1 </dev/null | cat >" + shell_quote(log));
  return {status, slurp(log)};
}

// The 3-D path, whose stages the tests name (the cylinder takes the meridian path under auto).
std::vector<std::string> modes_args(const TempDir& tmp, const std::string& out) {
  return {"modes", kSourceDir + "/data/tanks/cylinder.yaml", "--method", "3d", "--size", "0.3", "--modes", "4",
          "--out", tmp.file(out)};
}

class ProgressCli : public ::testing::Test {
 protected:
  void SetUp() override { binary(); }
  TempDir tmp;
};

TEST_F(ProgressCli, TerminalShowsTheBar) {
  const Captured r = run_on_terminal(modes_args(tmp, "tty"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_GE(count(r.output, '\r'), 3u) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(\r\[[#.]{20}\] +[0-9]+%  meshing)"))) << r.output;
  for (const char* stage : {"assembly", "eigen-solve", "writing output files", "100%  done"})
    EXPECT_NE(r.output.find(stage), std::string::npos) << stage << " missing in:\n" << r.output;
  EXPECT_NE(r.output.find("sloshfem modes: 4 modes"), std::string::npos) << "summary line after the bar";
  EXPECT_TRUE(std::filesystem::exists(tmp.file("tty") + "/results.json"));
}

TEST_F(ProgressCli, PipeGetsOneLinePerStage) {
  const Captured r = run_on_pipe(modes_args(tmp, "pipe"), tmp);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(count(r.output, '\r'), 0u) << r.output;
  EXPECT_EQ(r.output.find('%'), std::string::npos) << r.output;
  for (const char* stage : {"] meshing: ", "] assembly", "] factorisation and eigen-solve", "] writing output files"})
    EXPECT_NE(r.output.find(stage), std::string::npos) << stage << " missing in:\n" << r.output;
}

TEST_F(ProgressCli, QuietPrintsNothing) {
  auto args = modes_args(tmp, "quiet");
  args.push_back("--quiet");
  const Captured on_terminal = run_on_terminal(args);
  ASSERT_EQ(on_terminal.status, 0);
  EXPECT_EQ(on_terminal.output, "");
  const Captured on_pipe = run_on_pipe(args, tmp);
  ASSERT_EQ(on_pipe.status, 0);
  EXPECT_EQ(on_pipe.output, "");
}

TEST_F(ProgressCli, SweepCountsFillLevelsOnTheBar) {
  const Captured r = run_on_terminal({"sweep", kSourceDir + "/data/tanks/cylinder.yaml", "--fill", "0.3:0.5:0.1",
                                      "--by", "fraction", "--size", "0.35", "--modes", "4", "--out", tmp.file("sweep")});
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* text : {"0 of 3 fill levels done", "1 of 3 fill levels done", "3 of 3 fill levels done", "100%"})
    EXPECT_NE(r.output.find(text), std::string::npos) << text << " missing in:\n" << r.output;
  EXPECT_EQ(r.output.find("[sweep]"), std::string::npos) << "the old per-level lines";
  // Everything up to the bar's line end is whole redraws (no line torn by concurrent workers).
  for (const auto& p : redraws(r.output.substr(0, r.output.find('\n'))))
    EXPECT_TRUE(std::regex_match(p, kBarLine)) << "torn bar: " << p;
}

}  // namespace
