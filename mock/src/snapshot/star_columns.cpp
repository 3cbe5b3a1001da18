// Ages and metallicities of star particles, checked and converted on the
// way in (snapshot_detail.hpp, AgeConversion).
#include <algorithm>
#include <cmath>

#include "snapshot/snapshot_detail.hpp"
#include "twcore/error.hpp"

namespace mock::detail {

namespace {
// A formation time may exceed the snapshot's by float rounding (a star
// formed in the last step, stored as float32): up to this, relative.
constexpr double rounding = 1.0e-5;
}  // namespace

void store_ages(ParticleSet& chunk, const AgeConversion& c, const double* tform, std::size_t n,
                const std::string& file, const std::string& what, std::uint64_t first_index,
                const unsigned char* keep) {
  chunk.age.resize(n);
  const double t_now = c.clock ? c.clock->time_gyr(c.now) : 0.0;
  const double limit = c.now + rounding * std::max(std::fabs(c.now), c.clock ? 0.0 : 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (keep && !keep[i]) {
      chunk.age[i] = 0.0f;
      continue;
    }
    const double v = tform[i];
    const auto fail = [&](const char* expected) {
      return twcore::InputError(
          cat(file, ": ", what, ": value ", v, " at index ", first_index + i, ": expected ", expected));
    };
    if (!std::isfinite(v)) throw fail("a finite formation time");
    if (v > limit)
      throw fail(c.clock ? cat("a formation scale factor <= the snapshot's a = ", c.now).c_str()
                         : cat("a formation time <= the snapshot's time ", c.now).c_str());
    double age = 0.0;
    if (c.clock) {
      if (!(v > 0.0)) throw fail("a formation scale factor > 0");
      age = t_now - c.clock->time_gyr(std::min(v, c.now));
    } else {
      age = (c.now - v) * c.unit_gyr;
    }
    chunk.age[i] = static_cast<float>(std::max(age, 0.0));
  }
}

void store_metallicities(ParticleSet& chunk, const double* z, std::size_t n, std::size_t stride,
                         const std::string& file, const std::string& what, std::uint64_t first_index,
                         const unsigned char* keep) {
  chunk.metallicity.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double v = z[i * stride];
    if (keep && !keep[i]) {
      chunk.metallicity[i] = 0.0f;
      continue;
    }
    if (!(std::isfinite(v) && v >= 0.0 && v <= 1.0))
      throw twcore::InputError(cat(file, ": ", what, ": value ", v, " at index ", first_index + i,
                                   ": expected a metal mass fraction in [0, 1]"));
    chunk.metallicity[i] = static_cast<float>(v);
  }
}

}  // namespace mock::detail
