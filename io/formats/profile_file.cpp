#include "io/formats/profile_file.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>

#include "fem/errors.hpp"

namespace sloshfem {
namespace {

constexpr std::string_view kExpected = "two numbers z r per line (m)";

[[noreturn]] void fail(const std::string& path, const std::string& problem, std::string_view expected) {
  throw InputError(path + ": " + problem + " (expected " + std::string(expected) + ")");
}

bool parse_number(std::string_view s, double& x) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  return !s.empty() && ec == std::errc() && end == s.data() + s.size() && std::isfinite(x);
}

}  // namespace

std::vector<Eigen::Vector2d> read_profile_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) fail(path, "cannot read profile file: no such file", "a text file of points");
  std::ifstream in(path);
  if (!in) fail(path, "cannot open profile file (permissions?)", "a text file of points");
  std::vector<Eigen::Vector2d> points;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    for (char& c : line)
      if (c == ',' || c == ';' || c == '\t' || c == '\r') c = ' ';
    std::istringstream words(line);
    std::string first, second, extra;
    words >> first;
    if (first.empty() || first.front() == '#') continue;
    words >> second >> extra;
    Eigen::Vector2d p;
    if (second.empty() || !extra.empty() || !parse_number(first, p.x()) || !parse_number(second, p.y()))
      fail(path, "line " + std::to_string(number) + ": \"" + line.substr(0, 40) + "\" is not two finite numbers",
           kExpected);
    points.push_back(p);
  }
  if (points.empty()) fail(path, "the profile file holds no points", kExpected);
  return points;
}

}  // namespace sloshfem
