// Fourier modes, the bar region and the statistical errors of A2 and phi2
// on particle sets whose sums are known exactly.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "mock/intrinsic_profiles.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using mock::ParticleSet;
constexpr double pi = std::numbers::pi;

namespace {

// n particles on a ring of radius r at equally spaced angles, masses
// 1 + amp cos(m (theta - angle)): sum mu exp(i k theta) is exactly
// n amp / 2 exp(i m angle) for k = m (0 < m < n / 2), n for k = 0, 0 otherwise.
void add_ring(ParticleSet& p, double r, int n, int m, double amp, double angle) {
  for (int j = 0; j < n; ++j) {
    const double t = 2.0 * pi * (j + 0.25) / n;
    p.push_back(static_cast<float>(r * std::cos(t)), static_cast<float>(r * std::sin(t)), 0.0f, 0.0f, 0.0f,
                0.0f, static_cast<float>(1.0 + amp * std::cos(m * (t - angle))), 2);
  }
}

}  // namespace

TEST_CASE("A_m and phi_m of rings with a known m-fold density", "[intrinsic][fourier][analytic]") {
  ParticleSet p;
  add_ring(p, 1.0, 720, 2, 0.6, 0.3);   // an m = 2 "bar" at 0.3 rad
  add_ring(p, 3.0, 720, 4, 0.2, -0.1);  // m = 4 at -0.1 rad
  add_ring(p, 5.0, 720, 2, 0.0, 0.0);   // axisymmetric
  const std::vector<double> edges = {0.5, 1.5, 2.5, 3.5, 4.5, 5.5};
  const auto prof = mock::fourier_profile(p, edges);
  REQUIRE(prof.size() == 5);
  // float masses and positions: sums exact to ~1e-7 relative.
  CHECK(prof[0].n == 720);
  CHECK_THAT(prof[0].a[0], WithinAbs(1.0, 1e-12));
  CHECK_THAT(prof[0].a[2], WithinAbs(0.3, 2e-7));        // A2 = amp / 2
  CHECK_THAT(prof[0].phi_rad[2], WithinAbs(0.6, 2e-6));  // phi2 = 2 x 0.3
  CHECK_THAT(prof[0].bar_angle_rad(), WithinAbs(0.3, 1e-6));
  for (int m : {1, 3, 4, 5, 6}) CHECK(prof[0].a[static_cast<std::size_t>(m)] < 1e-6);
  CHECK(prof[1].n == 0);
  CHECK(prof[1].a[2] == 0.0);
  CHECK_THAT(prof[2].a[4], WithinAbs(0.1, 2e-7));
  CHECK_THAT(prof[2].phi_rad[4], WithinAbs(-0.4, 2e-6));
  CHECK(prof[2].a[2] < 1e-6);
  CHECK(prof[4].a[2] < 1e-6);
  CHECK_THAT(prof[0].r_mean_kpc, WithinRel(1.0, 1e-6));
  // Sigma0 = mass / area of the annulus.
  CHECK_THAT(prof[0].sigma_msun_kpc2, WithinRel(720.0 / (pi * (1.5 * 1.5 - 0.5 * 0.5)), 1e-6));
}

TEST_CASE("the errors of A2 and phi2 are the scatter of their estimates over realisations",
          "[intrinsic][fourier][property]") {
  // 400 realisations of 2000 particles drawn from 1 + 0.4 cos 2theta (A2 = 0.2):
  // the rms of (estimate - truth) / error must be 1 within its own sampling
  // scatter (~1/sqrt(2 x 400) = 0.035; 0.15 leaves 4 sigma).
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double pull_a = 0.0, pull_p = 0.0;
  const int n_real = 400;
  for (int k = 0; k < n_real; ++k) {
    ParticleSet p;
    while (p.size() < 2000) {
      const double t = 2.0 * pi * u(rng);
      if (1.4 * u(rng) > 1.0 + 0.4 * std::cos(2.0 * t)) continue;
      const double r = 1.0 + u(rng);
      p.push_back(static_cast<float>(r * std::cos(t)), static_cast<float>(r * std::sin(t)), 0.0f, 0.0f, 0.0f,
                  0.0f, static_cast<float>(0.5 + u(rng)), 2);  // unequal masses
    }
    const std::vector<double> edges = {0.5, 2.5};
    const auto a = mock::fourier_profile(p, edges).front();
    pull_a += std::pow((a.a[2] - 0.2) / a.a2_err, 2);
    pull_p += std::pow(mock::angle_difference(a.phi_rad[2], 0.0, 2.0 * pi) / a.phi2_err_rad, 2);
  }
  CHECK_THAT(std::sqrt(pull_a / n_real), WithinAbs(1.0, 0.15));
  CHECK_THAT(std::sqrt(pull_p / n_real), WithinAbs(1.0, 0.15));
}

