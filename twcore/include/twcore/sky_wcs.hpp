#pragma once
// The celestial WCS of a map (wcslib; Greisen & Calabretta 2002, Calabretta &
// Greisen 2002) and the sky geometry twmock needs from it: the pixel of a sky
// position (the galaxy centre from OBJRA/OBJDEC or --centre), and the grid
// PA_disk of an astronomer's position angle.
//
// Position angles. An astronomer's PA is measured on the sky from North
// through East. twmock's PA_disk (docs/CONVENTIONS.md) is measured on the
// pixel grid from +Y_grid towards +X_grid, and the slit axis X points along
// the *receding* half of the major axis (V > 0 at X > 0), so PA_disk is
// defined modulo 360 deg, not 180: the sky PA of the receding half maps to
// exactly one PA_disk. On a grid with North up and East left (CD1_1 < 0, as
// in MaNGA and MUSE products) PA_disk = -PA_sky; on twmock's own grid
// (+X_grid = East, +Y_grid = North: the handedness of conventions.hpp's view
// with the line of sight pointing away from the observer) PA_disk = PA_sky.
// Rotated and flipped grids are converted through the local Jacobian of the
// WCS at the given pixel (tests/twcore/test_fits_wcs.cpp pins each case).
#include <memory>
#include <optional>
#include <string>

namespace twcore {

struct SkyCoord {
  double ra_deg = 0.0;
  double dec_deg = 0.0;
};

struct PixelPoint {
  double x = 0.0;  // 0-based pixel coordinates (conventions.hpp)
  double y = 0.0;
};

class CelestialWcs {
 public:
  // Parses the celestial axes of a FITS header (80-character cards, as CFITSIO's
  // fits_hdr2str returns them); nullopt if the header has no celestial WCS
  // (no RA/DEC-like CTYPE pair). Throws InputError naming `where` if wcslib
  // rejects the cards it found (e.g. a singular CD matrix).
  static std::optional<CelestialWcs> from_header(const std::string& header, const std::string& where);

  // A gnomonic (TAN) WCS: reference pixel (0-based), the sky position there,
  // and the CD matrix in degrees per pixel (cd[i][j] = CDi+1_j+1).
  static CelestialWcs tangent(PixelPoint reference, SkyCoord at, const double (&cd_deg)[2][2]);

  CelestialWcs(const CelestialWcs& other);
  CelestialWcs& operator=(const CelestialWcs& other);
  CelestialWcs(CelestialWcs&&) noexcept;
  CelestialWcs& operator=(CelestialWcs&&) noexcept;
  ~CelestialWcs();

  SkyCoord pixel_to_sky(PixelPoint p) const;
  // Throws InputError if the position has no pixel (e.g. behind the projection).
  PixelPoint sky_to_pixel(SkyCoord s) const;

  // Side of a pixel in arcsec at pixel p (sqrt of the local pixel area); and
  // whether East is 90 deg counterclockwise from North on the grid (x right,
  // y up): the sky as seen, e.g. North up and East left. twmock's own grid is
  // the mirror image (East right).
  double spaxel_arcsec(PixelPoint p) const;
  bool east_left_of_north(PixelPoint p) const;

  // The local Jacobian at pixel p: the (East, North) tangent-plane offsets in
  // arcsec of one pixel step along +x ({east, north}[0]) and +y ([1]).
  struct Steps {
    double east[2] = {0.0, 0.0};
    double north[2] = {0.0, 0.0};
  };
  Steps sky_steps_arcsec(PixelPoint p) const;

  // PA_disk (deg, in (-180, 180]) on this grid of the direction whose sky PA
  // (North through East, deg) is sky_pa_deg, at pixel p; and the inverse.
  double pa_disk_from_sky_pa(double sky_pa_deg, PixelPoint p) const;
  double sky_pa_from_pa_disk(double pa_disk_deg, PixelPoint p) const;

  // The header cards this WCS was made from (for messages and for copying).
  const std::string& header() const { return header_; }

 private:
  struct Impl;
  CelestialWcs(std::string header, std::unique_ptr<Impl> impl);
  std::string header_;
  std::unique_ptr<Impl> impl_;
};

// Angle (deg) of the great-circle step from `from` to `to`, from North
// through East, and the point at angular distance `arcsec` from `from` along
// sky PA `pa_deg` (spherical trigonometry, exact at any distance).
double sky_position_angle_deg(SkyCoord from, SkyCoord to);
SkyCoord sky_offset(SkyCoord from, double pa_deg, double arcsec);

}  // namespace twcore
