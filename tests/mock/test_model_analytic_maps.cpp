// Analytic (razor-thin, particle-free) maps of the built-in galaxy: the TW
// identity on single-spaxel slits, per population and in total (paper Eq. 8),
// mass conservation under projection, geometry and provenance, dPA and the
// edge-on case.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "mock/galaxy_model.hpp"
#include "twcore/error.hpp"
#include "twcore/units.hpp"

namespace {

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

// TW integrals of one grid row (a slit one spaxel wide, parallel to the major
// axis when PA = 90): sum V F and sum X F with X the spaxel centre in kpc.
struct SlitSums {
  double vf = 0.0;
  double xf = 0.0;
  double f = 0.0;
  double abs_vf = 0.0;  // sum |V F|: the scale of rounding in vf
};
SlitSums slit_sums(const twcore::MapSet& m, int iy) {
  SlitSums s;
  const double pix = m.geometry.spaxel_kpc();
  for (int ix = 0; ix < m.nx(); ++ix) {
    const double x = (ix - m.geometry.centre_x_pix) * pix;
    s.vf += m.velocity(ix, iy) * m.flux(ix, iy);
    s.xf += x * m.flux(ix, iy);
    s.f += m.flux(ix, iy);
    s.abs_vf += std::fabs(m.velocity(ix, iy) * m.flux(ix, iy));
  }
  return s;
}

mock::GalaxyModelParams spiral_params() {
  mock::GalaxyModelParams p;
  p.spiral.enabled = true;
  return p;
}

}  // namespace

TEST_CASE("TW identity on the analytic bar maps gives Omega_b", "[analytic][property]") {
  const mock::GalaxyModel m{mock::GalaxyModelParams{}};
  const mock::ViewParams view{45.0, 45.0, 90.0, 0.0};
  mock::AnalyticGrid grid;  // 101 x 101 spaxels of 0.4" at 100 Mpc: +-9.8 kpc covers the bar
  const int ss = GENERATE(1, 2, 4, 8);
  grid.supersample = ss;
  const auto maps = m.analytic_maps(view, grid);
  const double sin_i = std::sin(twcore::units::deg_to_rad(view.incl_deg));
  double max_xf = 0.0;
  for (int iy = 0; iy < maps.ny(); ++iy) max_xf = std::max(max_xf, std::fabs(slit_sums(maps, iy).xf));
  int n_slits = 0;
  double worst = 0.0;
  for (int iy = 0; iy < maps.ny(); ++iy) {
    const auto s = slit_sums(maps, iy);
    if (std::fabs(s.xf) < 0.05 * max_xf) continue;  // slits that miss the bar: TW undefined
    ++n_slits;
    const double omega = s.vf / s.xf / sin_i;
    worst = std::max(worst, std::fabs(omega / m.params().omega_bar_kms_kpc - 1.0));
  }
  CAPTURE(ss, n_slits, worst);
  CHECK(n_slits >= 10);
  // In this model the rotating-frame flux Sigma (v - Omega_b x r) is azimuthal
  // with an axisymmetric magnitude, so (V - Omega_b sin i X) Sigma is odd in X
  // along every slit (docs/MODEL.md): point-sampled spaxels (supersample 1)
  // satisfy the identity to rounding. Supersampled spaxels average Sigma over
  // the spaxel but the denominator uses the spaxel-centre X; that leaves
  // 2e-7 to 7e-7 (measured for supersample 2 to 8), bounded here by 2e-6.
  CHECK(worst < (ss == 1 ? 1.0e-12 : 2.0e-6));
}

