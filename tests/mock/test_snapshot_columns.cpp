// The optional particle columns (ParticleSet::age, metallicity): carried
// through galaxy selection and the particle reordering, and the cosmic
// clock that turns formation scale factors into ages. Files in other
// codes' layouts are read in tests/mock/snapshot_py (variants ages_*).
#include <catch2/catch.hpp>
#include <cmath>

#include "mock/cosmic_time.hpp"
#include "mock/particle_order.hpp"
#include "mock/snapshot_tools.hpp"
#include "twcore/error.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using namespace mock;

namespace {

// n particles on a spiral, each with an age and a metallicity that encode
// its index, so that any reordering or loss shows.
ParticleSet tagged(std::size_t n) {
  ParticleSet p;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = 0.01 * static_cast<double>(i), phi = 0.37 * static_cast<double>(i);
    p.push_back(static_cast<float>(r * std::cos(phi)), static_cast<float>(r * std::sin(phi)), 0.0f, 1.0f,
                2.0f, 3.0f, static_cast<float>(1 + i), 4);
    p.age.push_back(static_cast<float>(i));
    p.metallicity.push_back(static_cast<float>(i) * 1e-6f);
  }
  return p;
}

void check_tags(const ParticleSet& p) {
  REQUIRE(p.age.size() == p.size());
  REQUIRE(p.metallicity.size() == p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    // The mass was 1 + index: every column still belongs to one particle.
    CHECK(p.age[i] == p.mass[i] - 1.0f);
    CHECK(p.metallicity[i] == (p.mass[i] - 1.0f) * 1e-6f);
  }
}

// Flat LCDM in closed form: t = 2 / (3 H0 sqrt(OL)) asinh(sqrt(OL / Om) a^(3/2)).
double flat_lcdm_gyr(double a, double om, double h) {
  const double ol = 1.0 - om;
  const double hubble_time_gyr = 1.0 / (0.1 * h * 1.0227121650537077);
  return 2.0 / 3.0 * hubble_time_gyr / std::sqrt(ol) * std::asinh(std::sqrt(ol / om) * std::pow(a, 1.5));
}

}  // namespace

TEST_CASE("optional columns follow their particles through sorting, both ways", "[snapshot][columns]") {
  for (const std::size_t buffered_up_to : {std::size_t{1} << 24, std::size_t{0}}) {
    ParticleSet p = tagged(5000);
    sort_for_locality(p, buffered_up_to);
    REQUIRE(p.size() == 5000);
    CHECK(p.mass[0] != 1.0f);  // the order did change
    check_tags(p);
  }
}

TEST_CASE("optional columns follow their particles through galaxy selection", "[snapshot][columns]") {
  ParticleSet p = tagged(3000);
  GalaxySelection s;
  s.centre_kpc = Vec3{0.0, 0.0, 0.0};
  s.aperture_kpc = 10.0;
  const SelectionReport r = select_galaxy(p, s, 100.0);
  CHECK(r.kept == p.size());
  CHECK(r.dropped > 0);
  check_tags(p);
}

TEST_CASE("a set without the optional columns keeps none", "[snapshot][columns]") {
  ParticleSet p;
  p.push_back(1.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 1.0f, 4);
  p.resize(10);
  CHECK_FALSE(p.has_ages());
  CHECK_FALSE(p.has_metallicities());
  ParticleSet q = tagged(4);
  q.resize(0);  // emptied with the rest
  CHECK_FALSE(q.has_ages());
  ParticleSet copy;
  const ParticleSet src = tagged(6);
  for (std::size_t i = 0; i < src.size(); i += 2) copy.append_entry(src, i);
  CHECK(copy.size() == 3);
  check_tags(copy);
}

TEST_CASE("the cosmic clock agrees with flat LCDM's closed form", "[snapshot][columns][analytic]") {
  // TNG's cosmology (Planck 2015): the table's Hermite interpolation is
  // good to ~1e-9; 1e-8 relative leaves room for the Gauss-Legendre sums.
  const double om = 0.3089, h = 0.6774;
  const CosmicClock clock(om, 1.0 - om, h, 1.0);
  for (const double a : {0.01, 0.1, 0.25, 0.5, 2.0 / 3.0, 0.9091, 1.0})
    CHECK_THAT(clock.time_gyr(a), WithinRel(flat_lcdm_gyr(a, om, h), 1e-8));
  // Today's age of that universe: 13.8 Gyr.
  CHECK_THAT(clock.time_gyr(1.0), WithinAbs(13.8, 0.05));
  CHECK(clock.time_gyr(0.0) == 0.0);
}

TEST_CASE("the cosmic clock with curvature: the Einstein-de Sitter and open limits",
          "[snapshot][columns][analytic]") {
  // Om = 1, OL = 0: t = 2 / (3 H0) a^(3/2).
  const double h = 0.7, th = 1.0 / (0.1 * h * 1.0227121650537077);
  const CosmicClock eds(1.0, 0.0, h, 1.0);
  for (const double a : {0.05, 0.3, 1.0})
    CHECK_THAT(eds.time_gyr(a), WithinRel(2.0 / 3.0 * th * std::pow(a, 1.5), 1e-9));
  // Om = 0.3, OL = 0 (open): t(a) = th [sqrt(a (Om + Ok a))/Ok - Om/Ok^1.5 asinh(sqrt(Ok a / Om))].
  const double om = 0.3, ok = 0.7;
  const CosmicClock open(om, 0.0, h, 1.0);
  for (const double a : {0.01, 0.05, 0.3, 1.0}) {
    const double t = th * (std::sqrt(a * (om + ok * a)) / ok -
                           om / std::pow(ok, 1.5) * std::asinh(std::sqrt(ok * a / om)));
    CHECK_THAT(open.time_gyr(a), WithinRel(t, 1e-7));
  }
}

TEST_CASE("the cosmic clock refuses what is not an expanding universe", "[snapshot][columns][input]") {
  CHECK_THROWS_WITH(CosmicClock(0.0, 0.7, 0.7, 1.0), Contains("expected Omega_m > 0"));
  CHECK_THROWS_WITH(CosmicClock(0.3, 0.7, 0.0, 1.0), Contains("expected h > 0"));
  CHECK_THROWS_WITH(CosmicClock(0.3, std::nan(""), 0.7, 1.0), Contains("expected finite numbers"));
  CHECK_THROWS_WITH(CosmicClock(0.3, 0.7, 0.7, -1.0), Contains("expected a scale factor in (0, 1000]"));
  // Om = 3, OL = -1: H^2 = H0^2 (3 a^-3 - 1 a^-2 ... ) turns negative before a = 3.
  CHECK_THROWS_WITH(CosmicClock(3.0, -1.0, 0.7, 3.0), Contains("H(a)^2 <= 0"));
}
