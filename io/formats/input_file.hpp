// An input file read in pieces, for readers that can refuse a file before its end: opened with the
// checks of read_input_file (io/formats/input_limits.hpp), so that devices, FIFOs, directories and files
// over the size limit are refused before a byte is read.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace sloshfem {

class InputFile {
 public:
  // Opens `path`; `what` names it in messages ("surface file"). Throws InputError
  // "<path>: <problem> (expected <expected>)".
  InputFile(const std::string& path, std::string_view what, std::uintmax_t max_bytes, std::string_view expected);
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  std::uintmax_t size() const { return size_; }  // when opened; reading stops there if the file grows

  // Appends up to `count` further bytes to `out`; returns how many (0 at the end of the file).
  std::size_t read_some(std::string& out, std::size_t count);
  // Appends the rest of the file to `out`.
  void read_rest(std::string& out);

 private:
  std::string path_, what_, expected_;
  int fd_ = -1;
  std::uintmax_t size_ = 0, done_ = 0;
  std::uint64_t digest_ = 14695981039346656037ull;  // FNV-1a of the bytes read so far
  bool recorded_ = false;
};

}  // namespace sloshfem
