#include "twcore/tw_options.hpp"

#include <cmath>

#include "twcore/option_check.hpp"

namespace twcore {

void TwOptions::validate(const std::string& path) const {
  check_option(!methods.empty(), path, "methods", "[]", "give at least one of tw_average, tw_fit, mk");
  check_option(std::isfinite(slit_width_arcsec) && slit_width_arcsec > 0.0, path, "slit_width_arcsec",
               slit_width_arcsec, "must be > 0");
  check_option(std::isfinite(half_length_kpc) && half_length_kpc > 0.0, path, "half_length_kpc",
               half_length_kpc, "must be > 0");
  if (slits == SlitSelection::list) {
    check_option(!slit_offsets_arcsec.empty(), path, "slit_offsets_arcsec", "[]",
                 "slits = list needs at least one offset");
    // |offset| <= 1e6 arcsec (278 deg) bounds every pixel index made from it
    // (1e308 once overflowed a double -> int conversion in the slit layout).
    for (const double o : slit_offsets_arcsec)
      check_option(std::isfinite(o) && o != 0.0 && std::fabs(o) <= 1.0e6, path, "slit_offsets_arcsec", o,
                   "offsets must be non-zero and within 1e6 arcsec (a slit on the major axis has no TW signal)");
  }
  check_option(n_slit_pairs >= 0 && n_slit_pairs <= 10000, path, "n_slit_pairs", std::to_string(n_slit_pairs),
               "must be in [0, 10000] (0 = as many as fit)");
  check_option(std::isfinite(bar_half_length_kpc) && bar_half_length_kpc >= 0.0, path, "bar_half_length_kpc",
               bar_half_length_kpc, "must be >= 0 (0 = data-driven inner slits)");
  check_option(std::isfinite(bar_ellipticity) && bar_ellipticity >= 0.0 && bar_ellipticity <= 1.0, path,
               "bar_ellipticity", bar_ellipticity, "must be in [0, 1] (1 - b/a; 1 = a thin line)");
  if (phi_bar_deg)
    check_option(std::isfinite(*phi_bar_deg) && *phi_bar_deg >= 0.0 && *phi_bar_deg <= 180.0, path,
                 "phi_bar_deg", *phi_bar_deg, "must be in [0, 180]");
  const auto& x = xc_vsys;
  check_option(std::isfinite(x.xc_min_pc) && std::isfinite(x.xc_max_pc) && x.xc_min_pc <= x.xc_max_pc, path,
               "xc_vsys.xc_min_pc",
               format_option_value(x.xc_min_pc) + " (xc_max_pc = " + format_option_value(x.xc_max_pc) + ")",
               "need finite bounds with xc_min_pc <= xc_max_pc");
  check_option(
      std::isfinite(x.vsys_min_kms) && std::isfinite(x.vsys_max_kms) && x.vsys_min_kms <= x.vsys_max_kms,
      path, "xc_vsys.vsys_min_kms",
      format_option_value(x.vsys_min_kms) + " (vsys_max_kms = " + format_option_value(x.vsys_max_kms) + ")",
      "need finite bounds with vsys_min_kms <= vsys_max_kms");
  check_option(std::isfinite(x.xc_pc), path, "xc_vsys.xc_pc", x.xc_pc, "must be finite");
  check_option(std::isfinite(x.vsys_kms), path, "xc_vsys.vsys_kms", x.vsys_kms, "must be finite");
  check_option(
      std::isfinite(convergence.tolerance) && convergence.tolerance > 0.0 && convergence.tolerance < 1.0,
      path, "convergence.tolerance", convergence.tolerance, "must be in (0, 1)");
  check_option(convergence.n_lengths >= 2 && convergence.n_lengths <= 100000, path, "convergence.n_lengths",
               std::to_string(convergence.n_lengths), "must be in [2, 100000]");
  const auto& u = uncertainty;
  check_option(u.min_pairs >= 1 && u.min_pairs <= 10000, path, "uncertainty.min_pairs",
               std::to_string(u.min_pairs), "must be in [1, 10000]");
  // 1e6 resamples: far beyond any useful error bar, and a bound on the run time.
  check_option(u.n_bootstrap >= 0 && u.n_bootstrap <= 1000000, path, "uncertainty.n_bootstrap",
               std::to_string(u.n_bootstrap), "must be in [0, 1000000]");
  check_option(u.particle_groups == 0 || (u.particle_groups >= 2 && u.particle_groups <= 255), path,
               "uncertainty.particle_groups", std::to_string(u.particle_groups),
               "must be 0 (off) or in [2, 255]");
  check_option(u.n_particle_bootstrap >= 0 && u.n_particle_bootstrap <= 1000000, path,
               "uncertainty.n_particle_bootstrap", std::to_string(u.n_particle_bootstrap),
               "must be in [0, 1000000]");
  check_option(u.n_monte_carlo >= 0 && u.n_monte_carlo <= 1000000, path, "uncertainty.n_monte_carlo",
               std::to_string(u.n_monte_carlo), "must be in [0, 1000000]");
  check_option(std::isfinite(u.sigma_pa_deg) && u.sigma_pa_deg >= 0.0, path, "uncertainty.sigma_pa_deg",
               u.sigma_pa_deg, "must be >= 0");
  check_option(std::isfinite(u.sigma_centre_arcsec) && u.sigma_centre_arcsec >= 0.0, path,
               "uncertainty.sigma_centre_arcsec", u.sigma_centre_arcsec, "must be >= 0");
  check_option(std::isfinite(u.sigma_incl_deg) && u.sigma_incl_deg >= 0.0, path, "uncertainty.sigma_incl_deg",
               u.sigma_incl_deg, "must be >= 0");
}

}  // namespace twcore
