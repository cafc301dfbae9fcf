// Triangle-surface reader: parsing of ASCII/binary STL and OFF into a triangle soup, vertex
// welding, and the topological and orientation checks a tank wall must pass before meshing.
#include "io/formats/surface_file.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <numeric>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "fem/errors.hpp"
#include "fem/geometry.hpp"
#include "fem/geometry/closed_surface.hpp"
#include "fem/number_format.hpp"
#include "fem/surface_checks.hpp"
#include "io/formats/input_file.hpp"
#include "io/formats/input_limits.hpp"
#include "io/formats/surface_formats.hpp"

namespace sloshfem {
namespace {

// Three consecutive corners per triangle, before welding.
using Soup = std::vector<Eigen::Vector3d>;

constexpr std::string_view kFormats = "an ASCII STL, binary STL, OFF, OBJ or PLY triangle surface";

[[noreturn]] void fail(const std::string& path, const std::string& problem, std::string_view expected) {
  throw InputError(path + ": " + problem + " (expected " + std::string(expected) + ")");
}


// Parses a whole token as a double; some writers emit a leading '+'.
bool parse_double(std::string_view s, double& x) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  return ec == std::errc() && end == s.data() + s.size() && !s.empty();
}

bool parse_count(std::string_view s, long long& n) {
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), n);
  return ec == std::errc() && end == s.data() + s.size() && !s.empty();
}

bool iequals(std::string_view a, std::string_view b) {
  return std::ranges::equal(a, b, [](char x, char y) {
    return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
  });
}

std::string quoted(std::string_view token) {
  if (token.empty()) return "end of file";
  constexpr std::size_t kMax = 40;
  return "'" + std::string(token.substr(0, kMax)) + (token.size() > kMax ? "...'" : "'");
}

std::uint32_t little_u32(const std::string& bytes, std::size_t at) {
  const auto byte = [&](std::size_t k) {
    return static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + k]));
  };
  return byte(0) | byte(1) << 8 | byte(2) << 16 | byte(3) << 24;
}

bool is_binary_stl(const std::string& bytes) {
  return bytes.size() >= 84 && bytes.size() == 84 + 50ull * little_u32(bytes, 80);
}

void parse_binary_stl(const std::string& path, const std::string& bytes, Soup& corners) {
  const std::uint32_t n = little_u32(bytes, 80);
  corners.reserve(3ull * n);
  for (std::uint32_t t = 0; t < n; ++t) {
    // Record: normal (ignored), three vertices, 2-byte attribute; little-endian IEEE floats.
    const std::size_t record = 84 + 50ull * t;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d v;
      for (int d = 0; d < 3; ++d)
        v[d] = std::bit_cast<float>(little_u32(bytes, record + 12 * (k + 1) + 4 * d));
      if (!v.allFinite())
        fail(path, "triangle " + std::to_string(t + 1) + " has a non-finite coordinate",
             "finite vertex coordinates");
      corners.push_back(v);
    }
  }
}

// Whitespace-separated tokens, with 1-based line numbers for messages.
class Tokens {
 public:
  explicit Tokens(std::string_view text) : text_(text) {}

  // Next token, empty at the end of the text.
  std::string_view next() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    if (pos_ > start) token_line_ = line_;
    return text_.substr(start, pos_ - start);
  }

  // Drops the rest of the current line (STL solid names may contain anything).
  void skip_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }

  // Line of the last token; at the end of the text, still the line of the last token.
  int line() const { return token_line_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int line_ = 1;
  int token_line_ = 1;
};

