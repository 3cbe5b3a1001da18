// Paper Sect. 4.3 (spatial binning), like for like with its Fig. 10: the
// relative error of TW averaging against the true pattern speed as a function
// of the number of Voronoi bins, on noisy mocks of the paper's 20 x 20 kpc
// field, with the S/N in ADU (the paper's bin-count scale, docs/BINNING.md).
// And the sign of the bias of severe binning, which follows Omega_b against
// the binned disk's rotation (docs/BINNING.md, "Why binning biases TW").
#include <catch2/catch.hpp>
#include <cmath>
#include <map>

#include "mock/photometry.hpp"
#include "mock/voronoi.hpp"
#include "science_support.hpp"

using namespace science;

namespace {

// The paper's binned maps: 20 kpc field, 2" seeing, photometric noise.
mock::ObservationOptions binning_observation(unsigned long long noise_seed) {
  mock::ObservationOptions o = paper_observation();
  o.fov_kpc = 20.0;
  o.noise.enabled = true;
  o.noise.seed = noise_seed;
  o.binning.counts = mock::PoissonCounts::adu;
  return o;
}

struct Binned {
  int n_bins = 0;  // 0 = unbinned
  std::optional<double> omega;
};

// TW averaging on one noisy mock, unbinned and binned to each target (the
// same noise realisation for every target, as the campaign pairs them).
std::vector<Binned> binning_curve(const mock::ParticleSet& p, double phi, double incl,
                                  unsigned long long noise_seed, const std::vector<double>& targets) {
  mock::ObservationOptions o = binning_observation(noise_seed);
  twcore::MapSet maps = view_maps(p, view(phi, incl), o);
  mock::apply_photometry(maps, o.noise);
  std::vector<Binned> out;
  out.push_back({0, omega(twcore::measure_tw_core(maps, paper_tw(phi)), "tw_average")});
  for (const double target : targets) {
    twcore::MapSet b = maps;
    o.binning.target_sn = target;
    const int n = mock::voronoi_bin_maps(b, o.binning, o.noise).n_bins();
    out.push_back({n, omega(twcore::measure_tw_core(b, paper_tw(phi)), "tw_average")});
  }
  return out;
}

// 1e6 particles of the default galaxy with pattern speed `omega_bar`.
const mock::ParticleSet& galaxy(unsigned long long seed, double omega_bar) {
  static std::map<std::pair<unsigned long long, double>, std::unique_ptr<mock::ParticleSet>> cache;
  auto& slot = cache[{seed, omega_bar}];
  if (!slot) {
    mock::GalaxyModelParams params = model_params({});
    params.seed = seed;
    params.omega_bar_kms_kpc = omega_bar;
    slot = std::make_unique<mock::ParticleSet>(mock::GalaxyModel(params).sample());
  }
  return *slot;
}

}  // namespace

