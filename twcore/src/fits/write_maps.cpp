// write_maps: one multi-extension FITS file per map set (docs/FORMATS.md),
// written to a temporary name and renamed when complete.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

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

// Linear WCS in arcsec offsets from the galaxy centre (conventions.hpp:
// CRPIX = 0-based centre + 1), plus the velocity axis of a LOSVD cube.
void write_wcs(const FitsHandle& f, const MapSet& m, const LosvdCube* cube) {
  const SkyGeometry& g = m.geometry;
  detail::write_long(f, "WCSAXES", cube != nullptr ? 3 : 2, "number of WCS axes");
  detail::write_string(f, "CTYPE1", "OFFSET-X", "X_grid offset from the galaxy centre");
  detail::write_string(f, "CTYPE2", "OFFSET-Y", "Y_grid offset from the galaxy centre");
  detail::write_string(f, "CUNIT1", "arcsec", "");
  detail::write_string(f, "CUNIT2", "arcsec", "");
  detail::write_double(f, "CRPIX1", g.centre_x_pix + 1.0, "galaxy centre (1-based pixel)");
  detail::write_double(f, "CRPIX2", g.centre_y_pix + 1.0, "galaxy centre (1-based pixel)");
  detail::write_double(f, "CRVAL1", 0.0, "[arcsec]");
  detail::write_double(f, "CRVAL2", 0.0, "[arcsec]");
  detail::write_double(f, "CDELT1", g.spaxel_arcsec, "[arcsec] spaxel side");
  detail::write_double(f, "CDELT2", g.spaxel_arcsec, "[arcsec] spaxel side");
  if (cube != nullptr) {
    detail::write_string(f, "CTYPE3", "VELO", "line-of-sight velocity, channel centres");
    detail::write_string(f, "CUNIT3", "km/s", "");
    detail::write_double(f, "CRPIX3", 1.0, "first channel");
    detail::write_double(f, "CRVAL3", cube->channel_centre_kms(0), "[km/s] centre of the first channel");
    detail::write_double(f, "CDELT3", cube->channel_kms, "[km/s] channel width");
  }
}

template <class T>
void write_image(const FitsHandle& f, const MapSet& m, const char* extname, int bitpix, int datatype,
                 const T* data, const std::string& bunit, const LosvdCube* cube = nullptr) {
  const std::string what = std::string("HDU ") + extname;
  long naxes[3] = {m.nx(), m.ny(), cube != nullptr ? cube->nchan : 1};
  const int naxis = cube != nullptr ? 3 : 2;
  int status = 0;
  fits_create_img(f.get(), bitpix, naxis, naxes, &status);
  f.check(status, what + ": creating the image");
  detail::write_string(f, card::extname, extname, "");
  detail::write_string(f, card::bunit, bunit, bunit.empty() ? "dimensionless" : "");
  write_wcs(f, m, cube);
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

void write_all(const FitsHandle& f, const MapSet& m) {
  int status = 0;
  // Empty primary HDU (NAXIS = 0) carrying the view and observation cards.
  fits_create_img(f.get(), BYTE_IMG, 0, nullptr, &status);
  f.check(status, "creating the primary HDU");
  write_view_cards(f, m);
  detail::write_checksum_cards(f.get(), &status);
  f.check(status, "primary HDU: writing CHECKSUM/DATASUM");

  const std::string kms = "km/s";
  write_image(f, m, "FLUX", DOUBLE_IMG, TDOUBLE, m.flux.data(), m.flux_unit);
  write_image(f, m, "VEL", DOUBLE_IMG, TDOUBLE, m.velocity.data(), kms);
  if (m.dispersion) write_image(f, m, "SIGMA", DOUBLE_IMG, TDOUBLE, m.dispersion->data(), kms);
  if (m.flux_err) write_image(f, m, "FLUX_ERR", DOUBLE_IMG, TDOUBLE, m.flux_err->data(), m.flux_unit);
  if (m.velocity_err) write_image(f, m, "VEL_ERR", DOUBLE_IMG, TDOUBLE, m.velocity_err->data(), kms);
  if (m.bin_id) {
    static_assert(sizeof(int) == 4, "BINID is written as 32-bit integers");
    write_image(f, m, "BINID", LONG_IMG, TINT, m.bin_id->data(), "");
  }
  if (!m.mask.empty()) {
    // On disk 1 = masked (the usual FITS data-quality sense, as in MaNGA DAP
    // masks); in memory MapSet::mask is 1 = valid.
    std::vector<unsigned char> bad(m.mask.size());
    for (std::size_t k = 0; k < bad.size(); ++k) bad[k] = m.mask[k] != 0 ? 0 : 1;
    write_image(f, m, "MASK", BYTE_IMG, TBYTE, bad.data(), "");
  }
  if (m.losvd) {
    write_image(f, m, "LOSVD", DOUBLE_IMG, TDOUBLE, m.losvd->data.data(), m.flux_unit, &*m.losvd);
  }
}

std::filesystem::path temporary_name(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  const auto ticks = std::chrono::steady_clock::now().time_since_epoch().count();
  // Built by appending: GCC 12 warns falsely (-Wrestrict) on "." + std::string&&.
  std::string leaf(1, '.');
  leaf += path.filename().string();
  leaf += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + "-" +
          std::to_string(ticks % 1000000);
  return path.parent_path() / leaf;
}

}  // namespace

void write_maps(const MapSet& maps, const std::filesystem::path& path) {
  const std::string where = path.string();
  maps.validate(where);
  validate_cube(maps, where);
  if (path.filename().empty()) throw InputError(where + ": output path names no file");
  const std::filesystem::path dir =
      path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw InputError(where + ": output directory " + dir.string() + " does not exist");
  }

  const std::filesystem::path temp = temporary_name(path);
  bool created = false;
  try {
    FitsHandle f = FitsHandle::create(temp, where);
    created = true;
    write_all(f, maps);
    f.close();
    std::filesystem::rename(temp, path, ec);
    if (ec) {
      throw InputError(where + ": cannot rename the completed temporary " + temp.filename().string() +
                       " onto it: " + ec.message());
    }
  } catch (...) {
    // Nothing is left behind: the handle is already closed (it lived in the
    // try block), so the partial temporary can be removed.
    if (created) std::filesystem::remove(temp, ec);
    throw;
  }
}

}  // namespace twcore