TEST_CASE("TW on two populations is the TW-weighted mean of their pattern speeds", "[analytic][property]") {
  const mock::GalaxyModel m{spiral_params()};
  const mock::ViewParams view{45.0, 45.0, 90.0, 0.0};
  mock::AnalyticGrid grid;
  grid.nx = 141;  // +-13.6 kpc along the major axis covers the arms (r_outer = 12 kpc)
  grid.ny = 101;  // +-9.8 kpc > 12 cos 45 = 8.5 kpc along the minor axis
  const auto total = m.analytic_maps(view, grid, -1);
  const auto bar = m.analytic_maps(view, grid, 0);
  const auto spiral = m.analytic_maps(view, grid, 1);
  CHECK(spiral.provenance.omega_true_kms_kpc.value() == 20.7);
  CHECK(total.provenance.omega_true_kms_kpc.value() == 36.3);
  const double sin_i = std::sin(twcore::units::deg_to_rad(view.incl_deg));
  const double ob = m.pattern_speed(0), os = m.pattern_speed(1);
  double max_xf = 0.0;
  for (int iy = 0; iy < total.ny(); ++iy) {
    max_xf = std::max(max_xf, std::fabs(slit_sums(bar, iy).xf));
    max_xf = std::max(max_xf, std::fabs(slit_sums(spiral, iy).xf));
  }
  int n_checked = 0;
  double worst_pop = 0.0, worst_total = 0.0;
  for (int iy = 0; iy < total.ny(); ++iy) {
    const auto t = slit_sums(total, iy), b = slit_sums(bar, iy), s = slit_sums(spiral, iy);
    // Maps are linear in the populations: flux adds, and flux-weighted V adds
    // as V F. Relative 1e-12: rounding only.
    CHECK_THAT(t.f, WithinRel(b.f + s.f, 1.0e-12));
    CHECK_THAT(t.vf, WithinAbs(b.vf + s.vf, 1.0e-12 * t.abs_vf));
    if (std::fabs(b.xf) > 0.05 * max_xf)
      worst_pop = std::max(worst_pop, std::fabs(b.vf / b.xf / sin_i / ob - 1.0));
    if (std::fabs(s.xf) > 0.05 * max_xf)
      worst_pop = std::max(worst_pop, std::fabs(s.vf / s.xf / sin_i / os - 1.0));
    if (std::fabs(t.xf) < 0.05 * max_xf) continue;
    ++n_checked;
    // The paper's Eq. 8 with TW weights: each population's X-moment.
    const double weighted = (ob * b.xf + os * s.xf) / (b.xf + s.xf);
    const double omega = t.vf / t.xf / sin_i;
    worst_total = std::max(worst_total, std::fabs(omega / weighted - 1.0));
  }
  CAPTURE(n_checked, worst_pop, worst_total);
  CHECK(n_checked >= 20);
  // Same spaxel-centre-X limit as for the bar alone (supersample 4: 2e-6).
  CHECK(worst_pop < 2.0e-6);
  CHECK(worst_total < 2.0e-6);
  // Outer slits, beyond the projected bar, measure the spiral's speed; the
  // central slit is dominated by the bar.
  const auto centre = slit_sums(total, total.ny() / 2 + 3);
  CHECK(centre.vf / centre.xf / sin_i > 0.5 * (ob + os));
  const int outer_row = total.ny() / 2 + static_cast<int>(std::lround(6.0 / total.geometry.spaxel_kpc()));
  const auto outer = slit_sums(total, outer_row);
  const auto outer_bar = slit_sums(bar, outer_row);
  CHECK(std::fabs(outer_bar.xf) < 1.0e-9 * std::fabs(outer.xf));  // the bar does not reach Y = 6 kpc
  CHECK_THAT(outer.vf / outer.xf / sin_i, WithinRel(os, 2.0e-6));
}

TEST_CASE("radial streaming leaves full slits exact and makes short slits biased", "[analytic][property]") {
  // Short slits: sums over |X| <= half_kpc only.
  auto short_omega = [](const twcore::MapSet& m, int iy, double half_kpc, double sin_i) {
    const double pix = m.geometry.spaxel_kpc();
    double vf = 0.0, xf = 0.0;
    for (int ix = 0; ix < m.nx(); ++ix) {
      const double x = (ix - m.geometry.centre_x_pix) * pix;
      if (std::fabs(x) > half_kpc) continue;
      vf += m.velocity(ix, iy) * m.flux(ix, iy);
      xf += x * m.flux(ix, iy);
    }
    return vf / xf / sin_i;
  };
  const mock::ViewParams view{45.0, 45.0, 90.0, 0.0};
  const double sin_i = std::sin(twcore::units::deg_to_rad(view.incl_deg));
  mock::AnalyticGrid grid;
  grid.supersample = 1;
  mock::GalaxyModelParams p;
  const auto circular = mock::GalaxyModel{p}.analytic_maps(view, grid);
  p.bar_streaming = 1.0;
  const mock::GalaxyModel m{p};
  const auto streaming = m.analytic_maps(view, grid);
  const int row = circular.ny() / 2 + 4;  // Y = 0.78 kpc: through the bar
  const auto full = slit_sums(streaming, row);
  // Full slit, streaming: the m = 2 stream function vanishes at both ends, so
  // the integral of its derivative along the slit is zero; the pixel sum
  // leaves a discretisation error because that derivative has a kink at the
  // bar end (A is only C1). Measured on 0.19 kpc spaxels: 0.7e-4 to 1.4e-4 on
  // three rows, falling to <= 1.1e-5 on 0.05 kpc spaxels. Bound: 5e-4.
  CHECK_THAT(full.vf / full.xf / sin_i, WithinRel(36.3, 5.0e-4));
  // Short slit (|X| < 1.5 kpc, inside the bar): exact without streaming, off
  // by more than 1% with it.
  CHECK_THAT(short_omega(circular, row, 1.5, sin_i), WithinRel(36.3, 1.0e-12));
  CHECK(std::fabs(short_omega(streaming, row, 1.5, sin_i) / 36.3 - 1.0) > 0.01);
}

