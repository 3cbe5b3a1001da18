// The radial TW (radial_tw.hpp) on analytic maps with a piecewise-constant
// Omega(R) (analytic_radial_maps.hpp: a bar at one speed inside a spiral at
// another, each continuity-exact), on the single-pattern bar maps, and on
// bad input.
#include <catch2/catch.hpp>
#include <cmath>

#include "analytic_bar_maps.hpp"
#include "analytic_radial_maps.hpp"
#include "twcore/error.hpp"
#include "twcore/tw_method.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using namespace twcore;

namespace {

TwOptions twr_options(std::vector<double> edges, RadialRegularisation reg = RadialRegularisation::none) {
  TwOptions o;
  o.methods = {TwMethod::tw_average, TwMethod::tw_fit, TwMethod::twr};
  o.slits = SlitSelection::all;
  o.twr.bins_kpc = std::move(edges);
  o.twr.regularisation = reg;
  return o;
}

// No number in the output is NaN or infinite; an undefined bin has none.
void check_finite(const RadialTwResult& r) {
  for (const auto& b : r.bins) {
    INFO("bin " << b.r_in_kpc << "-" << b.r_out_kpc << ": " << b.reason);
    if (b.omega_p) CHECK(std::isfinite(*b.omega_p));
    if (b.omega_err) CHECK(std::isfinite(*b.omega_err));
    if (b.status == TwStatus::undefined) CHECK_FALSE(b.omega_p);
    if (b.status != TwStatus::ok) CHECK_FALSE(b.reason.empty());
  }
  if (r.lambda) CHECK(std::isfinite(*r.lambda));
}

}  // namespace

TEST_CASE("TWR recovers a bar and a spiral at different speeds exactly", "[tw][twr][analytic]") {
  const tw_test::AnalyticTwoPattern g;
  for (const double phi : {30.0, 45.0, 60.0}) {
    for (const double incl : {30.0, 45.0, 60.0}) {
      INFO("phi_bar " << phi << " i " << incl);
      const MapSet maps = tw_test::two_pattern_maps(phi, incl);
      // Inner bins inside the bar (a = 4 kpc), outer bins over the spiral
      // (5-9 kpc); the edge at 4.5 kpc falls in the gap between them.
      TwOptions o = twr_options({0.0, 1.5, 3.0, 4.5, 6.0, 7.5, 9.0});
      o.xc_vsys.mode = XcVsysMode::fixed;
      const TwResult r = measure_tw(maps, o);
      REQUIRE(r.radial_tw);
      const RadialTwResult& t = *r.radial_tw;
      check_finite(t);
      CHECK(t.status == TwStatus::ok);
      CHECK(t.lambda_rule == "none");
      REQUIRE(t.bins.size() >= 6);
      int defined = 0;
      for (std::size_t j = 0; j < 6; ++j) {
        const RadialBin& b = t.bins[j];
        INFO("bin " << b.r_in_kpc << "-" << b.r_out_kpc << " " << b.reason);
        // At i = 60 few pairs cross the bar's light (at phi_bar = 30 only
        // two, for three bins inside it: the SVD's seventh singular value
        // is 2e-15 of the first): those bins are undefined, and say so.
        if (!b.omega_p) {
          CHECK(incl > 45.0);
          CHECK(b.status == TwStatus::undefined);
          CHECK_THAT(b.reason, Contains("under-determined"));
          continue;
        }
        ++defined;
        // Exact maps (point-sampled spaxels): the identity holds to rounding;
        // the bound is 1e-6.
        CHECK_THAT(*b.omega_p, WithinRel(b.r_out_kpc <= 4.5 ? g.omega_bar : g.omega_spiral, 1e-6));
        // No particles, no error maps: the least-squares error, flagged as untested.
        CHECK(b.status == TwStatus::flagged);
        CHECK(b.omega_err_method == "least_squares");
        CHECK_THAT(b.reason, Contains("least-squares covariance"));
        REQUIRE(b.resolution);
        CHECK_THAT(*b.resolution, WithinAbs(1.0, 1e-9));
      }
      CHECK(defined >= (incl <= 45.0 ? 6 : 3));
      // The light beyond the last edge is the disk's alone: no TW signal,
      // so that bin is under-determined and says so, with no number.
      if (t.bins.size() > 6) {
        CHECK(t.bins.back().status == TwStatus::undefined);
        CHECK_THAT(t.bins.back().reason, Contains("under-determined"));
      }
      // The single-speed TW sees a mixture of the two.
      const auto* fit = r.method("tw_fit");
      REQUIRE(fit);
      REQUIRE(fit->omega_p);
      CHECK(*fit->omega_p < g.omega_bar * 0.999);
      CHECK(*fit->omega_p > g.omega_spiral);
    }
  }
}

