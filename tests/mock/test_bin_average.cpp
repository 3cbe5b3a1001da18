// What a Voronoi bin averages (BinAverage), the velocity weights' clipping of
// negative fluxes, and the mechanism of the binning bias of TW (paper Sect.
// 4.3; docs/BINNING.md, "Why binning biases TW"): on noise-free analytic maps
// of the built-in galaxy, with bins that depend on the flux only.
#include <catch2/catch.hpp>
#include <cmath>

#include "mock/galaxy_model.hpp"
#include "mock/voronoi.hpp"
#include "twcore/tw_method.hpp"

namespace {

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

// A 3 x 1 map in one bin: fluxes 1, 3 and -1, velocities 10, 20, 1000.
twcore::MapSet three_spaxels() {
  twcore::MapSet m;
  m.flux = twcore::Image(3, 1);
  m.velocity = twcore::Image(3, 1);
  m.flux_unit = "nanomaggy/spaxel";
  const double f[3] = {1.0, 3.0, -1.0}, v[3] = {10.0, 20.0, 1000.0};
  for (int i = 0; i < 3; ++i) {
    m.flux(i, 0) = f[i];
    m.velocity(i, 0) = v[i];
  }
  return m;
}

mock::VoronoiResult one_bin(int n) {
  mock::VoronoiResult r;
  r.bin_id.assign(static_cast<std::size_t>(n), 0);
  r.bins.resize(1);
  return r;
}

// The view of the binning test: phi 45, i 45, the paper's 20 kpc field,
// point-sampled (so unbinned TW is exact on every slit, docs/MODEL.md).
twcore::MapSet model_maps(const mock::GalaxyModelParams& p) {
  mock::AnalyticGrid g;
  g.nx = g.ny = 105;
  g.supersample = 1;
  return mock::GalaxyModel(p).analytic_maps(mock::ViewParams{45.0, 45.0, 90.0, 0.0}, g);
}

struct Tw {
  double average = 0.0;
  double fit = 0.0;
};
// Xc and Vsys fixed at the true centre: the binned measurement is then a
// linear function of the maps (what the affine test relies on).
Tw tw(const twcore::MapSet& maps) {
  twcore::TwOptions t;
  t.phi_bar_deg = 45.0;
  t.xc_vsys.mode = twcore::XcVsysMode::fixed;
  const twcore::TwResult r = twcore::measure_tw(maps, t);
  return {r.method("tw_average")->omega_p.value(), r.method("tw_fit")->omega_p.value()};
}

// Bins the maps at the paper's S/N on Poisson electrons of the noise-free
// flux (docs/BINNING.md), returning the binned copy.
twcore::MapSet binned(twcore::MapSet maps, double target_sn, mock::BinAverage average,
                      std::vector<int>* ids = nullptr) {
  mock::BinningOptions b;
  b.target_sn = target_sn;
  b.average = average;
  const mock::VoronoiResult r = mock::voronoi_bin_maps(maps, b, mock::NoiseOptions{});
  if (ids) *ids = r.bin_id;
  return maps;
}

}  // namespace

TEST_CASE("a bin averages both, only the flux or only the velocity", "[voronoi][property]") {
  // Velocity weights are max(F, 0): (1 * 10 + 3 * 20) / 4 = 17.5; the -1 spaxel
  // (with its wild V) gets no weight. The flux is the plain mean, 1, so the
  // bin's total flux is kept.
  auto both = three_spaxels();
  mock::apply_voronoi_bins(both, one_bin(3), mock::BinAverage::both);
  for (int i = 0; i < 3; ++i) {
    CHECK(both.flux(i, 0) == 1.0);
    CHECK(both.velocity(i, 0) == 17.5);
  }
  auto flux = three_spaxels();
  mock::apply_voronoi_bins(flux, one_bin(3), mock::BinAverage::flux);
  CHECK(flux.flux(2, 0) == 1.0);
  CHECK(flux.velocity(0, 0) == 10.0);
  CHECK(flux.velocity(2, 0) == 1000.0);
  auto vel = three_spaxels();
  mock::apply_voronoi_bins(vel, one_bin(3), mock::BinAverage::velocity);
  CHECK(vel.flux(1, 0) == 3.0);
  CHECK(vel.flux(2, 0) == -1.0);
  CHECK(vel.velocity(2, 0) == 17.5);
  CHECK(vel.n_bins.value() == 1);
  // A bin with no positive flux has no velocity: 0, never 0/0.
  auto dark = three_spaxels();
  for (int i = 0; i < 3; ++i) dark.flux(i, 0) = -1.0;
  mock::apply_voronoi_bins(dark, one_bin(3));
  CHECK(dark.velocity(0, 0) == 0.0);
}

