// Paper Sects. 4.7 (slit width), 4.8 (seeing) and 3.4 (Xc, Vsys): the
// observing set-up changes Omega_p by no more than the paper's ~3%.
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>

#include "science_support.hpp"

using namespace science;

namespace {

// Omega_p(setting) - Omega_p(reference) on the same particles, per seed:
// pairing removes the particle noise common to both settings.
std::vector<double> paired_differences(
    const std::function<std::optional<double>(const mock::ParticleSet&)>& f,
    const std::function<std::optional<double>(const mock::ParticleSet&)>& ref) {
  std::vector<double> d;
  for (const auto seed : noise_seeds()) {
    SampleKey k;
    k.seed = seed;
    const auto a = f(particles(k));
    const auto b = ref(particles(k));
    REQUIRE(a);
    REQUIRE(b);
    d.push_back((*a - *b) / omega_b);
  }
  return d;
}

// The paper's agreement (~3%, Sects. 4.7 and 4.8) plus 3 standard errors of
// the 5-seed mean of the paired difference (particle noise).
void check_consistent(const std::vector<double>& d, const char* what) {
  const double m = mean(d), se = stddev(d) / std::sqrt(static_cast<double>(d.size()));
  report("%s: mean relative change %+.4f, standard error %.4f", what, m, se);
  CHECK(std::fabs(m) < 0.03 + 3.0 * se);
}

}  // namespace

TEST_CASE("seeing: Omega_p does not depend significantly on the PSF FWHM from 0 to 5 arcsec",
          "[.][science][seeing]") {
  for (const auto& [phi, incl] : std::vector<std::pair<double, double>>{{45.0, 45.0}, {135.0, 60.0}}) {
    for (const std::string method : {"tw_average", "tw_fit"}) {
      auto at = [&, phi = phi, incl = incl](double fwhm) {
        return [=](const mock::ParticleSet& p) {
          mock::ObservationOptions o = paper_observation();
          o.psf.fwhm_arcsec = fwhm;
          if (fwhm == 0.0) o.psf.type = mock::PsfType::none;
          return measure(p, view(phi, incl), method, o, paper_tw(phi));
        };
      };
      for (const double fwhm : {0.0, 1.0, 3.0, 4.0, 5.0}) {
        char what[128];
        std::snprintf(what, sizeof what, "seeing %s phi %.0f i %.0f FWHM %.0f\" vs 2\"", method.c_str(), phi,
                      incl, fwhm);
        check_consistent(paired_differences(at(fwhm), at(2.0)), what);
      }
    }
  }
}

TEST_CASE("slit width: 0.4 to 2.0 arcsec slits give consistent Omega_p", "[.][science][slit_width]") {
  for (const std::string method : {"tw_average", "tw_fit"}) {
    auto at = [&](double width) {
      return [=](const mock::ParticleSet& p) {
        twcore::TwOptions t = paper_tw(45.0);
        t.slit_width_arcsec = width;
        // Whole spaxel rows only tile odd widths (0.4, 1.2, 2.0"); fractional
        // spaxels serve every width alike.
        t.footprint = twcore::SlitFootprint::exact;
        return measure(p, view(45.0, 45.0), method, paper_observation(), t);
      };
    };
    for (const double w : {0.4, 0.8, 1.6, 2.0}) {
      char what[128];
      std::snprintf(what, sizeof what, "slit width %s phi 45 i 45 %.1f\" vs 1.2\"", method.c_str(), w);
      check_consistent(paired_differences(at(w), at(1.2)), what);
    }
  }
}

// Paper Sect. 3.4 on 12 favourable views, with the default estimator (Xc
// from the light, Vsys by least squares at it; xc_vsys.hpp). The paper's
// box fit is measured beside it: its objective is ill-posed (it falls toward
// any bound along Vsys / Xc = const), and with particle noise it ran to the
// bound in 3 of these 12 views, moving TW averaging by up to 5.8% (the
// former [!mayfail] case; docs/VALIDATION.md, check 10).
TEST_CASE("Xc and Vsys on centred mocks are small and barely change Omega_p", "[.][science][xc_vsys]") {
  const double spaxel_kpc = paper_observation().spaxel_arcsec * 100.0e3 / 206264.806;  // 0.194 kpc
  std::vector<double> changes;
  int box_on_bound = 0;
  for (const double phi : {20.0, 45.0, 70.0, 110.0, 135.0, 160.0}) {
    for (const double incl : {30.0, 60.0}) {
      const twcore::MapSet maps = view_maps(particles(), view(phi, incl));
      const twcore::TwResult fitted = twcore::measure_tw_core(maps, paper_tw(phi));
      twcore::TwOptions fixed_opt = paper_tw(phi);
      fixed_opt.xc_vsys.mode = twcore::XcVsysMode::fixed;  // Xc = Vsys = 0: the true centre of the mock
      const twcore::TwResult fixed = twcore::measure_tw_core(maps, fixed_opt);
      twcore::TwOptions box_opt = paper_tw(phi);
      box_opt.xc_vsys.mode = twcore::XcVsysMode::paper_box;
      const twcore::TwResult box = twcore::measure_tw_core(maps, box_opt);
      if (box.xc_vsys.on_bound) ++box_on_bound;
      const double xc = fitted.xc_vsys.xc_kpc, vsys = fitted.xc_vsys.vsys_kms;
      for (const std::string method : {"tw_average", "tw_fit"}) {
        const auto a = omega(fitted, method), b = omega(fixed, method), c = omega(box, method);
        REQUIRE(a);
        REQUIRE(b);
        REQUIRE(c);
        const double change = (*a - *b) / *b;
        changes.push_back(std::fabs(change));
        report(
            "xc_vsys %s phi %.0f i %.0f: light Xc %+.4f kpc (%+.3f spaxels), Vsys %+.3f km/s, Omega change "
            "%+.4f; paper box Xc %+.4f Vsys %+.3f on bound %d, Omega change %+.4f",
            method.c_str(), phi, incl, xc, xc / spaxel_kpc, vsys, change, box.xc_vsys.xc_kpc,
            box.xc_vsys.vsys_kms, box.xc_vsys.on_bound ? 1 : 0, (*c - *b) / *b);
        // Sect. 3.4: the fit changes Omega_p by < 3% in the favourable range.
        CHECK(std::fabs(change) < 0.03);
      }
      // The paper: offsets generally <~ 1 pixel, always <~ 2 pixels, Vsys
      // generally <~ 8 km/s; the mock is centred, so the bound here is the
      // task's 2 spaxels and 3 km/s.
      CHECK(std::fabs(xc) < 2.0 * spaxel_kpc);
      CHECK(std::fabs(vsys) < 3.0);
      CHECK(fitted.xc_vsys.status == twcore::TwStatus::ok);
      // A slope is invariant under (<X>, <V>) -> (<X> - Xc, <V> - Vsys): TW
      // fitting does not depend on the estimator at all (to rounding).
      CHECK_THAT(*omega(fitted, "tw_fit"), Catch::Matchers::WithinRel(*omega(fixed, "tw_fit"), 1e-12));
    }
  }
  report("xc_vsys: median |Omega change| %.4f (light); paper box on a bound in %d of 12 views",
         median(changes), box_on_bound);
}
