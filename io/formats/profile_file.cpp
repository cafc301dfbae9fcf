#include "io/formats/profile_file.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string_view>
#include <utility>

#include "fem/errors.hpp"
#include "io/formats/input_limits.hpp"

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

// Words of a line separated by blanks, commas, semicolons, tabs or CR.
std::vector<std::string_view> words_of(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  const auto separator = [](char c) { return c == ' ' || c == ',' || c == ';' || c == '\t' || c == '\r'; };
  while (i < line.size() && words.size() < 3) {
    while (i < line.size() && separator(line[i])) ++i;
    std::size_t j = i;
    while (j < line.size() && !separator(line[j])) ++j;
    if (j > i) words.push_back(line.substr(i, j - i));
    i = j;
  }
  return words;
}

double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double length2 = d.squaredNorm();
  const double t = length2 > 0 ? std::clamp((p - a).dot(d) / length2, 0.0, 1.0) : 0.0;
  return (a + t * d - p).norm();
}

}  // namespace

std::vector<Eigen::Vector2d> read_profile_file(const std::string& path) {
  return parse_profile_text(path, read_input_file(path, "profile file", limits::kMaxProfileFileBytes,
                                                  "a text file of points of at most 16 MiB"));
}

std::vector<Eigen::Vector2d> parse_profile_text(const std::string& path, const std::string& text) {
  std::vector<Eigen::Vector2d> points;
  std::size_t start = 0;
  for (int number = 1; start < text.size(); ++number) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string_view line(text.data() + start, end - start);
    start = end + 1;
    const auto words = words_of(line);
    if (words.empty() || words[0].front() == '#') continue;
    Eigen::Vector2d p;
    if (words.size() != 2 || !parse_number(words[0], p.x()) || !parse_number(words[1], p.y()))
      fail(path, "line " + std::to_string(number) + ": \"" + escape_for_message(line.substr(0, 40)) +
                     "\" is not two finite numbers", kExpected);
    for (int k = 0; k < 2; ++k)
      if (const auto range = out_of_range(p[k], limits::kCoordinate))
        fail(path, "line " + std::to_string(number) + ": " + (k == 0 ? "z " : "r ") + *range,
             "coordinates within " + format_number(limits::kCoordinate.high) + " m");
    if (points.size() == limits::kMaxProfilePoints)
      fail(path, "more than " + std::to_string(limits::kMaxProfilePoints) + " points",
           "at most " + std::to_string(limits::kMaxProfilePoints) + " points");
    points.push_back(p);
  }
  if (points.empty()) fail(path, "the profile file holds no points", kExpected);
  return points;
}

std::vector<Eigen::Vector2d> simplify_profile(const std::vector<Eigen::Vector2d>& zr, double tolerance) {
  if (zr.size() <= 2) return zr;
  std::vector<char> keep(zr.size(), 0);
  keep.front() = keep.back() = 1;
  // Iterative Douglas-Peucker: split each span at its farthest point until every point is within
  // the tolerance of its span's chord. Of points equally far (to 1e-12 of the span) the one nearest
  // the span's middle is taken, so that a profile no point of which can go (a zigzag of 1e5 teeth)
  // is split in halves, n log n, rather than one point at a time, n^2.
  std::vector<std::pair<std::size_t, std::size_t>> spans{{0, zr.size() - 1}};
  while (!spans.empty()) {
    const auto [a, b] = spans.back();
    spans.pop_back();
    double farthest = -1.0;
    std::size_t at = a;
    const double middle = 0.5 * double(a + b), tie = 1e-12 * ((zr[b] - zr[a]).norm() + tolerance);
    for (std::size_t i = a + 1; i < b; ++i) {
      const double d = distance_to_segment(zr[i], zr[a], zr[b]);
      if (d > farthest + tie || (d >= farthest - tie && std::abs(double(i) - middle) < std::abs(double(at) - middle))) {
        farthest = std::max(farthest, d);
        at = i;
      }
    }
    if (farthest > tolerance) {
      keep[at] = 1;
      spans.push_back({a, at});
      spans.push_back({at, b});
    }
  }
  std::vector<Eigen::Vector2d> kept;
  for (std::size_t i = 0; i < zr.size(); ++i)
    if (keep[i]) kept.push_back(zr[i]);
  return kept;
}

std::vector<Eigen::Vector2d> simplified_long_profile(const std::vector<Eigen::Vector2d>& zr) {
  if (zr.size() <= kProfileSimplifyAbove) return zr;
  Eigen::Vector2d low = zr.front(), high = zr.front();
  for (const auto& p : zr) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  const double tolerance = kProfileRelativeTolerance * (high - low).norm();
  std::vector<Eigen::Vector2d> kept = simplify_profile(zr, tolerance);
  if (kept.size() > kMaxSimplifiedProfilePoints)
    throw InputError(std::to_string(zr.size()) + " points of which " + std::to_string(kept.size()) +
                     " are needed at the tolerance " + format_number(tolerance) + " m");
  return kept;
}

}  // namespace sloshfem