TEST_CASE("projection conserves mass: the analytic flux sums to the disk mass", "[analytic]") {
  const mock::GalaxyModel m{mock::GalaxyModelParams{}};
  mock::AnalyticGrid grid;
  grid.spaxel_arcsec = 2.0;  // 0.97 kpc spaxels
  grid.nx = 45;              // +-21.8 kpc > r_max
  grid.ny = 45;
  grid.supersample = 8;
  for (const double incl : {0.0, 60.0}) {
    CAPTURE(incl);
    const auto maps = m.analytic_maps(mock::ViewParams{30.0, incl, 90.0, 0.0}, grid);
    double sum = 0.0;
    for (const double f : maps.flux.values()) sum += f;
    // 1e-3: midpoint quadrature on 0.12 kpc sub-pixels of the exponential's
    // central cusp and of the truncation edge (~2e-4).
    CHECK_THAT(sum, WithinRel(m.params().disk_mass_msun, 1.0e-3));
  }
}

TEST_CASE("analytic maps carry their geometry and provenance", "[analytic]") {
  const mock::GalaxyModel m{mock::GalaxyModelParams{}};
  mock::AnalyticGrid grid;
  grid.nx = 30;
  grid.ny = 21;
  const mock::ViewParams view{20.0, 50.0, 80.0, 5.0};
  const auto maps = m.analytic_maps(view, grid);
  CHECK(maps.nx() == 30);
  CHECK(maps.ny() == 21);
  CHECK(maps.velocity.same_shape(maps.flux));
  CHECK(maps.geometry.centre_x_pix == 14.5);
  CHECK(maps.geometry.centre_y_pix == 10.0);
  CHECK(maps.geometry.spaxel_arcsec == grid.spaxel_arcsec);
  CHECK(maps.geometry.distance_mpc == grid.distance_mpc);
  CHECK(maps.geometry.pa_disk_deg == 80.0);  // the assumed PA; dPA is not in the geometry
  CHECK(maps.geometry.incl_deg.value() == 50.0);
  CHECK(maps.provenance.phi_bar_deg.value() == 20.0);
  CHECK(maps.provenance.dpa_deg.value() == 5.0);
  CHECK(maps.provenance.omega_true_kms_kpc.value() == 36.3);
  CHECK(maps.flux_unit == "Msun/spaxel");
  REQUIRE(maps.dispersion.has_value());
  CHECK(maps.dispersion->same_shape(maps.flux));
  CHECK_NOTHROW(maps.validate("analytic maps"));
}

TEST_CASE("major axis on X: the receding side is at X > 0 and the maps are point-symmetric", "[analytic]") {
  const mock::GalaxyModel m{mock::GalaxyModelParams{}};
  mock::AnalyticGrid grid;
  grid.nx = 41;
  grid.ny = 41;
  const auto maps = m.analytic_maps(mock::ViewParams{45.0, 45.0, 90.0, 0.0}, grid);
  CHECK(maps.velocity(35, 20) > 100.0);  // prograde rotation: V > 0 at X > 0
  CHECK(maps.velocity(5, 20) < -100.0);
  // The m = 2 model is symmetric under rotation by 180 deg: F even, V odd.
  // 1e-12: the sub-pixel positions mirror exactly; rounding only.
  for (int iy = 0; iy < 41; iy += 3)
    for (int ix = 0; ix < 41; ix += 3) {
      CHECK_THAT(maps.flux(40 - ix, 40 - iy), WithinRel(maps.flux(ix, iy), 1.0e-12));
      CHECK_THAT(maps.velocity(40 - ix, 40 - iy), WithinAbs(-maps.velocity(ix, iy), 1.0e-9));
    }
}

