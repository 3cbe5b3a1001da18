// Centre and systemic velocity of a particle set.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "mock/snapshot_tools.hpp"
#include "snapshot/snapshot_detail.hpp"
#include "twcore/error.hpp"

namespace mock {

using detail::cat;

void ShrinkingSphereOptions::validate() const {
  twcore::require<twcore::ConfigError>(
      std::isfinite(initial_radius_kpc) && initial_radius_kpc >= 0.0,
      cat("centre.initial_radius_kpc = ", initial_radius_kpc, ": must be >= 0"));
  twcore::require<twcore::ConfigError>(shrink_factor > 0.0 && shrink_factor < 1.0,
                                       cat("centre.shrink_factor = ", shrink_factor, ": must be in (0, 1)"));
  twcore::require<twcore::ConfigError>(min_particles >= 1, "centre.min_particles = 0: must be >= 1");
  twcore::require<twcore::ConfigError>(min_fraction >= 0.0 && min_fraction < 1.0,
                                       cat("centre.min_fraction = ", min_fraction, ": must be in [0, 1)"));
}

namespace {

double distance2(const ParticleSet& p, std::size_t i, const Vec3& c) {
  const double dx = p.x[i] - c.x, dy = p.y[i] - c.y, dz = p.z[i] - c.z;
  return dx * dx + dy * dy + dz * dz;
}

double distance2_points(const Vec3& a, const Vec3& b) {
  const double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
  return dx * dx + dy * dy + dz * dz;
}

}  // namespace

Vec3 find_centre(const ParticleSet& particles, const ShrinkingSphereOptions& options) {
  options.validate();
  const std::size_t n = particles.size();
  twcore::require<twcore::InputError>(n > 0, "find_centre: no particles");
  Vec3 c;
  {
    double m = 0.0, sx = 0.0, sy = 0.0, sz = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double mi = particles.mass[i];
      m += mi;
      sx += mi * particles.x[i];
      sy += mi * particles.y[i];
      sz += mi * particles.z[i];
    }
    twcore::require<twcore::InputError>(m > 0.0,
                                        cat("find_centre: the ", n, " particles have zero total mass"));
    c = {sx / m, sy / m, sz / m};
  }
  double r = options.initial_radius_kpc;
  if (r <= 0.0) {
    double r2max = 0.0;
    for (std::size_t i = 0; i < n; ++i) r2max = std::max(r2max, distance2(particles, i, c));
    r = std::sqrt(r2max);
  }
  // Each step takes the centre of mass of ALL particles inside the current
  // sphere (not only of those inside the previous one, which lets the centre
  // drift as particles leave for good). To keep a step cheap, the particles
  // are looked up in a candidate list: those within radius rc of an anchor
  // point, valid while the sphere lies inside that ball. The candidates are
  // a packed copy of their positions and masses, in index order (so the sums
  // are those over the particles in index order), read sequentially.
  struct Packed {
    std::vector<float> x, y, z, m;
  };
  Packed everyone{particles.x, particles.y, particles.z, particles.mass};
  Packed cand = everyone;
  Vec3 anchor = c;
  double rc = std::numeric_limits<double>::infinity();
  constexpr double ball = 1.5;  // candidate-ball radius in sphere radii
  struct Inside {
    std::size_t n = 0;
    double m = 0.0, sx = 0.0, sy = 0.0, sz = 0.0;
    // The centre of mass; false when the mass is 0.
    bool centre(Vec3& out) const {
      if (!(m > 0.0)) return false;
      out = {sx / m, sy / m, sz / m};
      return true;
    }
  };
  const auto gather = [&](const Vec3& centre, double radius) {
    const double d = std::sqrt(distance2_points(centre, anchor));
    const auto d2 = [&](std::size_t k) {
      const double dx = cand.x[k] - centre.x, dy = cand.y[k] - centre.y, dz = cand.z[k] - centre.z;
      return dx * dx + dy * dy + dz * dz;
    };
    if (d + radius > rc) {  // the sphere leaves the candidate ball: start again from every particle
      cand = everyone;
      rc = std::numeric_limits<double>::infinity();
    } else if (d + ball * radius <= rc && 1.3 * ball * radius < rc) {
      // Shrink the ball to `ball` radii about the centre once the sphere has
      // shrunk by 1.3 (every ~10 steps): it then holds at most ~(1.3 ball)^3
      // times the sphere's particles, and a refilter is rare.
      const double r2 = ball * ball * radius * radius;
      std::size_t kept = 0;
      for (std::size_t k = 0; k < cand.x.size(); ++k) {
        if (d2(k) > r2) continue;
        cand.x[kept] = cand.x[k];
        cand.y[kept] = cand.y[k];
        cand.z[kept] = cand.z[k];
        cand.m[kept] = cand.m[k];
        ++kept;
      }
      for (auto* v : {&cand.x, &cand.y, &cand.z, &cand.m}) v->resize(kept);
      anchor = centre;
      rc = ball * radius;
    }
    Inside in;
    const double r2 = radius * radius;
    for (std::size_t k = 0; k < cand.x.size(); ++k) {
      if (d2(k) > r2) continue;
      const double mi = cand.m[k];
      ++in.n;
      in.m += mi;
      in.sx += mi * cand.x[k];
      in.sy += mi * cand.y[k];
      in.sz += mi * cand.z[k];
    }
    return in;
  };
  const Inside inside = gather(c, r);
  twcore::require<twcore::InputError>(inside.centre(c), cat("find_centre: no mass within the initial radius ",
                                                            r, " kpc of the centre of mass"));
  // max(min_particles, min_fraction N), never more than N/10 (small sets
  // still shrink) nor fewer than 1.
  const auto n_in = static_cast<double>(inside.n);
  const std::size_t n_stop = static_cast<std::size_t>(std::max(
      1.0, std::min(n_in / 10.0,
                    std::max(static_cast<double>(options.min_particles), options.min_fraction * n_in))));
  // 0.975^2000 ~ 1e-22: a bound for sets piled at one point.
  for (int step = 0; step < 2000 && r > 0.0; ++step) {
    r *= options.shrink_factor;
    const Inside next = gather(c, r);
    if (next.n < n_stop) break;
    Vec3 cn;
    if (!next.centre(cn)) break;
    c = cn;
  }
  return c;
}

