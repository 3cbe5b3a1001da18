// CelestialWcs: wcslib's wcsprm for the two celestial axes of a map, and the
// position-angle conversions of sky_wcs.hpp.
#include "twcore/sky_wcs.hpp"

#include <wcslib/wcs.h>
#include <wcslib/wcshdr.h>

#include <cfenv>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "twcore/error.hpp"
#include "twcore/units.hpp"

namespace twcore {

struct CelestialWcs::Impl {
  wcsprm wcs{};
  bool swapped = false;  // longitude on pixel axis 2, latitude on axis 1
  Impl() { wcs.flag = -1; }
  ~Impl() { wcsfree(&wcs); }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
};

namespace {

constexpr double deg = units::rad_per_deg;

// Wraps an angle in degrees into (-180, 180].
double wrap180(double a) {
  a = std::fmod(a, 360.0);
  if (a <= -180.0) a += 360.0;
  if (a > 180.0) a -= 360.0;
  return a;
}

std::string card(const std::string& key, const std::string& value) {
  std::string c = key;
  c.resize(8, ' ');
  c += "= " + value;
  c.resize(80, ' ');
  return c;
}

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17G", v);
  return buf;
}

// wcslib may raise floating-point flags on degenerate input (and the tests
// trap FE_INVALID / FE_DIVBYZERO): its calls run in non-stop mode, and every
// result is checked through the status it returns.
class QuietFpe {
 public:
  QuietFpe() { std::feholdexcept(&env_); }
  ~QuietFpe() {
    std::feclearexcept(FE_ALL_EXCEPT);
    std::fesetenv(&env_);
  }
  QuietFpe(const QuietFpe&) = delete;
  QuietFpe& operator=(const QuietFpe&) = delete;

 private:
  std::fenv_t env_{};
};

// Determinant of the pixel -> intermediate-world matrix wcslib will use.
double linear_determinant(const wcsprm& w) {
  if (w.altlin & 2) return w.cd[0] * w.cd[3] - w.cd[1] * w.cd[2];
  const double pc = w.pc[0] * w.pc[3] - w.pc[1] * w.pc[2];
  return pc * w.cdelt[0] * w.cdelt[1];
}

}  // namespace

std::optional<CelestialWcs> CelestialWcs::from_header(const std::string& header, const std::string& where) {
  if (header.size() % 80 != 0) {
    throw InputError(where + ": header of " + std::to_string(header.size()) +
                     " characters is not a whole number of 80-character cards");
  }
  std::string text = header;  // wcspih takes a non-const buffer
  const QuietFpe quiet;
  int nreject = 0, nwcs = 0;
  wcsprm* all = nullptr;
  const int status =
      wcspih(text.data(), static_cast<int>(text.size() / 80), WCSHDR_all, 0, &nreject, &nwcs, &all);
  if (status != 0) {
    if (all != nullptr) wcsvfree(&nwcs, &all);
    throw InputError(where + ": wcslib cannot parse the WCS cards (wcspih status " + std::to_string(status) +
                     ")");
  }
  // The primary description (no alternate letter) is the first one wcspih returns.
  const wcsprm* primary = nullptr;
  for (int k = 0; k < nwcs; ++k) {
    if (all[k].alt[0] == ' ' || all[k].alt[0] == '\0') {
      primary = &all[k];
      break;
    }
  }
  auto impl = std::make_unique<Impl>();
  int nsub = 2;
  int axes[2] = {WCSSUB_LONGITUDE, WCSSUB_LATITUDE};
  const int sub_status = primary != nullptr ? wcssub(1, primary, &nsub, axes, &impl->wcs) : -1;
  wcsvfree(&nwcs, &all);
  if (sub_status != 0 || nsub != 2) return std::nullopt;  // no celestial pair
  const bool straight = axes[0] == 1 && axes[1] == 2;
  const bool swapped = axes[0] == 2 && axes[1] == 1;
  if (!straight && !swapped) {
    throw InputError(where + ": the celestial WCS axes are pixel axes " + std::to_string(axes[0]) + " and " +
                     std::to_string(axes[1]) + ": expected the image axes 1 and 2");
  }
  impl->swapped = swapped;
  const double det = linear_determinant(impl->wcs);
  if (!std::isfinite(det) || det == 0.0) {
    throw InputError(where + ": the celestial WCS pixel matrix (CD, or CDELT with PC) is singular or not " +
                     "finite: a pixel must cover a non-zero area of sky");
  }
  const int set_status = wcsset(&impl->wcs);
  if (set_status != 0) {
    throw InputError(where + ": wcslib rejects the celestial WCS (wcsset status " +
                     std::to_string(set_status) + ": " +
                     (set_status < WCSERR_BAD_PIX ? wcs_errmsg[set_status] : "error") +
                     "); check CTYPE, CRVAL and the CD or CDELT/PC cards");
  }
  return CelestialWcs(header, std::move(impl));
}

