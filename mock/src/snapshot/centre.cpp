// Centre and systemic velocity of a particle set.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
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

// Count, mass and mass-weighted position sums of the particles in a sphere.
struct Inside {
  std::size_t n = 0;
  double m = 0.0, sx = 0.0, sy = 0.0, sz = 0.0;
  void add(const ParticleSet& p, std::size_t i) {
    const double mi = p.mass[i];
    ++n;
    m += mi;
    sx += mi * p.x[i];
    sy += mi * p.y[i];
    sz += mi * p.z[i];
  }
  // The centre of mass; false when the mass is 0.
  bool centre(Vec3& out) const {
    if (!(m > 0.0)) return false;
    out = {sx / m, sy / m, sz / m};
    return true;
  }
};

// The particles of a ball about an anchor point in shells of equal width by
// their distance rho from the anchor, with the sums over all shells inside
// each shell edge. A sphere of radius r about a point at distance d from
// the anchor holds every shell below r - d and none beyond r + d, so one
// lookup gives the sums over the first and only the particles of the shells
// in between are tested one by one: a step costs the particles near the
// sphere's surface, not those inside it. The set is that of a plain loop
// over every particle; the sums are added in another order (shell by
// shell), so they may differ from that loop's at rounding level (1e-16
// relative; not at all when every partial sum is exact, as for equal
// masses of few significant bits like make-galaxy's).
class RadialIndex {
 public:
  // The particles of p (when from is null) or of from's set within rc of
  // anchor (rc = infinity: all of them).
  void build(const ParticleSet& p, const RadialIndex* from, const Vec3& anchor, double rc) {
    if (from && from->all_) from = nullptr;  // every particle: read them in index order
    std::vector<std::uint32_t> old;
    if (from) old = from->order_;  // a copy: from may be *this
    const std::size_t n_from = from ? old.size() : p.size();
    const auto index = [&](std::size_t k) { return from ? std::size_t{old[k]} : k; };
    anchor_ = anchor;
    rc_ = rc;
    all_ = !from && !(rc < std::numeric_limits<double>::infinity());
    const double rc2 = rc * rc;
    double rho2_max = 0.0;
    for (std::size_t k = 0; k < n_from; ++k) {
      const double r2 = distance2(p, index(k), anchor);
      if (!(r2 > rc2)) rho2_max = std::max(rho2_max, r2);
    }
    width_ = std::sqrt(rho2_max) / static_cast<double>(n_shells);
    if (!(width_ > 0.0)) width_ = std::numeric_limits<double>::min();  // all at the anchor: shell 0
    const auto shell = [&](double r2) {
      return std::min(n_shells - 1, static_cast<std::size_t>(std::sqrt(r2) / width_));
    };
    // Counting sort by shell (stable, so each shell keeps from's order), and
    // each shell's sums in that order.
    start_.assign(n_shells + 1, 0);
    std::vector<Inside> shell_sums(n_shells);
    for (std::size_t k = 0; k < n_from; ++k) {
      const std::size_t i = index(k);
      const double r2 = distance2(p, i, anchor);
      if (r2 > rc2) continue;
      const std::size_t b = shell(r2);
      ++start_[b + 1];
      shell_sums[b].add(p, i);
    }
    for (std::size_t b = 0; b < n_shells; ++b) start_[b + 1] += start_[b];
    order_.assign(start_[n_shells], 0);
    std::vector<std::size_t> next(start_.begin(), start_.end() - 1);
    for (std::size_t k = 0; k < n_from; ++k) {
      const std::size_t i = index(k);
      const double r2 = distance2(p, i, anchor);
      if (r2 > rc2) continue;
      order_[next[shell(r2)]++] = static_cast<std::uint32_t>(i);
    }
    below_.assign(n_shells + 1, Inside{});
    for (std::size_t b = 0; b < n_shells; ++b) {
      const Inside& a = below_[b];
      const Inside& s = shell_sums[b];
      below_[b + 1] = {a.n + s.n, a.m + s.m, a.sx + s.sx, a.sy + s.sy, a.sz + s.sz};
    }
  }

  // Whether the ball of radius r about c lies within the indexed ball.
  bool covers(const Vec3& c, double r) const {
    return all_ || std::sqrt(distance2_points(c, anchor_)) + r <= rc_;
  }

  // The sums over the particles within r of c (covers(c, r) must hold).
  Inside sphere(const ParticleSet& p, const Vec3& c, double r) const {
    const double d = std::sqrt(distance2_points(c, anchor_));
    // A margin of 1e-9 r, far above the rounding of rho, r and d (1e-16
    // relative), so that a shell taken whole holds only particles that the
    // one-by-one test would take, and a shell skipped only particles it
    // would reject.
    const double lo = r * (1.0 - 1e-9) - d, hi = r * (1.0 + 1e-9) + d;
    const auto edge = [&](double rho) {
      return rho <= 0.0 ? std::size_t{0}
                        : static_cast<std::size_t>(
                              std::min(static_cast<double>(n_shells), std::floor(rho / width_)));
    };
    const std::size_t b_in = edge(lo), b_out = std::min(n_shells, edge(hi) + 1);
    Inside s = below_[b_in];
    const double r2 = r * r;
    for (std::size_t k = start_[b_in]; k < start_[std::max(b_in, b_out)]; ++k)
      if (!(distance2(p, order_[k], c) > r2)) s.add(p, order_[k]);
    return s;
  }