Vec3 systemic_velocity(const ParticleSet& particles, const Vec3& centre, double radius_kpc) {
  twcore::require<twcore::ConfigError>(std::isfinite(radius_kpc) && radius_kpc > 0.0,
                                       cat("systemic_velocity: radius ", radius_kpc, " kpc: must be > 0"));
  double m = 0.0, sx = 0.0, sy = 0.0, sz = 0.0;
  const double r2 = radius_kpc * radius_kpc;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (distance2(particles, i, centre) > r2) continue;
    const double mi = particles.mass[i];
    m += mi;
    sx += mi * particles.vx[i];
    sy += mi * particles.vy[i];
    sz += mi * particles.vz[i];
  }
  twcore::require<twcore::InputError>(
      m > 0.0, cat("systemic_velocity: no mass within ", radius_kpc, " kpc of the centre (", centre.x, ", ",
                   centre.y, ", ", centre.z, ") kpc"));
  return {sx / m, sy / m, sz / m};
}

double mass_radius(const ParticleSet& particles, const Vec3& centre, double fraction) {
  twcore::require<twcore::ConfigError>(fraction > 0.0 && fraction <= 1.0,
                                       cat("mass_radius: fraction ", fraction, ": must be in (0, 1]"));
  const std::size_t n = particles.size();
  std::vector<std::pair<double, double>> rm(n);
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    rm[i] = {distance2(particles, i, centre), particles.mass[i]};
    total += particles.mass[i];
  }
  twcore::require<twcore::InputError>(total > 0.0, "mass_radius: the particles have zero total mass");
  std::sort(rm.begin(), rm.end());
  double cum = 0.0;
  for (const auto& [r2, m] : rm) {
    cum += m;
    if (cum >= fraction * total) return std::sqrt(r2);
  }
  return std::sqrt(rm.back().first);
}

}  // namespace mock
