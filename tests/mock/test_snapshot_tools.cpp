// Centring, systemic velocity, spin flip, bar phase, A2 profiles and the
// disk-frame recipe (each half alone too, and prepare_snapshot), on particle
// sets whose answers are known analytically.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "mock/particle_order.hpp"
#include "mock/snapshot_prepare.hpp"
#include "mock/snapshot_tools.hpp"
#include "test_support.hpp"
#include "twcore/error.hpp"

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using namespace mock;

namespace {

constexpr double pi = std::numbers::pi;

// A 2-D Gaussian bar (sigma_x = a, sigma_y = q a) at angle phi, thin in z,
// in solid-body rotation at omega (km/s/kpc), shifted by (centre, velocity).
// For a Gaussian, <cos 2 theta> about its major axis is (1 - q) / (1 + q),
// so A2 = (1 - q) / (1 + q) exactly in the limit of many particles.
ParticleSet gaussian_bar(std::size_t n, double a, double q, double phi, double omega, Vec3 c, Vec3 v,
                         unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  const double cp = std::cos(phi), sp = std::sin(phi);
  ParticleSet p;
  p.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x0 = a * g(rng), y0 = q * a * g(rng);
    const double x = cp * x0 - sp * y0, y = sp * x0 + cp * y0, z = 0.1 * g(rng);
    p.push_back(static_cast<float>(x + c.x), static_cast<float>(y + c.y), static_cast<float>(z + c.z),
                static_cast<float>(-omega * y + v.x), static_cast<float>(omega * x + v.y),
                static_cast<float>(v.z), 1.0f, 2);
  }
  return p;
}

// Shrinking spheres as the definition reads (Power et al. 2003, Sect. 2.2):
// every step scans every particle in index order. find_centre looks the
// particles up in shells about an anchor instead; it must take the same
// particles at every step.
Vec3 plain_shrinking_spheres(const ParticleSet& p, const ShrinkingSphereOptions& o) {
  const auto sums = [&](const Vec3& c, double r, std::size_t& n_in) {
    double m = 0.0, sx = 0.0, sy = 0.0, sz = 0.0;
    n_in = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double dx = p.x[i] - c.x, dy = p.y[i] - c.y, dz = p.z[i] - c.z;
      if (dx * dx + dy * dy + dz * dz > r * r) continue;
      ++n_in;
      m += p.mass[i];
      sx += static_cast<double>(p.mass[i]) * p.x[i];
      sy += static_cast<double>(p.mass[i]) * p.y[i];
      sz += static_cast<double>(p.mass[i]) * p.z[i];
    }
    return m > 0.0 ? Vec3{sx / m, sy / m, sz / m} : c;
  };
  std::size_t n = 0;
  Vec3 c = sums(Vec3{}, std::numeric_limits<double>::infinity(), n);
  double r = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    r = std::max(r, std::hypot(p.x[i] - c.x, p.y[i] - c.y, p.z[i] - c.z));
  c = sums(c, r, n);
  const auto n0 = static_cast<double>(n);
  const auto n_stop = static_cast<std::size_t>(std::max(
      1.0, std::min(n0 / 10.0, std::max(static_cast<double>(o.min_particles), o.min_fraction * n0))));
  for (int step = 0; step < 2000; ++step) {
    r *= o.shrink_factor;
    const Vec3 next = sums(c, r, n);
    if (n < n_stop) break;
    c = next;
  }
  return c;
}

}  // namespace

