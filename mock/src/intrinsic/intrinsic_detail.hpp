#pragma once
// Internals shared by the intrinsic analysis' source files.
#include <cmath>
#include <cstddef>
#include <span>

#include "snapshot/snapshot_detail.hpp"  // cat()
#include "twcore/error.hpp"

namespace mock::detail {

// ConfigError unless edges has >= 2 finite values >= 0, strictly increasing.
inline void check_edges(std::span<const double> edges, const char* where) {
  twcore::require<twcore::ConfigError>(edges.size() >= 2, cat(where, ": need at least two annulus edges"));
  for (std::size_t k = 0; k < edges.size(); ++k)
    twcore::require<twcore::ConfigError>(
        std::isfinite(edges[k]) && edges[k] >= 0.0 && (k == 0 || edges[k] > edges[k - 1]),
        cat(where, ": edges[", k, "] = ", edges[k], ": edges must be finite, >= 0 and increasing"));
}

// Annulus index of cylindrical radius r for edges (npos outside).
inline std::size_t annulus_of(std::span<const double> edges, double r) {
  if (r < edges.front() || r >= edges.back()) return static_cast<std::size_t>(-1);
  std::size_t lo = 0, hi = edges.size() - 1;  // edges[lo] <= r < edges[hi]
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (r < edges[mid] ? hi : lo) = mid;
  }
  return lo;
}

}  // namespace mock::detail
