// The celestial WCS and the sky PA -> PA_disk conversion (twcore/sky_wcs.hpp).
// Each sign is pinned by hand: a grid whose North lies at angle a from
// +X_grid has a sky direction of PA phi at grid angle a + phi when East is
// counterclockwise from North (the sky as seen, e.g. MaNGA: North up, East
// left) and a - phi when the grid is mirrored (twmock's own grid); PA_disk
// = 90 deg - (that angle) (conventions.hpp).
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "twcore/error.hpp"
#include "twcore/sky_wcs.hpp"

namespace {

using Catch::Matchers::WithinAbs;
constexpr double deg = 3.14159265358979323846 / 180.0;

// CD matrix (deg/pixel) of square pixels of side s_arcsec whose North lies at
// grid angle north_deg from +X_grid, East 90 deg counterclockwise from North
// (east_ccw) or clockwise. Rows: (East, North) components of the pixel steps
// along +x (column 1) and +y (column 2) (Greisen & Calabretta 2002, Eq. 3).
struct Cd {
  double m[2][2];
};
Cd cd_matrix(double s_arcsec, double north_deg, bool east_ccw) {
  const double s = s_arcsec / 3600.0;
  const double e_deg = north_deg + (east_ccw ? 90.0 : -90.0);
  Cd cd{};
  cd.m[0][0] = s * std::cos(e_deg * deg);
  cd.m[0][1] = s * std::sin(e_deg * deg);
  cd.m[1][0] = s * std::cos(north_deg * deg);
  cd.m[1][1] = s * std::sin(north_deg * deg);
  return cd;
}

twcore::CelestialWcs field(double north_deg, bool east_ccw, double dec_deg = 45.0) {
  const Cd cd = cd_matrix(0.5, north_deg, east_ccw);
  return twcore::CelestialWcs::tangent({36.0, 36.0}, {150.0, dec_deg}, cd.m);
}

double wrap(double a) {
  a = std::fmod(a, 360.0);
  if (a <= -180.0) a += 360.0;
  if (a > 180.0) a -= 360.0;
  return a;
}

}  // namespace

TEST_CASE("sky PA of the receding half -> PA_disk, North up East left (MaNGA, MUSE)",
          "[fits][wcs][convention]") {
  const auto w = field(90.0, true);
  const twcore::PixelPoint c{36.0, 36.0};
  CHECK(w.east_left_of_north(c));
  // PA_disk = -PA_sky: a receding half at PA 30 (towards North-East, i.e. up
  // and to the left) is 30 deg counterclockwise from +Y_grid. The tolerance
  // is round-off of the one-pixel symmetric step (the TAN curvature cancels).
  CHECK_THAT(w.pa_disk_from_sky_pa(30.0, c), WithinAbs(-30.0, 1e-7));
  CHECK_THAT(w.pa_disk_from_sky_pa(150.0, c), WithinAbs(-150.0, 1e-7));
  CHECK_THAT(w.pa_disk_from_sky_pa(90.0, c), WithinAbs(-90.0, 1e-7));
  // The old docs' 180 - PA names the approaching half: 180 deg off.
  CHECK_THAT(std::fabs(wrap(w.pa_disk_from_sky_pa(30.0, c) - (180.0 - 30.0))), WithinAbs(180.0, 1e-7));
  CHECK_THAT(w.sky_pa_from_pa_disk(-30.0, c), WithinAbs(30.0, 1e-7));
  CHECK_THAT(w.spaxel_arcsec(c), WithinAbs(0.5, 1e-9));
}

TEST_CASE("twmock's own grid (+X_grid East, +Y_grid North): PA_disk = PA_sky", "[fits][wcs][convention]") {
  const auto w = field(90.0, false);
  const twcore::PixelPoint c{36.0, 36.0};
  CHECK_FALSE(w.east_left_of_north(c));
  for (const double pa : {0.0, 30.0, 90.0, 150.0, -120.0})
    CHECK_THAT(w.pa_disk_from_sky_pa(pa, c), WithinAbs(pa, 1e-7));
}

TEST_CASE("rotated and flipped fields convert through the WCS", "[fits][wcs][convention]") {
  const twcore::PixelPoint c{36.0, 36.0};
  for (const double rot : {25.0, -60.0, 180.0}) {
    const double north = 90.0 + rot;
    for (const bool ccw : {true, false}) {
      const auto w = field(north, ccw);
      for (const double pa : {30.0, 150.0}) {
        const double expected = wrap(90.0 - (north + (ccw ? pa : -pa)));
        INFO("rotation " << rot << ", east ccw " << ccw << ", PA " << pa);
        CHECK_THAT(wrap(w.pa_disk_from_sky_pa(pa, c) - expected), WithinAbs(0.0, 1e-7));
        CHECK_THAT(wrap(w.sky_pa_from_pa_disk(expected, c) - pa), WithinAbs(0.0, 1e-7));
      }
    }
  }
}

TEST_CASE("pixel <-> sky through the TAN projection", "[fits][wcs]") {
  const auto w = field(90.0, true, 30.0);
  const auto ref = w.pixel_to_sky({36.0, 36.0});
  CHECK_THAT(ref.ra_deg, WithinAbs(150.0, 1e-12));
  CHECK_THAT(ref.dec_deg, WithinAbs(30.0, 1e-12));
  // 10" due North is 20 pixels up; 10" due East is 20 pixels left. The
  // gnomonic projection stretches by 1/cos^2 of the offset: 1e-9 relative at 10".
  const auto north = w.sky_to_pixel(twcore::sky_offset(ref, 0.0, 10.0));
  CHECK_THAT(north.x, WithinAbs(36.0, 1e-7));
  CHECK_THAT(north.y, WithinAbs(56.0, 1e-6));
  const auto east = w.sky_to_pixel(twcore::sky_offset(ref, 90.0, 10.0));
  CHECK_THAT(east.x, WithinAbs(16.0, 1e-6));
  CHECK_THAT(east.y, WithinAbs(36.0, 1e-6));
  const auto back = w.pixel_to_sky(east);
  CHECK_THAT(twcore::sky_position_angle_deg(ref, back), WithinAbs(90.0, 1e-6));
}

TEST_CASE("headers without a celestial WCS, or a singular one", "[fits][wcs][input]") {
  auto card = [](std::string key, std::string value) {
    key.resize(8, ' ');
    std::string c = key + "= " + value;
    c.resize(80, ' ');
    return c;
  };
  const std::string linear = card("CTYPE1", "'OFFSET-X'") + card("CTYPE2", "'OFFSET-Y'") +
                             card("CDELT1", "0.4") + card("CDELT2", "0.4");
  CHECK_FALSE(twcore::CelestialWcs::from_header(linear, "x.fits").has_value());
  const std::string singular = card("CTYPE1", "'RA---TAN'") + card("CTYPE2", "'DEC--TAN'") +
                               card("CRVAL1", "10.0") + card("CRVAL2", "10.0") + card("CD1_1", "1E-4") +
                               card("CD1_2", "1E-4") + card("CD2_1", "1E-4") + card("CD2_2", "1E-4");
  CHECK_THROWS_AS(twcore::CelestialWcs::from_header(singular, "x.fits"), twcore::InputError);
  CHECK_THROWS_AS(twcore::CelestialWcs::from_header(std::string(79, ' '), "x.fits"), twcore::InputError);
}