TEST_CASE("dPA turns the true disk counterclockwise on the grid", "[analytic]") {
  const mock::GalaxyModel m{mock::GalaxyModelParams{}};
  mock::AnalyticGrid grid;
  grid.nx = 41;
  grid.ny = 41;
  const auto ref = m.analytic_maps(mock::ViewParams{30.0, 50.0, 90.0, 0.0}, grid);
  const auto turned = m.analytic_maps(mock::ViewParams{30.0, 50.0, 90.0, 90.0}, grid);
  CHECK(turned.geometry.pa_disk_deg == 90.0);  // the analysis keeps the assumed PA
  // Counterclockwise by 90 deg: (X, Y) -> (-Y, X), i.e. pixel (ix, iy) of the
  // reference lands on (40 - iy, ix). 1e-9: cos(90 deg) is 6e-17, not 0.
  for (int iy = 0; iy < 41; iy += 2)
    for (int ix = 0; ix < 41; ix += 2) {
      CHECK_THAT(turned.flux(40 - iy, ix), WithinRel(ref.flux(ix, iy), 1.0e-9));
      CHECK_THAT(turned.velocity(40 - iy, ix), WithinAbs(ref.velocity(ix, iy), 1.0e-7));
    }
  // A small dPA at PA = 90 is the same sky as PA = 90 - dPA without offset.
  const auto small = m.analytic_maps(mock::ViewParams{30.0, 50.0, 90.0, 10.0}, grid);
  const auto pa80 = m.analytic_maps(mock::ViewParams{30.0, 50.0, 80.0, 0.0}, grid);
  for (int iy = 0; iy < 41; iy += 4)
    for (int ix = 0; ix < 41; ix += 4) CHECK_THAT(small.flux(ix, iy), WithinRel(pa80.flux(ix, iy), 1.0e-12));
  CHECK(small.geometry.pa_disk_deg == 90.0);
  CHECK(pa80.geometry.pa_disk_deg == 80.0);
}

TEST_CASE("the analytic dispersion map is the random sigma plus the in-spaxel spread of V", "[analytic]") {
  const mock::GalaxyModel m{mock::GalaxyModelParams{}};
  mock::AnalyticGrid grid;
  grid.nx = 21;
  grid.ny = 21;
  // Face-on: V_los = 0 everywhere, so the dispersion is exactly sigma.
  const auto face_on = m.analytic_maps(mock::ViewParams{30.0, 0.0, 90.0, 0.0}, grid);
  for (const double s : face_on.dispersion->values()) CHECK(s == m.params().dispersion_kms);
  // Inclined, 2" (0.97 kpc) spaxels: the central spaxel straddles the inner
  // rotation curve, dV/dX ~ v_flat / r_turn sin i = 76 km/s/kpc, over sub-pixel
  // offsets of rms 0.27 kpc: ~21 km/s of spread, ~29 km/s in all. Without
  // sub-pixels there is no spread.
  grid.spaxel_arcsec = 2.0;
  const auto inclined = m.analytic_maps(mock::ViewParams{30.0, 60.0, 90.0, 0.0}, grid);
  CHECK(inclined.dispersion.value()(10, 10) > 25.0);
  CHECK(inclined.dispersion.value()(10, 10) < 35.0);
  for (const double s : inclined.dispersion->values()) CHECK(s >= m.params().dispersion_kms);
  grid.supersample = 1;
  const auto point = m.analytic_maps(mock::ViewParams{30.0, 60.0, 90.0, 0.0}, grid);
  // 1e-12: <V^2> - <V>^2 of a single sample is rounding of ~V^2 eps.
  for (const double s : point.dispersion->values())
    CHECK_THAT(s, WithinRel(m.params().dispersion_kms, 1.0e-12));
}

