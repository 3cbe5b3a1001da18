#include "twcore/slits.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <exception>
#include <limits>
#include <string>

#include "twcore/conventions.hpp"
#include "twcore/csv_table.hpp"  // format_number
#include "twcore/error.hpp"
#include "twcore/units.hpp"

namespace twcore {

namespace {

bool near_integer(double v, double tol = 1.0e-6) { return std::fabs(v - std::round(v)) < tol; }

// Which symmetric layouts put every slit edge on a spaxel edge when the major
// axis is on X_grid: edges at +/- (k + 1/2) w (a central slit) or at +/- k w
// (pairs touching on the axis). Pixel edges lie at Y = j + 1/2 - centre_y.
struct RowTiling {
  bool central = false;
  bool touching = false;
};

RowTiling row_tiling(double width_spaxels, double centre_y_pix) {
  RowTiling t;
  if (!near_integer(width_spaxels)) return t;
  const long n = std::lround(width_spaxels);
  const double f = centre_y_pix - std::floor(centre_y_pix);
  const bool on_centre = f < 1.0e-6 || f > 1.0 - 1.0e-6;
  const bool on_edge = std::fabs(f - 0.5) < 1.0e-6;
  t.central = (n % 2 == 1 && on_centre) || (n % 2 == 0 && on_edge);
  t.touching = on_edge;
  return t;
}

// Does the band |Y - offset| <= w/2 cross the minor axis (X = 0) inside the grid?
bool band_inside_grid_at_centre(const MapSet& maps, double y_lo_pix, double y_hi_pix, double angle) {
  const auto& g = maps.geometry;
  for (const double y : {y_lo_pix, y_hi_pix}) {
    const SkyPoint p = disk_axes_to_grid(0.0, y, angle);
    const double gx = p.x + g.centre_x_pix, gy = p.y + g.centre_y_pix;
    const double eps = 1.0e-9;
    if (gx < -0.5 - eps || gx > maps.nx() - 0.5 + eps || gy < -0.5 - eps || gy > maps.ny() - 0.5 + eps)
      return false;
  }
  return true;
}

// PA_disk = +/-90 deg (mod 360): the major axis along X_grid either way.
bool major_axis_on_x(double pa_disk_deg) {
  const double r = std::fmod(std::fabs(pa_disk_deg), 180.0);
  return std::fabs(r - 90.0) < 1.0e-9;
}

}  // namespace

bool aligned_footprint_tiles(const MapSet& maps, double width_arcsec) {
  const auto& g = maps.geometry;
  if (!major_axis_on_x(g.pa_disk_deg)) return false;
  const RowTiling t = row_tiling(width_arcsec / g.spaxel_arcsec, g.centre_y_pix);
  return t.central || t.touching;
}

SlitFootprint default_footprint(const MapSet& maps, double width_arcsec, bool pa_scan) {
  return aligned_footprint_tiles(maps, width_arcsec) && !pa_scan ? SlitFootprint::aligned : SlitFootprint::exact;
}

double default_slit_width_arcsec(double spaxel_arcsec) {
  const double paper_width_arcsec = 1.2;  // 3 x 0.4" (paper Sect. 3.3)
  const double w = std::max(1.0, std::round(paper_width_arcsec / spaxel_arcsec)) * spaxel_arcsec;
  // 3 x 0.4 is 1.2000000000000002: keep the paper's width bit for bit.
  return std::fabs(w - paper_width_arcsec) <= 1.0e-12 ? paper_width_arcsec : w;
}

double parse_slit_width_arcsec(const std::string& text, const SkyGeometry& g, const std::string& what) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  std::string unit = text.substr(used);
  while (!unit.empty() && unit.front() == ' ') unit.erase(unit.begin());
  double arcsec = 0.0;
  if (used == 0 || !std::isfinite(v)) {
    arcsec = -1.0;
  } else if (unit.empty() || unit == "arcsec" || unit == "\"") {
    arcsec = v;
  } else if (unit == "spx" || unit == "spaxel" || unit == "spaxels") {
    arcsec = v * g.spaxel_arcsec;
  } else if (unit == "kpc" || unit == "pc") {
    const double kpc = unit == "pc" ? v * units::kpc_per_pc : v;
    arcsec = units::kpc_to_arcsec(kpc, g.distance_mpc);
  } else {
    throw ConfigError(what + " " + text + ": unknown unit '" + unit +
                      "': expected a number of arcsec (1.2), spaxels (3spx) or kpc / pc (0.6kpc)");
  }
  if (!(std::isfinite(arcsec) && arcsec > 0.0)) {
    throw ConfigError(what + " " + text +
                      ": expected a width > 0 in arcsec (1.2), spaxels (3spx) or kpc (0.6kpc)");
  }
  return arcsec;
}

