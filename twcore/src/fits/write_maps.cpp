// write_maps: one multi-extension FITS file per map set (docs/FORMATS.md),
// written to a temporary name and renamed when complete.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "fits/atomic_output.hpp"
#include "fits/fits_cards.hpp"
#include "fits/fits_handle.hpp"
#include "twcore/error.hpp"
#include "twcore/fits_io.hpp"

namespace twcore {

namespace {

using detail::FitsHandle;
namespace card = detail::card;

// The view and observation cards, repeated in the primary HDU and in every
// image HDU so that a single extension cut out of the file describes itself.
void write_view_cards(const FitsHandle& f, const MapSet& m) {
  const SkyGeometry& g = m.geometry;
  const Provenance& p = m.provenance;
  detail::write_string(f, "ORIGIN", "twmock", "mock IFS maps (docs/FORMATS.md)");
  if (p.phi_bar_deg) detail::write_double(f, card::phi_bar, *p.phi_bar_deg, "[deg] bar angle in disk plane");
  if (g.incl_deg) detail::write_double(f, card::incl, *g.incl_deg, "[deg] assumed inclination");
  if (p.incl_deg) detail::write_double(f, card::incl_true, *p.incl_deg, "[deg] true inclination");
  detail::write_double(f, card::pa, g.pa_disk_deg, "[deg] assumed disk PA, +Y_grid to +X_grid");
  if (p.pa_disk_deg) detail::write_double(f, card::pa_true, *p.pa_disk_deg, "[deg] true disk PA");
  if (p.dpa_deg) detail::write_double(f, card::dpa, *p.dpa_deg, "[deg] PA error (true disk turned CCW)");
  if (p.seeing_fwhm_arcsec) {
    detail::write_double(f, card::seeing, *p.seeing_fwhm_arcsec, "[arcsec] PSF FWHM");
  }
  detail::write_double(f, card::spaxel, g.spaxel_arcsec, "[arcsec] spaxel side");
  detail::write_double(f, card::distance, g.distance_mpc, "[Mpc] distance");
  if (p.n_particles) detail::write_long(f, card::n_particles, *p.n_particles, "particles projected");
  if (p.omega_true_kms_kpc) {
    detail::write_double(f, card::omega_true, *p.omega_true_kms_kpc, "[km/s/kpc] true pattern speed");
  }
  if (m.n_bins) detail::write_long(f, card::n_bins, *m.n_bins, "number of Voronoi bins");
}

// One WCS description (alt = "" for the primary, "A" for the alternate):
// linear arcsec offsets from the galaxy centre (conventions.hpp: CRPIX =
// 0-based centre + 1), or RA---TAN / DEC--TAN about the centre's sky position
// with +X_grid East and +Y_grid North; plus the velocity axis of a LOSVD cube.
void write_wcs_axes(const FitsHandle& f, const MapSet& m, const LosvdCube* cube, const std::string& alt,
                    const SkyCoord* sky) {
  const SkyGeometry& g = m.geometry;
  const auto key = [&](const char* k) { return std::string(k) + alt; };
  detail::write_long(f, key("WCSAXES").c_str(), cube != nullptr ? 3 : 2, "number of WCS axes");
  if (sky != nullptr) {
    detail::write_string(f, key("WCSNAME").c_str(), "SKY", "celestial: +X_grid East, +Y_grid North");
    detail::write_string(f, key("RADESYS").c_str(), "ICRS", "");
    detail::write_string(f, key("CTYPE1").c_str(), "RA---TAN", "");
    detail::write_string(f, key("CTYPE2").c_str(), "DEC--TAN", "");
    detail::write_string(f, key("CUNIT1").c_str(), "deg", "");
    detail::write_string(f, key("CUNIT2").c_str(), "deg", "");
    detail::write_double(f, key("CRVAL1").c_str(), sky->ra_deg, "[deg] RA of the galaxy centre");
    detail::write_double(f, key("CRVAL2").c_str(), sky->dec_deg, "[deg] Dec of the galaxy centre");
    detail::write_double(f, key("CDELT1").c_str(), g.spaxel_arcsec / 3600.0,
                         "[deg] spaxel side, East along +X");
    detail::write_double(f, key("CDELT2").c_str(), g.spaxel_arcsec / 3600.0, "[deg] spaxel side");
  } else {
    detail::write_string(f, key("WCSNAME").c_str(), "OFFSET", "arcsec from the galaxy centre");
    detail::write_string(f, key("CTYPE1").c_str(), "OFFSET-X", "X_grid offset from the galaxy centre");
    detail::write_string(f, key("CTYPE2").c_str(), "OFFSET-Y", "Y_grid offset from the galaxy centre");
    detail::write_string(f, key("CUNIT1").c_str(), "arcsec", "");
    detail::write_string(f, key("CUNIT2").c_str(), "arcsec", "");
    detail::write_double(f, key("CRVAL1").c_str(), 0.0, "[arcsec]");
    detail::write_double(f, key("CRVAL2").c_str(), 0.0, "[arcsec]");
    detail::write_double(f, key("CDELT1").c_str(), g.spaxel_arcsec, "[arcsec] spaxel side");
    detail::write_double(f, key("CDELT2").c_str(), g.spaxel_arcsec, "[arcsec] spaxel side");
  }
  detail::write_double(f, key("CRPIX1").c_str(), g.centre_x_pix + 1.0, "galaxy centre (1-based pixel)");
  detail::write_double(f, key("CRPIX2").c_str(), g.centre_y_pix + 1.0, "galaxy centre (1-based pixel)");
  if (cube != nullptr) {
    detail::write_string(f, key("CTYPE3").c_str(), "VELO", "line-of-sight velocity, channel centres");
    detail::write_string(f, key("CUNIT3").c_str(), "km/s", "");
    detail::write_double(f, key("CRPIX3").c_str(), 1.0, "first channel");
    detail::write_double(f, key("CRVAL3").c_str(), cube->channel_centre_kms(0),
                         "[km/s] centre of the first channel");
    detail::write_double(f, key("CDELT3").c_str(), cube->channel_kms, "[km/s] channel width");
  }
}

void write_wcs(const FitsHandle& f, const MapSet& m, const LosvdCube* cube, const FitsWriteOptions& o) {
  if (o.centre_sky) {
    write_wcs_axes(f, m, cube, "", &*o.centre_sky);
    write_wcs_axes(f, m, cube, "A", nullptr);
  } else {
    write_wcs_axes(f, m, cube, "", nullptr);
  }
}

// BUNIT astropy parses (generic format) for twmock's per-spaxel flux units:
// the per-spaxel quantity, with the spaxel's area in SPAXAREA.
struct FitsUnit {
  std::string bunit;
  bool per_spaxel = false;
};

FitsUnit fits_unit(const std::string& text) {
  FitsUnit u;
  std::string t = text;
  const std::string suffix = "/spaxel";
  if (t.size() >= suffix.size() && t.compare(t.size() - suffix.size(), suffix.size(), suffix) == 0) {
    t.erase(t.size() - suffix.size());
    u.per_spaxel = true;
  }
  const std::pair<const char*, const char*> names[] = {{"Lsun", "solLum"}, {"Msun", "solMass"}};
  for (const auto& [from, to] : names) {
    const auto at = t.find(from);
    if (at != std::string::npos) t.replace(at, std::string(from).size(), to);
  }
  u.bunit = t;
  return u;
}

template <class T>
void write_image(const FitsHandle& f, const MapSet& m, const FitsWriteOptions& o, const char* extname,
                 int bitpix, int datatype, const T* data, const std::string& bunit, bool flux_like = false,
                 const LosvdCube* cube = nullptr) {
  const std::string what = std::string("HDU ") + extname;
  long naxes[3] = {m.nx(), m.ny(), cube != nullptr ? cube->nchan : 1};
  const int naxis = cube != nullptr ? 3 : 2;
  int status = 0;
  fits_create_img(f.get(), bitpix, naxis, naxes, &status);
  f.check(status, what + ": creating the image");
  detail::write_string(f, card::extname, extname, "");
  const FitsUnit unit = flux_like ? fits_unit(bunit) : FitsUnit{bunit, false};
  detail::write_string(f, card::bunit, unit.bunit, unit.bunit.empty() ? "dimensionless" : "");
  if (flux_like) {
    detail::write_string(f, card::flux_unit, bunit, "flux unit as twmock names it");
    if (unit.per_spaxel) {
      const double area = m.geometry.spaxel_arcsec * m.geometry.spaxel_arcsec;
      detail::write_double(f, card::spaxel_area, area, "[arcsec2] BUNIT is per spaxel of this area");
    }
  }
  write_wcs(f, m, cube, o);
  write_view_cards(f, m);
  const LONGLONG n = static_cast<LONGLONG>(naxes[0]) * naxes[1] * naxes[2];
  // CFITSIO takes a non-const pointer but only reads the array.
  fits_write_img(f.get(), datatype, 1, n, const_cast<T*>(data), &status);
  f.check(status, what + ": writing " + std::to_string(n) + " pixels");
  detail::write_checksum_cards(f.get(), &status);
  f.check(status, what + ": writing CHECKSUM/DATASUM");
}

void validate_cube(const MapSet& m, const std::string& where) {
  if (!m.losvd) return;
  const LosvdCube& c = *m.losvd;
  if (c.nx != m.nx() || c.ny != m.ny()) {
    throw InputError(where + ": LOSVD cube is " + std::to_string(c.nx) + "x" + std::to_string(c.ny) +
                     " but FLUX is " + std::to_string(m.nx()) + "x" + std::to_string(m.ny()) +
                     ": every map must have the same shape");
  }
  if (c.nchan <= 0 || c.data.size() != static_cast<std::size_t>(c.nx) * c.ny * c.nchan) {
    throw InputError(where + ": LOSVD cube has " + std::to_string(c.data.size()) + " values for " +
                     std::to_string(c.nchan) + " channels of " + std::to_string(c.nx) + "x" +
                     std::to_string(c.ny) + ": expected nchan > 0 and nx*ny*nchan values");
  }
  if (!(c.channel_kms > 0.0) || !std::isfinite(c.channel_kms) || !std::isfinite(c.v_min_kms)) {
    throw InputError(where + ": LOSVD channel width " + std::to_string(c.channel_kms) + " km/s, lower edge " +
                     std::to_string(c.v_min_kms) + " km/s: expected finite, width > 0");
  }
}

void write_all(const FitsHandle& f, const MapSet& m, const FitsWriteOptions& o) {
  int status = 0;
  // Empty primary HDU (NAXIS = 0) carrying the view and observation cards.
  fits_create_img(f.get(), BYTE_IMG, 0, nullptr, &status);
  f.check(status, "creating the primary HDU");
  write_view_cards(f, m);
  detail::write_checksum_cards(f.get(), &status);
  f.check(status, "primary HDU: writing CHECKSUM/DATASUM");

  const std::string kms = "km/s";
  write_image(f, m, o, "FLUX", DOUBLE_IMG, TDOUBLE, m.flux.data(), m.flux_unit, true);
  write_image(f, m, o, "VEL", DOUBLE_IMG, TDOUBLE, m.velocity.data(), kms);
  if (m.dispersion) write_image(f, m, o, "SIGMA", DOUBLE_IMG, TDOUBLE, m.dispersion->data(), kms);
  if (m.flux_err)
    write_image(f, m, o, "FLUX_ERR", DOUBLE_IMG, TDOUBLE, m.flux_err->data(), m.flux_unit, true);
  if (m.velocity_err) write_image(f, m, o, "VEL_ERR", DOUBLE_IMG, TDOUBLE, m.velocity_err->data(), kms);
  if (m.bin_id) {
    static_assert(sizeof(int) == 4, "BINID is written as 32-bit integers");
    write_image(f, m, o, "BINID", LONG_IMG, TINT, m.bin_id->data(), std::string());
  }
  if (!m.mask.empty()) {
    // On disk 1 = masked (the usual FITS data-quality sense, as in MaNGA DAP
    // masks); in memory MapSet::mask is 1 = valid.
    std::vector<unsigned char> bad(m.mask.size());
    for (std::size_t k = 0; k < bad.size(); ++k) bad[k] = m.mask[k] != 0 ? 0 : 1;
    write_image(f, m, o, "MASK", BYTE_IMG, TBYTE, bad.data(), std::string());
  }
  if (m.losvd) {
    write_image(f, m, o, "LOSVD", DOUBLE_IMG, TDOUBLE, m.losvd->data.data(), m.flux_unit, true, &*m.losvd);
  }
}

}  // namespace

void write_maps(const MapSet& maps, const std::filesystem::path& path, const FitsWriteOptions& options) {
  const std::string where = path.string();
  maps.validate(where);
  validate_cube(maps, where);
  if (options.centre_sky) {
    const SkyCoord& c = *options.centre_sky;
    if (!(std::isfinite(c.ra_deg) && c.ra_deg >= 0.0 && c.ra_deg < 360.0 && std::isfinite(c.dec_deg) &&
          c.dec_deg >= -90.0 && c.dec_deg <= 90.0)) {
      throw InputError(where + ": sky centre RA, Dec = " + std::to_string(c.ra_deg) + ", " +
                       std::to_string(c.dec_deg) + " deg: expected RA in [0, 360) and Dec in [-90, 90]");
    }
  }
  detail::write_atomically({path}, [&](const std::vector<std::filesystem::path>& temp) {
    FitsHandle f = FitsHandle::create(temp[0], where);
    write_all(f, maps, options);
    f.close();
  });
}

}  // namespace twcore