TEST_CASE("find_centre takes the particles of the plain shrinking-sphere loop at every step",
          "[snapshot][tools][differential]") {
  // Sets where the shells about the anchor matter: a lopsided clump (the
  // centre walks kpc from the first anchor, so the index is rebuilt), a flat
  // core (slow convergence), equal masses of few significant bits (every
  // partial sum exact, so the centre must agree to the last bit) and random
  // masses (the sums are added in another order: 1e-16 relative, so 1e-12
  // kpc is far below any effect and far above rounding).
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const int kind : {0, 1, 2}) {
    CAPTURE(kind);
    ParticleSet p;
    for (int i = 0; i < 30000; ++i) {
      const double m = kind == 2 ? 0.5 + 1.5 * u(rng) : 0.25;
      if (kind == 1) {  // a uniform disk of radius 5 kpc about (1, -2, 0): a flat core
        const double rr = 5.0 * std::sqrt(u(rng)), th = 2.0 * pi * u(rng);
        p.push_back(static_cast<float>(rr * std::cos(th) + 1.0), static_cast<float>(rr * std::sin(th) - 2.0),
                    static_cast<float>(0.2 * g(rng)), 0.0f, 0.0f, 0.0f, static_cast<float>(m), 2);
      } else if (i % 4 == 0)  // a quarter of the mass in a clump 8 kpc out
        p.push_back(static_cast<float>(8.0 + 0.3 * g(rng)), static_cast<float>(0.3 * g(rng)),
                    static_cast<float>(0.3 * g(rng)), 0.0f, 0.0f, 0.0f, static_cast<float>(m), 2);
      else
        p.push_back(static_cast<float>(2.0 * g(rng)), static_cast<float>(2.0 * g(rng)),
                    static_cast<float>(0.3 * g(rng)), 0.0f, 0.0f, 0.0f, static_cast<float>(m), 2);
    }
    const ShrinkingSphereOptions o;
    const Vec3 want = plain_shrinking_spheres(p, o), got = find_centre(p, o);
    if (kind == 2) {
      CHECK_THAT(got.x, WithinAbs(want.x, 1e-12));
      CHECK_THAT(got.y, WithinAbs(want.y, 1e-12));
      CHECK_THAT(got.z, WithinAbs(want.z, 1e-12));
    } else {
      CHECK(got.x == want.x);
      CHECK(got.y == want.y);
      CHECK(got.z == want.z);
    }
  }
  ParticleSet bad = gaussian_bar(100, 1.0, 0.5, 0.0, 0.0, {}, {}, 1);
  bad.x[7] = std::numeric_limits<float>::quiet_NaN();
  CHECK_THROWS_WITH(find_centre(bad), Catch::Contains("non-finite"));
}

TEST_CASE("shrinking spheres find the density peak, not the centre of mass", "[snapshot][tools][analytic]") {
  // A dense Gaussian clump at (5, -3, 2) plus a uniform, lopsided background
  // that pulls the centre of mass several kpc away.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 0.5);
  std::uniform_real_distribution<double> u(-10.0, 30.0);
  ParticleSet p;
  for (int i = 0; i < 40000; ++i)
    p.push_back(static_cast<float>(5.0 + g(rng)), static_cast<float>(-3.0 + g(rng)),
                static_cast<float>(2.0 + g(rng)), 10.0f, 20.0f, -5.0f, 1.0f, 4);
  for (int i = 0; i < 40000; ++i)
    p.push_back(static_cast<float>(u(rng)), static_cast<float>(u(rng)), static_cast<float>(u(rng)), -300.0f,
                0.0f, 0.0f, 1.0f, 4);
  const Vec3 c = find_centre(p);
  // The last sphere holds ~1000 clump particles within ~0.25 kpc: their mean
  // scatters by ~0.5/sqrt(1000) ~ 0.016 kpc per axis; 0.05 kpc is 3 sigma.
  CHECK_THAT(c.x, WithinAbs(5.0, 0.05));
  CHECK_THAT(c.y, WithinAbs(-3.0, 0.05));
  CHECK_THAT(c.z, WithinAbs(2.0, 0.05));
  // Within 1 kpc the clump dominates (its density there is ~1e3 times the
  // background's), so the systemic velocity is the clump's to < 1 km/s.
  const Vec3 v = systemic_velocity(p, c, 1.0);
  CHECK_THAT(v.x, WithinAbs(10.0, 1.0));
  CHECK_THAT(v.y, WithinAbs(20.0, 1.0));
  CHECK_THAT(v.z, WithinAbs(-5.0, 1.0));

  CHECK_THROWS_AS(find_centre(ParticleSet{}), twcore::InputError);
  CHECK_THROWS_WITH(systemic_velocity(p, Vec3{100.0, 100.0, 100.0}, 1.0),
                    Catch::Contains("no mass within 1 kpc"));
  ShrinkingSphereOptions bad;
  bad.shrink_factor = 1.0;
  CHECK_THROWS_AS(find_centre(p, bad), twcore::ConfigError);
}