void check_slit_footprint(const SkyGeometry& g, const TwOptions& options) {
  if (options.footprint != SlitFootprint::aligned) return;
  if (!major_axis_on_x(g.pa_disk_deg)) {
    throw ConfigError(
        "tw.footprint = aligned: PA_disk = " + std::to_string(g.pa_disk_deg) +
        " deg: aligned slits need the major axis on X_grid (PA_disk = +/-90 deg); use footprint "
        "irregular or exact, or recast the grid");
  }
  if (options.slits == SlitSelection::list) return;  // explicit offsets: the user's rows
  const double w = options.slit_width_arcsec;
  const RowTiling tiling = row_tiling(w / g.spaxel_arcsec, g.centre_y_pix);
  if (!tiling.central && !tiling.touching) {
    throw ConfigError("tw.footprint = aligned: slit width " + format_number(w) + " arcsec (" +
                      format_number(w / g.spaxel_arcsec) + " spaxels) with the centre at y = " +
                      format_number(g.centre_y_pix) +
                      " pix cannot tile whole spaxel rows symmetrically about the major axis: use a "
                      "width that is a whole number of spaxels with the centre on a spaxel centre or "
                      "edge, or footprint irregular or exact");
  }
}

std::vector<SlitSpec> slit_layout(const MapSet& maps, const TwOptions& options) {
  const auto& g = maps.geometry;
  const double w = options.slit_width_arcsec;
  const double sp = g.spaxel_arcsec;
  std::vector<SlitSpec> out;

  check_slit_footprint(g, options);

  if (options.slits == SlitSelection::list) {
    std::vector<double> abs_offsets;
    for (const double o : options.slit_offsets_arcsec) abs_offsets.push_back(std::fabs(o));
    std::sort(abs_offsets.begin(), abs_offsets.end());
    abs_offsets.erase(std::unique(abs_offsets.begin(), abs_offsets.end(),
                                  [w](double a, double b) { return std::fabs(a - b) < 1.0e-9 * w; }),
                      abs_offsets.end());
    for (const double o : options.slit_offsets_arcsec) {
      const auto it = std::find_if(abs_offsets.begin(), abs_offsets.end(),
                                   [&](double a) { return std::fabs(a - std::fabs(o)) < 1.0e-9 * w; });
      out.push_back({o, w, static_cast<int>(it - abs_offsets.begin()) + 1, o > 0.0 ? 1 : -1});
    }
  } else {
    const RowTiling tiling = row_tiling(w / sp, g.centre_y_pix);
    double first = 0.5 * w;
    if (tiling.central) first = w;
    const double angle = major_axis_angle_rad(g.pa_disk_deg);
    const int max_pairs = options.n_slit_pairs > 0 ? options.n_slit_pairs : 100000;
    for (int k = 1; k <= max_pairs; ++k) {
      const double off = first + (k - 1) * w;
      if (options.n_slit_pairs == 0) {
        const double lo = (off - 0.5 * w) / sp, hi = (off + 0.5 * w) / sp;
        if (!band_inside_grid_at_centre(maps, lo, hi, angle) ||
            !band_inside_grid_at_centre(maps, -hi, -lo, angle))
          break;
      }
      out.push_back({off, w, k, 1});
      out.push_back({-off, w, k, -1});
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const SlitSpec& a, const SlitSpec& b) {
    return a.pair != b.pair ? a.pair < b.pair : a.side > b.side;
  });
  return out;
}