CelestialWcs CelestialWcs::tangent(PixelPoint reference, SkyCoord at, const double (&cd)[2][2]) {
  std::string h;
  h += card("WCSAXES", "2");
  h += card("CTYPE1", "'RA---TAN'");
  h += card("CTYPE2", "'DEC--TAN'");
  h += card("CUNIT1", "'deg'");
  h += card("CUNIT2", "'deg'");
  h += card("CRPIX1", number(reference.x + 1.0));
  h += card("CRPIX2", number(reference.y + 1.0));
  h += card("CRVAL1", number(at.ra_deg));
  h += card("CRVAL2", number(at.dec_deg));
  h += card("CD1_1", number(cd[0][0]));
  h += card("CD1_2", number(cd[0][1]));
  h += card("CD2_1", number(cd[1][0]));
  h += card("CD2_2", number(cd[1][1]));
  auto wcs = from_header(h, "tangent WCS");
  if (!wcs) throw InputError("tangent WCS: wcslib found no celestial axes");
  return std::move(*wcs);
}

CelestialWcs::CelestialWcs(std::string header, std::unique_ptr<Impl> impl)
    : header_(std::move(header)), impl_(std::move(impl)) {}

CelestialWcs::CelestialWcs(const CelestialWcs& other) : CelestialWcs(*from_header(other.header_, "copy")) {}

CelestialWcs& CelestialWcs::operator=(const CelestialWcs& other) {
  if (this != &other) *this = CelestialWcs(other);
  return *this;
}

CelestialWcs::CelestialWcs(CelestialWcs&&) noexcept = default;
CelestialWcs& CelestialWcs::operator=(CelestialWcs&&) noexcept = default;
CelestialWcs::~CelestialWcs() = default;

SkyCoord CelestialWcs::pixel_to_sky(PixelPoint p) const {
  // wcslib counts pixels from 1 (FITS).
  double pix[2] = {p.x + 1.0, p.y + 1.0};
  if (impl_->swapped) std::swap(pix[0], pix[1]);
  double img[2], phi = 0.0, theta = 0.0, world[2];
  int stat = 0;
  const QuietFpe quiet;
  const int status = wcsp2s(&impl_->wcs, 1, 2, pix, img, &phi, &theta, world, &stat);
  if (status != 0 || stat != 0) {
    throw InputError("celestial WCS: pixel (" + number(p.x) + ", " + number(p.y) + ") has no sky position");
  }
  return {world[0], world[1]};
}

PixelPoint CelestialWcs::sky_to_pixel(SkyCoord s) const {
  double world[2] = {s.ra_deg, s.dec_deg};
  double phi = 0.0, theta = 0.0, img[2], pix[2];
  int stat = 0;
  const QuietFpe quiet;
  const int status = wcss2p(&impl_->wcs, 1, 2, world, &phi, &theta, img, pix, &stat);
  if (status != 0 || stat != 0) {
    throw InputError("celestial WCS: RA, Dec = " + number(s.ra_deg) + ", " + number(s.dec_deg) +
                     " deg has no pixel in this projection");
  }
  if (impl_->swapped) std::swap(pix[0], pix[1]);
  return {pix[0] - 1.0, pix[1] - 1.0};
}

namespace {

// Gnomonic (East, North) coordinates in arcsec of q on the tangent plane at c.
std::pair<double, double> tangent_plane_arcsec(SkyCoord c, SkyCoord q) {
  const double dc = c.dec_deg * deg, dq = q.dec_deg * deg, da = (q.ra_deg - c.ra_deg) * deg;
  const double cosd = std::sin(dc) * std::sin(dq) + std::cos(dc) * std::cos(dq) * std::cos(da);
  const double xi = std::cos(dq) * std::sin(da) / cosd;
  const double eta = (std::cos(dc) * std::sin(dq) - std::sin(dc) * std::cos(dq) * std::cos(da)) / cosd;
  return {xi / units::rad_per_arcsec, eta / units::rad_per_arcsec};
}

}  // namespace