TEST_CASE("angle_difference wraps to (-period/2, period/2]", "[intrinsic][fourier]") {
  CHECK_THAT(mock::angle_difference(0.1, 3.1, pi), WithinAbs(0.1 - 3.1 + pi, 1e-15));
  CHECK_THAT(mock::angle_difference(-1.5, 1.5, pi), WithinAbs(pi - 3.0, 1e-15));
  CHECK_THAT(mock::angle_difference(pi / 2, -pi / 2, pi), WithinAbs(0.0, 1e-15));
  CHECK_THAT(mock::angle_difference(pi / 2, 0.0, pi), WithinAbs(pi / 2, 1e-15));
  CHECK_THAT(mock::angle_difference(7.0, 0.5, 2 * pi), WithinAbs(7.0 - 0.5 - 2 * pi, 1e-15));
}

TEST_CASE("the bar region: the run of strong, phase-aligned annuli around the A2 peak",
          "[intrinsic][fourier][bar]") {
  ParticleSet p;
  // Rings 0.25 kpc apart: A2 = 0.05, 0.15, 0.25, 0.3, 0.25, 0.19 (at 0.2 rad,
  // the sixth at 0.21) then 0.25 at 1.0 rad.
  const double amps[] = {0.1, 0.3, 0.5, 0.6, 0.5, 0.38, 0.5};
  const double angles[] = {0.2, 0.2, 0.2, 0.2, 0.2, 0.21, 1.0};
  for (int k = 0; k < 7; ++k) add_ring(p, 0.125 + 0.25 * k, 1000, 2, amps[k], angles[k]);
  const auto prof = mock::fourier_profile(p, mock::annulus_edges(1.75, 0.25));
  mock::BarRegionOptions o;
  const mock::BarRegion b = mock::find_bar_region(prof, o);
  // A2 > max(0.2, 0.3/2) = 0.2: annuli 2..4 (A2 0.25, 0.3, 0.25); annulus 5
  // (A2 = 0.19) is below it, annulus 6 is misaligned anyway.
  CHECK(b.peak == 3);
  CHECK(b.first == 2);
  CHECK(b.last == 4);
  CHECK_THAT(b.r_inner_kpc, WithinAbs(0.5, 1e-12));
  CHECK_THAT(b.r_outer_kpc, WithinAbs(1.25, 1e-12));
  CHECK_THAT(b.a2_max, WithinAbs(0.3, 1e-6));
  CHECK_THAT(b.angle_rad, WithinAbs(0.2, 1e-6));
  CHECK(b.n == 3000);
  // The coherent region adds the aligned annuli 1 and 5, not annulus 0 (A2 =
  // 0.05 is below 3 errors, ~0.022 for 1000 particles) nor the misaligned 6.
  mock::BarLengthOptions lo;
  const mock::AnnulusRange c = mock::coherent_region(prof, b, lo);
  CHECK(prof[0].a2_err > 0.05 / 3.0);
  CHECK(c.first == 1);
  CHECK(c.last == 5);
  CHECK(c.n == 5000);
  SECTION("a weaker peak is no bar: one line saying why") {
    o.min_a2 = 0.35;
    CHECK_THROWS_WITH(mock::find_bar_region(prof, o),
                      Contains("no bar") && Contains("A2 = 0.3") && Contains("min_a2 = 0.35"));
  }
  SECTION("an axisymmetric disk is no bar") {
    ParticleSet round;
    for (int k = 0; k < 7; ++k) add_ring(round, 0.125 + 0.25 * k, 1000, 2, 0.0, 0.0);
    CHECK_THROWS_WITH(mock::find_bar_region(mock::fourier_profile(round, mock::annulus_edges(1.75, 0.25)), o),
                      Contains("no bar"));
  }
}
