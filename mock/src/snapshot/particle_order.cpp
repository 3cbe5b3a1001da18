// The particle order of twmock's sources (particle_order.hpp).
#include "mock/particle_order.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "twcore/error.hpp"

namespace mock {

namespace {

std::uint32_t spread(std::uint32_t v) {  // 16 bits -> every other bit of 32
  std::uint32_t x = v & 0xffffu;
  x = (x | (x << 8)) & 0x00ff00ffu;
  x = (x | (x << 4)) & 0x0f0f0f0fu;
  x = (x | (x << 2)) & 0x33333333u;
  x = (x | (x << 1)) & 0x55555555u;
  return x;
}

// p[j] = old p[order[j]] for every array of p, through one buffer of n
// floats reused for each array: the reads of an array are independent, so
// they overlap (fast), for 4 more bytes per particle than permute_in_place.
void permute_through_buffer(ParticleSet& p, const std::vector<std::uint32_t>& order) {
  std::vector<float> buffer(order.size());
  p.for_each_float_column([&](std::vector<float>& v) {
    for (std::size_t j = 0; j < order.size(); ++j) buffer[j] = v[order[j]];
    v.swap(buffer);
  });
  std::vector<std::uint8_t> type(order.size());
  for (std::size_t j = 0; j < order.size(); ++j) type[j] = p.type[order[j]];
  p.type.swap(type);
}

// The same in place: each cycle of the permutation is followed once
// (order[j] = j marks a done place), so nothing is copied, but each step
// waits for the read before (~3x slower at 1e6 particles).
void permute_in_place(ParticleSet& p, std::vector<std::uint32_t>& order) {
  struct One {
    float x, y, z, vx, vy, vz, m, age, metallicity;
    std::uint8_t t;
  };
  const bool ages = p.has_ages(), metals = p.has_metallicities();
  const auto get = [&](std::size_t i) {
    return One{p.x[i],
               p.y[i],
               p.z[i],
               p.vx[i],
               p.vy[i],
               p.vz[i],
               p.mass[i],
               ages ? p.age[i] : 0.0f,
               metals ? p.metallicity[i] : 0.0f,
               p.type[i]};
  };
  const auto put = [&](std::size_t i, const One& o) {
    p.x[i] = o.x;
    p.y[i] = o.y;
    p.z[i] = o.z;
    p.vx[i] = o.vx;
    p.vy[i] = o.vy;
    p.vz[i] = o.vz;
    p.mass[i] = o.m;
    if (ages) p.age[i] = o.age;
    if (metals) p.metallicity[i] = o.metallicity;
    p.type[i] = o.t;
  };
  for (std::size_t j = 0; j < order.size(); ++j) {
    if (order[j] == j) continue;
    const One first = get(j);
    std::size_t k = j;
    for (;;) {
      const std::size_t from = order[k];
      order[k] = static_cast<std::uint32_t>(k);
      if (from == j) {
        put(k, first);
        break;
      }
      put(k, get(from));
      k = from;
    }
  }
}

}  // namespace

void sort_for_locality(ParticleSet& p) { sort_for_locality(p, std::size_t{1} << 24); }

void sort_for_locality(ParticleSet& p, std::size_t buffered_up_to) {
  const std::size_t n = p.size();
  if (n < 2) return;
  twcore::require<twcore::InputError>(n <= std::numeric_limits<std::uint32_t>::max(),
                                      "sort_for_locality: more than 2^32 - 1 particles");
  float extent = 0.0f;
  for (std::size_t i = 0; i < n; ++i) extent = std::max({extent, std::fabs(p.x[i]), std::fabs(p.y[i])});
  if (!(extent > 0.0f)) return;
  const double scale = 65535.0 / (2.0 * extent);
  const auto key = [&](std::size_t i) {  // recomputed where needed: no array of n keys
    const auto ix = static_cast<std::uint32_t>((p.x[i] + extent) * scale);
    const auto iy = static_cast<std::uint32_t>((p.y[i] + extent) * scale);
    return spread(ix) | (spread(iy) << 1);
  };
  // By key, ties by index: a counting sort on the key's top 16 bits (stable,
  // so each bucket is in index order), then each bucket sorted by the whole
  // key. Two passes and small sorts instead of one sort of n pairs, and 6
  // bytes per particle (the order and the keys' low bits; then 4, or 8 with
  // the buffer below) instead of 12 (keys, order and a copy of one array):
  // at 1e8 particles, 0.6 GB less.
  constexpr int low_bits = 16;
  static_assert(low_bits == 16, "low keeps the low 16 bits");
  std::vector<std::size_t> start((std::size_t{1} << (32 - low_bits)) + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++start[(key(i) >> low_bits) + 1];
  for (std::size_t b = 1; b < start.size(); ++b) start[b] += start[b - 1];
  std::vector<std::uint32_t> order(n);
  std::vector<std::uint16_t> low(n);  // order[j]'s low key bits, read in sequence below
  {
    std::vector<std::size_t> next(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t k = key(i);
      const std::size_t j = next[k >> low_bits]++;
      order[j] = static_cast<std::uint32_t>(i);
      low[j] = static_cast<std::uint16_t>(k);
    }
  }
  std::vector<std::uint64_t> bucket;  // (low key bits, index): sorted, the order within the bucket
  for (std::size_t b = 0; b + 1 < start.size(); ++b) {
    if (start[b + 1] - start[b] < 2) continue;
    bucket.clear();
    for (std::size_t j = start[b]; j < start[b + 1]; ++j)
      bucket.push_back(std::uint64_t{low[j]} << 32 | order[j]);
    std::sort(bucket.begin(), bucket.end());
    for (std::size_t j = start[b]; j < start[b + 1]; ++j)
      order[j] = static_cast<std::uint32_t>(bucket[j - start[b]]);
  }
  std::vector<std::uint16_t>().swap(low);
  // Up to 2^24 particles by default (a 64 MB buffer) the faster way;
  // beyond, where memory counts, the one that needs none.
  if (n <= buffered_up_to)
    permute_through_buffer(p, order);
  else
    permute_in_place(p, order);
}

}  // namespace mock
