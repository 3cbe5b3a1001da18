// The intrinsic truth on the response galaxy (docs/MODEL.md): test particles
// in a bar potential turning at Omega_b = 36.3 km/s/kpc, whose axisymmetric
// part puts corotation at 5.52 kpc. Issue 25: the series' error covers the
// truth in at least 4 of 5 seeds (6 snapshots over 0.1 Gyr and 21 over 0.4
// Gyr), R_CR within 3% of the model's own. docs/INTRINSIC.md, "The
// response galaxy's series".
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "mock/intrinsic.hpp"
#include "mock/response_model.hpp"

using Catch::Matchers::WithinRel;

namespace {

constexpr double kOmegaB = 36.3;      // the defaults' Omega_b
constexpr double kCorotation = 5.52;  // sqrt((v_flat / Omega_b)^2 - r_turn^2), docs/MODEL.md

struct SeedResult {
  mock::SeriesFit six, all;
  double corotation_kpc = 0.0;
};

// 1e5 tracers of seed `seed`, settled `settle_gyr` in the steady bar, at
// 0, 0.02, ..., 0.4 Gyr after that: the series of the first six and of all
// 21 (one integration serves both).
SeedResult run_seed(unsigned seed, double settle_gyr) {
  mock::GalaxyModelParams p;
  p.kind = mock::ModelKind::response;
  p.n_particles = 100000;
  p.seed = seed;
  p.response.settle_gyr = settle_gyr;
  std::vector<double> later;
  for (int k = 0; k <= 20; ++k) later.push_back(0.02 * k);
  std::vector<mock::ParticleSet> snaps = mock::ResponseModel(p).sample_at(later);
  SeedResult out;
  for (const std::size_t n : {std::size_t{6}, snaps.size()}) {
    mock::IntrinsicSeries series{mock::IntrinsicOptions{}};
    for (std::size_t k = 0; k < n; ++k) series.add(snaps[k], later[k], "snap_" + std::to_string(k));
    const mock::IntrinsicReport r = series.finish(mock::PatternSpeedMethod::series);
    REQUIRE(r.series);
    (n == 6 ? out.six : out.all) = *r.series;
    if (n == 6) {
      REQUIRE(r.corotation);
      out.corotation_kpc = r.corotation->r_kpc;
    }
  }
  return out;
}

bool covers(const mock::SeriesFit& f) {
  return std::fabs(f.omega_kms_kpc - kOmegaB) < 2.0 * f.omega_err_kms_kpc;
}

}  // namespace

TEST_CASE("[science] the response galaxy at its default settle, phase-mixed: the series' error covers Omega_b, R_CR its own",
          "[.][science][intrinsic][response]") {
  // The default settle_gyr (3): after 1 Gyr the tracers' m = 2 still
  // librates about the potential's (the case below), the same in every seed.
  int six = 0, all = 0;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const SeedResult r = run_seed(seed, mock::ResponseParams{}.settle_gyr);
    INFO("seed " << seed << ": six " << r.six.omega_kms_kpc << " +- " << r.six.omega_err_kms_kpc << ", 21 "
                 << r.all.omega_kms_kpc << " +- " << r.all.omega_err_kms_kpc << ", R_CR "
                 << r.corotation_kpc);
    six += covers(r.six);
    all += covers(r.all);
    // Measured 5.52-5.56 (the Jeans-corrected curve of an orbit-made disk);
    // the goal is 3% (issue 25).
    CHECK_THAT(r.corotation_kpc, WithinRel(kCorotation, 0.03));
  }
  // Measured: six snapshots 36.17-36.29 +- 0.07-0.10 (5 of 5 within 2
  // errors), 21 snapshots 36.31-36.33 +- 0.01-0.08 (4 of 5). The goal: 4 of 5.
  CHECK(six >= 4);
  CHECK(all >= 4);
}

TEST_CASE("[science] the response galaxy after a 1 Gyr settle (the default before): a libration common to all seeds",
          "[.][science][intrinsic][response]") {
  // The mechanism of the default's bias: the series of every seed runs fast
  // by more than its error, which residuals cannot show (the tracers' m = 2
  // really turns faster over these 0.1 Gyr; the 21-snapshot span averages
  // part of it out): why the default settle_gyr is 3, not 1.
  int fast = 0;
  double mean = 0.0;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const SeedResult r = run_seed(seed, 1.0);
    INFO("seed " << seed << ": six " << r.six.omega_kms_kpc << " +- " << r.six.omega_err_kms_kpc);
    fast += r.six.omega_kms_kpc > kOmegaB + r.six.omega_err_kms_kpc;
    mean += r.six.omega_kms_kpc / 5.0;
  }
  // Measured 36.38-36.69 +- 0.06-0.08 (mean 36.53): every seed fast.
  CHECK(fast == 5);
  CHECK(mean > kOmegaB + 0.15);
}
