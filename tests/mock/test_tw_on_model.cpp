// TW on mock's built-in galaxy where the test needs mock itself: the
// footprint comparison uses mock::recast_to_major_axis, and the two-pattern
// identity uses the model's second (spiral) population and its pattern speed.
// Moved from tests/twcore, which builds against twcore alone (its own
// analytic maps: tests/twcore/analytic_bar_maps.hpp).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "mock/recast.hpp"
#include "tw_test_maps.hpp"
#include "twcore/bar_region.hpp"
#include "twcore/tw_method.hpp"

using Catch::Matchers::WithinRel;
using namespace twcore;

namespace {
constexpr double omega_b = 36.3;
}

TEST_CASE("footprints on grids rotated to PA_disk 0-90: exact < 0.5%, irregular scatters more, recast less",
          "[tw][analytic][footprint]") {
  const mock::GalaxyModel model(tw_test::bar_params());
  auto spread = [](const std::vector<double>& v) {
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    return (*hi - *lo) / omega_b;
  };
  std::vector<double> exact, irregular, recast;
  for (double pa = 0.0; pa <= 90.0; pa += 15.0) {
    const MapSet maps = tw_test::model_maps(model, 45.0, 45.0, pa);
    TwOptions o;
    o.footprint = SlitFootprint::exact;
    exact.push_back(*measure_tw(maps, o).method("tw_average")->omega_p);
    o.footprint = SlitFootprint::irregular;
    irregular.push_back(*measure_tw(maps, o).method("tw_average")->omega_p);
    o.footprint = SlitFootprint::aligned;
    recast.push_back(*measure_tw(mock::recast_to_major_axis(maps), o).method("tw_average")->omega_p);
  }
  INFO("spread exact " << spread(exact) << " irregular " << spread(irregular) << " recast "
                       << spread(recast));
  CHECK(spread(exact) < 5e-3);
  CHECK(spread(irregular) > 2.0 * spread(exact));
  // The paper's Fig. 11 finding: recasting scatters less than irregular slits.
  CHECK(spread(recast) < spread(irregular));
}

TEST_CASE("two patterns: each slit's Omega_p is the X Sigma-weighted mixture of the two speeds",
          "[tw][analytic][two-pattern]") {
  const mock::GalaxyModel model(tw_test::two_pattern_params());
  const double om1 = model.pattern_speed(0), om2 = model.pattern_speed(1);
  TwOptions o;
  o.slits = SlitSelection::all;
  o.xc_vsys.mode = twcore::XcVsysMode::fixed;  // the maps are centred; the identity is about the integrals
  const TwResult total = measure_tw(tw_test::model_maps(model, 45.0, 45.0), o);
  const TwResult pop1 = measure_tw(tw_test::model_maps(model, 45.0, 45.0, 90.0, 0.0, 0), o);
  const TwResult pop2 = measure_tw(tw_test::model_maps(model, 45.0, 45.0, 90.0, 0.0, 1), o);
  REQUIRE(total.slits.size() == pop1.slits.size());
  int checked = 0, differ = 0;
  for (std::size_t k = 0; k < total.slits.size(); ++k) {
    const auto& s = total.slits[k];
    if (!s.omega_p) continue;
    const auto mix = omega_mixture(pop1.slits[k].sum_x_sigma, om1, pop2.slits[k].sum_x_sigma, om2);
    REQUIRE(mix);
    INFO("slit " << k << " omega " << *s.omega_p << " mixture " << *mix);
    // Exact identity up to map quadrature; 1% is the bound.
    CHECK_THAT(*s.omega_p, WithinRel(*mix, 1e-2));
    // The paper's Eq. 8 approximation weights by flux instead: far off here
    // in the outer slits, where the bar population has flux but no X Sigma.
    const double f1 = pop1.slits[k].sum_sigma, f2 = pop2.slits[k].sum_sigma;
    if (std::fabs((om1 * f1 + om2 * f2) / (f1 + f2) - *mix) > 0.05 * *mix) ++differ;
    ++checked;
  }
  CHECK(checked >= 20);
  CHECK(differ > 0);
  // The two-pattern fit separates the inner and outer slopes.
  REQUIRE(total.two_pattern.omega_inner);
  REQUIRE(total.two_pattern.omega_outer);
  CHECK(*total.two_pattern.omega_outer < *total.two_pattern.omega_inner);
  CHECK(std::fabs(*total.two_pattern.omega_outer - om2) < std::fabs(*total.two_pattern.omega_outer - om1));
}
