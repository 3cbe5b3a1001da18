// The response galaxy (mock/response_model.hpp): its potential's rotation
// curve, the Jacobi integral along the orbits, the pattern speed of the
// tracers' density measured from the m = 2 phase of snapshots a known time
// apart, the structure only orbits give (m = 4 isophotes, the m = 2 response
// turning perpendicular beyond corotation), reproducibility on any thread
// count, and the parameter checks.
#include <omp.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>

#include "mock/galaxy_model.hpp"
#include "mock/response_model.hpp"
#include "twcore/error.hpp"
#include "twcore/units.hpp"

namespace {

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
constexpr double pi = twcore::units::pi;

mock::GalaxyModelParams response_params(long long n) {
  mock::GalaxyModelParams p;
  p.kind = mock::ModelKind::response;
  p.n_particles = n;
  return p;
}

// Snapshots every 0.02 Gyr over 0.4 Gyr after the end of the integration,
// 3e4 particles of the default response galaxy: one integration for the
// tests below (~1 s).
constexpr double kSpacing = 0.02;
const std::vector<mock::ParticleSet>& series() {
  static const std::vector<mock::ParticleSet> s = [] {
    std::vector<double> later;
    for (int k = 0; k <= 20; ++k) later.push_back(kSpacing * k);
    return mock::ResponseModel(response_params(30000)).sample_at(later);
  }();
  return s;
}

// sum over particles with r0 <= R < r1 of exp(i m theta), and their count.
std::pair<std::complex<double>, double> fourier(const mock::ParticleSet& s, int m, double r0, double r1) {
  std::complex<double> sum = 0.0;
  double n = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double r = std::hypot(s.x[i], s.y[i]);
    if (r < r0 || r >= r1) continue;
    sum += std::polar(1.0, m * std::atan2(static_cast<double>(s.y[i]), static_cast<double>(s.x[i])));
    n += 1.0;
  }
  return {sum, n};
}

}  // namespace

TEST_CASE("response galaxy: the potential's circular speed is the kinematic model's rotation curve",
          "[response][analytic]") {
  mock::GalaxyModelParams p = response_params(1);
  p.response.bar_strength = 0.0;
  const mock::ResponseModel m(p);
  for (const double r : {0.5, 2.5, 5.52, 10.0}) {
    // v_c^2 = R dPhi/dR by central differences (h = 1e-4 kpc: error ~1e-8).
    const double h = 1.0e-4;
    const double vc2 = r * (m.potential(r + h, 0.0, 0.0) - m.potential(r - h, 0.0, 0.0)) / (2.0 * h);
    const double expect = p.v_flat_kms * r / std::hypot(r, p.r_turn_kpc);
    CHECK_THAT(std::sqrt(vc2), WithinRel(expect, 1e-7));
  }
  // The bar lies along +x: its potential is lower there than across.
  const mock::ResponseModel barred(response_params(1));
  CHECK(barred.potential(3.0, 0.0, 0.0) < barred.potential(0.0, 3.0, 0.0));
}

TEST_CASE("response galaxy: the Jacobi integral is conserved along the orbits in the steady bar",
          "[response][property]") {
  // E_J = E - Omega_b L_z is the energy in the frame turning with the bar,
  // where the grown potential is steady: it is conserved exactly by the
  // dynamics, to leapfrog accuracy by the integration. It also checks that
  // the force integrated is the gradient of the potential evaluated here.
  const auto& s = series();
  const mock::ResponseModel m(response_params(30000));
  const double angle = m.pattern_speed() * kSpacing * 20 * twcore::units::per_gyr_per_kms_per_kpc;
  std::vector<double> rel;
  for (std::size_t i = 0; i < s[0].size(); ++i) {
    const double e0 =
        m.jacobi_energy(s[0].x[i], s[0].y[i], s[0].z[i], s[0].vx[i], s[0].vy[i], s[0].vz[i], 0.0);
    const double e1 =
        m.jacobi_energy(s[20].x[i], s[20].y[i], s[20].z[i], s[20].vx[i], s[20].vy[i], s[20].vz[i], angle);
    rel.push_back(std::fabs(e1 - e0) / std::fabs(e0));
  }
  std::sort(rel.begin(), rel.end());
  // Measured with 64 steps per orbit: median 4.5e-5, 99th percentile
  // 3.5e-4 (second order: 32 steps give 4x more); bounds 2x those.
  CHECK(rel[rel.size() / 2] < 1.0e-4);
  CHECK(rel[rel.size() * 99 / 100] < 7.0e-4);
  // The test can fail: with the bar's angle wrong by 10 deg, E_J changes.
  const double e_wrong = m.jacobi_energy(s[20].x[0], s[20].y[0], s[20].z[0], s[20].vx[0], s[20].vy[0],
                                         s[20].vz[0], angle + 0.17);
  CHECK(e_wrong !=
        m.jacobi_energy(s[20].x[0], s[20].y[0], s[20].z[0], s[20].vx[0], s[20].vy[0], s[20].vz[0], angle));
}

