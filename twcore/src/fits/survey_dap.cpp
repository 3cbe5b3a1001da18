// MaNGA DAP MAPS files, laid out as the DR17 DAP data model (Westfall et al.
// 2019, AJ 158, 231; sdss/mangadap docs/datamodel.rst, "DAP MAPS file"):
// 2-D maps in groups [property], [property]_IVAR, [property]_MASK, 3-D
// stacks whose channel names are the header cards C01, C02, ...; BINID in 5
// channels (binned spectra, stellar continuum, emission-line moments,
// emission-line models, spectral indices; -1 = in no bin); bitmasks of
// MANGA_DAPPIXMASK whose bit 30 is DONOTUSE; velocities relative to the input
// redshift cz = SCINPVEL (primary header), where OBJRA/OBJDEC give the galaxy.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "fits/fits_cards.hpp"
#include "fits/fits_probe.hpp"
#include "fits/map_planes.hpp"
#include "fits/survey_internal.hpp"
#include "twcore/error.hpp"

namespace twcore::detail {

namespace {

constexpr int donotuse_bit = 30;
constexpr int binid_stellar_channel = 1;  // 0-based: the stellar-continuum binning
constexpr int binid_emline_channel = 3;   // 0-based: the emission-line-model binning
constexpr double c_kms = 299792.458;

std::string trimmed(std::string s) {
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

bool same_name(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (std::tolower(static_cast<unsigned char>(a[k])) != std::tolower(static_cast<unsigned char>(b[k])))
      return false;
  }
  return true;
}

// 0-based channel of emission line `line` in the 3-D extension `ext`, by its
// C<n> card (C01 or C1: 1-based channel numbers).
int line_channel(const FitsHandle& f, const std::string& ext, const std::string& line,
                 const std::string& flag) {
  const int number = hdu_number(f, ext, IMAGE_HDU);
  if (number == 0)
    throw InputError(f.name() + ": no image extension " + ext + "; the file has: " + list_hdus(f));
  int status = 0;
  fits_movabs_hdu(f.get(), number, nullptr, &status);
  long naxes[3] = {1, 1, 1};
  int naxis = 0;
  fits_get_img_dim(f.get(), &naxis, &status);
  fits_get_img_size(f.get(), 3, naxes, &status);
  f.check(status, "HDU " + ext + ": reading NAXISn");
  const long n = naxis == 3 ? naxes[2] : 1;
  std::string names;
  for (long c = 1; c <= n && c <= 999; ++c) {
    char k2[16], k1[16];
    std::snprintf(k2, sizeof(k2), "C%02ld", c);
    std::snprintf(k1, sizeof(k1), "C%ld", c);
    auto v = read_string(f, k2, ext);
    if (!v) v = read_string(f, k1, ext);
    if (!v) continue;
    const std::string name = trimmed(*v);
    if (same_name(name, line)) return static_cast<int>(c - 1);
    names += (names.empty() ? "" : ", ") + name;
  }
  throw InputError(f.name() + ": " + flag + " " + line + ": no channel of " + ext +
                   " has that name (cards C01..C" + std::to_string(n) +
                   "); the lines are: " + (names.empty() ? "(no C<n> cards)" : names));
}

// SPX_SKYCOO ("sky-right offsets -- +x toward +RA and +y toward +DEC -- of
// each spaxel from the galaxy center", arcsec) as a least-squares plane per
// channel: the pixel where both vanish, and the (East, North) arcsec of one
// pixel step along +x and +y -- a WCS of its own, checked against the header's.
struct SkycooPlane {
  PixelPoint zero;
  CelestialWcs::Steps steps;
};

std::optional<SkycooPlane> skycoo_plane(const FitsHandle& f, long nx, long ny) {
  if (!has_hdu(f, "SPX_SKYCOO", IMAGE_HDU)) return std::nullopt;
  std::array<std::array<double, 3>, 2> coef{};
  for (int ch = 0; ch < 2; ++ch) {
    const auto v = read_image_plane(f, "SPX_SKYCOO", ch, nx, ny);
    double m[3][3] = {}, r[3] = {};
    for (long iy = 0; iy < ny; ++iy) {
      for (long ix = 0; ix < nx; ++ix) {
        const double z = v[static_cast<std::size_t>(iy * nx + ix)];
        if (!std::isfinite(z)) continue;
        const double b[3] = {1.0, static_cast<double>(ix), static_cast<double>(iy)};
        for (int i = 0; i < 3; ++i) {
          r[i] += b[i] * z;
          for (int j = 0; j < 3; ++j) m[i][j] += b[i] * b[j];
        }
      }
    }
    // Cramer's rule on the 3x3 normal equations.
    const auto det3 = [](const double a[3][3]) {
      return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
             a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
             a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    };
    const double d = det3(m);
    if (!(std::fabs(d) > 0.0)) return std::nullopt;
    for (int k = 0; k < 3; ++k) {
      double t[3][3];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) t[i][j] = j == k ? r[i] : m[i][j];
      coef[ch][k] = det3(t) / d;
    }
  }
  // Solve a1 x + a2 y = -a0, b1 x + b2 y = -b0.
  const double a1 = coef[0][1], a2 = coef[0][2], b1 = coef[1][1], b2 = coef[1][2];
  const double det = a1 * b2 - a2 * b1;
  if (!(std::fabs(det) > 0.0)) return std::nullopt;
  SkycooPlane p;
  p.zero = {(-coef[0][0] * b2 + a2 * coef[1][0]) / det, (-a1 * coef[1][0] + coef[0][0] * b1) / det};
  p.steps.east[0] = a1;
  p.steps.east[1] = a2;
  p.steps.north[0] = b1;
  p.steps.north[1] = b2;
  return p;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3g", v);
  return buf;
}

// SPX_SKYCOO and the header WCS describe the same sky: a pixel step must be
// the same (East, North) offset in both. 1% of a spaxel (0.6 deg of rotation)
// is far above the DAP's float32 offsets and its small-angle formula (~1e-7
// over a bundle), far below a PA error that matters.
void check_skycoo_against_wcs(const std::string& where, const SkycooPlane& p, const CelestialWcs& wcs,
                              const std::string& wcs_hdu) {
  const CelestialWcs::Steps w = wcs.sky_steps_arcsec(p.zero);
  const double side = std::sqrt(std::fabs(w.east[0] * w.north[1] - w.north[0] * w.east[1]));
  double worst = 0.0;
  for (int k = 0; k < 2; ++k) {
    worst = std::max({worst, std::fabs(w.east[k] - p.steps.east[k]), std::fabs(w.north[k] - p.steps.north[k])});
  }
  if (!(worst <= 0.01 * side)) {
    const double turn_w = std::atan2(w.north[1], w.east[1]), turn_s = std::atan2(p.steps.north[1], p.steps.east[1]);
    double turn = (turn_s - turn_w) * 180.0 / 3.14159265358979323846;
    turn = std::remainder(turn, 360.0);
    throw InputError(where + ": SPX_SKYCOO and the celestial WCS of " + wcs_hdu +
                     " disagree on the sky direction of a pixel step (by " + num(worst / side) +
                     " spaxel; the +y axis " + num(turn) +
                     " deg apart): the file contradicts itself and a sky PA cannot be put on the grid; give " +
                     "--pa-grid (PA_disk on the grid) with --centre-pix");
  }
}

}  // namespace

