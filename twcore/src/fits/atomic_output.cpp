#include "fits/atomic_output.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <string>
#include <system_error>

#include "twcore/error.hpp"

namespace twcore::detail {

namespace {

std::filesystem::path temporary_name(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  const auto ticks = std::chrono::steady_clock::now().time_since_epoch().count();
  // Built by appending: GCC 12 warns falsely (-Wrestrict) on "." + std::string&&.
  std::string leaf(1, '.');
  leaf += path.filename().string();
  leaf += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + "-" +
          std::to_string(ticks % 1000000);
  return path.parent_path() / leaf;
}

}  // namespace

void write_atomically(const std::vector<std::filesystem::path>& paths,
                      const std::function<void(const std::vector<std::filesystem::path>&)>& write) {
  std::error_code ec;
  std::vector<std::filesystem::path> temps;
  for (const auto& path : paths) {
    const std::string where = path.string();
    if (path.filename().empty()) throw InputError(where + ": output path names no file");
    const std::filesystem::path dir =
        path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
    if (!std::filesystem::is_directory(dir, ec)) {
      throw InputError(where + ": output directory " + dir.string() + " does not exist");
    }
    temps.push_back(temporary_name(path));
  }
  std::size_t renamed = 0;
  try {
    write(temps);
    for (; renamed < paths.size(); ++renamed) {
      std::filesystem::rename(temps[renamed], paths[renamed], ec);
      if (ec) {
        throw InputError(paths[renamed].string() + ": cannot rename the completed temporary " +
                         temps[renamed].filename().string() + " onto it: " + ec.message());
      }
    }
  } catch (...) {
    // The writer's handles are closed (they lived in its scope): nothing is left behind.
    for (std::size_t k = 0; k < paths.size(); ++k)
      std::filesystem::remove(k < renamed ? paths[k] : temps[k], ec);
    throw;
  }
}

}  // namespace twcore::detail