  const Vec3& anchor() const { return anchor_; }
  std::size_t size() const { return order_.size(); }
  double shell_width() const { return width_; }

 private:
  static constexpr std::size_t n_shells = 4096;
  Vec3 anchor_;
  double rc_ = 0.0;
  bool all_ = false;
  double width_ = 1.0;
  std::vector<std::uint32_t> order_;  // particle indices, shell by shell
  std::vector<std::size_t> start_;    // shell b is order_[start_[b], start_[b + 1])
  std::vector<Inside> below_;         // below_[b]: the sums over shells 0 .. b-1
};

}  // namespace

Vec3 find_centre(const ParticleSet& particles, const ShrinkingSphereOptions& options) {
  options.validate();
  const std::size_t n = particles.size();
  twcore::require<twcore::InputError>(n > 0, "find_centre: no particles");
  twcore::require<twcore::InputError>(n <= std::numeric_limits<std::uint32_t>::max(),
                                      cat("find_centre: ", n, " particles: at most 2^32 - 1 supported"));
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
    twcore::require<twcore::InputError>(
        std::isfinite(m) && std::isfinite(sx) && std::isfinite(sy) && std::isfinite(sz),
        cat("find_centre: the ", n, " particles have a non-finite position or mass (or sums that overflow)"));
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
  // drift as particles leave for good), looked up in a RadialIndex about an
  // anchor. The index is rebuilt about the current centre when the sphere
  // leaves its ball, when the centre has moved from the anchor by more than
  // 5% of the radius (the shells tested one by one span r +- d), or when the
  // sphere has shrunk to under 50 shell widths (thresholds from the timings
  // of bench_snapshot_io: tighter ones rebuild more often than they save
  // tests); a rebuild keeps the particles within 2 radii, taken from the
  // index itself when it covers that ball (read at random, so only when it
  // holds under 1/8 of the set; otherwise from every particle, in index
  // order).
  RadialIndex index;
  bool built = false;
  const auto gather = [&](const Vec3& centre, double radius) {
    const double d = built ? std::sqrt(distance2_points(centre, index.anchor())) : 0.0;
    if (!built || !index.covers(centre, radius) || d > 0.05 * radius || index.shell_width() * 50.0 > radius) {
      const bool from_index = built && index.covers(centre, 2.0 * radius) && 8 * index.size() < n;
      index.build(particles, from_index ? &index : nullptr, centre,
                  built ? 2.0 * radius : std::numeric_limits<double>::infinity());
      built = true;
    }
    return index.sphere(particles, centre, radius);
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
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) total += particles.mass[i];
  twcore::require<twcore::InputError>(total > 0.0, "mass_radius: the particles have zero total mass");
  // The particles ordered by r^2 (ties by mass) and their masses summed in
  // that order up to fraction * total; the r of the particle that gets there.
  // Instead of sorting all, a histogram of r^2 on the top 16 bits of its
  // float form (monotonic in r^2; buckets of 2^-8 relative width) finds the
  // bucket where the sum gets there, and only that bucket is sorted. The
  // buckets below are summed bucket by bucket, so the sum may differ from a
  // sum in sorted order at rounding level (1e-16 relative): the particle is
  // the same unless the sum meets fraction * total that closely.
  const auto bucket_of = [](double r2) {
    const float f = static_cast<float>(r2);
    std::uint32_t bits;
    std::memcpy(&bits, &f, sizeof bits);
    return bits >> 16;  // r^2 >= 0: the sign bit is 0, so 2^15 buckets
  };
  constexpr std::size_t n_buckets = std::size_t{1} << 15;
  std::vector<double> bucket_mass(n_buckets, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    bucket_mass[bucket_of(distance2(particles, i, centre))] += particles.mass[i];
  const double target = fraction * total;
  double cum = 0.0, r2_last = 0.0;
  std::vector<std::pair<double, double>> rm;
  for (std::size_t b = 0; b < n_buckets; ++b) {
    if (bucket_mass[b] == 0.0) continue;
    if (cum + bucket_mass[b] < target * (1.0 - 1e-12)) {  // clearly below: skip the bucket whole
      cum += bucket_mass[b];
      continue;
    }
    rm.clear();
    for (std::size_t i = 0; i < n; ++i) {
      const double r2 = distance2(particles, i, centre);
      if (bucket_of(r2) == b) rm.emplace_back(r2, particles.mass[i]);
    }
    std::sort(rm.begin(), rm.end());
    for (const auto& [r2, m] : rm) {
      cum += m;
      if (cum >= target) return std::sqrt(r2);
    }
    r2_last = rm.back().first;
  }
  return std::sqrt(r2_last);
}

}  // namespace mock