void parse_ascii_stl(const std::string& path, std::string_view text, Soup& corners) {
  Tokens tokens(text);
  const auto unexpected = [&](std::string_view found, std::string_view expected) {
    fail(path, "line " + std::to_string(tokens.line()) + ": found " + quoted(found), expected);
  };
  const auto expect = [&](std::string_view keyword) {
    const std::string_view t = tokens.next();
    if (!iequals(t, keyword)) unexpected(t, "'" + std::string(keyword) + "'");
  };
  const auto coordinate = [&] {
    const std::string_view t = tokens.next();
    double x = 0.0;
    if (!parse_double(t, x)) unexpected(t, "a number");
    if (!std::isfinite(x)) unexpected(t, "a finite number");
    return x;
  };
  // Several `solid ... endsolid` blocks in one file are read as one surface.
  for (std::string_view t = tokens.next(); !t.empty(); t = tokens.next()) {
    if (!iequals(t, "solid")) unexpected(t, "'solid'");
    tokens.skip_line();
    for (;;) {
      t = tokens.next();
      if (iequals(t, "endsolid")) {
        tokens.skip_line();
        break;
      }
      if (!iequals(t, "facet")) unexpected(t, "'facet' or 'endsolid'");
      expect("normal");
      for (int d = 0; d < 3; ++d) coordinate();
      expect("outer");
      expect("loop");
      for (int k = 0; k < 3; ++k) {
        expect("vertex");
        Eigen::Vector3d v;
        for (int d = 0; d < 3; ++d) v[d] = coordinate();
        corners.push_back(v);
      }
      expect("endloop");
      expect("endfacet");
    }
  }
}

// Non-empty lines of a text with `#` comments removed, one at a time: an OFF file of many short
// lines never holds more than one line's tokens. Read from a file in pieces, it holds the lines
// not yet read of the last piece only, so a reader that stops early reads no further.
class ContentLines {
 public:
  // Appends the next bytes of the text to its argument; false when there are none.
  using Refill = std::function<bool(std::string&)>;

  explicit ContentLines(std::string_view text) : text_(text) {}
  ContentLines(std::string head, Refill refill)
      : owned_(std::move(head)), text_(owned_), refill_(std::move(refill)) {}

  // Advances to the next non-empty line; false at the end of the text.
  bool next() {
    tokens_.clear();
    while (tokens_.empty()) {
      std::size_t searched = start_;
      std::size_t end = text_.find('\n', searched);
      while (end == std::string_view::npos && refill(searched)) end = text_.find('\n', searched);
      if (start_ >= text_.size()) break;
      if (end == std::string_view::npos) end = text_.size();
      ++number_;
      std::string_view line = text_.substr(start_, end - start_);
      line = line.substr(0, line.find('#'));
      Tokens tokens(line);
      for (std::string_view t = tokens.next(); !t.empty(); t = tokens.next()) tokens_.push_back(t);
      start_ = end + 1;
    }
    return !tokens_.empty();
  }
  const std::vector<std::string_view>& tokens() const { return tokens_; }
  int number() const { return number_; }  // 1-based line of the current tokens

 private:
  // Drops the lines already read and appends the next piece; `searched` (where the search for the
  // end of the current line has got to) moves with the text.
  bool refill(std::size_t& searched) {
    if (!refill_) return false;
    searched = owned_.size() - start_;
    owned_.erase(0, start_);
    start_ = 0;
    const bool more = refill_(owned_);
    text_ = owned_;
    return more;
  }

  std::string owned_;
  std::string_view text_;
  Refill refill_;
  std::size_t start_ = 0;
  int number_ = 0;
  std::vector<std::string_view> tokens_;
};

// First word of the text, skipping `#` comment lines (OFF allows them before its header).
std::string_view first_word(std::string_view text) {
  constexpr std::string_view kSpace = " \t\r\n\f\v";
  std::size_t pos = 0;
  for (;;) {
    pos = text.find_first_not_of(kSpace, pos);
    if (pos == std::string_view::npos) return {};
    if (text[pos] != '#') break;
    pos = text.find('\n', pos);
  }
  const std::size_t end = text.find_first_of(" \t\r\n\f\v#", pos);
  return text.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos);
}

