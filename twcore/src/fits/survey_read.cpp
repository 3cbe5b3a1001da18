// read_survey_maps: layout detection by content, dispatch to the layout
// readers, and the readers of the simple layouts (twmock, user, PHANGS-MUSE).
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>
#include <vector>

#include "fits/fits_cards.hpp"
#include "fits/fits_probe.hpp"
#include "fits/map_planes.hpp"
#include "fits/survey_internal.hpp"
#include "twcore/error.hpp"
#include "twcore/survey_maps.hpp"

namespace twcore {

MapLayout parse_layout(const std::string& name, const std::string& what) {
  MapLayout layout{};
  if (lookup_enum(name, layout)) return layout;
  // auto: the caller leaves the layout unset (told from the content).
  throw ConfigError(what + " " + name + ": expected auto, " + join_names(canonical_names<MapLayout>()));
}

namespace detail {

std::string layout_label(const SurveyReadOptions& options, MapLayout layout) {
  if (options.layout) return options.fits.name_of("layout") + " " + to_string(layout);
  return std::string("layout ") + to_string(layout) + " (told from the file's content)";
}

namespace {

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// An image <LINE>_VEL whose <LINE> is a PHANGS line name (letters then the
// rest wavelength, e.g. HA6562, OIII5006).
bool has_phangs_line(const FitsHandle& f) {
  int status = 0, n = 0;
  fits_get_num_hdus(f.get(), &n, &status);
  for (int k = 2; k <= n; ++k) {
    fits_movabs_hdu(f.get(), k, nullptr, &status);
    const auto name = read_string(f, card::extname, hdu_label(k));
    if (!name || name->size() < 5 || name->compare(name->size() - 4, 4, "_VEL") != 0) continue;
    const std::string line = name->substr(0, name->size() - 4);
    const bool digits_end = !line.empty() && std::isdigit(static_cast<unsigned char>(line.back()));
    if (digits_end && line.find('_') == std::string::npos) return true;
  }
  return false;
}

}  // namespace

// twmock's own mocks: read_maps with the header cards, plus a celestial WCS
// when the mock was written with RA/Dec.
LayoutRead read_twmock(const std::filesystem::path& path, const SurveyReadOptions& options) {
  probe_fits_file(path);
  {
    const FitsHandle f = FitsHandle::open_read(path);
    for (const char* ext : {"FLUX", "VEL"}) {
      if (!has_hdu(f, ext, IMAGE_HDU)) {
        throw InputError(path.string() + ": " + layout_label(options, MapLayout::twmock) +
                         ": no image extension " + ext +
                         " (a twmock mock has FLUX, VEL, ...; docs/FORMATS.md); the file has: " + list_hdus(f));
      }
    }
  }
  FitsReadOptions fo;
  fo.option_names = options.fits.option_names;
  LayoutRead r;
  r.layout = MapLayout::twmock;
  r.where = path.string();
  r.maps = read_maps(path, fo);
  const SkyGeometry& g = r.maps.geometry;
  r.spaxel_arcsec = g.spaxel_arcsec;
  r.distance_mpc = g.distance_mpc;
  r.pa_disk_deg = g.pa_disk_deg;
  r.incl_deg = g.incl_deg;
  r.centre = PixelPoint{g.centre_x_pix, g.centre_y_pix};
  r.centre_source = "CRPIX1/2 (twmock: the galaxy centre)";
  r.frame = "twmock mock: velocities relative to the galaxy";
  r.description = "twmock map set (FLUX, VEL" + std::string(r.maps.losvd ? ", LOSVD" : "") + ")";
  FitsHandle f = FitsHandle::open_read(path);
  r.wcs = read_celestial_wcs(f, hdu_number(f, "VEL", IMAGE_HDU), "VEL");
  f.close();
  r.n_masked = count_masked(r.maps);
  return r;
}

// Extensions named by the user (FitsReadOptions); no twmock cards are
// trusted (a real product's PA or INCL card may mean something else).
LayoutRead read_user(const std::filesystem::path& path, const SurveyReadOptions& options) {
  probe_fits_file(path);
  FitsHandle f = FitsHandle::open_read(path);
  MapPlanes planes = read_planes(f, options.fits);
  LayoutRead r;
  r.layout = MapLayout::user;
  r.where = path.string();
  r.maps = std::move(planes.maps);
  r.description = "extensions " + planes.flux_ext + " (flux), " + planes.velocity_ext + " (velocity)";
  for (const auto& e : planes.error_kinds) r.notes.push_back(e);
  r.wcs = read_celestial_wcs(f, planes.velocity_hdu, planes.velocity_ext);
  if (!r.wcs) r.spaxel_arcsec = wcs_spaxel_arcsec(f, planes.velocity_hdu, planes.velocity_ext);
  int status = 0;
  fits_movabs_hdu(f.get(), planes.velocity_hdu, nullptr, &status);
  double crpix[2] = {0.0, 0.0};
  fits_read_key(f.get(), TDOUBLE, "CRPIX1", &crpix[0], nullptr, &status);
  fits_read_key(f.get(), TDOUBLE, "CRPIX2", &crpix[1], nullptr, &status);
  if (status == 0) {
    r.centre = PixelPoint{crpix[0] - 1.0, crpix[1] - 1.0};
    r.centre_source =
        "CRPIX1/2 of " + planes.velocity_ext + " (the WCS reference pixel: check it is the nucleus)";
  } else {
    fits_clear_errmsg();
  }
  r.frame = "as in the file";
  r.n_masked = count_masked(r.maps);
  f.close();
  return r;
}

// PHANGS-MUSE DR1 MAPS (Emsellem et al. 2022, A&A 659, A191, Sect. 6): one
// 2-D image per quantity with the mosaic's celestial WCS, NaN where there is
// no measurement; stellar kinematics V_STARS / FORM_ERR_V_STARS /
// SIGMA_STARS, emission lines <LINE>_FLUX(_ERR) / _VEL(_ERR) / _SIGMA.
LayoutRead read_phangs(const std::filesystem::path& path, const SurveyReadOptions& options) {
  probe_fits_file(path);
  FitsHandle f = FitsHandle::open_read(path);
  if (!has_hdu(f, "V_STARS", IMAGE_HDU) && !has_phangs_line(f)) {
    throw InputError(path.string() + ": " + layout_label(options, MapLayout::phangs) +
                     ": no image extension V_STARS or <LINE>_VEL (a PHANGS-MUSE MAPS file has FLUX, "
                     "V_STARS, ...); the file has: " +
                     list_hdus(f));
  }
  FitsReadOptions fo;
  fo.option_names = options.fits.option_names;
  fo.mask_ext = "";
  // The public DR1 MAPS name the Voronoi bins BIN_ID.
  fo.binid_ext = has_hdu(f, "BIN_ID", IMAGE_HDU) ? "BIN_ID" : has_hdu(f, "BINID", IMAGE_HDU) ? "BINID" : "";
  fo.cube_ext = "";
  std::string what;
  if (options.line.empty()) {
    if (!has_hdu(f, "FLUX", IMAGE_HDU)) {
      // The public DR1 MAPS carry the stellar kinematics without a stellar
      // flux image (Emsellem et al. 2022, Sect. 6; their IMAGES products have it).
      throw InputError(path.string() + ": " + layout_label(options, MapLayout::phangs) +
                       ": V_STARS but no FLUX image: the TW integrals weight the velocities by the stellar "
                       "surface brightness, which PHANGS-MUSE DR1 MAPS do not carry; add the white-light (or "
                       "stellar-mass) image of the same grid as an extension FLUX, or give " +
                       options.fits.name_of("line") + " HA6562 for the gas");
    }
    fo.flux_ext = "FLUX";
    fo.velocity_ext = "V_STARS";
    fo.velocity_err_ext = "FORM_ERR_V_STARS";
    fo.dispersion_ext = "SIGMA_STARS";
    fo.flux_err_ext = "";
    what = "stellar kinematics V_STARS, flux FLUX";
  } else {
    const std::string line = upper(options.line);
    if (!has_hdu(f, line + "_VEL", IMAGE_HDU)) {
      throw InputError(path.string() + ": no image " + line + "_VEL for " + options.fits.name_of("line") +
                       " " + options.line +
                       " (PHANGS-MUSE names lines as e.g. HA6562, OIII5006); the file has: " + list_hdus(f));
    }
    fo.flux_ext = line + "_FLUX";
    fo.flux_err_ext = line + "_FLUX_ERR";
    fo.velocity_ext = line + "_VEL";
    fo.velocity_err_ext = line + "_VEL_ERR";
    fo.dispersion_ext = line + "_SIGMA";
    what = "gas kinematics " + line + "_VEL, flux " + line + "_FLUX";
  }
  MapPlanes planes = read_planes(f, fo);
  LayoutRead r;
  r.layout = MapLayout::phangs;
  r.where = path.string();
  r.maps = std::move(planes.maps);
  r.description = "PHANGS-MUSE MAPS: " + what;
  r.wcs = read_celestial_wcs(f, planes.velocity_hdu, planes.velocity_ext);
  r.frame = "PHANGS-MUSE velocities as stored (checked below)";
  r.n_masked = count_masked(r.maps);
  r.notes.push_back("spaxels with NaN in " + fo.flux_ext + " or " + fo.velocity_ext + " are masked");
  f.close();
  return r;
}

}  // namespace detail

MapLayout detect_layout(const std::filesystem::path& path) {
  using namespace detail;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return MapLayout::gist;
  probe_fits_file(path);
  FitsHandle f = FitsHandle::open_read(path);
  const auto frmt = primary_string(f, "DAPFRMT");
  if (frmt && upper(*frmt).rfind("MAPS", 0) == 0) return MapLayout::manga_dap;
  if (has_hdu(f, "TABLE", BINARY_TBL) || has_hdu(f, "KIN_DATA", BINARY_TBL)) return MapLayout::gist;
  if (has_hdu(f, "STELLAR_VEL", IMAGE_HDU) && has_hdu(f, "SPX_MFLUX", IMAGE_HDU)) return MapLayout::manga_dap;
  if (has_hdu(f, "V_STARS", IMAGE_HDU) || has_phangs_line(f)) return MapLayout::phangs;
  const auto origin = primary_string(f, "ORIGIN");
  if ((origin && *origin == "twmock") || (has_hdu(f, "FLUX", IMAGE_HDU) && has_hdu(f, "VEL", IMAGE_HDU)))
    return MapLayout::twmock;
  if (has_hdu(f, "V", IMAGE_HDU) && (has_hdu(f, "FORM_ERR_V", IMAGE_HDU) || has_hdu(f, "SIGMA", IMAGE_HDU)))
    return MapLayout::gist;
  if (has_hdu(f, "BINID", IMAGE_HDU) && has_hdu(f, "FLUX", IMAGE_HDU) && has_hdu(f, "SNRBIN", IMAGE_HDU))
    return MapLayout::gist;
  throw InputError(path.string() +
                   ": cannot tell the layout (not a twmock mock, MaNGA DAP MAPS, GIST/nGIST " +
                   "product or PHANGS-MUSE MAPS); the file has: " + list_hdus(f) +
                   "; give --layout user with --flux-ext and --vel-ext");
}

SurveyMaps read_survey_maps(const std::filesystem::path& path, const SurveyReadOptions& options) {
  const MapLayout layout = options.layout ? *options.layout : detect_layout(path);
  if (!options.line.empty() && (layout == MapLayout::twmock || layout == MapLayout::gist)) {
    throw ConfigError(options.fits.name_of("line") + " " + options.line + ": the " + to_string(layout) +
                      " layout has no emission-line maps (" + path.string() + ")");
  }
  if (!options.mask_bits.empty() && layout != MapLayout::manga_dap) {
    throw ConfigError(options.fits.name_of("mask_bits") + ": mask bits apply to MaNGA DAP bitmasks; " +
                      path.string() + " is read as layout " + to_string(layout));
  }
  std::error_code ec;
  if (layout != MapLayout::gist && std::filesystem::is_directory(path, ec)) {
    throw ConfigError(path.string() + ": a directory (a GIST run is read as one), but " +
                      detail::layout_label(options, layout) + " reads one FITS file: give the file");
  }
  detail::LayoutRead read;
  switch (layout) {
    case MapLayout::twmock:
      read = detail::read_twmock(path, options);
      break;
    case MapLayout::manga_dap:
      read = detail::read_manga_dap(path, options);
      break;
    case MapLayout::gist:
      read = detail::read_gist(path, options);
      break;
    case MapLayout::phangs:
      read = detail::read_phangs(path, options);
      break;
    case MapLayout::user:
      read = detail::read_user(path, options);
      break;
  }
  return detail::resolve_geometry(std::move(read), options);
}

}  // namespace twcore
