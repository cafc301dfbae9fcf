#include "io/formats/input_limits.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <mutex>
#include <utility>

#include "fem/errors.hpp"
#include "io/formats/input_file.hpp"

namespace sloshfem {

std::optional<std::string> out_of_range(double x, const Quantity& q) {
  const double magnitude = std::abs(x);
  if (magnitude == 0.0 && q.low == 0.0) return std::nullopt;
  if (magnitude >= q.low && magnitude <= q.high) return std::nullopt;
  return format_number(x) + " is out of the supported range";
}

std::string supported_range(const Quantity& q) {
  std::string text = "a magnitude in [" + format_number(q.low) + ", " + format_number(q.high) + "]";
  if (!q.unit.empty()) text += " " + std::string(q.unit);
  return text;
}

bool parse_yaml_float(std::string_view s, double& x) {
  std::string_view body = s;
  const bool negative = !body.empty() && body.front() == '-';
  if (!body.empty() && (body.front() == '-' || body.front() == '+')) body.remove_prefix(1);
  if (body == ".inf" || body == ".Inf" || body == ".INF") {
    x = (negative ? -1.0 : 1.0) * std::numeric_limits<double>::infinity();
    return true;
  }
  if (s == ".nan" || s == ".NaN" || s == ".NAN") {
    x = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  // The grammar first, so that from_chars' own extensions (inf, nan, hex after "0x") never apply.
  std::size_t i = 0, digits = 0;
  const auto is_digit = [&](std::size_t k) { return k < body.size() && std::isdigit(static_cast<unsigned char>(body[k])); };
  while (is_digit(i)) ++i, ++digits;
  if (i < body.size() && body[i] == '.') {
    ++i;
    while (is_digit(i)) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < body.size() && (body[i] == 'e' || body[i] == 'E')) {
    ++i;
    if (i < body.size() && (body[i] == '+' || body[i] == '-')) ++i;
    if (!is_digit(i)) return false;
    while (is_digit(i)) ++i;
  }
  if (i != body.size()) return false;
  // from_chars takes no leading '+'; overflow gives result_out_of_range, reported as infinite.
  const auto [end, ec] = std::from_chars(body.data(), body.data() + body.size(), x);
  if (ec == std::errc::result_out_of_range) {
    x = std::numeric_limits<double>::infinity();
  } else if (ec != std::errc() || end != body.data() + body.size()) {
    return false;
  }
  if (negative) x = -x;
  return true;
}

std::string escape_for_message(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '\n' || c == '\r' || c == '\t') {
      out += ' ';
    } else if (byte < 0x20 || byte == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", byte);
      out += hex;
    } else {
      out += c;
    }
  }
  return out;
}

namespace {

std::mutex digests_lock;
std::vector<std::pair<std::string, std::string>> digests;  // path, digest

void record_digest(const std::string& path, std::uint64_t digest) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(digest));
  const std::lock_guard<std::mutex> lock(digests_lock);
  for (auto& [known, value] : digests)
    if (known == path) {
      value = hex;
      return;
    }
  digests.emplace_back(path, hex);
}

}  // namespace

std::vector<std::string> input_file_digests() {
  const std::lock_guard<std::mutex> lock(digests_lock);
  std::vector<std::string> out;
  for (const auto& [path, digest] : digests) out.push_back(digest);
  return out;
}

InputFile::InputFile(const std::string& path, std::string_view what, std::uintmax_t max_bytes,
                     std::string_view expected)
    : path_(path), what_(what), expected_(expected) {
  const auto fail = [&](const std::string& problem) {
    if (fd_ >= 0) ::close(fd_);
    throw InputError(path + ": " + problem + " (expected " + std::string(expected) + ")");
  };
  // O_NONBLOCK: opening a FIFO must not wait for a writer; the type check below refuses it.
  fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    const int error = errno;
    if (error == ENOENT) fail("cannot read " + what_ + ": no such file");
    if (error == EACCES) fail("cannot open " + what_ + ": permission denied");
    fail("cannot open " + what_ + ": " + std::strerror(error));
  }
  struct stat info {};
  if (::fstat(fd_, &info) != 0) fail("cannot read " + what_ + ": " + std::strerror(errno));
  if (S_ISDIR(info.st_mode)) fail("cannot read " + what_ + ": it is a directory");
  if (!S_ISREG(info.st_mode)) fail("cannot read " + what_ + ": not a regular file (a device, FIFO or socket)");
  size_ = static_cast<std::uintmax_t>(info.st_size);
  if (size_ > max_bytes)
    fail(what_ + " is " + std::to_string(size_) + " bytes, over the limit of " + std::to_string(max_bytes) + " bytes");
}

InputFile::~InputFile() { ::close(fd_); }

std::size_t InputFile::read_some(std::string& out, std::size_t count) {
  const auto wanted = static_cast<std::size_t>(std::min<std::uintmax_t>(count, size_ - done_));
  const std::size_t old = out.size();
  out.resize(old + wanted);
  std::size_t got = 0;
  while (got < wanted) {
    const ssize_t n = ::read(fd_, out.data() + old + got, wanted - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0)
      throw InputError(path_ + ": read error on " + what_ + ": " + std::strerror(errno) + " (expected " + expected_ +
                       ")");
    if (n == 0) {
      size_ = done_ + got;  // the file shrank while being read
      break;
    }
    got += static_cast<std::size_t>(n);
  }
  out.resize(old + got);
  done_ += got;
  for (std::size_t i = old; i < old + got; ++i) {
    digest_ ^= static_cast<unsigned char>(out[i]);
    digest_ *= 1099511628211ull;
  }
  if (done_ == size_ && !recorded_) {
    record_digest(path_, digest_);
    recorded_ = true;
  }
  return got;
}

void InputFile::read_rest(std::string& out) {
  out.reserve(out.size() + static_cast<std::size_t>(size_ - done_));
  while (read_some(out, static_cast<std::size_t>(size_ - done_)) > 0) {
  }
}

std::string read_input_file(const std::string& path, std::string_view what, std::uintmax_t max_bytes,
                            std::string_view expected) {
  InputFile file(path, what, max_bytes, expected);
  std::string bytes;
  file.read_rest(bytes);
  return bytes;
}

}  // namespace sloshfem