// OFF from `lines`, the lines of a file of `size` bytes. It stops at the first line past the
// announced counts, so trailing content is refused without reading the rest.
void parse_off(const std::string& path, ContentLines& lines, std::uintmax_t file_size, Soup& corners) {
  bool more = lines.next();  // the `OFF` line, present: the format was recognised by it
  const auto location = [&] { return more ? "line " + std::to_string(lines.number()) : std::string("end of file"); };
  // Counts may follow `OFF` on the header line or stand on the next line.
  std::vector<std::string_view> counts(lines.tokens().begin() + 1, lines.tokens().end());
  if (counts.empty()) {
    more = lines.next();
    counts = lines.tokens();
  }
  long long nv = 0, nf = 0;
  if (counts.size() < 2 || !parse_count(counts[0], nv) || !parse_count(counts[1], nf) || nv < 0 || nf < 0)
    fail(path, location() + ": bad OFF header", "'OFF' then vertex, face and edge counts");
  // Each vertex line holds at least 6 bytes ("0 0 0\n") and each face 8, so counts beyond the
  // file size are refused before anything is allocated from them.
  const auto size = static_cast<long long>(file_size);
  if (nv > size / 6 || nf > size / 8 || 6 * nv + 8 * nf > size + 1)
    fail(path,
         "OFF header announces " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
             " faces, more than a file of " + std::to_string(file_size) + " bytes can hold",
         "counts that match the file");

  std::vector<Eigen::Vector3d> vertices;
  vertices.reserve(static_cast<std::size_t>(nv));
  for (long long i = 0; i < nv; ++i) {
    if (!(more = lines.next()))
      fail(path, "file ends after " + std::to_string(i) + " of " + std::to_string(nv) + " vertices",
           "one line 'x y z' per vertex");
    const auto& tokens = lines.tokens();
    Eigen::Vector3d v;
    // Extra values on a vertex line are colours or texture coordinates, not geometry.
    bool good = tokens.size() >= 3;
    for (int d = 0; d < 3 && good; ++d) good = parse_double(tokens[d], v[d]) && std::isfinite(v[d]);
    if (!good) fail(path, location() + ": bad vertex", "three finite coordinates 'x y z'");
    vertices.push_back(v);
  }
  corners.reserve(3 * static_cast<std::size_t>(nf));
  for (long long j = 0; j < nf; ++j) {
    if (!(more = lines.next()))
      fail(path, "file ends after " + std::to_string(j) + " of " + std::to_string(nf) + " faces",
           "one line '3 i j k' per face");
    const auto& tokens = lines.tokens();
    long long k = 0;
    if (!parse_count(tokens[0], k) || k != 3)
      fail(path, location() + ": face with " + quoted(tokens[0]) + " vertices", "triangles only: '3 i j k'");
    if (tokens.size() < 4) fail(path, location() + ": face lists fewer than 3 vertices", "'3 i j k'");
    for (int c = 1; c <= 3; ++c) {
      long long index = -1;
      if (!parse_count(tokens[c], index) || index < 0 || index >= nv)
        fail(path, location() + ": vertex index " + quoted(tokens[c]) + " out of range",
             "an index in [0, " + std::to_string(nv) + ")");
      corners.push_back(vertices[static_cast<std::size_t>(index)]);
    }
  }
  if ((more = lines.next()))
    fail(path, location() + ": unexpected content after the last face",
         std::to_string(nv) + " vertices and " + std::to_string(nf) + " faces as announced");
}

void parse_off(const std::string& path, std::string_view text, Soup& corners) {
  ContentLines lines(text);
  parse_off(path, lines, text.size(), corners);
}

// Whether `head`, the first bytes of a file of `size` bytes, already shows what parse_any_format
// would find on the whole file: OFF (not a binary STL, not PLY, the first word complete).
bool head_is_off(const std::string& head, std::uintmax_t size) {
  if (head.size() >= 84 && size == 84 + 50ull * little_u32(head, 80)) return false;
  if (looks_like_ply(head)) return false;
  const std::string_view word = first_word(head);
  return word == "OFF" && (head.size() == size || word.data() + word.size() < head.data() + head.size());
}