Slit build_slit(const MapSet& maps, const SlitSpec& spec, SlitFootprint footprint, double major_axis_rad,
                double half_length_kpc) {
  const auto& g = maps.geometry;
  const double spk = g.spaxel_kpc();
  const double kpc_per_arcsec = spk / g.spaxel_arcsec;
  const double y0 = (spec.offset_arcsec - 0.5 * spec.width_arcsec) * kpc_per_arcsec;
  const double y1 = (spec.offset_arcsec + 0.5 * spec.width_arcsec) * kpc_per_arcsec;
  const double c = std::cos(major_axis_rad), s = std::sin(major_axis_rad);
  const int nx = maps.nx(), ny = maps.ny();

  Slit slit;
  slit.spec = spec;
  slit.footprint = footprint;
  slit.spaxel_kpc = spk;
  slit.length_limit = LengthLimit::requested;

  // Largest L with the rectangle [-L, L] x [y0, y1] inside the grid: each
  // corner (+/-L, Y) maps to the grid linearly in L.
  const double gx_lo = (-0.5 - g.centre_x_pix) * spk, gx_hi = (nx - 0.5 - g.centre_x_pix) * spk;
  const double gy_lo = (-0.5 - g.centre_y_pix) * spk, gy_hi = (ny - 0.5 - g.centre_y_pix) * spk;
  double l_grid = std::numeric_limits<double>::max();
  bool inside_at_centre = true;
  auto limit = [&](double p0, double d, double lo, double hi) {
    const double eps = 1.0e-9 * spk;
    if (p0 < lo - eps || p0 > hi + eps) inside_at_centre = false;
    if (d > 1.0e-12) l_grid = std::min(l_grid, (hi - p0) / d);
    if (d < -1.0e-12) l_grid = std::min(l_grid, (lo - p0) / d);
  };
  for (const double yy : {y0, y1}) {
    for (const double sign : {1.0, -1.0}) {
      limit(-s * yy, sign * c, gx_lo, gx_hi);  // disk_axes_to_grid(sign L, yy)
      limit(c * yy, sign * s, gy_lo, gy_hi);
    }
  }
  if (!inside_at_centre) l_grid = 0.0;
  double l_cap = std::max(0.0, std::min(half_length_kpc, l_grid));
  if (l_grid < half_length_kpc) slit.length_limit = LengthLimit::field_of_view;

  // Spaxels that can touch the rectangle.
  double bx0 = 1e300, bx1 = -1e300, by0 = 1e300, by1 = -1e300;
  for (const double yy : {y0, y1}) {
    for (const double xx : {-l_cap, l_cap}) {
      const SkyPoint p = disk_axes_to_grid(xx, yy, major_axis_rad);
      bx0 = std::min(bx0, p.x / spk + g.centre_x_pix);
      bx1 = std::max(bx1, p.x / spk + g.centre_x_pix);
      by0 = std::min(by0, p.y / spk + g.centre_y_pix);
      by1 = std::max(by1, p.y / spk + g.centre_y_pix);
    }
  }
  const int ix0 = std::max(0, static_cast<int>(std::floor(bx0)) - 1);
  const int ix1 = std::min(nx - 1, static_cast<int>(std::ceil(bx1)) + 1);
  const int iy0 = std::max(0, static_cast<int>(std::floor(by0)) - 1);
  const int iy1 = std::min(ny - 1, static_cast<int>(std::ceil(by1)) + 1);

  const bool exact = footprint == SlitFootprint::exact;
  const double spk2 = spk * spk;

  slit.y0_kpc = y0;
  slit.y1_kpc = y1;
  slit.major_axis_rad = major_axis_rad;
  slit.centre_x_pix = g.centre_x_pix;
  slit.centre_y_pix = g.centre_y_pix;
  slit.nx = nx;
  auto clip_part = [&](int ix, int iy, double l, ConvexPolygon& part) {
    return slit.clip_spaxel(static_cast<std::uint32_t>(maps.flux.index(ix, iy)), l, part);
  };
  // Irregular / aligned: the spaxel centre, half-open in Y so that adjacent
  // slits never share a spaxel.
  auto centre_in = [&](int ix, int iy, double l, SkyPoint& p) {
    p = grid_to_disk_axes((ix - g.centre_x_pix) * spk, (iy - g.centre_y_pix) * spk, major_axis_rad);
    return p.y >= y0 && p.y < y1 && std::fabs(p.x) <= l * (1.0 + 1.0e-12);
  };

  // Pass 1: the first masked spaxel on either side limits the usable length.
  // Per side (X > 0, X < 0), the nearest masked |X| and the spaxel that sets
  // it; that spaxel tells a hole in the data ("masked spaxel", flagged: a
  // star, a bad region) from the end of the coverage ("coverage edge", like
  // the field of view: an IFU footprint seen obliquely by the slit).
  double mask_at[2] = {l_cap, l_cap};  // [0]: X > 0, [1]: X < 0
  int cut_ix[2] = {-1, -1}, cut_iy[2] = {-1, -1};
  auto note = [&](int ix, int iy, double lo, double hi) {
    for (int k = 0; k < 2; ++k) {
      const bool touches = k == 0 ? hi >= 0.0 : lo <= 0.0;
      const double near = k == 0 ? std::max(0.0, lo) : std::max(0.0, -hi);
      if (touches && near < mask_at[k]) {
        mask_at[k] = near;
        cut_ix[k] = ix;
        cut_iy[k] = iy;
      }
    }
  };
  if (!maps.mask.empty()) {
    for (int iy = iy0; iy <= iy1; ++iy) {
      for (int ix = ix0; ix <= ix1; ++ix) {
        if (maps.valid(ix, iy)) continue;
        if (exact) {
          ConvexPolygon part;
          if (!clip_part(ix, iy, l_cap, part)) continue;
          note(ix, iy, part.min_x(), part.max_x());
        } else {
          SkyPoint p;
          if (!centre_in(ix, iy, l_cap, p)) continue;
          // A masked spaxel cuts at its near edge.
          const double near = p.x >= 0.0 ? std::max(0.0, p.x - 0.5 * spk) : std::min(0.0, p.x + 0.5 * spk);
          note(ix, iy, near, near);
        }
      }
    }
  }
  // A masked spaxel is a hole when valid data enclose it: valid spaxels on
  // both sides of it in its grid row and in its grid column. Outside a convex
  // footprint (MaNGA's hexagon, a MUSE field) a row or a column is empty on
  // one side, however the slit crosses the edge.
  auto enclosed = [&](int ix, int iy) {
    bool left = false, right = false, below = false, above = false;
    for (int j = 0; j < nx && !(left && right); ++j)
      if (j != ix && maps.valid(j, iy)) (j < ix ? left : right) = true;
    for (int j = 0; j < ny && !(below && above); ++j)
      if (j != iy && maps.valid(ix, j)) (j < iy ? below : above) = true;
    return left && right && below && above;
  };
  const double l_mask = std::min(mask_at[0], mask_at[1]);
  if (l_mask < l_cap) {
    const double eps = 1.0e-9 * spk;
    bool hole = false;
    for (int k = 0; k < 2; ++k)
      if (cut_ix[k] >= 0 && mask_at[k] <= l_mask + eps) hole = hole || enclosed(cut_ix[k], cut_iy[k]);
    slit.length_limit = hole ? LengthLimit::masked_spaxel : LengthLimit::coverage_edge;
    l_cap = l_mask;
  }
  slit.half_length_kpc = l_cap;
  if (!(l_cap > 0.0)) return slit;  // no usable length: an empty slit

  // Pass 2: the cells within the usable length.
  const std::size_t estimate = static_cast<std::size_t>((2.0 * l_cap / spk + 2.0) * ((y1 - y0) / spk + 2.0));
  slit.cells.reserve(estimate);
  for (int iy = iy0; iy <= iy1; ++iy) {
    for (int ix = ix0; ix <= ix1; ++ix) {
      SlitCell cell;
      cell.index = static_cast<std::uint32_t>(maps.flux.index(ix, iy));
      if (!exact) {
        SkyPoint p;
        if (!centre_in(ix, iy, l_cap, p) || !maps.valid(ix, iy)) continue;
        cell.weight = 1.0;
        cell.x_kpc = cell.x_lo_kpc = cell.x_hi_kpc = p.x;
        cell.y_kpc = p.y;
        slit.cells.push_back(cell);
        continue;
      }
      ConvexPolygon part;
      if (!maps.valid(ix, iy) || !clip_part(ix, iy, l_cap, part)) continue;
      const Vertex centroid = part.centroid();
      cell.weight = part.area() / spk2;
      cell.x_kpc = centroid.x;
      cell.y_kpc = centroid.y;
      cell.x_lo_kpc = part.min_x();
      cell.x_hi_kpc = part.max_x();
      slit.cells.push_back(cell);
    }
  }
  return slit;
}

