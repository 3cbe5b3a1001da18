// Paper Sect. 4.1 (convergence figure): with bar streaming, Omega_p converges
// at a shorter half-length than the two TW integrals separately; without it
// the model's TW identity holds on every slit length.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "science_support.hpp"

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
};

// Convergence distances of the used slits of five views at i = 45 deg, with
// radial streaming eps = 1 along the bar (docs/MODEL.md), computed once.
const Distances& streaming_distances() {
  static const Distances d = [] {
    Distances out;
    SampleKey k;
    k.bar_streaming = 1.0;
    for (const double phi : {30.0, 45.0, 60.0, 120.0, 150.0}) {
      const twcore::MapSet maps = view_maps(particles(k), view(phi, 45.0));
      const twcore::TwResult r = twcore::measure_tw(maps, paper_tw(phi));
      for (const auto& s : r.slits) {
        if (!s.used || !s.converge_dist_kpc || !s.converge_dist_num_kpc || !s.converge_dist_den_kpc) continue;
        out.omega.push_back(*s.converge_dist_kpc);
        out.num.push_back(*s.converge_dist_num_kpc);
        out.den.push_back(*s.converge_dist_den_kpc);
      }
      const auto w = omega(r, "tw_average");
      report("convergence phi %.0f i 45 streaming 1: tw_average %.3f", phi, w ? *w : 0.0);
    }
    report(
        "convergence (streaming 1, %zu slits): median distance Omega_p %.2f kpc, int V Sigma %.2f kpc, "
        "int X Sigma %.2f kpc, max Omega_p %.2f kpc (bar half-length 4.6 kpc)",
        out.omega.size(), median(out.omega), median(out.num), median(out.den),
        out.omega.empty() ? 0.0 : *std::max_element(out.omega.begin(), out.omega.end()));
    return out;
  }();
  return d;
}

}  // namespace

TEST_CASE("convergence: with bar streaming Omega_p converges within 1.2 bar half-lengths",
          "[.][science][convergence]") {
  const Distances& d = streaming_distances();
  REQUIRE(d.omega.size() >= 10);
  // Paper Sect. 4.1: Omega_p profiles converge by ~1.2 a_bar (a_bar = 4.6
  // kpc). Distances are sampled every ~0.2 kpc; no noise allowance needed at
  // 1e6 particles (the profile tolerance is 10%, noise per slit ~1%).
  CHECK(median(d.omega) < 1.2 * 4.6);
  CHECK(*std::max_element(d.omega.begin(), d.omega.end()) < 1.2 * 4.6);
}

// Marked [!mayfail]: the built-in galaxy does not reproduce this. Its m = 2
// perturbation ends at the bar end (A(R) = 0 beyond a_bar, docs/MODEL.md), so
// both integrals settle where the slit leaves the bar (median 3.2 and 3.6
// kpc), and streaming (eps = 1, 2, 3 tried) only delays Omega_p (3.4, 3.8,
// 4.0 kpc). In the paper's N-body disk the integrals converge at ~8 kpc
// (outer disk structure beyond the bar), while the ratio settles by ~1.2
// a_bar. A model limitation, not a TW bug (docs/VALIDATION.md).
TEST_CASE("convergence: with bar streaming Omega_p converges before the two integrals (paper's finding)",
          "[.][science][convergence][!mayfail]") {
  const Distances& d = streaming_distances();
  REQUIRE(d.omega.size() >= 10);
  CHECK(median(d.omega) < median(d.num));
  CHECK(median(d.omega) < median(d.den));
}
