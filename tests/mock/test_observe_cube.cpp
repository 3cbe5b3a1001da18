// LOSVD cube mode: collapse = flux map, first moment = velocity map within
// the channel discretisation, Gaussian fits, dropped particles, threads.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "mock/cube.hpp"
#include "mock/observe.hpp"

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using namespace mock;

namespace {

// Thick rotating disk, |V_los| well inside the default +-600 km/s.
ParticleSet rotating_disk(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  ParticleSet p;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = 8.0 * std::sqrt(u(rng)), a = 6.283185307179586 * u(rng);
    const double v = 200.0 * r / (r + 1.0);
    p.push_back(static_cast<float>(r * std::cos(a)), static_cast<float>(r * std::sin(a)),
                static_cast<float>(0.2 * g(rng)), static_cast<float>(-v * std::sin(a) + 40.0 * g(rng)),
                static_cast<float>(v * std::cos(a) + 40.0 * g(rng)), static_cast<float>(30.0 * g(rng)),
                static_cast<float>(1.0 + u(rng)), 2);
  }
  return p;
}

double peak(const twcore::Image& im) {
  double m = 0.0;
  for (const double v : im.values()) m = std::max(m, v);
  return m;
}

}  // namespace

TEST_CASE("collapsing the cube gives the flux map; its first moment the velocity map", "[analytic][cube]") {
  const ParticleSet p = rotating_disk(100000, 21);
  PsfConvolver conv({false, 1});
  for (const DepositScheme s : {DepositScheme::ngp, DepositScheme::cic}) {
    for (const double fwhm : {0.0, 2.0}) {
      ObservationOptions opt;
      opt.deposit = s;
      opt.psf.fwhm_arcsec = fwhm;
      opt.cube.enabled = true;
      opt.cube.channel_kms = 20.0;
      const twcore::MapSet m = observe(p, ViewParams{40.0, 60.0, 90.0, 0.0}, opt, conv);
      REQUIRE(m.losvd);
      CHECK(m.losvd->nchan == 60);
      CHECK(m.losvd->v_min_kms == -600.0);
      const CubeMoments mom = cube_moments(*m.losvd);
      const double pk = peak(m.flux);
      for (std::size_t i = 0; i < m.flux.size(); ++i) {
        // Same particles, same cells, same linear PSF + rebin: only rounding
        // differs (fixed-point vs double sums, FFT per channel ~1e-15 of the peak).
        REQUIRE_THAT(mom.flux.values()[i], WithinAbs(m.flux.values()[i], 1e-10 * pk));
        if (m.mask[i] == 0 || m.flux.values()[i] < 1e-6 * pk) continue;
        // Every particle is within half a channel of its channel centre, and the
        // PSF weights are positive: the means differ by at most half a channel.
        REQUIRE(std::fabs(mom.velocity.values()[i] - m.velocity.values()[i]) <=
                0.5 * opt.cube.channel_kms + 1e-9);
      }
    }
  }
}

TEST_CASE("cube moments are exact for velocities at channel centres", "[analytic][cube]") {
  // Face-on, V_los = v_z exactly; v_z on channel centres (-595, -585, ... km/s).
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::uniform_int_distribution<int> ch(30, 89);
  ParticleSet p;
  for (int k = 0; k < 50000; ++k) {
    p.push_back(static_cast<float>(u(rng)), static_cast<float>(u(rng)), 0.0f, 0.0f, 0.0f,
                static_cast<float>(-595.0 + 10.0 * ch(rng)), 1.0f, 2);
  }
  ObservationOptions opt;
  opt.psf.type = PsfType::none;
  opt.dispersion = true;
  opt.cube.enabled = true;
  PsfConvolver conv({false, 1});
  const twcore::MapSet m = observe(p, ViewParams{0.0, 0.0, 90.0, 0.0}, opt, conv);
  const CubeMoments mom = cube_moments(*m.losvd);
  int n = 0;
  for (std::size_t i = 0; i < m.flux.size(); ++i) {
    if (m.mask[i] == 0) continue;
    ++n;
    // Sums of a few hundred terms of ~500 km/s: rounding ~1e-13 km/s.
    REQUIRE_THAT(mom.velocity.values()[i], WithinAbs(m.velocity.values()[i], 1e-9));
    REQUIRE_THAT(mom.dispersion.values()[i], WithinAbs(m.dispersion->values()[i], 1e-6));
  }
  CHECK(n > 900);
}