TEST_CASE("make_prograde rotates by 180 deg about x: Lz > 0 and the frame stays right-handed",
          "[snapshot][tools][analytic]") {
  ParticleSet p = gaussian_bar(2000, 3.0, 0.4, 0.3, -30.0, {}, {}, 5);  // retrograde: Lz < 0
  p.z[0] = 1.5f;
  p.vz[0] = 7.0f;
  const ParticleSet before = p;
  REQUIRE(angular_momentum_z(p) < 0.0);
  CHECK(make_prograde(p));
  CHECK(angular_momentum_z(p) > 0.0);
  CHECK_THAT(angular_momentum_z(p), WithinRel(-angular_momentum_z(before), 1e-12));
  // A proper rotation maps r x v to R (r x v): the full angular momentum
  // vector of each particle goes (Lx, Ly, Lz) -> (Lx, -Ly, -Lz).
  for (std::size_t i = 0; i < 50; ++i) {
    const double lx0 = double(before.y[i]) * before.vz[i] - double(before.z[i]) * before.vy[i];
    const double ly0 = double(before.z[i]) * before.vx[i] - double(before.x[i]) * before.vz[i];
    const double lx1 = double(p.y[i]) * p.vz[i] - double(p.z[i]) * p.vy[i];
    const double ly1 = double(p.z[i]) * p.vx[i] - double(p.x[i]) * p.vz[i];
    REQUIRE(lx1 == lx0);  // sign flips of floats are exact
    REQUIRE(ly1 == -ly0);
  }
  CHECK_FALSE(make_prograde(p));  // already prograde: untouched
}

TEST_CASE("bar_phase and align_bar: the m = 2 phase of a Gaussian bar", "[snapshot][tools][analytic]") {
  const double phi = GENERATE(-1.2, -0.4, 0.0, 0.7, 1.5);
  const double q = 0.4;
  CAPTURE(phi);
  ParticleSet p = gaussian_bar(200000, 3.0, q, phi, 0.0, {}, {}, 17);
  const BarPhase b = bar_phase(p, 1.0e3);
  // Statistical error of A2 and of 2*phase ~ 1/sqrt(2 N) ~ 0.0016 for N = 2e5;
  // 0.01 is ~6 sigma.
  CHECK_THAT(b.a2, WithinAbs((1.0 - q) / (1.0 + q), 0.01));
  CHECK_THAT(b.phase_rad, WithinAbs(phi, 0.01));
  CHECK(b.n == p.size());
  const double rot = align_bar(p, 1.0e3);
  CHECK_THAT(rot, WithinAbs(-phi, 0.01));
  CHECK_THAT(bar_phase(p, 1.0e3).phase_rad, WithinAbs(0.0, 1e-5));  // float rounding of the rotated positions
  CHECK_THAT(bar_phase(p, 1.0e3).a2, WithinRel(b.a2, 1e-5));        // a rotation keeps A2
}