TEST_CASE("edge-on and invalid grids are refused with a clear message", "[input]") {
  const mock::GalaxyModel m{mock::GalaxyModelParams{}};
  CHECK_THROWS_AS(m.analytic_maps(mock::ViewParams{45.0, 90.0, 90.0, 0.0}, mock::AnalyticGrid{}),
                  twcore::ConfigError);
  CHECK_THROWS_WITH(m.analytic_maps(mock::ViewParams{45.0, 90.0, 90.0, 0.0}, mock::AnalyticGrid{}),
                    Contains("incl_deg = 90") && Contains("edge-on"));
  mock::AnalyticGrid bad;
  bad.supersample = 0;
  CHECK_THROWS_WITH(m.analytic_maps(mock::ViewParams{}, bad), Contains("supersample = 0"));
  bad = mock::AnalyticGrid{};
  bad.spaxel_arcsec = -0.4;
  CHECK_THROWS_WITH(m.analytic_maps(mock::ViewParams{}, bad), Contains("spaxel_arcsec"));
  // Nearly edge-on still works (the razor-thin projection is defined).
  CHECK_NOTHROW(m.analytic_maps(mock::ViewParams{45.0, 89.0, 90.0, 0.0}, mock::AnalyticGrid{}));
}

TEST_CASE("i > 90 deg sees the disk from below: the mirror image of 180 - i with dPA reversed",
          "[analytic]") {
  // view.hpp: (phi_bar, i, dPA) observes the Y-mirror of (phi_bar, 180 - i,
  // -dPA) of the z-mirrored disk; the razor-thin model is its own z-mirror.
  const mock::GalaxyModel m{mock::GalaxyModelParams{}};
  mock::AnalyticGrid grid;
  grid.nx = 41;
  grid.ny = 41;
  const double dpa = GENERATE(0.0, 3.0);
  const auto below = m.analytic_maps(mock::ViewParams{30.0, 130.0, 90.0, dpa}, grid);
  const auto above = m.analytic_maps(mock::ViewParams{30.0, 50.0, 90.0, -dpa}, grid);
  CAPTURE(dpa);
  // The analysis sees the observer's inclination; the provenance keeps the view.
  CHECK(below.geometry.incl_deg.value() == 50.0);
  CHECK(below.provenance.incl_deg.value() == 130.0);
  // 1e-12: cos(130 deg) = -cos(50 deg) up to rounding; the sub-pixel
  // positions mirror exactly about the grid centre.
  for (int iy = 0; iy < 41; iy += 2)
    for (int ix = 0; ix < 41; ix += 2) {
      CHECK_THAT(below.flux(ix, 40 - iy), WithinRel(above.flux(ix, iy), 1.0e-12));
      CHECK_THAT(below.velocity(ix, 40 - iy), WithinAbs(above.velocity(ix, iy), 1.0e-9));
    }
  // Seen from below the disk turns clockwise on the sky, yet the receding
  // side stays at X > 0, so TW still gives a prograde Omega_p.
  CHECK(below.velocity(35, 20) > 100.0);
}

TEST_CASE("TW on a disk seen from below gives Omega_b with the folded inclination", "[analytic][property]") {
  const mock::GalaxyModel m{mock::GalaxyModelParams{}};
  mock::AnalyticGrid grid;
  grid.supersample = 1;  // point-sampled: every slit exact to rounding (first test above)
  const auto maps = m.analytic_maps(mock::ViewParams{45.0, 135.0, 90.0, 0.0}, grid);
  const double sin_i = std::sin(twcore::units::deg_to_rad(*maps.geometry.incl_deg));
  double max_xf = 0.0;
  for (int iy = 0; iy < maps.ny(); ++iy) max_xf = std::max(max_xf, std::fabs(slit_sums(maps, iy).xf));
  int n_slits = 0;
  for (int iy = 0; iy < maps.ny(); ++iy) {
    const auto s = slit_sums(maps, iy);
    if (std::fabs(s.xf) < 0.05 * max_xf) continue;
    ++n_slits;
    // 1e-12 as for i = 45 deg: the identity is exact on point samples.
    CHECK_THAT(s.vf / s.xf / sin_i, WithinRel(m.params().omega_bar_kms_kpc, 1.0e-12));
  }
  CHECK(n_slits >= 10);
}
