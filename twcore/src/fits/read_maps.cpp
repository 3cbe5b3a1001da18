// read_maps: the twmock FITS layout, or a real data product whose extensions
// the user names (e.g. a MaNGA DAP MAPS file). docs/FORMATS.md.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "fits/fits_cards.hpp"
#include "fits/fits_handle.hpp"
#include "fits/fits_probe.hpp"
#include "fits/fits_sanity.hpp"
#include "fits/map_planes.hpp"
#include "fits/survey_internal.hpp"
#include "twcore/error.hpp"
#include "twcore/fits_io.hpp"
#include "twcore/units.hpp"

namespace twcore {

namespace {

using detail::FitsHandle;
namespace card = detail::card;

// An image HDU found by EXTNAME.
struct ImageHdu {
  int number = 0;  // 1-based, CFITSIO's numbering (1 = primary)
  std::string name;
  int naxis = 0;
  long naxes[3] = {1, 1, 1};
};

void move_to(const FitsHandle& f, int number) {
  int status = 0;
  fits_movabs_hdu(f.get(), number, nullptr, &status);
  f.check(status, "moving to HDU " + std::to_string(number));
}

// Finds the image extension `name`; nullopt if absent, InputError if it is
// present but not an image of 2 or 3 axes.
std::optional<ImageHdu> find_image(const FitsHandle& f, const std::string& name) {
  if (name.empty()) return std::nullopt;
  int status = 0;
  fits_movnam_hdu(f.get(), IMAGE_HDU, const_cast<char*>(name.c_str()), 0, &status);
  if (status == BAD_HDU_NUM) {
    fits_clear_errmsg();
    return std::nullopt;
  }
  f.check(status, "looking for extension " + name);
  ImageHdu hdu;
  hdu.name = name;
  fits_get_hdu_num(f.get(), &hdu.number);
  fits_get_img_dim(f.get(), &hdu.naxis, &status);
  f.check(status, "HDU " + name + ": reading NAXIS");
  if (hdu.naxis != 2 && hdu.naxis != 3) {
    throw InputError(f.name() + ": HDU " + name + " has NAXIS = " + std::to_string(hdu.naxis) +
                     ": expected a 2-D image or a 3-D stack of 2-D planes");
  }
  fits_get_img_size(f.get(), hdu.naxis, hdu.naxes, &status);
  f.check(status, "HDU " + name + ": reading NAXISn");
  // A wrong DATASUM means corrupted pixels. A wrong header CHECKSUM is
  // tolerated: headers are often edited by hand without updating it.
  int data_ok = 0;
  int hdu_ok = 0;
  fits_verify_chksum(f.get(), &data_ok, &hdu_ok, &status);
  f.check(status, "HDU " + name + ": verifying DATASUM");
  if (data_ok < 0) {
    throw InputError(f.name() + ": HDU " + name + ": the pixels do not match DATASUM: the file is corrupted");
  }
  return hdu;
}

ImageHdu require_image(const FitsHandle& f, const std::string& name, const char* role,
                       const std::string& option) {
  if (name.empty()) {
    throw InputError(f.name() + ": no extension named for the " + role + " map (" + option + " is empty)");
  }
  auto hdu = find_image(f, name);
  if (!hdu) {
    if (detail::has_hdu(f, name, BINARY_TBL)) {
      throw InputError(f.name() + ": extension '" + name + "' (the " + role + " map, " + option +
                       ") is a binary table, not an image: a table of bins (e.g. an nGIST/GIST *_kin.fits) " +
                       "is read through its *_table.fits (layout gist), not as a map");
    }
    throw InputError(f.name() + ": no image extension EXTNAME = '" + name + "' (the " + role + " map, " +
                     option + "); the file has: " + detail::list_hdus(f));
  }
  return *hdu;
}

std::string shape_text(long nx, long ny) { return std::to_string(nx) + "x" + std::to_string(ny); }

// Reads one 2-D plane of `hdu` as doubles. A 3-D extension gives its plane
// `plane`; a 2-D one is taken whole, and `plane` must then be 0 unless the
// plane only follows another extension's choice (`plane_follows`).
std::vector<double> read_plane(const FitsHandle& f, const ImageHdu& hdu, int plane,
                               const std::string& plane_option, bool plane_follows, long nx, long ny,
                               const std::string& reference) {
  if (hdu.naxes[0] != nx || hdu.naxes[1] != ny) {
    throw InputError(f.name() + ": HDU " + hdu.name + " is " + shape_text(hdu.naxes[0], hdu.naxes[1]) +
                     " but " + reference + " is " + shape_text(nx, ny) +
                     ": every map must have the same shape");
  }
  long first[3] = {1, 1, 1};
  if (hdu.naxis == 3) {
    if (plane < 0 || plane >= hdu.naxes[2]) {
      throw InputError(f.name() + ": HDU " + hdu.name + " has " + std::to_string(hdu.naxes[2]) +
                       " planes (NAXIS3): " + plane_option + " = " + std::to_string(plane) +
                       " is out of range [0, " + std::to_string(hdu.naxes[2] - 1) + "]");
    }
    first[2] = plane + 1;
  } else if (plane != 0 && !plane_follows) {
    throw InputError(f.name() + ": HDU " + hdu.name + " is a 2-D image (one plane): " + plane_option + " = " +
                     std::to_string(plane) + " is out of range [0, 0]");
  }
  move_to(f, hdu.number);
  std::vector<double> values(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
  int status = 0;
  int any_null = 0;
  // No null value: pixels are read as stored (NaN stays NaN and is masked below).
  fits_read_pix(f.get(), TDOUBLE, first, static_cast<LONGLONG>(values.size()), nullptr, values.data(),
                &any_null, &status);
  f.check(status, "HDU " + hdu.name + ": reading " + shape_text(nx, ny) + " pixels");
  return values;
}

Image to_image(std::vector<double>&& values, long nx, long ny) {
  Image image(static_cast<int>(nx), static_cast<int>(ny));
  std::copy(values.begin(), values.end(), image.data());
  return image;
}

// Factor from the unit of a velocity extension (BUNIT) to km/s; absent = km/s.
double velocity_factor(const FitsHandle& f, const ImageHdu& hdu) {
  move_to(f, hdu.number);
  const auto unit = detail::read_string(f, card::bunit, hdu.name);
  if (!unit) return 1.0;
  std::string u;
  for (const char c : *unit) {
    if (c != ' ') u += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  if (u == "km/s" || u == "kms-1" || u == "km.s-1" || u == "kms^-1" || u == "km/sec") return 1.0;
  if (u == "m/s" || u == "ms-1" || u == "m.s-1" || u == "ms^-1") return 1.0e-3;
  throw InputError(f.name() + ": HDU " + hdu.name + ": BUNIT = '" + *unit +
                   "': expected a velocity unit (km/s or m/s)");
}

void scale(std::vector<double>& values, double factor) {
  if (factor == 1.0) return;
  for (double& v : values) {
    if (std::isfinite(v)) v *= factor;
  }
}

// Looks for a card in a list of HDUs, first hit wins.
class CardSearch {
 public:
  CardSearch(const FitsHandle& f, std::vector<std::pair<int, std::string>> hdus)
      : f_(f), hdus_(std::move(hdus)) {}

  std::optional<double> number(const char* key) const {
    for (const auto& [num, label] : hdus_) {
      move_to(f_, num);
      if (auto v = detail::read_double(f_, key, label)) return v;
    }
    return std::nullopt;
  }
  std::optional<long long> integer(const char* key) const {
    for (const auto& [num, label] : hdus_) {
      move_to(f_, num);
      if (auto v = detail::read_long(f_, key, label)) return v;
    }
    return std::nullopt;
  }
  std::string labels() const {
    std::string out;
    for (const auto& h : hdus_) out += (out.empty() ? "" : ", ") + h.second;
    return out;
  }

 private:
  const FitsHandle& f_;
  std::vector<std::pair<int, std::string>> hdus_;
};

// Arcsec per unit of a celestial or linear WCS axis (CUNITi); absent = deg.
double arcsec_per_unit(const FitsHandle& f, const std::string& hdu, const char* key) {
  const auto unit = detail::read_string(f, key, hdu);
  const std::string u = unit ? *unit : "deg";
  if (u == "deg" || u == "degree" || u == "degrees") return 3600.0;
  if (u == "arcmin") return 60.0;
  if (u == "arcsec") return 1.0;
  if (u == "mas") return 1.0e-3;
  if (u == "rad") return 1.0 / units::rad_per_arcsec;
  throw InputError(f.name() + ": HDU " + hdu + ": " + key + " = '" + u +
                   "': expected an angle unit (deg, arcmin, arcsec, mas, rad)");
}

// Spaxel side (arcsec) from the WCS of one HDU: the CD matrix, or CDELTi
// with an optional PCi_j matrix (Greisen & Calabretta 2002, Sect. 2.1).
}  // namespace

namespace detail {

std::optional<double> wcs_spaxel_arcsec(const FitsHandle& f, int number, const std::string& name) {
  const ImageHdu hdu{number, name, 2, {1, 1, 1}};
  move_to(f, hdu.number);
  const auto cd11 = detail::read_double(f, "CD1_1", hdu.name);
  const auto cd22 = detail::read_double(f, "CD2_2", hdu.name);
  const auto cd12 = detail::read_double(f, "CD1_2", hdu.name);
  const auto cd21 = detail::read_double(f, "CD2_1", hdu.name);
  double m[2][2];
  if (cd11 || cd22 || cd12 || cd21) {
    m[0][0] = cd11.value_or(0.0);
    m[0][1] = cd12.value_or(0.0);
    m[1][0] = cd21.value_or(0.0);
    m[1][1] = cd22.value_or(0.0);
  } else {
    const auto d1 = detail::read_double(f, "CDELT1", hdu.name);
    const auto d2 = detail::read_double(f, "CDELT2", hdu.name);
    if (!d1 || !d2) return std::nullopt;
    m[0][0] = *d1 * detail::read_double(f, "PC1_1", hdu.name).value_or(1.0);
    m[0][1] = *d1 * detail::read_double(f, "PC1_2", hdu.name).value_or(0.0);
    m[1][0] = *d2 * detail::read_double(f, "PC2_1", hdu.name).value_or(0.0);
    m[1][1] = *d2 * detail::read_double(f, "PC2_2", hdu.name).value_or(1.0);
  }
  const double u1 = arcsec_per_unit(f, hdu.name, "CUNIT1");
  const double u2 = arcsec_per_unit(f, hdu.name, "CUNIT2");
  // Columns of the matrix are the sky steps of one pixel along NAXIS1, NAXIS2.
  const double s1 = std::hypot(m[0][0] * u1, m[1][0] * u2);
  const double s2 = std::hypot(m[0][1] * u1, m[1][1] * u2);
  const double area = std::abs(m[0][0] * m[1][1] - m[0][1] * m[1][0]) * u1 * u2;
  if (!(area > 0.0)) {
    throw InputError(f.name() + ": HDU " + hdu.name + ": the WCS pixel matrix (CD or CDELT/PC) is singular");
  }
  // Mixed-up rows of a rotated grid differ in the last digits; a real
  // rectangle differs by far more than 1e-6.
  if (std::abs(s1 - s2) > 1.0e-6 * std::max(s1, s2)) {
    throw InputError(f.name() + ": HDU " + hdu.name + ": spaxels are " + std::to_string(s1) + " x " +
                     std::to_string(s2) + " arcsec: expected square spaxels");
  }
  return std::sqrt(area);
}

}  // namespace detail

namespace {

// Masks spaxels whose value is not finite and zeroes the value, so that no
// NaN travels further (the TW sums multiply by the mask, they do not skip).
void mask_non_finite(std::vector<double>& values, std::vector<std::uint8_t>& valid) {
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (!std::isfinite(values[k])) {
      values[k] = 0.0;
      valid[k] = 0;
    }
  }
}

// Inverse variance -> 1-sigma error; ivar <= 0 (or not finite) masks the spaxel.
void ivar_to_error(std::vector<double>& values, std::vector<std::uint8_t>& valid) {
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (std::isfinite(values[k]) && values[k] > 0.0) {
      values[k] = 1.0 / std::sqrt(values[k]);
    } else {
      values[k] = 0.0;
      valid[k] = 0;
    }
  }
}

// Variance -> 1-sigma error; a negative or non-finite variance masks the spaxel.
void variance_to_error(std::vector<double>& values, std::vector<std::uint8_t>& valid) {
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (std::isfinite(values[k]) && values[k] >= 0.0) {
      values[k] = std::sqrt(values[k]);
    } else {
      values[k] = 0.0;
      valid[k] = 0;
    }
  }
}

enum class ErrorKind { sigma, variance, ivar };

const char* to_string(ErrorKind k) {
  switch (k) {
    case ErrorKind::sigma:
      return "1-sigma errors";
    case ErrorKind::variance:
      return "variances";
    case ErrorKind::ivar:
      return "inverse variances";
  }
  return "errors";
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

// What an error extension holds: its HDUCLASS cards (ESO VLT-SPE-ESO-19500-5667
// Sect. 5; used by MaNGA DAP), else its name, else the option; the option may
// not contradict what the file says.
ErrorKind error_kind(const FitsHandle& f, const ImageHdu& hdu, const FitsReadOptions& options) {
  move_to(f, hdu.number);
  std::optional<ErrorKind> said;
  std::string why;
  const auto clas2 = detail::read_string(f, "HDUCLAS2", hdu.name);
  const auto clas3 = detail::read_string(f, "HDUCLAS3", hdu.name);
  if (clas2 && upper(*clas2) == "ERROR" && clas3) {
    const std::string c = upper(*clas3);
    if (c == "INVMSE") said = ErrorKind::ivar;
    if (c == "MSE") said = ErrorKind::variance;
    if (c == "RMSE") said = ErrorKind::sigma;
    why = "HDUCLAS3 = '" + c + "'";
  }
  const std::string name = upper(hdu.name);
  if (!said && ends_with(name, "_IVAR")) {
    said = ErrorKind::ivar;
    why = "its name ends in _IVAR";
  } else if (!said && ends_with(name, "_VAR")) {
    said = ErrorKind::variance;
    why = "its name ends in _VAR";
  }
  if (said && options.errors_are_ivar && *options.errors_are_ivar != (*said == ErrorKind::ivar)) {
    throw InputError(f.name() + ": HDU " + hdu.name + " holds " + to_string(*said) + " (" + why + "), but " +
                     options.name_of("errors_are_ivar") + " says " +
                     (*options.errors_are_ivar ? "inverse variances" : "1-sigma errors"));
  }
  if (said) return *said;
  return options.errors_are_ivar.value_or(false) ? ErrorKind::ivar : ErrorKind::sigma;
}

std::vector<int> to_bin_ids(const FitsHandle& f, const ImageHdu& hdu, const std::vector<double>& values) {
  std::vector<int> ids(values.size());
  for (std::size_t k = 0; k < values.size(); ++k) {
    const double v = values[k];
    // NaN is a float image's "no value": in no bin (PHANGS-MUSE BIN_ID, GIST
    // BINID maps outside the coverage).
    if (std::isnan(v)) {
      ids[k] = -1;
      continue;
    }
    if (!std::isfinite(v) || v != std::floor(v) || v < std::numeric_limits<int>::min() ||
        v > std::numeric_limits<int>::max()) {
      throw InputError(f.name() + ": HDU " + hdu.name + ": value at pixel " + std::to_string(k) +
                       " is not an integer bin number");
    }
    ids[k] = static_cast<int>(v);
  }
  return ids;
}

LosvdCube read_cube(const FitsHandle& f, const ImageHdu& hdu, long nx, long ny) {
  if (hdu.naxis != 3 || hdu.naxes[0] != nx || hdu.naxes[1] != ny) {
    throw InputError(f.name() + ": HDU " + hdu.name + " has NAXIS = " + std::to_string(hdu.naxis) + ", " +
                     shape_text(hdu.naxes[0], hdu.naxes[1]) + ": expected a 3-D cube " + shape_text(nx, ny) +
                     " x channels");
  }
  move_to(f, hdu.number);
  const auto crval = detail::read_double(f, "CRVAL3", hdu.name);
  const auto cdelt = detail::read_double(f, "CDELT3", hdu.name);
  const double crpix = detail::read_double(f, "CRPIX3", hdu.name).value_or(1.0);
  if (!crval || !cdelt || !(*cdelt > 0.0)) {
    throw InputError(f.name() + ": HDU " + hdu.name +
                     ": expected CRVAL3 and CDELT3 > 0 giving the velocity channel centres");
  }
  const auto cunit = detail::read_string(f, "CUNIT3", hdu.name);
  double factor = 1.0;
  if (cunit && *cunit == "m/s") {
    factor = 1.0e-3;
  } else if (cunit && *cunit != "km/s") {
    throw InputError(f.name() + ": HDU " + hdu.name + ": CUNIT3 = '" + *cunit + "': expected km/s or m/s");
  }
  LosvdCube cube;
  cube.nx = static_cast<int>(nx);
  cube.ny = static_cast<int>(ny);
  cube.nchan = static_cast<int>(hdu.naxes[2]);
  cube.channel_kms = *cdelt * factor;
  // Channel 0 (pixel 1) is centred at CRVAL3 + (1 - CRPIX3) CDELT3; its lower edge half a channel below.
  cube.v_min_kms = (*crval + (1.0 - crpix) * *cdelt) * factor - 0.5 * cube.channel_kms;
  cube.data.resize(static_cast<std::size_t>(nx) * ny * cube.nchan);
  int status = 0;
  int any_null = 0;
  long first[3] = {1, 1, 1};
  fits_read_pix(f.get(), TDOUBLE, first, static_cast<LONGLONG>(cube.data.size()), nullptr, cube.data.data(),
                &any_null, &status);
  f.check(status, "HDU " + hdu.name + ": reading the " + std::to_string(cube.nchan) + "-channel cube");
  for (double& v : cube.data) {
    if (!std::isfinite(v)) v = 0.0;  // an empty channel, not a number to propagate
  }
  return cube;
}

}  // namespace

namespace detail {

MapPlanes read_planes(const FitsHandle& f, const FitsReadOptions& options) {
  const auto opt = [&](const char* field) { return options.name_of(field); };
  const ImageHdu flux_hdu = require_image(f, options.flux_ext, "flux", opt("flux_ext"));
  const ImageHdu vel_hdu = require_image(f, options.velocity_ext, "velocity", opt("velocity_ext"));
  const long nx = flux_hdu.naxes[0];
  const long ny = flux_hdu.naxes[1];
  const std::string ref = "HDU " + flux_hdu.name;

  MapPlanes out;
  out.flux_hdu = flux_hdu.number;
  out.velocity_hdu = vel_hdu.number;
  out.flux_ext = flux_hdu.name;
  out.velocity_ext = vel_hdu.name;
  MapSet& m = out.maps;
  const std::size_t n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  // Read the velocity first so a shape mismatch names VEL against FLUX.
  std::vector<double> vel =
      read_plane(f, vel_hdu, options.velocity_plane, opt("velocity_plane"), false, nx, ny, ref);
  scale(vel, velocity_factor(f, vel_hdu));
  std::vector<double> flux =
      read_plane(f, flux_hdu, options.flux_plane, opt("flux_plane"), false, nx, ny, ref);

  // Mask: the mask extension (the selected bits, or any non-zero value), then
  // non-finite values.
  std::vector<std::uint8_t> valid(n, 1);
  bool have_mask_ext = false;
  if (auto hdu = find_image(f, options.mask_ext)) {
    const int plane = options.mask_plane.value_or(options.velocity_plane);
    const auto bad =
        read_plane(f, *hdu, plane, options.mask_plane ? opt("mask_plane") : opt("velocity_plane"),
                   !options.mask_plane, nx, ny, ref);
    for (std::size_t k = 0; k < n; ++k) {
      if (!std::isfinite(bad[k])) {
        valid[k] = 0;
      } else if (options.mask_bits) {
        // Bitmasks are stored as integers (DAP: 32-bit); a non-integer is not a bitmask.
        if (bad[k] != std::floor(bad[k]) || bad[k] < 0.0 || bad[k] > 1.8e19) {
          throw InputError(f.name() + ": HDU " + hdu->name + ": value " + std::to_string(bad[k]) +
                           " at pixel " + std::to_string(k) + " is not a non-negative integer bitmask");
        }
        if ((static_cast<std::uint64_t>(bad[k]) & *options.mask_bits) != 0) valid[k] = 0;
      } else if (bad[k] != 0.0) {
        valid[k] = 0;
      }
    }
    have_mask_ext = true;
    for (const auto v : valid) out.n_masked_by_mask_ext += v == 0 ? 1 : 0;
  }
  mask_non_finite(flux, valid);
  mask_non_finite(vel, valid);

  const auto optional_plane = [&](const std::string& ext, int plane, const std::string& plane_option,
                                  bool is_velocity, bool is_error) -> std::optional<Image> {
    auto hdu = find_image(f, ext);
    if (!hdu) return std::nullopt;
    std::vector<double> v = read_plane(f, *hdu, plane, plane_option, true, nx, ny, ref);
    const ErrorKind kind = is_error ? error_kind(f, *hdu, options) : ErrorKind::sigma;
    if (kind == ErrorKind::ivar) {
      // The error is then in the velocity map's unit (an ivar's BUNIT is its inverse square).
      ivar_to_error(v, valid);
      if (is_velocity) scale(v, velocity_factor(f, vel_hdu));
    } else if (kind == ErrorKind::variance) {
      variance_to_error(v, valid);
      if (is_velocity) scale(v, velocity_factor(f, vel_hdu));
    } else {
      if (is_velocity) scale(v, velocity_factor(f, *hdu));
      mask_non_finite(v, valid);
    }
    if (is_error) out.error_kinds.push_back(hdu->name + ": " + to_string(kind));
    return to_image(std::move(v), nx, ny);
  };
  m.dispersion =
      optional_plane(options.dispersion_ext, options.velocity_plane, opt("velocity_plane"), true, false);
  m.flux_err = optional_plane(options.flux_err_ext, options.flux_plane, opt("flux_plane"), false, true);
  m.velocity_err =
      optional_plane(options.velocity_err_ext, options.velocity_plane, opt("velocity_plane"), true, true);

  m.flux = to_image(std::move(flux), nx, ny);
  m.velocity = to_image(std::move(vel), nx, ny);
  const bool any_masked = std::find(valid.begin(), valid.end(), 0) != valid.end();
  if (have_mask_ext || any_masked) m.mask = std::move(valid);

  if (auto hdu = find_image(f, options.binid_ext)) {
    const auto ids = read_plane(f, *hdu, options.binid_plane, opt("binid_plane"), false, nx, ny, ref);
    m.bin_id = to_bin_ids(f, *hdu, ids);
  }
  if (auto hdu = find_image(f, options.cube_ext)) m.losvd = read_cube(f, *hdu, nx, ny);

  move_to(f, flux_hdu.number);
  // twmock writes its own name of the unit in FLUXUNIT beside an astropy BUNIT.
  const auto named = detail::read_string(f, card::flux_unit, flux_hdu.name);
  m.flux_unit = named ? *named : detail::read_string(f, card::bunit, flux_hdu.name).value_or("");
  if (m.bin_id) {
    std::set<int> distinct;
    for (const int id : *m.bin_id) {
      if (id >= 0) distinct.insert(id);
    }
    m.n_bins = static_cast<int>(distinct.size());
  }
  return out;
}

}  // namespace detail

MapSet read_maps(const std::filesystem::path& path, const FitsReadOptions& options) {
  detail::probe_fits_file(path);
  FitsHandle f = FitsHandle::open_read(path);
  detail::MapPlanes planes = detail::read_planes(f, options);
  MapSet& m = planes.maps;
  const auto opt = [&](const char* field) { return options.name_of(field); };

  // Geometry and provenance: cards of the velocity HDU, then FLUX, then the
  // primary; options override.
  const int vel_number = planes.velocity_hdu, flux_number = planes.flux_hdu;
  const CardSearch cards(f,
                         {{vel_number, planes.velocity_ext}, {flux_number, planes.flux_ext}, {1, "primary"}});
  const CardSearch wcs(f, {{vel_number, planes.velocity_ext}, {flux_number, planes.flux_ext}});
  SkyGeometry& g = m.geometry;

  if (options.spaxel_arcsec) {
    g.spaxel_arcsec = *options.spaxel_arcsec;
  } else if (const auto s = cards.number(card::spaxel)) {
    g.spaxel_arcsec = *s;
  } else if (const auto sv = detail::wcs_spaxel_arcsec(f, vel_number, planes.velocity_ext)) {
    g.spaxel_arcsec = *sv;
  } else if (const auto sf = detail::wcs_spaxel_arcsec(f, flux_number, planes.flux_ext)) {
    g.spaxel_arcsec = *sf;
  } else {
    throw InputError(path.string() + ": no spaxel size: no SPAXSIZE card (HDUs " + cards.labels() +
                     "), no CDELT1/CDELT2 or CD matrix (HDUs " + wcs.labels() + "), and no " +
                     opt("spaxel_arcsec") + ": give the spaxel side in arcsec");
  }

  const auto distance = options.distance_mpc ? options.distance_mpc : cards.number(card::distance);
  if (!distance) {
    throw InputError(path.string() + ": no distance: no DISTMPC card (HDUs " + cards.labels() + ") and no " +
                     opt("distance_mpc") + ": give the distance in Mpc");
  }
  g.distance_mpc = *distance;

  const auto pa = options.pa_disk_deg ? options.pa_disk_deg : cards.number(card::pa);
  if (!pa) {
    throw InputError(path.string() + ": no disk position angle: no PA card (HDUs " + cards.labels() +
                     ") and no " + opt("pa_disk_deg") +
                     ": give the disk PA in deg from +Y_grid towards +X_grid");
  }
  g.pa_disk_deg = *pa;
  g.incl_deg = options.incl_deg ? options.incl_deg : cards.number(card::incl);

  const auto crpix1 = wcs.number("CRPIX1");
  const auto crpix2 = wcs.number("CRPIX2");
  if ((!options.centre_x_pix && !crpix1) || (!options.centre_y_pix && !crpix2)) {
    throw InputError(
        path.string() + ": no galaxy centre: no CRPIX1/CRPIX2 (HDUs " + wcs.labels() + ") and no " +
        (opt("centre_x_pix") == opt("centre_y_pix") ? opt("centre_x_pix")
                                                    : opt("centre_x_pix") + "/" + opt("centre_y_pix")) +
        ": give the 0-based centre pixel");
  }
  // FITS pixels count from 1 (conventions.hpp).
  g.centre_x_pix = options.centre_x_pix ? *options.centre_x_pix : *crpix1 - 1.0;
  g.centre_y_pix = options.centre_y_pix ? *options.centre_y_pix : *crpix2 - 1.0;

  Provenance& p = m.provenance;
  p.phi_bar_deg = cards.number(card::phi_bar);
  p.incl_deg = cards.number(card::incl_true);
  p.pa_disk_deg = cards.number(card::pa_true);
  p.dpa_deg = cards.number(card::dpa);
  p.seeing_fwhm_arcsec = cards.number(card::seeing);
  p.omega_true_kms_kpc = cards.number(card::omega_true);
  p.n_particles = cards.integer(card::n_particles);
  if (const auto nb = cards.integer(card::n_bins)) m.n_bins = static_cast<int>(*nb);

  f.close();
  m.validate(path.string());
  detail::check_map_values(m, path.string());
  return m;
}

}  // namespace twcore