TEST_CASE("a2_profile: a Gaussian bar has A2 falling with R, an axisymmetric disk ~ 1/sqrt(n)",
          "[snapshot][tools][analytic]") {
  const ParticleSet bar = gaussian_bar(100000, 3.0, 0.4, 0.5, 0.0, {}, {}, 23);
  const auto prof = a2_profile(bar, 9.0, 9);
  REQUIRE(prof.size() == 9);
  CHECK(prof[0].r_inner_kpc == 0.0);
  CHECK(prof[8].r_outer_kpc == 9.0);
  std::size_t total = 0;
  for (const auto& a : prof) {
    total += a.n;
    // Every annulus shares the bar's phase, to its statistical error
    // 1 / (2 A2 sqrt(2 n)) (the scatter of the m = 2 sum across its mean); 5 sigma.
    if (a.n > 100) CHECK_THAT(a.phase_rad, WithinAbs(0.5, 5.0 / (2.0 * a.a2 * std::sqrt(2.0 * a.n))));
  }
  CHECK(total <= bar.size());
  // At R << sigma_y the annulus sees both axes: A2 grows with R out to ~ the
  // minor-axis scale; far out only the major axis is populated (A2 -> 1).
  CHECK(prof[6].a2 > prof[0].a2);

  const ParticleSet disk = gaussian_bar(100000, 3.0, 1.0, 0.0, 0.0, {}, {}, 29);
  for (const auto& a : a2_profile(disk, 6.0, 6)) {
    // |sum exp(2 i theta)| / n of n random angles: mean sqrt(pi / (4 n)); 5x that bounds it safely.
    if (a.n > 0) CHECK(a.a2 < 5.0 * std::sqrt(pi / (4.0 * a.n)));
  }
  const A2Annulus peak = a2_maximum(bar, 9.0, 9, 200);
  CHECK(peak.n >= 200);
  const std::vector<double> bad_edges{0.0, 2.0, 1.0};
  CHECK_THROWS_AS(a2_profile(bar, bad_edges), twcore::ConfigError);
}

TEST_CASE("to_disk_frame: centred, at rest, prograde, bar along +x", "[snapshot][tools][analytic]") {
  const Vec3 c{12.0, -7.0, 3.0}, v{110.0, -40.0, 25.0};
  ParticleSet p = gaussian_bar(100000, 2.0, 0.4, 1.0, -40.0, c, v, 31);
  DiskFrameOptions o;
  o.bar_radius_kpc = 4.0;
  const DiskFrameReport rep = to_disk_frame(p, o);
  // Centre: the last sphere holds ~1000 particles within ~0.15 kpc; their mean
  // scatters by ~0.03 kpc; 0.1 kpc bounds it.
  CHECK_THAT(rep.centre.x, WithinAbs(c.x, 0.1));
  CHECK_THAT(rep.centre.y, WithinAbs(c.y, 0.1));
  // Velocity: solid-body rotation about the true centre averages to v, up to
  // omega times the centre error (40 x 0.1 = 4 km/s) and sampling noise.
  CHECK_THAT(rep.velocity.x, WithinAbs(v.x, 5.0));
  CHECK_THAT(rep.velocity.y, WithinAbs(v.y, 5.0));
  CHECK_THAT(rep.velocity.z, WithinAbs(v.z, 1e-3));  // vz is exactly v.z for every particle (float rounding)
  CHECK(rep.flipped);                                // omega < 0 was retrograde
  CHECK(angular_momentum_z(p) > 0.0);
  // The flip mirrors the phase: 1.0 -> -1.0 rad, then the alignment rotates it to 0.
  CHECK_THAT(rep.bar.phase_rad, WithinAbs(-1.0, 0.02));  // ~1/sqrt(N) statistical error plus centring
  CHECK_THAT(bar_phase(p, 4.0).phase_rad, WithinAbs(0.0, 1e-4));
}