TEST_CASE("response galaxy: the density turns at the bar potential's pattern speed", "[response][property]") {
  // The m = 2 phase of the particles inside 4 kpc, snapshot by snapshot: the
  // bar turns Omega_b * 0.02 Gyr = 0.74 rad of m = 2 phase per step, less
  // than the pi/2 of phase ambiguity, so it unwraps; the pattern speed is
  // the phase advanced over 0.4 Gyr (three turns of the bar).
  const auto& s = series();
  const double gyr = twcore::units::per_gyr_per_kms_per_kpc;
  std::vector<double> phase;
  double unwrapped = 0.0, previous = 0.0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const double q = 0.5 * std::arg(fourier(s[k], 2, 0.0, 4.0).first);
    if (k > 0) {
      double d = q - previous;
      while (d > 0.5 * pi) d -= pi;
      while (d < -0.5 * pi) d += pi;
      unwrapped += d;
    }
    previous = q;
    phase.push_back(unwrapped);
  }
  const double omega_b = mock::ResponseModel(response_params(1)).pattern_speed();
  const double measured = phase.back() / (kSpacing * 20 * gyr);
  CAPTURE(measured, omega_b);
  // Measured over seeds 1-4 with 5e4 particles: 36.24-36.32 (0.1% scatter,
  // finite-N fluctuation of the phase); 1% allows 3e4 particles.
  CHECK_THAT(measured, WithinRel(omega_b, 0.01));
  // Two snapshots 0.04 Gyr apart alone: 35.9-36.9 over those seeds; 5%.
  CHECK_THAT(phase[2] / (2 * kSpacing * gyr), WithinRel(omega_b, 0.05));
  // At the end of the integration the bar lies along +x (the disk frame).
  CHECK_THAT(0.5 * std::arg(fourier(s[0], 2, 0.0, 4.0).first), WithinAbs(0.0, 0.05));
}

TEST_CASE("response galaxy: orbits give m = 4 isophotes and a perpendicular response beyond corotation",
          "[response][property]") {
  // 1e5 particles: the outer response weakens as the disk phase-mixes (A2
  // at 7-10 kpc 0.12 after a 1 Gyr settle, 0.081 after the default 3, 4.5
  // noise amplitudes at 3e4 particles); ~7 s of CPU.
  static const mock::ParticleSet s = mock::ResponseModel(response_params(100000)).sample();
  // Fourier amplitudes |sum e^{i m theta}| / n of an axisymmetric sample
  // have rms 1/sqrt(n); each check below is >= 5 of those.
  auto amp = [&](int m, double r0, double r1) {
    const auto [sum, n] = fourier(s, m, r0, r1);
    return std::pair{std::abs(sum) / n, 1.0 / std::sqrt(n)};
  };
  // The bar (2-4 kpc): a strong m = 2 along +x.
  const auto bar = amp(2, 2.0, 4.0);
  CHECK(bar.first > 0.2);
  CHECK_THAT(0.5 * std::arg(fourier(s, 2, 2.0, 4.0).first), WithinAbs(0.0, 0.05));
  // Non-elliptical isophotes: an m = 4 term (measured 0.12 inside 2 kpc);
  // the kinematic model's density has none.
  const auto inner4 = amp(4, 0.0, 2.0);
  CHECK(inner4.first > 5.0 * inner4.second);
  // Beyond corotation (5.5 kpc), between it and the outer Lindblad
  // resonance, orbits are elongated across the bar: the m = 2 response of
  // 7-10 kpc is perpendicular to it (measured A2 0.12 at -83 deg after a
  // 1 Gyr settle).
  const auto outer = amp(2, 7.0, 10.0);
  CHECK(outer.first > 5.0 * outer.second);
  const double outer_phase = 0.5 * std::arg(fourier(s, 2, 7.0, 10.0).first);
  CHECK(std::fabs(outer_phase) > 0.5 * pi - 0.35);  // within 20 deg of perpendicular
}

TEST_CASE("response galaxy: reproducible, the same on 1 and 2 threads; masses and types", "[response]") {
  const mock::ResponseModel m(response_params(3000));
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const mock::ParticleSet a = m.sample();
  omp_set_num_threads(2);
  const mock::ParticleSet b = m.sample();
  omp_set_num_threads(saved);
  REQUIRE(a.size() == 3000);
  CHECK(a.x == b.x);
  CHECK(a.vy == b.vy);
  CHECK(a.z == b.z);
  double mass = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    mass += a.mass[i];
    CHECK(a.type[i] == 2);
  }
  CHECK_THAT(mass, WithinRel(m.params().disk_mass_msun, 1e-6));  // float masses
  mock::GalaxyModelParams other = m.params();
  other.seed = 2;
  CHECK(mock::ResponseModel(other).sample().x != a.x);
  // sample_builtin_galaxy dispatches on model.kind.
  CHECK(mock::sample_builtin_galaxy(m.params()).x == a.x);
}

TEST_CASE("response galaxy: bad parameters and times are refused with the key", "[response][input]") {
  auto expect_error = [](auto modify, const std::string& fragment) {
    mock::GalaxyModelParams p = response_params(10);
    modify(p);
    CHECK_THROWS_WITH(mock::ResponseModel{p}, Contains(fragment));
  };
  expect_error([](auto& p) { p.response.bar_strength = 1.5; }, "model.response.bar_strength = 1.5");
  expect_error([](auto& p) { p.response.bar_radius_kpc = 0.0; }, "model.response.bar_radius_kpc = 0");
  expect_error([](auto& p) { p.response.steps_per_orbit = 8; }, "model.response.steps_per_orbit = 8");
  expect_error([](auto& p) { p.response.settle_gyr = -1.0; }, "model.response.settle_gyr = -1");
  expect_error([](auto& p) { p.spiral.enabled = true; }, "model.spiral.enabled = true: must be false when");
  expect_error([](auto& p) { p.kind = mock::ModelKind::kinematic; }, "model.kind must be response");
  CHECK_THROWS_WITH(mock::GalaxyModel{response_params(10)}, Contains("use mock::ResponseModel"));
  const mock::ResponseModel m(response_params(10));
  CHECK_THROWS_WITH(m.sample_at({0.1, 0.05}), Contains("ascending"));
  CHECK_THROWS_WITH(m.sample_at({-1.0}), Contains("in [0, 100] Gyr"));
  CHECK_THROWS_WITH(m.sample_at({1.0e9}), Contains("in [0, 100] Gyr"));
}
