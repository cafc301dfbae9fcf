// Output directory whose files appear all at once: each file is written under a temporary
// name and renamed into place only by commit(), so a failed or killed run leaves no results.
#pragma once
#include <string>
#include <vector>

namespace sloshfem {

class OutputDirectory {
 public:
  explicit OutputDirectory(std::string directory);
  ~OutputDirectory();  // removes the temporaries of an uncommitted run
  OutputDirectory(const OutputDirectory&) = delete;
  OutputDirectory& operator=(const OutputDirectory&) = delete;

  // Writes `content` to a hidden temporary beside DIR/name.
  void write(const std::string& name, const std::string& content);
  // Renames every temporary into place; results.json last, so its presence marks a complete run.
  void commit();
  const std::string& directory() const { return directory_; }

 private:
  std::string directory_;
  std::vector<std::pair<std::string, std::string>> pending_;  // (temporary, final)
  bool committed_ = false;
};

}  // namespace sloshfem