// snapshot.centre: false keeps the file's origin and velocities and only
// turns the bar onto +x, by the recipe's own radius rule (the A2 peak within
// R90, here about the origin); nothing else moves.
TEST_CASE("to_disk_frame without recentre: the bar along +x about the file's origin",
          "[snapshot][tools][analytic]") {
  const Vec3 v{60.0, -25.0, 10.0};
  ParticleSet p = gaussian_bar(100000, 2.0, 0.4, 1.0, 40.0, Vec3{}, v, 32);
  const auto mean_velocity = [](const ParticleSet& s) {
    double sx = 0.0, sy = 0.0, sz = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) sx += s.vx[i], sy += s.vy[i], sz += s.vz[i];
    const double n = static_cast<double>(s.size());
    return Vec3{sx / n, sy / n, sz / n};
  };
  const Vec3 before = mean_velocity(p);  // v plus the rotation's sampling noise
  DiskFrameOptions o;
  o.recentre = false;
  const DiskFrameReport rep = to_disk_frame(p, o);
  CHECK(rep.centre.x == 0.0);  // nothing measured, nothing subtracted
  CHECK(rep.velocity.x == 0.0);
  CHECK_FALSE(rep.flipped);
  CHECK(rep.bar_radius_kpc > 0.0);
  // A rotation by -1 rad (the bar's angle; ~1/sqrt(N) statistical error):
  // the systemic velocity is turned with the particles, not removed, so its
  // length and z part stay (float columns: ~1e-7 relative per value).
  CHECK_THAT(rep.rotation_rad, WithinAbs(-1.0, 0.02));
  const Vec3 after = mean_velocity(p);
  CHECK_THAT(std::hypot(after.x, after.y), WithinRel(std::hypot(before.x, before.y), 1e-6));
  CHECK_THAT(after.z, WithinAbs(before.z, 1e-5));
  CHECK_THAT(bar_phase(p, rep.bar_radius_kpc).phase_rad, WithinAbs(0.0, 1e-4));
}

// snapshot.align_bar: false: centred, at rest and prograde, the bar left
// where the (flipped) file had it.
TEST_CASE("to_disk_frame without align_bar: centred, at rest, prograde, not rotated",
          "[snapshot][tools][analytic]") {
  const Vec3 c{12.0, -7.0, 3.0}, v{110.0, -40.0, 25.0};
  ParticleSet p = gaussian_bar(100000, 2.0, 0.4, 1.0, -40.0, c, v, 31);
  DiskFrameOptions o;
  o.align_bar = false;
  const DiskFrameReport rep = to_disk_frame(p, o);
  CHECK_THAT(rep.centre.x, WithinAbs(c.x, 0.1));  // as the whole recipe above
  CHECK(rep.flipped);
  CHECK(angular_momentum_z(p) > 0.0);
  CHECK(rep.rotation_rad == 0.0);
  CHECK(rep.bar_radius_kpc == 0.0);
  CHECK_THAT(bar_phase(p, 4.0).phase_rad, WithinAbs(-1.0, 0.02));  // the flip mirrors 1.0 -> -1.0 rad
}

TEST_CASE("prepare_snapshot is read_snapshot, to_disk_frame and sort_for_locality, and names the file",
          "[snapshot][tools]") {
  twmock_test::ScratchDir dir("snap-prepare");
  const auto file = dir / "bar.hdf5";
  write_snapshot_hdf5(gaussian_bar(20000, 2.0, 0.4, 1.0, 40.0, Vec3{1.0, 2.0, 0.5}, Vec3{}, 33), file);
  for (const bool recentre : {true, false}) {
    for (const bool align : {true, false}) {
      DiskFrameOptions o;
      o.recentre = recentre;
      o.align_bar = align;
      const PreparedSnapshot s = prepare_snapshot(file, {}, o);
      ParticleSet p = read_snapshot(file);
      const DiskFrameReport rep = to_disk_frame(p, o);
      sort_for_locality(p);
      CHECK(s.particles.x == p.x);  // the same steps, so the same floats
      CHECK(s.particles.vy == p.vy);
      CHECK(s.particles.type == p.type);
      CHECK(s.frame.rotation_rad == rep.rotation_rad);
    }
  }
  // Zero mass: the centring fails, and the error names the file.
  ParticleSet empty = gaussian_bar(100, 1.0, 0.5, 0.0, 0.0, Vec3{}, Vec3{}, 34);
  std::fill(empty.mass.begin(), empty.mass.end(), 0.0f);
  const auto massless = dir / "massless.hdf5";
  write_snapshot_hdf5(empty, massless);
  CHECK_THROWS_WITH(prepare_snapshot(massless, {}, {}), Catch::Contains(massless.string()));
}

