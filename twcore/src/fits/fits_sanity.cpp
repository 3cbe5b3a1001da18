#include "fits/fits_sanity.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "twcore/error.hpp"

namespace twcore::detail {
namespace {

std::string text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

void require_range(const std::string& file, const char* what, double v, double lo, double hi,
                   const char* unit) {
  if (std::isfinite(v) && v >= lo && v <= hi) return;
  throw InputError(file + ": " + what + " = " + text(v) + ": expected a value in [" + text(lo) + ", " +
                   text(hi) + "]" + unit);
}
void require_range(const std::string& file, const char* what, const std::optional<double>& v, double lo,
                   double hi, const char* unit) {
  if (v) require_range(file, what, *v, lo, hi, unit);
}

}  // namespace

void check_map_values(const MapSet& m, const std::string& file) {
  const SkyGeometry& g = m.geometry;
  // Angles beyond a few turns carry no precision (cos(1e300) is noise).
  require_range(file, "PA (card or pa_disk_deg)", g.pa_disk_deg, -360.0, 360.0, " deg");
  require_range(file, "INCL (card or incl_deg)", g.incl_deg, 0.0, 90.0, " deg");
  // A spaxel of more than a degree, a distance beyond the observable universe.
  require_range(file, "spaxel size (SPAXSIZE, WCS or spaxel_arcsec)", g.spaxel_arcsec, 1.0e-6, 3600.0,
                " arcsec");
  require_range(file, "DISTMPC (card or distance_mpc)", g.distance_mpc, 1.0e-6, 1.0e5, " Mpc");
  // The centre within a few map sizes of the map.
  const double span = 10.0 * std::max(m.nx(), m.ny());
  require_range(file, "centre x (CRPIX1 - 1 or centre_x_pix)", g.centre_x_pix, -span, span, " pix");
  require_range(file, "centre y (CRPIX2 - 1 or centre_y_pix)", g.centre_y_pix, -span, span, " pix");
  const Provenance& p = m.provenance;
  require_range(file, "PHIBAR", p.phi_bar_deg, -360.0, 360.0, " deg");
  require_range(file, "INCLTRUE", p.incl_deg, 0.0, 90.0, " deg");
  require_range(file, "PATRUE", p.pa_disk_deg, -360.0, 360.0, " deg");
  require_range(file, "DPA", p.dpa_deg, -180.0, 180.0, " deg");
  require_range(file, "SEEING", p.seeing_fwhm_arcsec, 0.0, 3600.0, " arcsec");
  require_range(file, "OMEGATRU", p.omega_true_kms_kpc, -1.0e6, 1.0e6, " km/s/kpc");
  if (p.n_particles) require_range(file, "NPART", static_cast<double>(*p.n_particles), 0.0, 1.0e15, "");
  if (m.n_bins)
    require_range(file, "NBINS", static_cast<double>(*m.n_bins), 0.0, static_cast<double>(m.nx()) * m.ny(),
                  " (at most one bin per spaxel)");
  if (m.losvd) {
    // Channels of at least 1 m/s, the cube within +-c.
    require_range(file, "LOSVD channel width (CDELT3)", m.losvd->channel_kms, 1.0e-3, 1.0e5, " km/s");
    require_range(file, "LOSVD lower velocity edge (CRVAL3, CRPIX3)", m.losvd->v_min_kms, -3.0e5, 3.0e5,
                  " km/s");
    require_range(file, "LOSVD upper velocity edge (CRVAL3, CDELT3, NAXIS3)",
                  m.losvd->v_min_kms + m.losvd->nchan * m.losvd->channel_kms, -3.0e5, 3.0e5, " km/s");
  }
}

}  // namespace twcore::detail