TEST_CASE("Gaussian fits recover a Gaussian LOSVD", "[analytic][cube]") {
  twcore::LosvdCube c;
  c.nx = 3;
  c.ny = 2;
  c.nchan = 80;
  c.channel_kms = 10.0;
  c.v_min_kms = -400.0;
  c.data.assign(static_cast<std::size_t>(c.nx * c.ny * c.nchan), 0.0);
  const double f = 2.5, v0 = 37.3, s = 55.0;
  for (int ic = 0; ic < c.nchan; ++ic) {
    const double lo = c.v_min_kms + ic * c.channel_kms, hi = lo + c.channel_kms;
    c(1, 1, ic) =
        f * 0.5 * (std::erf((hi - v0) / (s * std::sqrt(2.0))) - std::erf((lo - v0) / (s * std::sqrt(2.0))));
    c(2, 0, ic) =
        0.5 * f * 0.5 *
        (std::erf((hi + 100.0) / (20.0 * std::sqrt(2.0))) - std::erf((lo + 100.0) / (20.0 * std::sqrt(2.0))));
  }
  const GaussianFitMaps g = fit_gaussian_losvd(c);
  // The model is exact: least squares converge to the generating parameters.
  CHECK(g.mask[g.flux.index(1, 1)] == 1);
  CHECK_THAT(g.velocity(1, 1), WithinAbs(v0, 1e-6));
  CHECK_THAT(g.dispersion(1, 1), WithinRel(s, 1e-8));
  CHECK_THAT(g.flux(1, 1), WithinRel(f, 1e-8));
  CHECK_THAT(g.velocity(2, 0), WithinAbs(-100.0, 1e-6));
  CHECK_THAT(g.dispersion(2, 0), WithinRel(20.0, 1e-8));
  CHECK(g.mask[g.flux.index(0, 0)] == 0);  // empty spaxel
  CHECK(g.velocity(0, 0) == 0.0);
}

TEST_CASE("cube: particles beyond the channels are dropped and counted; threads agree", "[property][cube]") {
  const ParticleSet disk = rotating_disk(40000, 4);
  ParticleSet p = disk;
  p.push_back(0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 700.0f, 5.0f, 2);
  p.push_back(0.0f, 0.0f, 0.0f, 0.0f, 0.0f, -601.0f, 5.0f, 2);
  const FineGrid grid = make_fine_grid(ObservationOptions{});
  CubeOptions cube;
  cube.enabled = true;
  PsfOptions psf;
  psf.fwhm_arcsec = 1.0;
  PsfConvolver conv({false, 1});
  CubeStats st;
  omp_set_num_threads(1);
  const twcore::LosvdCube one =
      observe_cube(p, ViewParams{0.0, 0.0, 90.0, 0.0}, grid, DepositScheme::cic, cube, psf, conv, &st);
  CHECK(st.n_outside_channels == 2);
  CHECK(st.n_outside_grid == 0);
  omp_set_num_threads(2);
  const twcore::LosvdCube two =
      observe_cube(p, ViewParams{0.0, 0.0, 90.0, 0.0}, grid, DepositScheme::cic, cube, psf, conv);
  CHECK(one.data == two.data);
  // Dropped: the cube is the disk's alone, bit for bit (the fixed-point
  // deposit does not depend on which other particles were summed).
  const twcore::LosvdCube alone =
      observe_cube(disk, ViewParams{0.0, 0.0, 90.0, 0.0}, grid, DepositScheme::cic, cube, psf, conv);
  CHECK(one.data == alone.data);
}
