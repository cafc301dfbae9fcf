#include "io/output_files.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "fem/errors.hpp"

namespace sloshfem {

OutputDirectory::OutputDirectory(std::string directory) : directory_(std::move(directory)) {}

OutputDirectory::~OutputDirectory() {
  if (committed_) return;
  std::error_code ignored;
  for (const auto& [temporary, final_name] : pending_) std::filesystem::remove(temporary, ignored);
}

void OutputDirectory::write(const std::string& name, const std::string& content) {
  std::error_code error;
  std::filesystem::create_directories(directory_, error);
  if (error) throw InputError(directory_ + ": cannot create the output directory (" + error.message() + ")");
  const std::string final_name = (std::filesystem::path(directory_) / name).string();
  const std::string temporary =
      (std::filesystem::path(directory_) / ("." + name + ".tmp" + std::to_string(::getpid()))).string();
  std::ofstream out(temporary, std::ios::binary);
  out << content;
  out.close();
  if (!out) throw InputError(final_name + ": cannot write the output file");
  pending_.emplace_back(temporary, final_name);
}

void OutputDirectory::commit() {
  std::stable_partition(pending_.begin(), pending_.end(), [](const auto& entry) {
    return std::filesystem::path(entry.second).filename() != "results.json";
  });
  for (const auto& [temporary, final_name] : pending_) std::filesystem::rename(temporary, final_name);
  committed_ = true;
}

}  // namespace sloshfem