TEST_CASE("TWR with the centre and Vsys from the light, and on supersampled maps", "[tw][twr][analytic]") {
  const tw_test::AnalyticTwoPattern g;
  for (const int ss : {1, 4}) {
    INFO("supersample " << ss);
    const MapSet maps = tw_test::two_pattern_maps(45.0, 45.0, 101, ss);
    const TwResult r = measure_tw(maps, twr_options({0.0, 1.5, 3.0, 4.5, 6.0, 7.5, 9.0}));
    REQUIRE(r.radial_tw);
    check_finite(*r.radial_tw);
    for (std::size_t j = 0; j < 6; ++j) {
      const RadialBin& b = r.radial_tw->bins[j];
      REQUIRE(b.omega_p);
      // Point sampling: Xc from the light converges to 1e-9 spaxel, Vsys to
      // rounding (1e-6). 4x4 sub-pixels: the spaxel's X and R are not its
      // light's (quadrature; the spiral's bins, where the light is faint and
      // <X> small, are the most sensitive): 1%.
      CHECK_THAT(*b.omega_p,
                 WithinRel(b.r_out_kpc <= 4.5 ? g.omega_bar : g.omega_spiral, ss == 1 ? 1e-6 : 1e-2));
    }
  }
}

TEST_CASE("one TWR bin is TW fitting through the adopted Xc, Vsys", "[tw][twr][analytic]") {
  const MapSet maps = tw_test::bar_maps(45.0, 45.0);
  const TwResult r = measure_tw(maps, twr_options({0.0, 20.0}));
  REQUIRE(r.radial_tw);
  double sxx = 0.0, sxv = 0.0;
  for (const auto& s : r.slits) {
    if (!s.x_mean_kpc) continue;
    const double x = *s.x_mean_kpc - r.xc_vsys.xc_kpc, v = *s.v_mean_kms - r.xc_vsys.vsys_kms;
    sxx += x * x;
    sxv += x * v;
  }
  const RadialBin& b = r.radial_tw->bins.front();
  REQUIRE(b.omega_p);
  CHECK_THAT(*b.omega_p, WithinRel(sxv / sxx / r.sin_i, 1e-12));
  // A single rigid bar: that is Omega_b, to the maps' quadrature.
  CHECK_THAT(*b.omega_p, WithinRel(36.3, 1e-4));
}

TEST_CASE("TWR regularisation: GCV strength reported, undetermined bins marked", "[tw][twr][analytic]") {
  const tw_test::AnalyticTwoPattern g;
  const MapSet maps = tw_test::two_pattern_maps(45.0, 45.0);
  for (const auto reg : {RadialRegularisation::tikhonov, RadialRegularisation::constant,
                         RadialRegularisation::linear, RadialRegularisation::quadratic}) {
    INFO(to_string(reg));
    TwOptions o = twr_options({0.0, 1.5, 3.0, 4.5, 6.0, 7.5, 9.0}, reg);
    o.xc_vsys.mode = XcVsysMode::fixed;
    const TwResult r = measure_tw(maps, o);
    REQUIRE(r.radial_tw);
    const RadialTwResult& t = *r.radial_tw;
    check_finite(t);
    CHECK(t.lambda_rule == "gcv");
    REQUIRE(t.lambda);
    CHECK(*t.lambda > 0.0);
    CHECK(t.effective_dof > 0.0);
    // Exact data: GCV takes a weak penalty, and the determined bins stay
    // within 1% of their speeds.
    for (std::size_t j = 0; j < 6; ++j) {
      const RadialBin& b = t.bins[j];
      REQUIRE(b.omega_p);
      CHECK_THAT(*b.omega_p, WithinRel(b.r_out_kpc <= 4.5 ? g.omega_bar : g.omega_spiral, 1e-2));
    }
    // The disk-only bin beyond the spiral has a value only through the penalty.
    if (t.bins.size() > 6) {
      const RadialBin& last = t.bins.back();
      CHECK(last.status == TwStatus::flagged);
      CHECK_THAT(last.reason, Contains("regularisation-dominated") || Contains("set by the regularisation"));
    }
  }
  // A given strength is used and said so.
  TwOptions o = twr_options({0.0, 1.5, 3.0, 4.5, 6.0, 7.5, 9.0}, RadialRegularisation::constant);
  o.twr.lambda = 0.5;
  const TwResult r = measure_tw(maps, o);
  REQUIRE(r.radial_tw);
  CHECK(r.radial_tw->lambda_rule == "given");
  CHECK(*r.radial_tw->lambda == 0.5);
}

