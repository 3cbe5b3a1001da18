// Paper Sect. 4.2 (slit selection figures) with the spiral population: outer
// slits are pulled toward Omega_s; each slit follows the two-population
// weighting (docs/MODEL.md Eq. 4); all slits average lower than inner slits.
#include <catch2/catch.hpp>
#include <cmath>

#include "science_support.hpp"
#include "twcore/slits.hpp"

using namespace science;

TEST_CASE("spiral: every slit's Omega_p is the two-population weighting of Omega_b and Omega_s",
          "[.][science][spiral]") {
  SampleKey k;
  k.spiral = true;
  const mock::GalaxyModel model(model_params(k));
  const double omega_s = model.pattern_speed(1);
  mock::AnalyticGrid grid;
  grid.nx = grid.ny = 125;
  grid.supersample = 1;  // point sampling: Eq. (4) holds spaxel by spaxel
  for (const double phi : {45.0, 135.0}) {
    const auto v = view(phi, 45.0);
    const twcore::MapSet total = model.analytic_maps(v, grid);
    const twcore::MapSet bar = model.analytic_maps(v, grid, 0);
    const twcore::MapSet spiral = model.analytic_maps(v, grid, 1);
    twcore::TwOptions t = paper_tw(phi);
    t.slits = twcore::SlitSelection::all;
    t.xc_vsys.mode = twcore::XcVsysMode::fixed;  // centred maps: the weighting is about X = 0
    const twcore::TwResult r = twcore::measure_tw_core(total, t);
    const std::vector<twcore::Slit> slits = twcore::lay_slits(total, t);
    int n = 0;
    for (const auto& s : r.slits) {
      if (!s.omega_p) continue;
      for (const auto& sl : slits) {
        if (sl.spec.offset_arcsec != s.spec.offset_arcsec) continue;
        const double bb = twcore::slit_sums(sl, bar).x_sigma, bs = twcore::slit_sums(sl, spiral).x_sigma;
        if (std::fabs(bb + bs) < 1e-6 * (std::fabs(bb) + std::fabs(bs))) continue;
        const double expected = (omega_b * bb + omega_s * bs) / (bb + bs);
        ++n;
        // Eq. (4) on point-sampled maps holds to rounding; 1e-9 allows the
        // cancellation in the small B of slits beyond the bar.
        CHECK_THAT(*s.omega_p, Catch::Matchers::WithinRel(expected, 1e-9));
        report("spiral phi %.0f slit offset %+.1f\": Omega_p %.3f, two-population weighting %.3f", phi,
               s.spec.offset_arcsec, *s.omega_p, expected);
      }
    }
    CHECK(n >= 10);
  }
}

TEST_CASE("spiral: outer slits are pulled toward Omega_s and all slits average lower than inner slits",
          "[.][science][spiral]") {
  std::vector<double> diff, diff_fit, outer_medians;
  // Ten realisations: the all-slit average includes faint outer slits with
  // a small <X>, whose noise (~8% per realisation) needs them.
  for (unsigned long long seed = 1; seed <= 10; ++seed) {
    SampleKey k;
    k.spiral = true;
    k.seed = seed;
    const twcore::MapSet maps = view_maps(particles(k), view(45.0, 45.0));
    twcore::TwOptions all = paper_tw(45.0);
    all.slits = twcore::SlitSelection::all;
    const twcore::TwResult ra = twcore::measure_tw_core(maps, all);
    const twcore::TwResult ri = twcore::measure_tw_core(maps, paper_tw(45.0));
    const auto wa = omega(ra, "tw_average"), wi = omega(ri, "tw_average");
    REQUIRE(wa);
    REQUIRE(wi);
    diff.push_back((*wa - *wi) / omega_b);
    const auto fa = omega(ra, "tw_fit"), fi = omega(ri, "tw_fit");
    REQUIRE(fa);
    REQUIRE(fi);
    diff_fit.push_back((*fa - *fi) / omega_b);
    // Outer slits (beyond the projected bar, 6 arcsec = 2.9 kpc and more
    // from the major axis) lie between Omega_s = 20.7 and Omega_b.
    std::vector<double> outer;
    for (const auto& s : ra.slits)
      if (s.omega_p && std::fabs(s.spec.offset_arcsec) > 6.0 && std::fabs(s.spec.offset_arcsec) < 12.0)
        outer.push_back(*s.omega_p);
    report("spiral seed %llu: inner %.3f, all %.3f, median outer slit (6-12\") %.3f (%zu slits)", seed, *wi,
           *wa, median(outer), outer.size());
    REQUIRE(outer.size() >= 4);
    outer_medians.push_back(median(outer));
  }
  // Pulled toward Omega_s: the mean over realisations of the outer slits'
  // median is below Omega_b and not below Omega_s, each by more than 4
  // standard errors (the seed scatter of one median is ~3 km/s/kpc).
  const double mo = mean(outer_medians), seo = stddev(outer_medians) / std::sqrt(10.0);
  report("spiral: outer slits' median Omega_p %.3f +- %.3f (Omega_b %.1f, Omega_s 20.7)", mo, seo, omega_b);
  CHECK(mo < omega_b - 4.0 * seo);
  CHECK(mo > 20.7 - 4.0 * seo);
  const double m = mean(diff), se = stddev(diff) / std::sqrt(static_cast<double>(diff.size()));
  report("spiral: all - inner slits, mean relative difference %+.4f, standard error %.4f", m, se);
  // Lower by more than 3 standard errors of the mean (one-sided, ~1e-3
  // false-failure probability for t with 9 dof would need 4.3: use 4).
  CHECK(m < -4.0 * se);
  const double mf = mean(diff_fit), sef = stddev(diff_fit) / std::sqrt(static_cast<double>(diff_fit.size()));
  report("spiral: all - inner slits, TW fitting, mean relative difference %+.4f, standard error %.4f", mf,
         sef);
  CHECK(mf < -4.0 * sef);
}
