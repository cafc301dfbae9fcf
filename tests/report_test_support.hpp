// Shared by the report tests (test_report_html, test_report_schema, test_report_browser): running
// the executable, reading files, and a well-formedness check of a report.html.
#pragma once
#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/cli_harness.hpp"
#include "tests/temp_dir.hpp"

namespace sloshfem::report_test {

inline const std::string kSourceDir = SLOSHFEM_SOURCE_DIR;
inline const std::string kHostile = "</td><script>alert(\"x&y\")</script><b onclick='z'>";

using TempDir = sloshfem::test_support::TempDir;
using sloshfem::test_support::binary;

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::string quote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs a shell command with stdout and stderr into `log`; returns the exit status (-1: signal).
inline int run(const std::string& command, const std::string& log) {
  const int status = std::system((command + " >" + quote(log) + " 2>&1").c_str());
  if (status == -1 || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}

inline std::size_t count(const std::string& haystack, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t pos = haystack.find(needle); pos != std::string::npos; pos = haystack.find(needle, pos + 1)) ++n;
  return n;
}

// ---------------------------------------------------------------------------------------------
// Well-formedness: tags nest and close (void elements excepted), entities are valid, no text
// "nan" / "inf", nothing executable or external.

inline ::testing::AssertionResult well_formed(const std::string& html) {
  if (html.rfind("<!DOCTYPE html>", 0) != 0) return ::testing::AssertionFailure() << "no doctype";
  static const std::vector<std::string> void_elements = {"meta", "br", "hr", "img", "input", "link", "col", "wbr"};
  std::vector<std::string> stack;
  std::size_t i = 0;
  while (i < html.size()) {
    const char c = html[i];
    if (c == '&') {
      static const std::regex entity("^&([A-Za-z][A-Za-z0-9]*|#[0-9]+|#x[0-9A-Fa-f]+);");
      std::smatch m;
      const std::string tail = html.substr(i, 16);
      if (!std::regex_search(tail, m, entity))
        return ::testing::AssertionFailure() << "bare '&' at " << i << ": " << html.substr(i, 30);
      i += std::size_t(m.length(0));
      continue;
    }
    if (c == '>') return ::testing::AssertionFailure() << "bare '>' at " << i << ": " << html.substr(i > 30 ? i - 30 : 0, 60);
    if (c != '<') {
      ++i;
      continue;
    }
    if (html.compare(i, 2, "<!") == 0) {
      i = html.find('>', i);
      if (i == std::string::npos) return ::testing::AssertionFailure() << "unterminated <!";
      ++i;
      continue;
    }
    const std::size_t end = html.find('>', i);
    if (end == std::string::npos) return ::testing::AssertionFailure() << "unterminated tag at " << i;
    const std::string tag = html.substr(i + 1, end - i - 1);
    if (tag.find('<') != std::string::npos) return ::testing::AssertionFailure() << "'<' inside tag: " << tag;
    // Attribute values must be quoted and contain no raw quote of the same kind (checked by parity).
    if (count(tag, "\"") % 2 != 0) return ::testing::AssertionFailure() << "odd quotes in tag: " << tag;
    static const std::regex handler("\\son[a-z]+\\s*=", std::regex::icase);
    if (std::regex_search(tag, handler)) return ::testing::AssertionFailure() << "event handler in tag: " << tag;
    const bool closing = !tag.empty() && tag[0] == '/';
    std::string name;
    for (std::size_t k = closing ? 1 : 0; k < tag.size() && (std::isalnum((unsigned char)tag[k]) || tag[k] == '-'); ++k)
      name += char(std::tolower((unsigned char)tag[k]));
    if (name.empty()) return ::testing::AssertionFailure() << "bad tag: <" << tag << ">";
    i = end + 1;
    if (name == "style") {  // raw text up to </style>
      const std::size_t close = html.find("</style>", i);
      if (close == std::string::npos) return ::testing::AssertionFailure() << "unterminated <style>";
      i = close + 8;
      continue;
    }
    if (closing) {
      if (stack.empty() || stack.back() != name)
        return ::testing::AssertionFailure() << "</" << name << "> closes <" << (stack.empty() ? "nothing" : stack.back())
                                             << "> near " << html.substr(end > 200 ? end - 200 : 0, 260);
      stack.pop_back();
    } else if (tag.back() != '/' && std::find(void_elements.begin(), void_elements.end(), name) == void_elements.end()) {
      stack.push_back(name);
    }
  }
  if (!stack.empty()) return ::testing::AssertionFailure() << "unclosed <" << stack.back() << ">";
  if (count(html, "<svg") != count(html, "</svg>")) return ::testing::AssertionFailure() << "unbalanced <svg>";
  static const std::regex nonfinite("(^|[^A-Za-z_])(nan|inf|infinity)([^A-Za-z_]|$)", std::regex::icase);
  std::smatch m;
  if (std::regex_search(html, m, nonfinite))
    return ::testing::AssertionFailure() << "non-finite text: '" << m.str(0) << "' at " << m.position(0);
  std::string lower = html;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
  for (const char* bad : {"<script", "javascript:", "src=", "<link", "@import", "url(http", "href=\"http"})
    if (lower.find(bad) != std::string::npos) return ::testing::AssertionFailure() << "found '" << bad << "'";
  return ::testing::AssertionSuccess();
}

inline const std::vector<std::string> kSectionTitles = {
    "Inputs", "Liquid and free surface", "Mesh summary and quality", "Sloshing modes",
    "Free-surface elevation of the first modes", "Liquid inertia", "Reduced coupled model",
    "Equivalent mechanical models", "Dynamic mass D(&omega;)", "Validation", "Timings and software"};

}  // namespace sloshfem::report_test