TEST_CASE("binning: TW averaging against Omega_int over the number of bins (paper Fig. 10)",
          "[.][science][binning]") {
  // The paper's S/N targets of its Fig. 9 (50, 100, 150, 200 -> 516, 142,
  // 64, 36 bins at phi 45, i 45).
  const std::vector<double> targets = {50.0, 100.0, 150.0, 200.0};
  for (const auto& [phi, incl] : std::vector<std::pair<double, double>>{{45.0, 45.0}, {135.0, 60.0}}) {
    std::vector<std::vector<double>> err(targets.size() + 1);
    std::vector<double> bins(targets.size() + 1, 0.0);
    for (const auto seed : noise_seeds()) {
      const auto curve = binning_curve(particles({seed}), phi, incl, 1000 + seed, targets);
      for (std::size_t k = 0; k < curve.size(); ++k) {
        REQUIRE(curve[k].omega);
        err[k].push_back(*curve[k].omega / omega_b - 1.0);
        bins[k] += curve[k].n_bins / static_cast<double>(noise_seeds().size());
      }
    }
    for (std::size_t k = 0; k < err.size(); ++k) {
      const double se = stddev(err[k]) / std::sqrt(static_cast<double>(err[k].size()));
      report("binning phi %.0f i %.0f target S/N %.0f (ADU): %.0f bins, TW averaging error %+.4f +- %.4f",
             phi, incl, k == 0 ? 0.0 : targets[k - 1], bins[k], mean(err[k]), se);
    }
    if (phi == 45.0) {
      // The S/N scale: with Poisson counts in ADU, the paper's S/N 50 gives
      // its 516 bins to within 25% (measured 501; the galaxies' light
      // differs in detail). In electrons it would be ~3.5x as many.
      CHECK(std::fabs(bins[1] / 516.0 - 1.0) < 0.25);
    }
    // Paper: no effect with >~ 200 bins. Paired with the unbinned mock of
    // the same noise: within 3% (the paper's "few per cent") + 3 SE.
    for (std::size_t k = 1; k < err.size(); ++k) {
      if (bins[k] < 200.0) continue;
      std::vector<double> d;
      for (std::size_t s = 0; s < err[k].size(); ++s) d.push_back(err[k][s] - err[0][s]);
      CHECK(std::fabs(mean(d)) < 0.03 + 3.0 * stddev(d) / std::sqrt(static_cast<double>(d.size())));
    }
  }
}

TEST_CASE("binning: a slow pattern is pulled up, a fast one less or down (bias vs Omega_b)",
          "[.][science][binning]") {
  // Same rotation curve and density, four pattern speeds. With one seed the
  // particle positions, the noisy flux and so the bins are the same for every
  // Omega_b (only the velocities change), so the bias of one seed is compared
  // across Omega_b without bin-geometry noise. The binned disk carries its own
  // rotation across slits (docs/BINNING.md): bias = (1 - s)(Omega* - Omega_b).
  // S/N 100 in ADU (~120 bins), where that term dominates TW fitting.
  const std::vector<double> omegas = {20.0, 36.3, 60.0, 90.0};
  std::map<std::string, std::map<double, std::vector<double>>> bias;  // method -> Omega_b -> per seed
  for (const double ob : omegas) {
    for (const auto seed : noise_seeds()) {
      mock::ObservationOptions o = binning_observation(1000 + seed);
      twcore::MapSet maps = view_maps(galaxy(seed, ob), view(45.0, 45.0), o);
      mock::apply_photometry(maps, o.noise);
      const twcore::TwResult r0 = twcore::measure_tw_core(maps, paper_tw(45.0));
      o.binning.target_sn = 100.0;
      mock::voronoi_bin_maps(maps, o.binning, o.noise);
      const twcore::TwResult r1 = twcore::measure_tw_core(maps, paper_tw(45.0));
      for (const std::string m : {"tw_average", "tw_fit"}) {
        REQUIRE(omega(r0, m));
        REQUIRE(omega(r1, m));
        bias[m][ob].push_back((*omega(r1, m) - *omega(r0, m)) / ob);  // paired with the unbinned mock
      }
    }
  }
  for (const auto& [m, by_omega] : bias)
    for (const auto& [ob, b] : by_omega)
      report("binning bias at S/N 100 (ADU), phi 45 i 45, Omega_b %.1f: %s %+.4f +- %.4f", ob, m.c_str(),
             mean(b), stddev(b) / std::sqrt(static_cast<double>(b.size())));
  const auto& fit = bias["tw_fit"];
  const double se20 = stddev(fit.at(20.0)) / std::sqrt(static_cast<double>(fit.at(20.0).size()));
  std::vector<double> drop;  // per seed: bias at 20 minus bias at 90
  for (std::size_t k = 0; k < fit.at(20.0).size(); ++k) drop.push_back(fit.at(20.0)[k] - fit.at(90.0)[k]);
  CHECK(mean(fit.at(20.0)) > 3.0 * se20);
  CHECK(mean(drop) > 3.0 * stddev(drop) / std::sqrt(static_cast<double>(drop.size())));
}