namespace {

// Everything build_slit reads: the grid, its mask, the slits asked for
// (numbers by their bits, so that a hit gives the same bytes: -0 != +0).
struct LayoutKey {
  int nx = 0, ny = 0;
  SlitFootprint footprint = SlitFootprint::aligned;
  std::vector<std::uint64_t> numbers;  // spaxel size, centre, angle, half-length, then offset and width per slit
  std::vector<std::uint8_t> mask;
  bool operator==(const LayoutKey&) const = default;
};

// lay_slits is a pure function of its key, and a campaign asks for the same
// layout again for every resampled replica of a mock (17 per view with the
// default 16-group jackknife); with the exact footprint that is a polygon
// clip per spaxel each time. So each thread keeps its last few layouts.
struct LayoutMemo {
  static constexpr std::size_t size = 4;
  std::array<std::pair<LayoutKey, std::vector<Slit>>, size> entries;
  std::size_t next = 0;
};

}  // namespace

std::vector<Slit> lay_slits(const MapSet& maps, const TwOptions& options) {
  const double angle = major_axis_angle_rad(maps.geometry.pa_disk_deg);
  const std::vector<SlitSpec> specs = slit_layout(maps, options);
  const auto& g = maps.geometry;
  LayoutKey key{maps.nx(), maps.ny(), options.footprint, {}, maps.mask};
  for (const double v : {g.spaxel_kpc(), g.spaxel_arcsec, g.centre_x_pix, g.centre_y_pix, angle,
                         options.half_length_kpc})
    key.numbers.push_back(std::bit_cast<std::uint64_t>(v));
  for (const SlitSpec& spec : specs)
    for (const double v : {spec.offset_arcsec, spec.width_arcsec}) key.numbers.push_back(std::bit_cast<std::uint64_t>(v));

  thread_local LayoutMemo memo;
  for (const auto& [k, slits] : memo.entries) {
    if (!(k == key)) continue;
    std::vector<Slit> out = slits;
    for (std::size_t i = 0; i < out.size(); ++i) out[i].spec = specs[i];  // pair and side too
    return out;
  }
  std::vector<Slit> slits;
  for (const SlitSpec& spec : specs)
    slits.push_back(build_slit(maps, spec, options.footprint, angle, options.half_length_kpc));
  memo.entries[memo.next] = {std::move(key), slits};
  memo.next = (memo.next + 1) % LayoutMemo::size;
  return slits;
}

