// The particle order of twmock's sources (particle_order.hpp).
#include "mock/particle_order.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace mock {

void sort_for_locality(ParticleSet& p) {
  const std::size_t n = p.size();
  if (n < 2) return;
  float extent = 0.0f;
  for (std::size_t i = 0; i < n; ++i) extent = std::max({extent, std::fabs(p.x[i]), std::fabs(p.y[i])});
  if (!(extent > 0.0f)) return;
  auto spread = [](std::uint32_t v) {  // 16 bits -> every other bit of 32
    std::uint32_t x = v & 0xffffu;
    x = (x | (x << 8)) & 0x00ff00ffu;
    x = (x | (x << 4)) & 0x0f0f0f0fu;
    x = (x | (x << 2)) & 0x33333333u;
    x = (x | (x << 1)) & 0x55555555u;
    return x;
  };
  std::vector<std::pair<std::uint32_t, std::uint32_t>> keys(n);
  const double scale = 65535.0 / (2.0 * extent);
  for (std::size_t i = 0; i < n; ++i) {
    const auto ix = static_cast<std::uint32_t>((p.x[i] + extent) * scale);
    const auto iy = static_cast<std::uint32_t>((p.y[i] + extent) * scale);
    keys[i] = {spread(ix) | (spread(iy) << 1), static_cast<std::uint32_t>(i)};
  }
  std::sort(keys.begin(), keys.end());
  auto permute = [&](auto& v) {
    auto copy = v;
    for (std::size_t i = 0; i < n; ++i) v[i] = copy[keys[i].second];
  };
  for (auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.mass}) permute(*v);
  permute(p.type);
}

}  // namespace mock
