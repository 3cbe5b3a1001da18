#pragma once
// The field of view of an IFS on the sky (docs/INSTRUMENTS.md): a hexagonal
// fibre bundle (MaNGA, PPak), a circular one (SAMI) or a rectangular lenslet
// or slicer field (MUSE, SAURON), centred on the galaxy. As a mask on a map
// set it makes the TW slits end at the field's edge: build_slit stops each
// slit at its first masked spaxel (slits.hpp).
#include <cstddef>

#include "twcore/enum_names.hpp"
#include "twcore/maps.hpp"

namespace twcore {

enum class FovShape { none, hexagon, circle, rectangle };
inline constexpr EnumName<FovShape> fov_shape_names[] = {{"none", FovShape::none},
                                                         {"hexagon", FovShape::hexagon},
                                                         {"circle", FovShape::circle},
                                                         {"rectangle", FovShape::rectangle}};
constexpr std::span<const EnumName<FovShape>> enum_names(FovShape) { return fov_shape_names; }

struct FieldOfView {
  FovShape shape = FovShape::none;
  // circle: diameter; hexagon: vertex-to-vertex diameter (twice the
  // circumradius); rectangle: the side along angle_deg.
  double width_arcsec = 0.0;
  double height_arcsec = 0.0;  // rectangle: the other side
  double angle_deg = 0.0;      // counterclockwise from X_grid: a hexagon's first vertex, a rectangle's width

  // Whether a point (arcsec from the field centre, grid axes) is inside;
  // a point on the edge is inside.
  bool contains(double dx_arcsec, double dy_arcsec) const;
  // The area: pi w^2/4 (circle), 3 sqrt(3) w^2/8 (hexagon), w h (rectangle).
  double area_arcsec2() const;
};

// Masks (0) every spaxel of `maps` whose centre lies outside the field
// centred on the galaxy centre (maps.geometry.centre_x_pix, centre_y_pix),
// the convention of cubes resampled from fibres or slices; spaxels already
// masked stay masked. Returns the number of valid spaxels left. A field of
// shape none changes nothing.
std::size_t apply_field_of_view(MapSet& maps, const FieldOfView& fov);


}  // namespace twcore
