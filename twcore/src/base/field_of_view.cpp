// Field-of-view footprints as spaxel masks (field_of_view.hpp).
#include "twcore/field_of_view.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace twcore {

bool FieldOfView::contains(double dx_arcsec, double dy_arcsec) const {
  // In the footprint's own axes (rotated by -angle_deg); an edge tolerance of
  // 1e-9 of the size keeps spaxel centres that fall on an edge inside.
  const double a = angle_deg * std::numbers::pi / 180.0;
  const double x = std::cos(a) * dx_arcsec + std::sin(a) * dy_arcsec;
  const double y = -std::sin(a) * dx_arcsec + std::cos(a) * dy_arcsec;
  const double tol = 1.0e-9 * width_arcsec;
  switch (shape) {
    case FovShape::none:
      return true;
    case FovShape::circle:
      return std::hypot(x, y) <= 0.5 * width_arcsec + tol;
    case FovShape::rectangle:
      return std::fabs(x) <= 0.5 * width_arcsec + tol && std::fabs(y) <= 0.5 * height_arcsec + tol;
    case FovShape::hexagon: {
      // Vertices at 0, 60, ... deg: the sides' normals at 30, 90, 150 deg,
      // each side at the apothem sqrt(3)/2 of the circumradius.
      const double apothem = 0.5 * width_arcsec * std::sqrt(3.0) / 2.0;
      for (const double n_deg : {30.0, 90.0, 150.0}) {
        const double n = n_deg * std::numbers::pi / 180.0;
        if (std::fabs(std::cos(n) * x + std::sin(n) * y) > apothem + tol) return false;
      }
      return true;
    }
  }
  return true;
}

double FieldOfView::area_arcsec2() const {
  const double w = width_arcsec;
  switch (shape) {
    case FovShape::none:
      return std::numeric_limits<double>::infinity();
    case FovShape::circle:
      return std::numbers::pi * w * w / 4.0;
    case FovShape::hexagon:
      return 3.0 * std::sqrt(3.0) * w * w / 8.0;
    case FovShape::rectangle:
      return w * height_arcsec;
  }
  return 0.0;
}

std::size_t apply_field_of_view(MapSet& maps, const FieldOfView& fov) {
  const int nx = maps.nx(), ny = maps.ny();
  const std::size_t n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  std::size_t kept = 0;
  if (fov.shape == FovShape::none) {
    for (std::size_t i = 0; i < n; ++i) kept += maps.mask.empty() || maps.mask[i] != 0;
    return kept;
  }
  if (maps.mask.empty()) maps.mask.assign(n, 1);
  const double s = maps.geometry.spaxel_arcsec;
  for (int iy = 0; iy < ny; ++iy) {
    for (int ix = 0; ix < nx; ++ix) {
      const std::size_t i = maps.flux.index(ix, iy);
      if (maps.mask[i] &&
          !fov.contains((ix - maps.geometry.centre_x_pix) * s, (iy - maps.geometry.centre_y_pix) * s))
        maps.mask[i] = 0;
      kept += maps.mask[i] != 0;
    }
  }
  return kept;
}

}  // namespace twcore
