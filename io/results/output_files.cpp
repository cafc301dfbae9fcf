#include "io/results/output_files.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "fem/errors.hpp"
#include "io/formats/input_limits.hpp"

namespace sloshfem {
namespace {

namespace fs = std::filesystem;

constexpr const char* kLockName = ".sloshfem.lock";
constexpr const char* kManifestName = ".sloshfem-manifest";
constexpr const char* kStagingPrefix = ".sloshfem-staging-";
constexpr const char* kExpected = " (expected a writable output directory for --out)";

[[noreturn]] void fail(const std::string& directory, const std::string& problem) {
  throw InputError((directory.empty() ? std::string("command line: --out") : directory) + ": " + problem + kExpected);
}

// A name written by a run: one path component, not hidden, so that removing it stays inside DIR.
bool is_plain_name(const std::string& name) {
  return !name.empty() && name.front() != '.' && name.find('/') == std::string::npos;
}

// Temporaries of the first OutputDirectory version: ".NAME.tmpPID" beside the final name.
bool is_old_temporary(const std::string& name) {
  const auto at = name.rfind(".tmp");
  return name.front() == '.' && at != std::string::npos && at + 4 < name.size() &&
         std::all_of(name.begin() + static_cast<std::ptrdiff_t>(at + 4), name.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// The previous run's manifest: names, one per line. Anything but a regular file of at most 1 MiB
// is no manifest.
std::vector<std::string> read_manifest(const fs::path& path) {
  std::vector<std::string> names;
  const OutputFileRead read = read_output_file(path.string(), 1u << 20);
  std::istringstream lines(read.text);
  for (std::string name; std::getline(lines, name);) names.push_back(name);
  return names;
}

void write_all(int fd, const std::string& content, const std::string& file) {
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw InputError(file + ": cannot write the output file (" + std::strerror(errno) + ")");
    done += static_cast<std::size_t>(n);
  }
}

}  // namespace

OutputFileRead read_output_file(const std::string& path, std::uintmax_t max_bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return {"", errno == ENOENT ? "missing" : errno == ELOOP ? "a symbolic link" : std::strerror(errno)};
  struct stat info {};
  OutputFileRead read;
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    read.problem = "not a regular file";
  } else if (std::uintmax_t(info.st_size) > max_bytes) {
    read.problem = "over the limit of " + std::to_string(max_bytes) + " bytes";
  } else {
    read.text.resize(std::size_t(info.st_size));
    std::size_t got = 0;
    while (got < read.text.size()) {
      const ssize_t n = ::read(fd, read.text.data() + got, read.text.size() - got);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      got += std::size_t(n);
    }
    read.text.resize(got);
  }
  ::close(fd);
  return read;
}

OutputDirectory::OutputDirectory(std::string directory) : directory_(std::move(directory)) {
  if (directory_.empty()) fail("", "the directory name is empty");
  // error_code forms throughout: a name the file system refuses (ENAMETOOLONG, ELOOP) is bad input.
  std::error_code error, status_error;
  fs::create_directories(directory_, error);
  if (!fs::is_directory(directory_, status_error)) {
    if (fs::exists(directory_, status_error)) fail(escape_for_message(directory_), "exists and is not a directory");
    fail(escape_for_message(directory_.substr(0, 200)), "cannot create the output directory (" +
                                                              (error ? error : status_error).message() + ")");
  }
  if (::access(directory_.c_str(), W_OK | X_OK) != 0) fail(directory_, "the directory is not writable");
  const std::string lock = (fs::path(directory_) / kLockName).string();
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) fail(directory_, std::string("cannot open the lock file ") + kLockName + " (" + std::strerror(errno) + ")");
  struct stat lock_info {};
  if (::fstat(lock_fd_, &lock_info) != 0 || !S_ISREG(lock_info.st_mode)) {
    ::close(lock_fd_);
    lock_fd_ = -1;
    fail(directory_, std::string("the lock file ") + kLockName + " is not a regular file (remove it)");
  }
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(lock_fd_);
    lock_fd_ = -1;
    fail(directory_, "another sloshfem run is writing into this directory (one run per output directory at a time)");
  }
  // Holding the lock, anything staged here belongs to a run that was killed.
  for (const auto& entry : fs::directory_iterator(directory_, error)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(kStagingPrefix, 0) == 0 || is_old_temporary(name)) fs::remove_all(entry.path(), error);
  }
  std::string pattern = (fs::path(directory_) / (std::string(kStagingPrefix) + "XXXXXX")).string();
  if (::mkdtemp(pattern.data()) == nullptr)
    fail(directory_, std::string("cannot create a staging directory (") + std::strerror(errno) + ")");
  staging_ = pattern;
}

OutputDirectory::~OutputDirectory() {
  std::error_code ignored;
  if (!committed_ && !staging_.empty()) fs::remove_all(staging_, ignored);
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

void OutputDirectory::write(const std::string& name, const std::string& content) {
  const std::string final_name = (fs::path(directory_) / name).string();
  const std::string staged = (fs::path(staging_) / name).string();
  // O_EXCL | O_NOFOLLOW: a file or link planted under this name is never opened, let alone followed.
  const int fd = ::open(staged.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError(final_name + ": cannot create the output file (" + std::strerror(errno) + ")");
  try {
    write_all(fd, content, final_name);
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (::close(fd) != 0) throw InputError(final_name + ": cannot write the output file (" + std::strerror(errno) + ")");
  names_.push_back(name);
}

void OutputDirectory::commit() {
  const fs::path dir(directory_);
  std::error_code error;
  fs::remove(dir / "results.json", error);
  for (const std::string& name : read_manifest(dir / kManifestName))
    if (is_plain_name(name) && std::find(names_.begin(), names_.end(), name) == names_.end())
      fs::remove(dir / name, error);
  std::ostringstream manifest;
  for (const auto& name : names_) manifest << name << "\n";
  write(kManifestName, manifest.str());
  std::stable_partition(names_.begin(), names_.end(), [](const std::string& name) { return name != "results.json"; });
  for (const auto& name : names_) {
    fs::rename(fs::path(staging_) / name, dir / name, error);
    if (error) throw InputError((dir / name).string() + ": cannot move the output file into place (" + error.message() + ")");
  }
  fs::remove(staging_, error);
  committed_ = true;
}

}  // namespace sloshfem
