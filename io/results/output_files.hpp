// Output directory whose files appear all at once and belong to one run (docs/hardening.md):
// files are written into a private staging directory (mkdtemp, created exclusively, never through
// a link) and renamed into place only by commit(); a lock file keeps a second run out meanwhile.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace sloshfem {

// What reading one file of an output directory found: its text, or why it was not read.
struct OutputFileRead {
  std::string text;
  std::string problem;  // empty when read; else "missing", "a symbolic link", "not a regular file", ...
};

// Reads `path` when it is a regular file of at most `max_bytes`. Links, FIFOs and devices are never
// opened through (O_NOFOLLOW | O_NONBLOCK, then fstat), and a file over the limit is not read.
OutputFileRead read_output_file(const std::string& path, std::uintmax_t max_bytes);

class OutputDirectory {
 public:
  // Creates `directory` if needed and checks it before any computation: a non-empty path, a
  // directory, writable, not locked by another sloshfem run (flock on DIR/.sloshfem.lock).
  // Staging directories left by killed runs are removed. Throws InputError naming the directory.
  explicit OutputDirectory(std::string directory);
  ~OutputDirectory();  // an uncommitted run removes its staging directory: DIR is left as it was
  OutputDirectory(const OutputDirectory&) = delete;
  OutputDirectory& operator=(const OutputDirectory&) = delete;

  // Writes `content` to the staging directory under `name` (a plain file name).
  void write(const std::string& name, const std::string& content);
  // Replaces the previous run's files by this run's: the old results.json goes first, then the
  // old files this run does not write (listed in DIR/.sloshfem-manifest), then the new files are
  // renamed in, results.json last, so that its presence marks one complete run.
  void commit();
  const std::string& directory() const { return directory_; }

 private:
  std::string directory_;
  std::string staging_;
  std::vector<std::string> names_;
  int lock_fd_ = -1;
  bool committed_ = false;
};

}  // namespace sloshfem
