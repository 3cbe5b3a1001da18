#include "completed_groups.hpp"

#include <algorithm>
#include <cstring>

#include "twcore/error.hpp"

namespace pipelines::detail {

void CompletedGroups::add(std::size_t group, std::string_view entry) {
  twcore::require(!entry.empty(), "internal: an empty journal entry");
  if (has(group)) return;
  if (blocks_.empty() || blocks_.back().size - blocks_.back().used < entry.size()) {
    // Blocks of 4 MB (a few hundred views' rows), or one entry if larger.
    const std::size_t size = std::max<std::size_t>(std::size_t{4} << 20, entry.size());
    blocks_.push_back({std::make_unique<char[]>(size), size, 0});
  }
  Block& b = blocks_.back();
  char* at = b.data.get() + b.used;
  std::memcpy(at, entry.data(), entry.size());
  b.used += entry.size();
  entries_.at(group) = std::string_view(at, entry.size());
}

GroupRows CompletedGroups::rows(std::size_t group) const {
  GroupRows rows;
  twcore::require(has(group), "internal: writing outputs before every group is done");
  twcore::require(deserialize_group(std::string(entries_[group]), rows) && rows.group == group,
                  "internal: a completed group's rows do not read back");
  return rows;
}

}  // namespace pipelines::detail
