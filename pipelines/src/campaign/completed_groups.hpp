#pragma once
// The groups a run has completed, held until its outputs are written. Each
// is kept as its journal entry's text (serialize_group), laid end to end in
// large blocks: as cells (a string and a row vector each) the rows of a long
// campaign are several copies' worth of small allocations scattered between
// the per-view buffers, and the heap grows with the number of views
// (docs/PERFORMANCE.md, "Peak memory of the 703-view grid").
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "journal.hpp"

namespace pipelines::detail {

class CompletedGroups {
 public:
  explicit CompletedGroups(std::size_t n_groups = 0) : entries_(n_groups) {}

  std::size_t size() const { return entries_.size(); }
  bool has(std::size_t group) const { return entries_.at(group).data() != nullptr; }
  // Keeps `entry` (serialize_group's text of group `group`); the first one
  // given for a group is kept.
  void add(std::size_t group, std::string_view entry);
  // The group's rows, parsed back from its text.
  GroupRows rows(std::size_t group) const;

 private:
  struct Block {
    std::unique_ptr<char[]> data;
    std::size_t size = 0, used = 0;
  };
  std::vector<Block> blocks_;
  std::vector<std::string_view> entries_;  // into blocks_; empty: not completed
};

}  // namespace pipelines::detail
