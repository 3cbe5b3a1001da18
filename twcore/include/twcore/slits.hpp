#pragma once
// Pseudo-slits on a map set (paper Sect. 3.3): slits of one width, adjacent and
// non-overlapping, in pairs at +/- offsets Y from the assumed major axis, each
// cut symmetrically about the minor axis to a usable half-length L.
//
// Slit coordinates: X along the assumed major axis (angle
// major_axis_angle_rad(pa_disk_deg) from X_grid), Y along the minor axis, both
// relative to the assumed centre (conventions.hpp, grid_to_disk_axes).
//
// Footprints:
//  - aligned: whole spaxel rows; needs pa_disk = 90 deg and slit edges on spaxel
//    edges (paper Fig. 4, left);
//  - irregular: the spaxels whose centre falls inside the rotated rectangle
//    (paper Fig. 4, right, red);
//  - exact: every spaxel weighted by the fraction of its area inside the
//    rectangle (Sutherland-Hodgman clipping), its X taken at the centroid of
//    that part (paper Sect. 2.2 item 4, "fractional spaxels").
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "twcore/convex_polygon.hpp"
#include "twcore/enum_names.hpp"
#include "twcore/maps.hpp"
#include "twcore/tw_options.hpp"

namespace twcore {

struct SlitSpec {
  double offset_arcsec = 0.0;  // slit centre along the minor axis (signed)
  double width_arcsec = 0.0;
  int pair = 0;  // 1 = the pair nearest the major axis
  int side = 0;  // +1 (Y > 0) or -1
};

// One spaxel's part of a slit.
struct SlitCell {
  std::uint32_t index = 0;  // spaxel index iy * nx + ix
  double weight = 1.0;      // fraction of the spaxel inside the slit (at the usable length)
  double x_kpc = 0.0;       // X of that part (spaxel centre, or centroid of the clipped part)
  double x_lo_kpc = 0.0;    // X extent of that part
  double x_hi_kpc = 0.0;
  double y_kpc = 0.0;  // Y of that part
};

// What set a slit's usable half-length: the request, the map's field of
// view, the coverage edge (the data end there: the cutting masked spaxel has
// no valid spaxel beyond it in its grid row or column), or a masked spaxel
// (a hole the valid data enclose in its row and column: flagged,
// tw_method.cpp).
enum class LengthLimit { requested, field_of_view, coverage_edge, masked_spaxel };
inline constexpr EnumName<LengthLimit> length_limit_names[] = {{"requested", LengthLimit::requested},
                                                                {"field of view", LengthLimit::field_of_view},
                                                                {"coverage edge", LengthLimit::coverage_edge},
                                                                {"masked spaxel", LengthLimit::masked_spaxel}};
constexpr std::span<const EnumName<LengthLimit>> enum_names(LengthLimit) { return length_limit_names; }

// A slit laid on a map set: its cells within the usable half-length.
struct Slit {
  SlitSpec spec;
  SlitFootprint footprint = SlitFootprint::exact;
  double spaxel_kpc = 0.0;       // spaxel side, for area fractions
  double half_length_kpc = 0.0;  // usable half-length, the same on both sides of the minor axis
  LengthLimit length_limit = LengthLimit::requested;
  std::vector<SlitCell> cells;
  // Geometry, to re-clip a spaxel at a shorter length (exact footprint).
  double y0_kpc = 0.0, y1_kpc = 0.0;  // band edges in Y
  double major_axis_rad = 0.0;
  double centre_x_pix = 0.0, centre_y_pix = 0.0;
  int nx = 0;

  // The part of spaxel `index` inside |X| <= l, y0 <= Y <= y1 (slit coordinates,
  // kpc), by Sutherland-Hodgman clipping; false if it misses.
  bool clip_spaxel(std::uint32_t index, double l, ConvexPolygon& part) const;
};

// Sums along a slit over |X| <= L (spaxel fluxes F, velocities V, X in kpc):
// S = sum w F, B = sum w F X, A = sum w F V (paper Eq. 1a before Xc, Vsys), and
// the noise moments needed to propagate FLUX_ERR / VEL_ERR to any Xc, Vsys.
struct SlitSums {
  double sigma = 0.0;    // S
  double x_sigma = 0.0;  // B
  double v_sigma = 0.0;  // A
  int n_cells = 0;
  bool has_noise = false;
  double e_ff = 0.0;    // sum w^2 sF^2
  double e_ffx = 0.0;   // sum w^2 sF^2 X
  double e_ffxx = 0.0;  // sum w^2 sF^2 X^2
  double e_ffv = 0.0;   // sum w^2 sF^2 V
  double e_ffvv = 0.0;  // sum w^2 sF^2 V^2
  double e_ffxv = 0.0;  // sum w^2 sF^2 X V (the covariance of B and A)
  double e_vv = 0.0;    // sum w^2 F^2 sV^2

