#include "test_support.hpp"

#include <unistd.h>

#include <fstream>
#include <sstream>

namespace twmock_test {

ScratchDir::ScratchDir(const std::string& name)
    : path_(std::filesystem::path(TWMOCK_BINARY_DIR) / "test-scratch" /
            (name + "-" + std::to_string(::getpid()))) {
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::filesystem::path source_path(const std::string& relative) {
  return std::filesystem::path(TWMOCK_SOURCE_DIR) / relative;
}

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::map<std::string, std::string>> read_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  auto split = [](const std::string& s) {
    std::vector<std::string> f;
    std::string cur;
    bool quoted = false;
    for (const char c : s) {
      if (c == '"') {
        quoted = !quoted;
      } else if (c == ',' && !quoted) {
        f.push_back(cur);
        cur.clear();
      } else {
        cur += c;
      }
    }
    f.push_back(cur);
    return f;
  };
  std::vector<std::string> head;
  std::vector<std::map<std::string, std::string>> rows;
  if (std::getline(in, line)) head = split(line);
  while (std::getline(in, line)) {
    const auto f = split(line);
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < head.size() && k < f.size(); ++k) row[head[k]] = f[k];
    rows.push_back(row);
  }
  return rows;
}

std::filesystem::path twmock_executable() {
  return std::filesystem::path(TWMOCK_BINARY_DIR) / "pipelines" / "twmock";
}

}  // namespace twmock_test