bool Slit::clip_spaxel(std::uint32_t index, double l, ConvexPolygon& part) const {
  const double spk = spaxel_kpc;
  const int ix = static_cast<int>(index % static_cast<std::uint32_t>(nx));
  const int iy = static_cast<int>(index / static_cast<std::uint32_t>(nx));
  const double gx = (ix - centre_x_pix) * spk, gy = (iy - centre_y_pix) * spk;
  const double c = std::cos(major_axis_rad), s = std::sin(major_axis_rad);
  const double cx = c * gx + s * gy, cy = -s * gx + c * gy;  // grid_to_disk_axes
  // Quick rejection and acceptance by the rotated square's half-extent along
  // X and Y before clipping (most spaxels are wholly in or out); 1e-9 of a
  // spaxel absorbs round-off where an edge falls on a slit edge.
  const double e = 0.5 * spk * (std::fabs(c) + std::fabs(s));
  const double tol = 1.0e-9 * spk;
  if (cy + e <= y0_kpc || cy - e >= y1_kpc || std::fabs(cx) - e >= l) return false;
  part =
      ConvexPolygon::rectangle(gx - 0.5 * spk, gx + 0.5 * spk, gy - 0.5 * spk, gy + 0.5 * spk).rotated(c, s);
  const bool inside = cy - e >= y0_kpc - tol && cy + e <= y1_kpc + tol && std::fabs(cx) + e <= l + tol;
  if (!inside) part = part.clipped(0.0, -1.0, -y0_kpc).clipped(0.0, 1.0, y1_kpc).clipped_x(-l, l);
  // Slivers below 1e-9 of a spaxel are round-off of a shared edge.
  return !part.empty() && part.area() > 1.0e-9 * spk * spk;
}