  // Variances of B - Xc S and A - Vsys S.
  double var_den(double xc) const { return e_ffxx - 2.0 * xc * e_ffx + xc * xc * e_ff; }
  double var_num(double vsys) const { return e_ffvv - 2.0 * vsys * e_ffv + vsys * vsys * e_ff + e_vv; }
};

// Offsets of the slits (paper Sect. 3.3): pairs at +/- offsets, adjacent and
// non-overlapping. If the width is an odd number of spaxels (or the aligned
// footprint needs it) the pairs sit at k w (a central slit on the major axis,
// which carries no TW signal, is left out); otherwise they touch on the axis,
// at (k - 1/2) w. n_slit_pairs = 0 takes every pair whose band crosses the
// minor axis inside the grid. slits = list takes slit_offsets_arcsec.
// Throws ConfigError for an aligned footprint that cannot tile spaxel rows.
std::vector<SlitSpec> slit_layout(const MapSet& maps, const TwOptions& options);

// The checks slit_layout makes of the grid before it lays slits (aligned
// footprint: major axis on X_grid, whole spaxel rows); a campaign makes them
// when it is planned, from the geometry its maps will have.
void check_slit_footprint(const SkyGeometry& geometry, const TwOptions& options);

// Whether the aligned footprint tiles whole spaxel rows for slits of this
// width on these maps: the major axis on X_grid (PA_disk = +/-90 deg), the
// width a whole number of spaxels, and every edge on a spaxel edge (pairs
// about a central slit, or pairs touching on the axis; see slit_layout).
bool aligned_footprint_tiles(const MapSet& maps, double width_arcsec);

// The footprint `twmock measure` and twmock.measure() take when none is
// given: whole spaxel rows where they tile these slits exactly, exact
// fractions otherwise, and always with the PA scan (its trial axes leave
// the rows).
SlitFootprint default_footprint(const MapSet& maps, double width_arcsec, bool pa_scan);

// The default slit width on a grid of this spaxel: the whole number of
// spaxels nearest the paper's 1.2" (3 spaxels of 0.4"; Sect. 3.3), at least one.
double default_slit_width_arcsec(double spaxel_arcsec);

// A slit width as a user writes it: "1.2" or "1.2arcsec" (arcsec), "3spx" /
// "3spaxels" (spaxels), "0.6kpc" or "600pc" (physical); converted with the
// map's spaxel and distance. Throws ConfigError naming `what` for anything
// else or a width <= 0.
double parse_slit_width_arcsec(const std::string& text, const SkyGeometry& geometry, const std::string& what);

// Lays one slit on the maps: cells within the usable half-length
// min(half_length_kpc, field of view, first masked spaxel) on both sides.
// major_axis_rad: angle of the assumed major axis from X_grid.
Slit build_slit(const MapSet& maps, const SlitSpec& spec, SlitFootprint footprint, double major_axis_rad,
                double half_length_kpc);

// Sums over |X| <= half_length_kpc (clamped to the slit's usable length).
SlitSums slit_sums(const Slit& slit, const MapSet& maps, double half_length_kpc);
SlitSums slit_sums(const Slit& slit, const MapSet& maps);  // at the usable length

// Sum of w * values over the slit at its usable length (e.g. one population's
// flux, or a flux weighted by a region mask).
double slit_weighted_sum(const Slit& slit, std::span<const double> values);

// Every slit of the layout, laid with the options' footprint and half-length
// on the assumed major axis of maps.geometry.
std::vector<Slit> lay_slits(const MapSet& maps, const TwOptions& options);


}  // namespace twcore
