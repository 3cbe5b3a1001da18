// Particle-free maps of the razor-thin model on a sky grid (docs/MODEL.md,
// "Analytic mode"). Each sky sub-pixel is mapped back to the disk plane
// through the inverse of twcore::view_matrix; the disk's surface density seen
// on the sky is Sigma_disk / |cos i|, and V_los is the view matrix's third row
// dotted with the mean velocity. Spaxel values are averages over
// supersample x supersample sub-pixels, V flux-weighted; the dispersion map
// adds the model's random dispersion and the sub-pixel spread of V in quadrature.
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "mock/galaxy_model.hpp"
#include "model/model_internal.hpp"
#include "twcore/conventions.hpp"
#include "twcore/error.hpp"

namespace mock {
namespace {

void check_grid(const AnalyticGrid& g) {
  auto fail = [](const std::string& key, const std::string& value, const char* expected) {
    throw twcore::ConfigError("analytic grid: " + key + " = " + value + ": " + expected);
  };
  if (g.nx < 1) fail("nx", std::to_string(g.nx), "must be >= 1");
  if (g.ny < 1) fail("ny", std::to_string(g.ny), "must be >= 1");
  if (!(std::isfinite(g.spaxel_arcsec) && g.spaxel_arcsec > 0.0))
    fail("spaxel_arcsec", std::to_string(g.spaxel_arcsec), "must be > 0");
  if (!(std::isfinite(g.distance_mpc) && g.distance_mpc > 0.0))
    fail("distance_mpc", std::to_string(g.distance_mpc), "must be > 0");
  if (g.supersample < 1) fail("supersample", std::to_string(g.supersample), "must be >= 1");
}

}  // namespace

twcore::MapSet GalaxyModel::analytic_maps(const ViewParams& view, const AnalyticGrid& grid,
                                          int population) const {
  detail::check_population(*this, population, "GalaxyModel::analytic_maps", true);
  check_grid(grid);
  for (const double angle : {view.phi_bar_deg, view.incl_deg, view.pa_disk_deg, view.dpa_deg}) {
    if (!std::isfinite(angle))
      throw twcore::ConfigError(
          "analytic maps: view angles must be finite (phi_bar_deg, incl_deg, "
          "pa_disk_deg, dpa_deg)");
  }
  const twcore::Matrix3 rot =
      twcore::view_matrix(view.phi_bar_deg, view.incl_deg, view.pa_disk_deg, view.dpa_deg);
  // Sky (X_grid, Y_grid) of a disk point (x, y, 0) is the upper-left 2x2 block
  // of the rotation; its determinant is the cofactor of R_zz, i.e. cos i.
  const double det = rot[0][0] * rot[1][1] - rot[0][1] * rot[1][0];
  if (std::fabs(det) < 1.0e-6) {
    throw twcore::ConfigError("analytic maps: incl_deg = " + std::to_string(view.incl_deg) +
                              ": a razor-thin disk seen edge-on has no surface-density map; use "
                              "incl_deg < 90 or project sampled particles (which have thickness)");
  }
  const double inv_det = 1.0 / det;
  const double sky_per_disk = 1.0 / std::fabs(det);  // Sigma_sky = Sigma_disk / |cos i|

  const auto pops = detail::make_populations(params_);
  const double pix_kpc = twcore::units::arcsec_to_kpc(grid.spaxel_arcsec, grid.distance_mpc);
  const double spaxel_area = pix_kpc * pix_kpc;
  const int ns = grid.supersample;
  const double cx = 0.5 * (grid.nx - 1);
  const double cy = 0.5 * (grid.ny - 1);

  twcore::MapSet maps;
  maps.flux = twcore::Image(grid.nx, grid.ny);
  maps.velocity = twcore::Image(grid.nx, grid.ny);
  twcore::Image dispersion(grid.nx, grid.ny);
  // The isotropic random motions project to sigma along any line of sight.
  const double sigma_los2 = params_.dispersion_kms * params_.dispersion_kms;
  maps.flux_unit = "Msun/spaxel";

#pragma omp parallel for schedule(static)
  for (int iy = 0; iy < grid.ny; ++iy) {
    for (int ix = 0; ix < grid.nx; ++ix) {
      double sum_sigma = 0.0, sum_sigma_v = 0.0, sum_sigma_v2 = 0.0;
      for (int sy = 0; sy < ns; ++sy) {
        const double yg = (iy - cy - 0.5 + (sy + 0.5) / ns) * pix_kpc;
        for (int sx = 0; sx < ns; ++sx) {
          const double xg = (ix - cx - 0.5 + (sx + 0.5) / ns) * pix_kpc;
          // Disk point projecting onto (xg, yg): invert the 2x2 block.
          const double x = (rot[1][1] * xg - rot[0][1] * yg) * inv_det;
          const double y = (-rot[1][0] * xg + rot[0][0] * yg) * inv_det;
          double vx = 0.0, vy = 0.0, sigma = 0.0;
          if (population >= 0) {
            const auto& p = pops[static_cast<std::size_t>(population)];
            sigma = p.sigma(x, y);
            p.mean_velocity(x, y, vx, vy);
          } else {
            sigma = detail::total_mean_velocity(pops, x, y, vx, vy);
          }
          sum_sigma += sigma;
          const double v_los = rot[2][0] * vx + rot[2][1] * vy;
          sum_sigma_v += sigma * v_los;
          sum_sigma_v2 += sigma * v_los * v_los;
        }
      }
      const double mean_sigma = sum_sigma / (ns * ns);
      maps.flux(ix, iy) = mean_sigma * sky_per_disk * spaxel_area;
      const double v_mean = sum_sigma > 0.0 ? sum_sigma_v / sum_sigma : 0.0;
      maps.velocity(ix, iy) = v_mean;
      // LOS dispersion: the random sigma plus the spread of the mean field
      // across the spaxel (flux-weighted), as a particle map would measure.
      const double spread = sum_sigma > 0.0 ? std::max(0.0, sum_sigma_v2 / sum_sigma - v_mean * v_mean) : 0.0;
      dispersion(ix, iy) = std::sqrt(sigma_los2 + spread);
    }
  }

  maps.dispersion = std::move(dispersion);
  maps.geometry.spaxel_arcsec = grid.spaxel_arcsec;
  maps.geometry.distance_mpc = grid.distance_mpc;
  maps.geometry.centre_x_pix = cx;
  maps.geometry.centre_y_pix = cy;
  maps.geometry.pa_disk_deg = view.pa_disk_deg;
  maps.geometry.incl_deg = observed_incl_deg(view.incl_deg);  // i > 90: seen from below (view.hpp)
  maps.provenance.phi_bar_deg = view.phi_bar_deg;
  maps.provenance.incl_deg = view.incl_deg;
  maps.provenance.pa_disk_deg = view.pa_disk_deg;
  maps.provenance.dpa_deg = view.dpa_deg;
  maps.provenance.seeing_fwhm_arcsec = 0.0;
  // The spiral population's own map turns at Omega_s; everything else is
  // labelled with the bar's pattern speed (what TW on the bar should find).
  maps.provenance.omega_true_kms_kpc = population == 1 ? pattern_speed(1) : params_.omega_bar_kms_kpc;
  return maps;
}

}  // namespace mock