SlitSums slit_sums(const Slit& slit, const MapSet& maps) {
  return slit_sums(slit, maps, slit.half_length_kpc);
}

SlitSums slit_sums(const Slit& slit, const MapSet& maps, double half_length_kpc) {
  const double l = std::min(half_length_kpc, slit.half_length_kpc);
  const double* f = maps.flux.data();
  const double* v = maps.velocity.data();
  const double* ef = maps.flux_err ? maps.flux_err->data() : nullptr;
  const double* ev = maps.velocity_err ? maps.velocity_err->data() : nullptr;
  const double spk2 = slit.spaxel_kpc * slit.spaxel_kpc;
  SlitSums sums;
  sums.has_noise = ef != nullptr || ev != nullptr;
  for (const SlitCell& cell : slit.cells) {
    double w = cell.weight, x = cell.x_kpc;
    if (cell.x_lo_kpc >= -l && cell.x_hi_kpc <= l) {
      // the whole part lies inside
    } else if (cell.x_lo_kpc > l || cell.x_hi_kpc < -l || slit.footprint != SlitFootprint::exact) {
      continue;
    } else {
      ConvexPolygon part;
      if (!slit.clip_spaxel(cell.index, l, part)) continue;
      w = part.area() / spk2;
      x = part.centroid().x;
    }
    const double fi = f[cell.index], vi = v[cell.index];
    const double wf = w * fi;
    sums.sigma += wf;
    sums.x_sigma += wf * x;
    sums.v_sigma += wf * vi;
    ++sums.n_cells;
    if (ef != nullptr) {
      const double e = w * w * ef[cell.index] * ef[cell.index];
      sums.e_ff += e;
      sums.e_ffx += e * x;
      sums.e_ffxx += e * x * x;
      sums.e_ffv += e * vi;
      sums.e_ffvv += e * vi * vi;
      sums.e_ffxv += e * x * vi;
    }
    if (ev != nullptr) sums.e_vv += wf * wf * ev[cell.index] * ev[cell.index];
  }
  return sums;
}

double slit_weighted_sum(const Slit& slit, std::span<const double> values) {
  double sum = 0.0;
  for (const SlitCell& cell : slit.cells) sum += cell.weight * values[cell.index];
  return sum;
}

}  // namespace twcore