TEST_CASE("sort_for_locality orders by Morton key of (x, y), ties by index, and moves every array alike",
          "[snapshot][tools]") {
  // The definition: one sort of (key, index) pairs. Positions on a coarse
  // lattice so that many particles share a key (ties), plus a clump so that
  // one top-level bucket holds many.
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> lattice(-40, 40);
  std::normal_distribution<double> g(0.0, 0.01);
  ParticleSet p;
  for (int i = 0; i < 50000; ++i) {
    const bool clump = i % 3 == 0;
    const float x = clump ? static_cast<float>(g(rng)) : 0.25f * static_cast<float>(lattice(rng));
    const float y = clump ? static_cast<float>(g(rng)) : 0.25f * static_cast<float>(lattice(rng));
    p.push_back(x, y, static_cast<float>(i), static_cast<float>(i) + 0.5f, 0.0f, 0.0f,
                static_cast<float>(i % 7), static_cast<std::uint8_t>(i % 6));
  }
  float extent = 0.0f;
  for (std::size_t i = 0; i < p.size(); ++i)
    extent = std::max({extent, std::fabs(p.x[i]), std::fabs(p.y[i])});
  const auto spread = [](std::uint32_t v) {
    std::uint32_t s = 0;
    for (int b = 0; b < 16; ++b) s |= ((v >> b) & 1u) << (2 * b);
    return s;
  };
  const double scale = 65535.0 / (2.0 * extent);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> want(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto ix = static_cast<std::uint32_t>((p.x[i] + extent) * scale);
    const auto iy = static_cast<std::uint32_t>((p.y[i] + extent) * scale);
    want[i] = {spread(ix) | (spread(iy) << 1), static_cast<std::uint32_t>(i)};
  }
  std::sort(want.begin(), want.end());
  for (const std::size_t buffered_up_to : {std::size_t{0}, p.size()}) {  // in place, through the buffer
    CAPTURE(buffered_up_to);
    ParticleSet q = p;
    sort_for_locality(q, buffered_up_to);
    bool same = q.size() == p.size();
    for (std::size_t j = 0; same && j < q.size(); ++j) {
      const std::size_t i = want[j].second;  // z holds the original index, so every array is checked
      same = q.z[j] == p.z[i] && q.x[j] == p.x[i] && q.y[j] == p.y[i] && q.vx[j] == p.vx[i] &&
             q.type[j] == p.type[i] && q.mass[j] == p.mass[i];
    }
    CHECK(same);
  }
}

TEST_CASE("mass_radius is the radius where the mass summed outwards reaches the fraction",
          "[snapshot][tools]") {
  // The definition: sort by r (ties by mass), sum the masses in that order.
  std::mt19937_64 rng(9);
  std::normal_distribution<double> g(0.0, 2.0);
  std::uniform_real_distribution<double> u(0.5, 2.0);
  ParticleSet p;
  for (int i = 0; i < 40000; ++i)
    p.push_back(static_cast<float>(g(rng)), static_cast<float>(g(rng)), static_cast<float>(0.1 * g(rng)),
                0.0f, 0.0f, 0.0f, i % 2 ? 1.0f : static_cast<float>(u(rng)), 2);
  const Vec3 c{0.3, -0.2, 0.0};
  std::vector<std::pair<double, double>> rm;
  double total = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double dx = p.x[i] - c.x, dy = p.y[i] - c.y, dz = p.z[i] - c.z;
    rm.emplace_back(dx * dx + dy * dy + dz * dz, p.mass[i]);
    total += p.mass[i];
  }
  std::sort(rm.begin(), rm.end());
  for (const double f : {0.01, 0.5, 0.9, 0.999}) {
    CAPTURE(f);
    double cum = 0.0, want = 0.0;
    for (const auto& [r2, m] : rm) {
      cum += m;
      if (cum >= f * total) {
        want = std::sqrt(r2);
        break;
      }
    }
    CHECK(mass_radius(p, c, f) == want);  // the same particle, so the same double
  }
  CHECK(mass_radius(p, c, 1.0) == std::sqrt(rm.back().first));
}
