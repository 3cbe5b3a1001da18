// Paper Sect. 4.1 (convergence figure): on the galaxy of
// configs/paper/convergence.yaml (bar streaming and a co-rotating m = 2 to
// 8 kpc), Omega_p converges at a shorter half-length than the two TW
// integrals separately; without streaming the model's TW identity holds on
// every slit length.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "pipelines/config_loader.hpp"
#include "science_support.hpp"
#include "test_support.hpp"
#include "twcore/units.hpp"

using namespace science;

TEST_CASE("convergence: without streaming Omega_p is exact at every slit length (analytic maps)",
          "[.][science][convergence]") {
  const mock::GalaxyModel model(model_params({}));
  mock::AnalyticGrid grid;
  grid.nx = grid.ny = 125;  // 24 kpc at 100 Mpc, as the particle mocks
  // Point sampling: the TW integrand is then exactly odd in X on every row
  // (sub-spaxel averaging would pair exact V Sigma integrals with X at the
  // spaxel centre, a quadrature error of up to 10% on the shortest slits).
  grid.supersample = 1;
  const twcore::MapSet maps = model.analytic_maps(view(45.0, 45.0), grid);
  twcore::TwOptions t = paper_tw(45.0);
  t.xc_vsys.mode = twcore::XcVsysMode::fixed;  // the analytic maps are centred exactly
  const twcore::TwResult r = twcore::measure_tw(maps, t);
  int n = 0;
  for (const auto& s : r.slits) {
    if (!s.used) continue;
    for (const auto& pt : s.profile) {
      if (!pt.omega_p) continue;
      ++n;
      // Exact to rounding (docs/MODEL.md: ~4e-15); 1e-9 allows sums of
      // ~1e4 terms cancelling to the small <X> of the shortest slits.
      CHECK_THAT(*pt.omega_p, Catch::Matchers::WithinRel(omega_b, 1e-9));
    }
  }
  CHECK(n > 50);
}

namespace {

struct Distances {
  std::vector<double> omega, num, den;
  std::vector<double> omega_minus_projected_bar;  // per view: median Omega_p distance - projected a_bar
};

// Convergence distances of the inner slits of five views at i = 45 deg
// (paper Sect. 4.1 uses its inner slits for the Omega_p statement), 2"
// seeing, 1e6 particles of `params`.
Distances distances(const mock::GalaxyModelParams& params, const char* label) {
  Distances out;
  const mock::ParticleSet p = mock::GalaxyModel(params).sample();
  const double a_bar = params.bar_half_length_kpc;
  for (const double phi : {30.0, 45.0, 60.0, 120.0, 150.0}) {
    const twcore::MapSet maps = view_maps(p, view(phi, 45.0));
    const twcore::TwResult r = twcore::measure_tw(maps, paper_tw(phi));
    std::vector<double> view_omega;
    for (const auto& s : r.slits) {
      if (!s.used || !s.converge_dist_kpc || !s.converge_dist_num_kpc || !s.converge_dist_den_kpc) continue;
      out.omega.push_back(*s.converge_dist_kpc);
      view_omega.push_back(*s.converge_dist_kpc);
      out.num.push_back(*s.converge_dist_num_kpc);
      out.den.push_back(*s.converge_dist_den_kpc);
    }
    // The bar's projected half-length on the sky: its end (a cos phi, a sin phi cos i).
    const double ph = twcore::units::deg_to_rad(phi), ci = std::cos(twcore::units::deg_to_rad(45.0));
    const double projected = a_bar * std::hypot(std::cos(ph), std::sin(ph) * ci);
    out.omega_minus_projected_bar.push_back(median(view_omega) - projected);
    const auto w = omega(r, "tw_average");
    report(
        "convergence (%s) phi %.0f i 45: tw_average %.3f, median Omega_p distance %.2f kpc, projected bar "
        "half-length %.2f kpc",
        label, phi, w ? *w : 0.0, median(view_omega), projected);
  }
  report(
      "convergence (%s, %zu slits): median distance Omega_p %.2f kpc, int V Sigma %.2f kpc, int X Sigma %.2f "
      "kpc, max Omega_p %.2f kpc (paper: Omega_p ~3 kpc = 1.3 Re, integrals ~8 kpc)",
      label, out.omega.size(), median(out.omega), median(out.num), median(out.den),
      out.omega.empty() ? 0.0 : *std::max_element(out.omega.begin(), out.omega.end()));
  return out;
}

// The galaxy of configs/paper/convergence.yaml: bar streaming and a
// co-rotating m = 2 to 8 kpc (docs/MODEL.md), computed once.
const Distances& config_distances() {
  static const Distances d = [] {
    const auto c = pipelines::load_campaign_config(twmock_test::source_path("configs/paper/convergence.yaml"),
                                                   pipelines::ConfigOverrides{});
    REQUIRE(c.base.model.outer_m2.amplitude > 0.0);
    REQUIRE(c.base.model.bar_streaming > 0.0);
    return distances(c.base.model, "convergence.yaml: streaming + outer m = 2");
  }();
  return d;
}

}  // namespace

TEST_CASE("convergence: Omega_p converges within the projected bar half-length (paper ~3 kpc)",
          "[.][science][convergence]") {
  const Distances& d = config_distances();
  REQUIRE(d.omega.size() >= 10);
  // Paper Sect. 4.1: Omega_p converges by ~3 kpc (~1.3 Re), "slightly
  // shorter than the projected bar half-length"; that is tested view by
  // view. Distances are sampled every 0.2 kpc; no noise allowance at 1e6
  // particles (the profile band is 10%, the noise per slit ~1%).
  for (const double excess : d.omega_minus_projected_bar) CHECK(excess < 0.0);
}

// The paper's ordering (integrals ~8 kpc, Omega_p ~3 kpc) on the galaxy of
// configs/paper/convergence.yaml: the outer m = 2 keeps the integrals
// changing to ~5 kpc while Omega_p settles where the bar's streaming ends.
TEST_CASE("convergence: Omega_p converges before the two integrals (paper's finding)",
          "[.][science][convergence]") {
  const Distances& d = config_distances();
  REQUIRE(d.omega.size() >= 10);
  CHECK(median(d.omega) < median(d.num));
  CHECK(median(d.omega) < median(d.den));
}

// The mechanism: the integrals converge where the m = 2 ends. With the
// bar alone (A = 0 beyond a_bar) they settle inside the bar, with Omega_p,
// so the ordering needs the outer m = 2 (docs/VALIDATION.md).
TEST_CASE("convergence: the integrals converge where the m = 2 perturbation ends",
          "[.][science][convergence]") {
  mock::GalaxyModelParams bar_only = model_params({});
  bar_only.bar_streaming = 1.0;
  const Distances plain = distances(bar_only, "streaming 1, bar only");
  const Distances& extended = config_distances();
  const double a_bar = bar_only.bar_half_length_kpc;
  CHECK(median(plain.num) < a_bar);
  CHECK(median(plain.den) < a_bar);
  CHECK(median(extended.num) > a_bar);
  CHECK(median(extended.den) > a_bar);
}