CelestialWcs::Steps CelestialWcs::sky_steps_arcsec(PixelPoint p) const {
  // Symmetric half-pixel steps on the tangent plane at p.
  const SkyCoord c = pixel_to_sky(p);
  const auto [ex, nx] = tangent_plane_arcsec(c, pixel_to_sky({p.x + 0.5, p.y}));
  const auto [wx, sx] = tangent_plane_arcsec(c, pixel_to_sky({p.x - 0.5, p.y}));
  const auto [ey, ny] = tangent_plane_arcsec(c, pixel_to_sky({p.x, p.y + 0.5}));
  const auto [wy, sy] = tangent_plane_arcsec(c, pixel_to_sky({p.x, p.y - 0.5}));
  Steps s;
  s.east[0] = ex - wx;
  s.north[0] = nx - sx;
  s.east[1] = ey - wy;
  s.north[1] = ny - sy;
  return s;
}

double CelestialWcs::spaxel_arcsec(PixelPoint p) const {
  // Area of the pixel from its unit steps on the tangent plane at p.
  const Steps s = sky_steps_arcsec(p);
  return std::sqrt(std::fabs(s.east[0] * s.north[1] - s.north[0] * s.east[1]));
}

namespace {

// Pixel direction (unit step, grid angle in rad from +X_grid) of sky PA pa_deg at p.
double grid_angle_of_sky_pa(const CelestialWcs& w, double pa_deg, PixelPoint p) {
  const SkyCoord c = w.pixel_to_sky(p);
  // A symmetric step of one pixel side keeps the projection's curvature out
  // of the direction to second order.
  const double step = w.spaxel_arcsec(p);
  const PixelPoint a = w.sky_to_pixel(sky_offset(c, pa_deg, step));
  const PixelPoint b = w.sky_to_pixel(sky_offset(c, pa_deg + 180.0, step));
  return std::atan2(a.y - b.y, a.x - b.x);
}

}  // namespace

bool CelestialWcs::east_left_of_north(PixelPoint p) const {
  const double n = grid_angle_of_sky_pa(*this, 0.0, p);
  const double e = grid_angle_of_sky_pa(*this, 90.0, p);
  // Counterclockwise turn from North to East on the grid.
  return std::sin(e - n) > 0.0;
}

double CelestialWcs::pa_disk_from_sky_pa(double sky_pa_deg, PixelPoint p) const {
  // conventions.hpp: the major axis lies at 90 deg - PA_disk from +X_grid.
  const double theta_deg = grid_angle_of_sky_pa(*this, sky_pa_deg, p) / deg;
  return wrap180(90.0 - theta_deg);
}

double CelestialWcs::sky_pa_from_pa_disk(double pa_disk_deg, PixelPoint p) const {
  const double theta = (90.0 - pa_disk_deg) * deg;
  const double c = std::cos(theta), s = std::sin(theta);
  // PAs measured at p itself (meridians converge away from it): the step
  // forwards, and the step backwards turned by 180 deg, averaged.
  const SkyCoord o = pixel_to_sky(p);
  const double fwd = sky_position_angle_deg(o, pixel_to_sky({p.x + 0.5 * c, p.y + 0.5 * s}));
  const double bwd = sky_position_angle_deg(o, pixel_to_sky({p.x - 0.5 * c, p.y - 0.5 * s})) + 180.0;
  return wrap180(fwd + 0.5 * wrap180(bwd - fwd));
}

double sky_position_angle_deg(SkyCoord from, SkyCoord to) {
  const double d1 = from.dec_deg * deg, d2 = to.dec_deg * deg;
  const double da = (to.ra_deg - from.ra_deg) * deg;
  return std::atan2(std::sin(da) * std::cos(d2),
                    std::cos(d1) * std::sin(d2) - std::sin(d1) * std::cos(d2) * std::cos(da)) /
         deg;
}

SkyCoord sky_offset(SkyCoord from, double pa_deg, double arcsec) {
  const double d = arcsec * units::rad_per_arcsec;
  const double pa = pa_deg * deg;
  const double d1 = from.dec_deg * deg;
  const double sin_d2 = std::sin(d1) * std::cos(d) + std::cos(d1) * std::sin(d) * std::cos(pa);
  const double d2 = std::asin(std::max(-1.0, std::min(1.0, sin_d2)));
  const double da =
      std::atan2(std::sin(pa) * std::sin(d) * std::cos(d1), std::cos(d) - std::sin(d1) * sin_d2);
  return {from.ra_deg + da / deg, d2 / deg};
}

}  // namespace twcore