struct Bits3Hash {
  std::size_t operator()(const std::array<std::uint64_t, 3>& k) const {
    std::uint64_t h = 0x9E3779B97F4A7C15ull;
    for (std::uint64_t x : k) h = (h ^ x) * 0xBF58476D1CE4E5B9ull + (h >> 29);
    return static_cast<std::size_t>(h ^ (h >> 31));
  }
};

struct Cell3Hash {
  std::size_t operator()(const std::array<std::int64_t, 3>& k) const {
    return Bits3Hash()({static_cast<std::uint64_t>(k[0]), static_cast<std::uint64_t>(k[1]),
                        static_cast<std::uint64_t>(k[2])});
  }
};

// Welds the soup: exact duplicates first (bit pattern, -0 = +0), then points closer than
// `tolerance` to an earlier kept point, found through a grid of cells of that size.
// Vertices are numbered in order of first use, so the same soup gives the same V and F
// whatever the file format.
void weld(const Soup& corners, double tolerance, Eigen::MatrixX3d& V, Eigen::MatrixX3i& F) {
  std::unordered_map<std::array<std::uint64_t, 3>, int, Bits3Hash> exact;
  std::vector<int> unique_of_corner(corners.size());
  std::vector<Eigen::Vector3d> unique;
  for (std::size_t c = 0; c < corners.size(); ++c) {
    std::array<std::uint64_t, 3> key;
    for (int d = 0; d < 3; ++d) key[d] = std::bit_cast<std::uint64_t>(corners[c][d] + 0.0);
    const auto [it, inserted] = exact.try_emplace(key, static_cast<int>(unique.size()));
    if (inserted) unique.push_back(corners[c]);
    unique_of_corner[c] = it->second;
  }

  std::vector<int> kept_of_unique(unique.size());
  std::vector<int> kept;  // indices into `unique`
  if (tolerance > 0.0) {
    Eigen::Vector3d low = unique.front();
    for (const auto& p : unique) low = low.cwiseMin(p);
    std::unordered_map<std::array<std::int64_t, 3>, std::vector<int>, Cell3Hash> grid;
    for (std::size_t u = 0; u < unique.size(); ++u) {
      std::array<std::int64_t, 3> cell;
      for (int d = 0; d < 3; ++d)
        cell[d] = static_cast<std::int64_t>(std::floor((unique[u][d] - low[d]) / tolerance));
      int match = -1;
      for (int dx = -1; dx <= 1 && match < 0; ++dx)
        for (int dy = -1; dy <= 1 && match < 0; ++dy)
          for (int dz = -1; dz <= 1 && match < 0; ++dz) {
            const auto it = grid.find({cell[0] + dx, cell[1] + dy, cell[2] + dz});
            if (it == grid.end()) continue;
            for (int k : it->second)
              if ((unique[kept[k]] - unique[u]).norm() <= tolerance) {
                match = k;
                break;
              }
          }
      if (match < 0) {
        match = static_cast<int>(kept.size());
        kept.push_back(static_cast<int>(u));
        grid[cell].push_back(match);
      }
      kept_of_unique[u] = match;
    }
  } else {
    kept.resize(unique.size());
    std::iota(kept.begin(), kept.end(), 0);
    std::iota(kept_of_unique.begin(), kept_of_unique.end(), 0);
  }

  V.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t k = 0; k < kept.size(); ++k) V.row(static_cast<Eigen::Index>(k)) = unique[kept[k]];
  F.resize(static_cast<Eigen::Index>(corners.size() / 3), 3);
  for (std::size_t c = 0; c < corners.size(); ++c)
    F(static_cast<Eigen::Index>(c / 3), static_cast<Eigen::Index>(c % 3)) =
        kept_of_unique[unique_of_corner[c]];
}


