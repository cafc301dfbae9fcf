#include "io/formats/yaml_reader.hpp"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "fem/errors.hpp"

namespace sloshfem::yaml {
namespace {

// Documents in the text, counted up to 2. Not YAML::LoadAll: on a quoted scalar followed by a
// comma ("",x) yaml-cpp 0.7 reports empty documents forever (yaml-cpp PR #1319; found by
// tests/fuzz/fuzz_tank_file), so LoadAll never returns and its memory grows without bound.
int count_documents(const std::string& text) {
  struct Ignore : YAML::EventHandler {
    void OnDocumentStart(const YAML::Mark&) override {}
    void OnDocumentEnd() override {}
    void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
    void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
    void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
    void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
    void OnSequenceEnd() override {}
    void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
    void OnMapEnd() override {}
  } ignore;
  std::istringstream stream(text);
  YAML::Parser parser(stream);
  int documents = 0;
  while (documents < 2 && parser.HandleNextDocument(ignore)) ++documents;
  return documents;
}

}  // namespace

std::string join(const Keys& keys, std::string_view separator) {
  std::string out;
  for (std::string_view k : keys) out += (out.empty() ? "" : std::string(separator)) + std::string(k);
  return out;
}

std::string child(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string element(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

bool contains(const Keys& keys, std::string_view key) { return std::ranges::find(keys, key) != keys.end(); }

bool is_plain(const YAML::Node& node) { return node.IsScalar() && node.Tag() == "?"; }

std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Scalar: {
      std::string s = node.Scalar();
      std::ranges::replace(s, '\n', ' ');
      if (s.size() > 40) s = s.substr(0, 37) + "...";
      return is_plain(node) ? s : "\"" + s + "\"";
    }
    case YAML::NodeType::Sequence:
      return "a list of " + std::to_string(node.size()) + (node.size() == 1 ? " item" : " items");
    case YAML::NodeType::Map:
      return "a map";
    default:
      return "an empty value";
  }
}

std::string flow(const YAML::Node& list) {
  std::string out;
  for (const auto& item : list) out += (out.empty() ? "" : ", ") + describe(item);
  return "[" + out + "]";
}

void Reader::fail(const std::string& path, const std::string& problem, const std::string& expected) const {
  throw InputError(file_ + ": " + (path.empty() ? "document" : path) + ": " + problem + " (expected " + expected +
                   ")");
}

// YAML streams hold printable characters only (YAML 1.2, c-printable): C0 controls other than
// tab, LF and CR, and DEL, are refused before yaml-cpp sees them; a form feed makes yaml-cpp
// 0.7 loop forever, allocating nodes (found by tests/fuzz/fuzz_tank_file).
void Reader::check_printable(const std::string& text) const {
  int line = 1, column = 1;
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if ((byte < 0x20 && c != '\t' && c != '\n' && c != '\r') || byte == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02x", byte);
      throw InputError(file_ + ": line " + std::to_string(line) + ", column " + std::to_string(column) +
                       ": control character " + hex + " (expected printable YAML text)");
    }
    if (c == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
}

YAML::Node Reader::load(const std::string& text, const std::string& root_expected) const {
  check_printable(text);
  try {
    const int documents = count_documents(text);
    if (documents == 0) fail("", "file is empty", root_expected);
    if (documents > 1) fail("", "file holds more than one YAML document", "exactly one");
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    // yaml-cpp's line and column are 0-based.
    const std::string where = e.mark.is_null() ? std::string("YAML")
                                               : "line " + std::to_string(e.mark.line + 1) + ", column " +
                                                     std::to_string(e.mark.column + 1);
    throw InputError(file_ + ": " + where + ": " + e.msg + " (expected valid YAML)");
  }
}

void Reader::check_map(const YAML::Node& node, const std::string& path, const Keys& allowed,
                       const std::string& expected) const {
  if (!node.IsMap()) fail(path, describe(node) + " is not a map", expected);
  std::set<std::string> seen;
  for (const auto& entry : node) {
    if (!entry.first.IsScalar())
      fail(path, "a key is " + describe(entry.first) + ", not a name", "keys among " + join(allowed));
    const std::string& key = entry.first.Scalar();
    if (!seen.insert(key).second) fail(child(path, key), "duplicate key", "each key once");
    if (!contains(allowed, key)) fail(child(path, key), "unknown key", "one of " + join(allowed));
  }
}

YAML::Node Reader::required(const YAML::Node& map, const std::string& path, std::string_view key,
                            const std::string& expected) const {
  const YAML::Node node = map[std::string(key)];
  if (!node) fail(child(path, key), "missing", expected);
  return node;
}

double Reader::number(const YAML::Node& node, const std::string& path, const std::string& expected) const {
  if (!node.IsScalar()) fail(path, describe(node) + " is not a number", expected);
  if (!is_plain(node)) fail(path, describe(node) + " is a string, not a number", expected);
  double x = 0.0;
  if (!parse_yaml_float(node.Scalar(), x)) fail(path, describe(node) + " is not a number", expected);
  if (!std::isfinite(x)) fail(path, describe(node) + " is not finite", expected);
  return x;
}

double Reader::positive(const YAML::Node& node, const std::string& path, const std::string& expected) const {
  const double x = number(node, path, expected);
  if (x <= 0.0) fail(path, describe(node) + " is not positive", expected);
  return x;
}

double Reader::non_negative(const YAML::Node& node, const std::string& path, const std::string& expected) const {
  const double x = number(node, path, expected);
  if (x < 0.0) fail(path, describe(node) + " is negative", expected);
  return x;
}

double Reader::in_range(const YAML::Node& node, const std::string& path, const Quantity& q,
                        const std::string& expected) const {
  const double x = number(node, path, expected);
  if (const auto problem = out_of_range(x, q)) fail(path, *problem, expected + ", " + supported_range(q));
  return x;
}

double Reader::positive_in_range(const YAML::Node& node, const std::string& path, const Quantity& q,
                                 const std::string& expected) const {
  positive(node, path, expected);
  return in_range(node, path, q, expected);
}

long long Reader::integer(const YAML::Node& node, const std::string& path, const std::string& expected) const {
  number(node, path, expected);  // type and finiteness messages
  long long n = 0;
  const std::string& s = node.Scalar();
  const char* begin = s.data() + (s.starts_with('+') ? 1 : 0);
  const auto [end, ec] = std::from_chars(begin, s.data() + s.size(), n);
  if (ec == std::errc::result_out_of_range) fail(path, describe(node) + " is out of range", expected);
  if (ec != std::errc() || end != s.data() + s.size()) fail(path, describe(node) + " is not an integer", expected);
  return n;
}

bool Reader::boolean(const YAML::Node& node, const std::string& path) const {
  if (is_plain(node)) {
    const std::string& s = node.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
  }
  fail(path, describe(node) + " is not a boolean", "true or false");
}

std::string Reader::name(const YAML::Node& node, const std::string& path, const std::string& expected) const {
  if (!node.IsScalar() || node.Scalar().empty()) fail(path, describe(node) + " is not a name", expected);
  return node.Scalar();
}

Eigen::Vector3d Reader::vector3(const YAML::Node& node, const std::string& path, const std::string& expected) const {
  if (!node.IsSequence()) fail(path, describe(node) + " is not a list", expected);
  if (node.size() != 3) fail(path, "the list has " + std::to_string(node.size()) + " items, not 3", expected);
  Eigen::Vector3d v;
  for (std::size_t i = 0; i < 3; ++i)
    v[static_cast<Eigen::Index>(i)] = number(node[i], element(path, i), "a finite number");
  return v;
}

Eigen::Vector3d Reader::point(const YAML::Node& node, const std::string& path) const {
  const Eigen::Vector3d p = vector3(node, path);
  for (std::size_t i = 0; i < 3; ++i) in_range(node[i], element(path, i), limits::kCoordinate, "a coordinate in m");
  return p;
}

Eigen::Vector3d Reader::positive_vector3(const YAML::Node& node, const std::string& path) const {
  const std::string expected = "a list of 3 numbers > 0";
  Eigen::Vector3d v = vector3(node, path, expected);
  for (std::size_t i = 0; i < 3; ++i) {
    if (v[static_cast<Eigen::Index>(i)] <= 0.0)
      fail(element(path, i), describe(node[i]) + " is not positive", "a number > 0");
    in_range(node[i], element(path, i), limits::kLength, "a length > 0 in m");
  }
  return v;
}

Eigen::Matrix3d Reader::matrix3(const YAML::Node& node, const std::string& path, const std::string& expected) const {
  if (!node.IsSequence()) fail(path, describe(node) + " is not a list of rows", expected);
  if (node.size() != 3) fail(path, "the matrix has " + std::to_string(node.size()) + " rows, not 3", expected);
  Eigen::Matrix3d m;
  for (std::size_t i = 0; i < 3; ++i)
    m.row(static_cast<Eigen::Index>(i)) = vector3(node[i], element(path, i), expected).transpose();
  return m;
}

}  // namespace sloshfem::yaml