LayoutRead read_manga_dap(const std::filesystem::path& path, const SurveyReadOptions& options) {
  probe_fits_file(path);
  FitsHandle f = FitsHandle::open_read(path);
  const std::string flag_layout = layout_label(options, MapLayout::manga_dap);
  for (const char* ext : {"STELLAR_VEL", "SPX_MFLUX"}) {
    if (!has_hdu(f, ext, IMAGE_HDU)) {
      throw InputError(path.string() + ": " + flag_layout + ": no image extension " + ext +
                       " (a DAP MAPS file has SPX_MFLUX, STELLAR_VEL, ...); the file has: " + list_hdus(f));
    }
  }
  std::uint64_t bits = std::uint64_t{1} << donotuse_bit;
  std::string bit_text = "bit 30 (DONOTUSE)";
  for (const int b : options.mask_bits) {
    if (b < 0 || b > 63) {
      throw ConfigError(options.fits.name_of("mask_bits") + " " + std::to_string(b) +
                        ": expected bit numbers 0..63 of MANGA_DAPPIXMASK");
    }
    bits |= std::uint64_t{1} << b;
    bit_text += ", " + std::to_string(b);
  }
  FitsReadOptions fo;
  fo.option_names = options.fits.option_names;
  fo.mask_bits = bits;
  fo.cube_ext = "";
  fo.errors_are_ivar = true;
  fo.binid_ext = has_hdu(f, "BINID", IMAGE_HDU) ? "BINID" : "";
  std::string what;
  if (options.line.empty()) {
    fo.flux_ext = "SPX_MFLUX";
    fo.flux_err_ext = "SPX_MFLUX_IVAR";
    fo.velocity_ext = "STELLAR_VEL";
    fo.velocity_err_ext = "STELLAR_VEL_IVAR";
    fo.dispersion_ext = "STELLAR_SIGMA";
    fo.mask_ext = "STELLAR_VEL_MASK";
    fo.binid_plane = binid_stellar_channel;
    what =
        "stellar kinematics STELLAR_VEL (mask STELLAR_VEL_MASK, ivar STELLAR_VEL_IVAR), flux SPX_MFLUX, "
        "BINID channel 1 (stellar continuum)";
  } else {
    const int k = line_channel(f, "EMLINE_GVEL", options.line, options.fits.name_of("line"));
    fo.flux_ext = "EMLINE_GFLUX";
    fo.flux_err_ext = "EMLINE_GFLUX_IVAR";
    fo.velocity_ext = "EMLINE_GVEL";
    fo.velocity_err_ext = "EMLINE_GVEL_IVAR";
    fo.dispersion_ext = "EMLINE_GSIGMA";
    fo.mask_ext = "EMLINE_GVEL_MASK";
    fo.flux_plane = fo.velocity_plane = k;
    fo.binid_plane = binid_emline_channel;
    what = "gas kinematics EMLINE_GVEL channel " + std::to_string(k + 1) + " (" + options.line +
           "), flux EMLINE_GFLUX, BINID channel 3 (emission-line models)";
  }
  // The data model gives every property its _IVAR and _MASK (and the data
  // HDU names them in ERRDATA / QUALDATA): a DAP file without them was cut
  // short or stripped, and read on would silently drop the DONOTUSE mask
  // (a foreground star, the edge of the bundle) and the errors.
  for (const std::string& ext : {fo.velocity_err_ext, fo.mask_ext, fo.flux_err_ext}) {
    if (!has_hdu(f, ext, IMAGE_HDU)) {
      throw InputError(path.string() + ": " + flag_layout + ": no image extension " + ext +
                       " (the DAP data model has [property], [property]_IVAR and [property]_MASK): the file is "
                       "incomplete (truncated, or extensions removed); the file has: " +
                       list_hdus(f) + "; to read it anyway name the maps with " + options.fits.name_of("layout") +
                       " user");
    }
  }
  MapPlanes planes = read_planes(f, fo);
  LayoutRead r;
  r.layout = MapLayout::manga_dap;
  r.where = path.string();
  r.maps = std::move(planes.maps);
  MapSet& m = r.maps;
  // Spaxels in no bin (BINID = -1) carry no measurement (the DAP flags them
  // DONOTUSE too; a file that does not is still not trusted there).
  if (m.bin_id) {
    if (m.mask.empty()) m.mask.assign(m.flux.size(), 1);
    for (std::size_t k = 0; k < m.mask.size(); ++k) {
      if ((*m.bin_id)[k] < 0 && m.mask[k] != 0) {
        m.mask[k] = 0;
        m.flux.data()[k] = 0.0;
        m.velocity.data()[k] = 0.0;
      }
    }
  }
  const auto daptype = primary_string(f, "DAPTYPE");
  const auto plateifu = primary_string(f, "PLATEIFU");
  r.description = "MaNGA DAP MAPS" + (plateifu ? " " + trimmed(*plateifu) : std::string()) +
                  (daptype ? " (" + trimmed(*daptype) + ")" : std::string()) + ": " + what +
                  "; masked: " + bit_text + ", ivar <= 0, BINID < 0";
  r.wcs = read_celestial_wcs(f, planes.velocity_hdu, planes.velocity_ext);
  const auto ra = primary_number(f, "OBJRA");
  const auto dec = primary_number(f, "OBJDEC");
  if (ra && dec) {
    r.object = SkyCoord{*ra, *dec};
    r.object_source = "OBJRA/OBJDEC";
  }
  if (const auto plane = skycoo_plane(f, m.nx(), m.ny())) {
    r.centre = plane->zero;
    r.centre_source = "SPX_SKYCOO = (0, 0)";
    if (r.wcs) check_skycoo_against_wcs(path.string(), *plane, *r.wcs, planes.velocity_ext);
  }
  if (const auto cz = primary_number(f, "SCINPVEL")) {
    r.redshift = *cz / c_kms;
    r.redshift_source = "SCINPVEL = " + std::to_string(*cz) + " km/s (cz)";
    r.frame = "relative to the input redshift (SCINPVEL = " + std::to_string(*cz) + " km/s)";
  } else {
    r.frame = "relative to the DAP's input redshift (no SCINPVEL card)";
  }
  r.n_masked = count_masked(m);
  r.notes.push_back(std::to_string(planes.n_masked_by_mask_ext) + " spaxels masked by " + fo.mask_ext + " (" +
                    bit_text + ")");
  f.close();
  return r;
}

}  // namespace twcore::detail
