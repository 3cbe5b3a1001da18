#pragma once
// Small helpers shared by the tests: scratch directories and paths.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace twmock_test {

// A fresh, empty directory under the build tree, removed when the object dies.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& leaf) const { return path_ / leaf; }

 private:
  std::filesystem::path path_;
};

// Path of a file in the source tree (e.g. "configs/quickstart.yaml").
std::filesystem::path source_path(const std::string& relative);
// The whole content of a file (binary), or "" if it cannot be read.
std::string slurp(const std::filesystem::path& path);

// Rows of a CSV file keyed by column name (quoted cells may hold commas,
// not line breaks).
std::vector<std::map<std::string, std::string>> read_csv(const std::filesystem::path& path);

// Path of the built twmock executable.
std::filesystem::path twmock_executable();

}  // namespace twmock_test