// The closed-surface checks of fem, with the file named in the message.
void validate(const std::string& path, const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  try {
    check_closed_surface(V, F);
  } catch (const GeometryError& e) {
    throw InputError(path + ": " + e.problem);
  }
}

// The checks every format shares once its triangles are read: something to mesh, within the
// supported coordinate range (io/formats/input_limits.hpp), and few enough triangles to index with int.
void check_corners(const std::string& path, const Soup& corners) {
  if (corners.empty()) fail(path, "surface file holds no triangles", "a closed triangle surface");
  if (corners.size() / 3 > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    fail(path, "surface has more than 2^31 triangles", "a smaller surface");
  for (std::size_t c = 0; c < corners.size(); ++c)
    for (int d = 0; d < 3; ++d)
      if (const auto problem = out_of_range(corners[c][d], limits::kCoordinate))
        fail(path,
             "triangle " + std::to_string(c / 3 + 1) + ": coordinate " + *problem + ", at vertex " +
                 format_point(corners[c]),
             "vertex coordinates of " + supported_range(limits::kCoordinate));
}

// Dispatch by content to the format parsers.
void parse_any_format(const std::string& path, const std::string& bytes, Soup& corners) {
  if (is_binary_stl(bytes)) return parse_binary_stl(path, bytes, corners);
  const std::string_view word = first_word(bytes);
  const bool text = bytes.find('\0') == std::string::npos;
  if (looks_like_ply(bytes)) return parse_ply(path, bytes, corners);
  if (word == "OFF") return parse_off(path, bytes, corners);
  if (text && looks_like_obj(bytes)) return parse_obj(path, bytes, corners);
  if (text && iequals(word, "solid")) return parse_ascii_stl(path, bytes, corners);
  if (bytes.size() >= 84) {
    const std::uint32_t n = little_u32(bytes, 80);
    fail(path,
         "truncated or corrupt binary STL: the header announces " + std::to_string(n) + " triangles, i.e. " +
             std::to_string(84 + 50ull * n) + " bytes, but the file has " + std::to_string(bytes.size()),
         kFormats);
  }
  fail(path, "unrecognised surface file format", kFormats);
}

// Welds and checks the triangles of a parsed file.
void finish_surface(const std::string& path, const Soup& corners, Eigen::MatrixX3d& V, Eigen::MatrixX3i& F) {
  check_corners(path, corners);
  Eigen::Vector3d low = corners.front(), high = corners.front();
  for (const auto& p : corners) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  weld(corners, 1e-9 * (high - low).norm(), V, F);
  validate(path, V, F);
  if (const auto pair = first_self_intersection(V, F))
    fail(path,
         "surface intersects itself: triangles " + std::to_string(pair->first + 1) + " and " +
             std::to_string(pair->second + 1) + " cross, near " + format_point(V.row(F(pair->first, 0)).transpose()),
         "a surface without self-intersections");
}

}  // namespace

void parse_surface(const std::string& path, const std::string& bytes, Eigen::MatrixX3d& V, Eigen::MatrixX3i& F) {
  Soup corners;
  parse_any_format(path, bytes, corners);
  finish_surface(path, corners, V, F);
}

void read_surface_file(const std::string& path, Eigen::MatrixX3d& V, Eigen::MatrixX3i& F) {
  // OFF is read in pieces of this size, so that it is refused at its first bad line without
  // reading the rest; the other formats are read whole (within the size limit).
  constexpr std::size_t kPiece = 64u << 10;
  InputFile file(path, "surface file", limits::kMaxSurfaceFileBytes, kFormats);
  std::string head;
  file.read_some(head, kPiece);
  if (head_is_off(head, file.size())) {
    ContentLines lines(std::move(head), [&file](std::string& text) { return file.read_some(text, kPiece) > 0; });
    Soup corners;
    parse_off(path, lines, file.size(), corners);
    return finish_surface(path, corners, V, F);
  }
  file.read_rest(head);
  parse_surface(path, head, V, F);
}

}  // namespace sloshfem