TEST_CASE("binning bias: TW on binned maps is affine in Omega_b, the bias changes sign",
          "[voronoi][analytic][property]") {
  // The surface density does not depend on Omega_b, so neither do the bins;
  // the mean velocity is affine in Omega_b (docs/MODEL.md, Eq. 3), and so is
  // every binned TW sum. Binned Omega_TW = Omega* + s (Omega_b - Omega*):
  // the bar's pattern mixed with a component that does not depend on Omega_b,
  // the disk's own rotation carried across slits by the averaging.
  const std::vector<double> omegas = {20.0, 36.3, 60.0, 90.0};
  std::vector<Tw> bias;
  std::vector<int> ids0;
  for (const double ob : omegas) {
    mock::GalaxyModelParams p;
    p.omega_bar_kms_kpc = ob;
    const twcore::MapSet maps = model_maps(p);
    const Tw exact = tw(maps);
    // Point-sampled analytic maps: TW exact to rounding (docs/MODEL.md).
    CHECK_THAT(exact.average, WithinRel(ob, 1e-9));
    std::vector<int> ids;
    const Tw b = tw(binned(maps, 200.0, mock::BinAverage::both, &ids));
    if (ids0.empty()) ids0 = ids;
    CHECK(ids == ids0);  // the same bins for every Omega_b
    bias.push_back({b.average - ob, b.fit - ob});
  }
  for (const auto method : {&Tw::average, &Tw::fit}) {
    // The line through the first and last points predicts the middle two;
    // 1e-9 of Omega_b: rounding of the sums only.
    const double slope = (bias[3].*method - bias[0].*method) / (omegas[3] - omegas[0]);
    for (std::size_t k = 1; k < 3; ++k)
      CHECK_THAT(bias[k].*method, WithinAbs(bias[0].*method + slope * (omegas[k] - omegas[0]), 1e-9 * 90.0));
    // The sign: positive for a slow pattern, negative for a fast one
    // (measured at 144 bins: +3.2% / -3.8% averaging, +1.6% / -6.1% fitting,
    // for Omega_b = 20 / 90; docs/BINNING.md).
    CHECK(bias[0].*method > 0.0);
    CHECK(bias[3].*method < 0.0);
    CHECK(slope < 0.0);
  }
}

TEST_CASE("binning bias: a disk co-rotating with its pattern has none when only the flux is averaged",
          "[voronoi][analytic][property]") {
  // Omega_c(R) = Omega_b everywhere (a rigidly rotating disk: r_turn >> the
  // field, v_flat = Omega_b r_turn): the mean velocity is then Omega_b z x r,
  // V = Omega_b sin i X at every spaxel, whatever the density. Averaging the
  // flux alone keeps V = Omega_b sin i X at each spaxel, so each slit's
  // sum F V = Omega_b sin i sum F X exactly: the bias needs the disk to turn
  // relative to the pattern (Omega_c - Omega_b), carried across slits.
  mock::GalaxyModelParams rigid;
  rigid.r_turn_kpc = 1.0e4;
  rigid.v_flat_kms = rigid.omega_bar_kms_kpc * rigid.r_turn_kpc;
  const twcore::MapSet maps = model_maps(rigid);
  const Tw flux_only = tw(binned(maps, 200.0, mock::BinAverage::flux));
  // Omega_c(10 kpc) / Omega_c(0) - 1 = -5e-7 for this r_turn: 1e-6.
  CHECK_THAT(flux_only.average, WithinRel(rigid.omega_bar_kms_kpc, 1e-6));
  CHECK_THAT(flux_only.fit, WithinRel(rigid.omega_bar_kms_kpc, 1e-6));
  // The same flux-only averaging of the default disk (Omega_c from 88 to 21
  // km/s/kpc across the field) is biased.
  const Tw usual = tw(binned(model_maps(mock::GalaxyModelParams{}), 200.0, mock::BinAverage::flux));
  CHECK(std::fabs(usual.average / 36.3 - 1.0) > 1e-3);
}