TEST_CASE("TWR bad input: a config error or a bin marked undefined with its reason", "[tw][twr][input]") {
  const MapSet maps = tw_test::two_pattern_maps(45.0, 45.0);
  SECTION("edges out of order, too few, negative: config errors") {
    CHECK_THROWS_WITH(measure_tw(maps, twr_options({0.0, 4.0, 3.0})),
                      Contains("tw.twr.bins_kpc = 3 after 4: edges must be strictly increasing"));
    CHECK_THROWS_WITH(measure_tw(maps, twr_options({4.0})),
                      Contains("tw.twr.bins_kpc") && Contains("at least two"));
    CHECK_THROWS_AS(measure_tw(maps, twr_options({-1.0, 4.0})), ConfigError);
    TwOptions o = twr_options({});
    o.twr.n_bins = 0;
    CHECK_THROWS_WITH(measure_tw(maps, o), Contains("tw.twr.n_bins = 0"));
  }
  SECTION("bins beyond the field: undefined, beyond the slits' reach") {
    const TwResult r = measure_tw(maps, twr_options({0.0, 4.5, 9.0, 30.0, 40.0}));
    REQUIRE(r.radial_tw);
    check_finite(*r.radial_tw);
    const RadialBin& far = r.radial_tw->bins.back();
    CHECK(far.r_in_kpc == 30.0);
    CHECK(far.status == TwStatus::undefined);
    CHECK_THAT(far.reason, Contains("beyond the slits' reach"));
  }
  SECTION("fewer slits than bins: under-determined bins undefined") {
    TwOptions o = twr_options({0.0, 1.0, 2.0, 3.0, 4.5, 6.0, 7.5, 9.0});
    o.slits = SlitSelection::list;
    o.slit_offsets_arcsec = {2.4, -2.4, 3.6};
    const TwResult r = measure_tw(maps, o);
    REQUIRE(r.radial_tw);
    const RadialTwResult& t = *r.radial_tw;
    check_finite(t);
    CHECK_THAT(t.reason, Contains("usable slits for"));
    for (const auto& b : t.bins)
      if (b.omega_p) CHECK_THAT(b.reason, Contains("usable slits for"));
    int under = 0;
    for (const auto& b : t.bins)
      if (b.status == TwStatus::undefined && b.reason.find("under-determined") != std::string::npos) ++under;
    CHECK(under >= static_cast<int>(t.bins.size()) - 3);
    // The innermost bin lies inside every slit's offset: no light at all.
    CHECK_THAT(t.bins.front().reason, Contains("beyond the light") || Contains("under-determined"));
  }
  SECTION("inclination 0: every bin undefined") {
    MapSet face = tw_test::two_pattern_maps(45.0, 0.0);
    const TwResult r = measure_tw(face, twr_options({0.0, 4.5, 9.0}));
    REQUIRE(r.radial_tw);
    check_finite(*r.radial_tw);
    for (const auto& b : r.radial_tw->bins) {
      CHECK(b.status == TwStatus::undefined);
      CHECK_THAT(b.reason, Contains("inclination 0"));
    }
  }
  SECTION("TWR not asked for: no radial result") {
    TwOptions o;
    const TwResult r = measure_tw(maps, o);
    CHECK_FALSE(r.radial_tw);
  }
}

TEST_CASE("two patterns found by TWR flag the single-speed rows; one pattern does not",
          "[tw][twr][analytic]") {
  {
    const MapSet maps = tw_test::two_pattern_maps(45.0, 45.0);
    const TwResult r = measure_tw(maps, twr_options({0.0, 2.25, 4.5, 6.75, 9.0}));
    for (const char* name : {"tw_average", "tw_fit"}) {
      const auto* m = r.method(name);
      REQUIRE(m);
      INFO(m->reason.text());
      CHECK(m->status == TwStatus::flagged);
      CHECK(m->reason.has(Reason::two_patterns));
      CHECK_THAT(m->reason.text(), Contains("radial TW: two pattern speeds, 36.3") && Contains("20.7") &&
                                Contains("the second pattern's bins span R = 4.5-9 kpc"));
    }
  }
  {
    // One rigid bar: every bin at Omega_b (to the maps' quadrature), no such reason.
    const MapSet maps = tw_test::bar_maps(45.0, 45.0);
    const TwResult r = measure_tw(maps, twr_options({0.0, 1.5, 3.0, 4.6, 7.0, 10.0}));
    REQUIRE(r.radial_tw);
    for (const auto& m : r.methods) CHECK_FALSE(m.reason.has(Reason::two_patterns));
  }
}
