#pragma once
// Analytic IFS maps for twcore's own tests, built directly as a
// twcore::MapSet (no particles, no mock): a razor-thin disk made of
//   - an axisymmetric exponential disk on circular orbits, v_c(R) e_phi, and
//   - an elliptical bar, Sigma_b = S_b (1 - q)^2 inside q = (x/a)^2 + (y/b)^2 < 1,
//     turning rigidly at Omega_b: v_b = Omega_b (-y, x), and
//   - optionally a faint, longer co-rotating oval of the same form (the
//     paper's m = 2 feature out to ~8 kpc, Zou et al. Sect. 4.1), off by default.
// Both components satisfy the continuity equation exactly (the disk is
// steady; the bar is advected by its own rigid rotation), so the TW identity
// (Tremaine & Weinberg 1984; Zou et al. Eq. 3) holds on every slit and at
// every slit half-length: the disk adds nothing to either integral (even
// Sigma, odd V_los in X), and the bar's (and oval's) V_los is Omega_b sin i X
// at every point. The only error left is the spaxel quadrature (X of the spaxel centre
// against the sub-pixel X of the velocity), ~1e-6 relative.
//
// Geometry as the paper's galaxy (Zou et al. Sect. 3.1): bar half-length
// a = 4.6 kpc, ellipticity 1 - b/a = 0.47 (TwOptions' defaults), Omega_b =
// 36.3 km/s/kpc, 0.4" spaxels at 100 Mpc, i.e. what twcore's TW tests need
// to know in closed form without mock::GalaxyModel.
#include <cmath>

#include "twcore/conventions.hpp"
#include "twcore/maps.hpp"
#include "twcore/units.hpp"

namespace tw_test {

struct AnalyticBar {
  double omega_b = 36.3;          // km/s/kpc, bar pattern speed
  double a_kpc = 4.6;             // bar half-length
  double ellipticity = 0.47;      // 1 - b/a
  double bar_peak = 0.5;          // S_b / Sigma_d(0)
  double scale_length_kpc = 1.9;  // exponential disk
  double r_max_kpc = 20.0;        // disk truncation
  double v_flat_kms = 220.0;      // v_c = v_flat R / sqrt(R^2 + r_turn^2)
  double r_turn_kpc = 2.5;
  double dispersion_kms = 20.0;  // the SIGMA map (constant: no TW test uses its shape)
  double oval_peak = 0.0;        // co-rotating oval's peak / Sigma_d(0); 0 = none
  double oval_a_kpc = 8.0;
  double oval_ellipticity = 0.3;
};

// Maps of `bar` seen at (phi_bar, i, PA_disk, dPA) (twcore::view_matrix; 0 <= i < 90),
// n x n spaxels of 0.4" at 100 Mpc centred on the galaxy, each the average
// of supersample^2 sub-pixels (V flux-weighted). Provenance carries the view
// and Omega_b, as a mock would.
inline twcore::MapSet bar_maps(double phi_bar_deg, double incl_deg, double pa_disk_deg = 90.0,
                               double dpa_deg = 0.0, int n = 101, int supersample = 4,
                               const AnalyticBar& bar = {}) {
  const twcore::Matrix3 rot = twcore::view_matrix(phi_bar_deg, incl_deg, pa_disk_deg, dpa_deg);
  // Sky (X_grid, Y_grid) of a disk point (x, y, 0) is the upper-left 2x2 block; det = cos i.
  const double det = rot[0][0] * rot[1][1] - rot[0][1] * rot[1][0];
  const double spaxel_arcsec = 0.4, distance_mpc = 100.0;
  const double pix = twcore::units::arcsec_to_kpc(spaxel_arcsec, distance_mpc);
  const double c = 0.5 * (n - 1);
  // (1 - q)^2 inside the ellipse q < 1 of semi-axes a, b along the bar: smooth, compact.
  auto oval = [](double x, double y, double a, double ellipticity) {
    const double b = a * (1.0 - ellipticity);
    const double q = (x / a) * (x / a) + (y / b) * (y / b);
    return q < 1.0 ? (1.0 - q) * (1.0 - q) : 0.0;
  };
  const int ns = supersample;

  twcore::MapSet maps;
  maps.flux = twcore::Image(n, n);
  maps.velocity = twcore::Image(n, n);
  maps.dispersion = twcore::Image(n, n, bar.dispersion_kms);
  maps.flux_unit = "Msun/spaxel";
  for (int iy = 0; iy < n; ++iy) {
    for (int ix = 0; ix < n; ++ix) {
      double sum_sigma = 0.0, sum_sigma_v = 0.0;
      for (int sy = 0; sy < ns; ++sy) {
        const double yg = (iy - c - 0.5 + (sy + 0.5) / ns) * pix;
        for (int sx = 0; sx < ns; ++sx) {
          const double xg = (ix - c - 0.5 + (sx + 0.5) / ns) * pix;
          // The disk point that projects onto (xg, yg): invert the 2x2 block.
          const double x = (rot[1][1] * xg - rot[0][1] * yg) / det;
          const double y = (-rot[1][0] * xg + rot[0][0] * yg) / det;
          const double r = std::hypot(x, y);
          const double sigma_d = r < bar.r_max_kpc ? std::exp(-r / bar.scale_length_kpc) : 0.0;
          double sigma_b = bar.bar_peak * oval(x, y, bar.a_kpc, bar.ellipticity);
          if (bar.oval_peak > 0.0)
            sigma_b += bar.oval_peak * oval(x, y, bar.oval_a_kpc, bar.oval_ellipticity);
          // Angular speeds: circular v_c / R for the disk, Omega_b for bar and oval; v = w (-y, x).
          const double w_d = bar.v_flat_kms / std::sqrt(r * r + bar.r_turn_kpc * bar.r_turn_kpc);
          const double sv_x = -(sigma_d * w_d + sigma_b * bar.omega_b) * y;
          const double sv_y = (sigma_d * w_d + sigma_b * bar.omega_b) * x;
          sum_sigma += sigma_d + sigma_b;
          sum_sigma_v += rot[2][0] * sv_x + rot[2][1] * sv_y;
        }
      }
      // Sigma on the sky is Sigma_disk / cos i; 1e9 Msun/kpc^2 at the centre.
      maps.flux(ix, iy) = 1.0e9 * sum_sigma / (ns * ns) / std::fabs(det) * pix * pix;
      maps.velocity(ix, iy) = sum_sigma > 0.0 ? sum_sigma_v / sum_sigma : 0.0;
    }
  }
  maps.geometry.spaxel_arcsec = spaxel_arcsec;
  maps.geometry.distance_mpc = distance_mpc;
  maps.geometry.centre_x_pix = c;
  maps.geometry.centre_y_pix = c;
  maps.geometry.pa_disk_deg = pa_disk_deg;
  maps.geometry.incl_deg = incl_deg;
  maps.provenance.phi_bar_deg = phi_bar_deg;
  maps.provenance.incl_deg = incl_deg;
  maps.provenance.pa_disk_deg = pa_disk_deg;
  maps.provenance.dpa_deg = dpa_deg;
  maps.provenance.seeing_fwhm_arcsec = 0.0;
  maps.provenance.omega_true_kms_kpc = bar.omega_b;
  return maps;
}

}  // namespace tw_test
