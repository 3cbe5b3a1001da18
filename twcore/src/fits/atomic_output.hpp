#pragma once
// Outputs written whole or not at all (DESIGN.md, "Errors and bad input"):
// each file goes to a temporary name in its own directory and is renamed
// onto its final name only when every file of the set is complete.
#include <filesystem>
#include <functional>
#include <vector>

namespace twcore::detail {

// Writes the files `paths` with write(temporaries), the temporaries in the
// same order; renames them all when it returns, removes them all if it (or a
// rename) throws. Checks first that each directory exists and each name is a file.
void write_atomically(const std::vector<std::filesystem::path>& paths,
                      const std::function<void(const std::vector<std::filesystem::path>&)>& write);

}  // namespace twcore::detail
