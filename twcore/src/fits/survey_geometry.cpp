// The geometry of a survey map set, resolved once: centre, PA, inclination,
// spaxel, distance and systemic velocity, each from the user's option, else
// the layout's header, and each with its source said.
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "fits/fits_sanity.hpp"
#include "fits/survey_internal.hpp"
#include "twcore/error.hpp"
#include "twcore/survey_maps.hpp"

namespace twcore {

namespace {

std::string num(double v, int digits = 6) {
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
  return buf;
}

// Value at a fractional pixel by bilinear interpolation of valid spaxels
// (all four neighbours valid), or the pixel itself when p falls on one.
bool sample(const MapSet& m, const Image& img, double x, double y, double& out) {
  const double rx = std::round(x), ry = std::round(y);
  if (std::fabs(x - rx) < 1e-9 && std::fabs(y - ry) < 1e-9) {
    const int ix = static_cast<int>(rx), iy = static_cast<int>(ry);
    if (ix < 0 || iy < 0 || ix >= m.nx() || iy >= m.ny() || !m.valid(ix, iy)) return false;
    out = img(ix, iy);
    return true;
  }
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= m.nx() || y0 + 1 >= m.ny()) return false;
  for (int dy = 0; dy <= 1; ++dy)
    for (int dx = 0; dx <= 1; ++dx)
      if (!m.valid(x0 + dx, y0 + dy)) return false;
  const double fx = x - x0, fy = y - y0;
  out = (1 - fx) * (1 - fy) * img(x0, y0) + fx * (1 - fy) * img(x0 + 1, y0) +
        (1 - fx) * fy * img(x0, y0 + 1) + fx * fy * img(x0 + 1, y0 + 1);
  return true;
}

}  // namespace

std::optional<double> estimate_systemic_velocity(const MapSet& m) {
  const double cx = m.geometry.centre_x_pix, cy = m.geometry.centre_y_pix;
  std::vector<std::pair<double, double>> pairs;  // (pair mean velocity, weight)
  double sw = 0.0;
  for (int iy = 0; iy < m.ny(); ++iy) {
    for (int ix = 0; ix < m.nx(); ++ix) {
      const double fa = m.flux(ix, iy);
      if (!m.valid(ix, iy) || !(fa > 0.0)) continue;
      double vb = 0.0, fb = 0.0;
      const double xb = 2.0 * cx - ix, yb = 2.0 * cy - iy;
      if (!sample(m, m.velocity, xb, yb, vb) || !sample(m, m.flux, xb, yb, fb) || !(fb > 0.0)) continue;
      // (V(c + d) + V(c - d)) / 2 is Vsys for a point-symmetric velocity
      // field; the smaller flux of the pair weights it (paper-style light weighting).
      const double w = std::min(fa, fb);
      pairs.emplace_back(0.5 * (m.velocity(ix, iy) + vb), w);
      sw += w;
    }
  }
  if (!(sw > 0.0)) return std::nullopt;
  // The weighted median, not the mean: a bright unmasked outlier (a
  // foreground star at V ~ -cz) would drag a mean by tens of km/s.
  std::sort(pairs.begin(), pairs.end());
  double acc = 0.0;
  for (const auto& [v, w] : pairs) {
    acc += w;
    if (acc >= 0.5 * sw) return v;
  }
  return pairs.back().first;
}

std::optional<KinematicAxis> kinematic_major_axis(const MapSet& m) {
  const double cx = m.geometry.centre_x_pix, cy = m.geometry.centre_y_pix;
  struct Spaxel {
    double dx, dy, v;
  };
  std::vector<Spaxel> sp;
  for (int iy = 0; iy < m.ny(); ++iy)
    for (int ix = 0; ix < m.nx(); ++ix)
      if (m.valid(ix, iy) && m.flux(ix, iy) > 0.0) sp.push_back({ix - cx, iy - cy, m.velocity(ix, iy)});
  if (sp.size() < 20) return std::nullopt;
  // A regular subsample bounds the cost on mosaics (1e6 spaxels): ~2e4 points
  // define a mirror axis to far better than a degree.
  const std::size_t stride = std::max<std::size_t>(1, sp.size() / 20000);
  const double deg = 3.14159265358979323846 / 180.0;
  // Mean absolute mismatch of the two mirror symmetries of a rotating disk:
  // V is even about the major axis and odd about the minor axis (both hold
  // for circular and for bar-driven m = 2 streaming up to the bar's twist).
  // Only pairs whose mirror spaxel has data enter, so the field's shape and
  // holes do not bias the axis.
  const auto mismatch = [&](double theta_deg) {
    const double c = std::cos(theta_deg * deg), s = std::sin(theta_deg * deg);
    double sum = 0.0;
    long n = 0;
    for (std::size_t k = 0; k < sp.size(); k += stride) {
      const Spaxel& p = sp[k];
      const double a = p.dx * c + p.dy * s, b = -p.dx * s + p.dy * c;
      double v = 0.0;
      // Mirror about the axis: (a, -b); about the perpendicular: (-a, b).
      if (sample(m, m.velocity, cx + a * c + b * s, cy + a * s - b * c, v)) {
        sum += std::fabs(p.v - v);
        ++n;
      }
      if (sample(m, m.velocity, cx - a * c - b * s, cy - a * s + b * c, v)) {
        sum += std::fabs(p.v + v);
        ++n;
      }
    }
    return std::make_pair(n > 0 ? sum / static_cast<double>(n) : 0.0, n);
  };
  int best = -1;
  double best_cost = 0.0;
  std::vector<double> cost(180);
  long pairs = 0;
  for (int t = 0; t < 180; ++t) {
    const auto [c, n] = mismatch(t);
    cost[static_cast<std::size_t>(t)] = c;
    if (n > 0 && (best < 0 || c < best_cost)) {
      best_cost = c;
      best = t;
      pairs = n;
    }
  }
  if (pairs < 20) return std::nullopt;
  // Parabola through the minimum and its neighbours (period 180 deg).
  const double cm = cost[static_cast<std::size_t>((best + 179) % 180)],
               cp = cost[static_cast<std::size_t>((best + 1) % 180)];
  const double curv = cm + cp - 2.0 * best_cost;
  double axis = best;
  if (curv > 0.0) axis += std::max(-0.5, std::min(0.5, 0.5 * (cm - cp) / curv));
  // Contrast: the mismatch on the best axis against the axis 90 deg away,
  // where a rotating disk mirrors V onto -V (mismatch ~ 2 |V|).
  const double across = cost[static_cast<std::size_t>((best + 90) % 180)];
  KinematicAxis k;
  k.contrast = across > 0.0 ? best_cost / across : 1.0;
  // The receding half: V > 0 along it (velocities relative to Vsys).
  const double c = std::cos(axis * deg), s = std::sin(axis * deg);
  double side = 0.0;
  for (const Spaxel& p : sp) side += p.v * (p.dx * c + p.dy * s);
  k.grid_angle_deg = std::fmod(side >= 0.0 ? axis + 360.0 : axis + 180.0, 360.0);
  k.n_pairs = pairs;
  return k;
}

double angular_diameter_distance_mpc(double z) {
  if (!(std::isfinite(z) && z > 0.0 && z < 20.0)) {
    throw InputError("redshift z = " + num(z) +
                     ": expected 0 < z < 20 to derive a distance; give the distance");
  }
  // D_C = (c / H0) int_0^z dz' / E(z'), E = sqrt(Om (1 + z)^3 + 1 - Om)
  // (Hogg 1999, Eqs. 14-15; radiation neglected, < 1e-4 below z = 1); Simpson's rule.
  const double c_kms = 299792.458;
  const int n = 2000;
  const double h = z / n;
  const auto inv_e = [](double zz) {
    return 1.0 / std::sqrt(cosmology_omega_m * std::pow(1.0 + zz, 3) + 1.0 - cosmology_omega_m);
  };
  double s = inv_e(0.0) + inv_e(z);
  for (int k = 1; k < n; ++k) s += (k % 2 == 1 ? 4.0 : 2.0) * inv_e(k * h);
  const double dc = c_kms / cosmology_h0 * s * h / 3.0;
  return dc / (1.0 + z);  // Hogg 1999, Eq. 18 (flat)
}

namespace detail {

namespace {

double wrap180(double a) {
  a = std::fmod(a, 360.0);
  if (a <= -180.0) a += 360.0;
  if (a > 180.0) a -= 360.0;
  return a;
}

// The PA used against the velocity field's own major axis. A disk's
// kinematic and photometric PAs agree to within ~20 deg even in strongly
// barred galaxies (Barrera-Ballesteros et al. 2014, A&A 568, A70), and the
// TW method assumes the disk PA: an axis more than 45 deg from the
// kinematic one (the approaching half, the minor axis, a PA of the other
// handedness) flags every row; it is not an error, since the check is a
// heuristic and the user may know better.
void check_pa_against_kinematics(SurveyMaps& out) {
  const auto k = kinematic_major_axis(out.maps);
  // Contrast 0.5: the mismatch on the axis is at most half that across it;
  // a field without a clear rotation (face-on, noise) is not judged.
  if (!k || !(k->contrast < 0.5)) {
    out.notes.push_back("kinematic PA: not determined (no clear rotation about the centre)");
    return;
  }
  const SkyGeometry& g = out.maps.geometry;
  const double kin_disk = wrap180(90.0 - k->grid_angle_deg);  // conventions.hpp
  std::string where = "PA_disk " + num(kin_disk, 4);
  if (out.wcs) {
    where = "PA " + num(out.wcs->sky_pa_from_pa_disk(kin_disk, {g.centre_x_pix, g.centre_y_pix}), 4) +
            " (North through East; " + where + ")";
  }
  const double off = std::fabs(wrap180(g.pa_disk_deg - kin_disk));
  out.notes.push_back("kinematic PA of the receding half (the velocity field's mirror symmetry): " + where +
                      "; the PA used is " + num(off, 3) + " deg from it");
  if (off <= 45.0) return;
  out.geometry_flag = "PA " + num(off, 3) + " deg from the velocity field's receding half at " + where +
                      (off > 135.0 ? " (the approaching half given?)" : "") +
                      ": not the disk's major axis (--pa is North through East, receding half)";
}

}  // namespace

SurveyMaps resolve_geometry(LayoutRead&& read, const SurveyReadOptions& options) {
  const auto name = [&](const char* field) { return options.fits.name_of(field); };
  const std::string& where = read.where;
  SurveyMaps out;
  out.layout = read.layout;
  out.description = std::move(read.description);
  out.notes = std::move(read.notes);
  out.wcs = std::move(read.wcs);
  out.maps = std::move(read.maps);
  MapSet& m = out.maps;
  SkyGeometry& g = m.geometry;
  const bool twmock = read.layout == MapLayout::twmock;

  if (options.centre_sky && options.centre_pix) {
    throw ConfigError(name("centre_sky") + " and " + name("centre_pix") +
                      " both given: give the centre once");
  }
  if (options.sky_pa_deg && options.pa_disk_deg) {
    throw ConfigError(name("sky_pa_deg") + " and " + name("pa_disk_deg") + " both given: give the PA once");
  }

  // Centre.
  PixelPoint c;
  if (options.centre_pix) {
    c = *options.centre_pix;
    out.centre_source = name("centre_pix");
  } else if (options.centre_sky) {
    if (!out.wcs) {
      throw ConfigError(name("centre_sky") + ": " + where +
                        " has no celestial WCS to place RA, Dec on the grid; " + "give " +
                        name("centre_pix") + " X,Y (0-based pixels)");
    }
    try {
      c = out.wcs->sky_to_pixel(*options.centre_sky);
    } catch (const InputError&) {
      throw InputError(name("centre_sky") + " " + num(options.centre_sky->ra_deg, 10) + "," +
                       num(options.centre_sky->dec_deg, 10) + ": no pixel of " + where +
                       " (the position is far from the field)");
    }
    out.centre_source = name("centre_sky") + " through the WCS";
  } else if (read.object && out.wcs) {
    try {
      c = out.wcs->sky_to_pixel(*read.object);
    } catch (const InputError&) {
      throw InputError(where + ": " + read.object_source + " = " + num(read.object->ra_deg, 10) + ", " +
                       num(read.object->dec_deg, 10) + " deg has no pixel in the map's WCS");
    }
    out.centre_source = read.object_source + " through the WCS";
    if (read.centre) {
      const double d = std::hypot(c.x - read.centre->x, c.y - read.centre->y);
      // Both name the same point; a spaxel apart means one of them is wrong.
      if (d > 1.0) {
        throw InputError(where + ": " + read.object_source + " fall at pixel (" + num(c.x) + ", " + num(c.y) +
                         ") but " + read.centre_source + " at (" + num(read.centre->x) + ", " +
                         num(read.centre->y) + "), " + num(d, 3) + " spaxels apart: the file contradicts " +
                         "itself; give " + name("centre_sky") + " or " + name("centre_pix"));
      }
    }
  } else if (read.centre) {
    c = *read.centre;
    out.centre_source = read.centre_source;
  } else {
    throw InputError(where + ": no galaxy centre (" + to_string(read.layout) + " layout" +
                     (out.wcs ? "" : ", no celestial WCS") + "): give " + name("centre_sky") +
                     " RA,DEC (deg) or " + name("centre_pix") + " X,Y (0-based pixels)");
  }
  if (!(std::isfinite(c.x) && std::isfinite(c.y)) || c.x < -0.5 || c.y < -0.5 || c.x > m.nx() - 0.5 ||
      c.y > m.ny() - 0.5) {
    throw InputError(where + ": the centre (" + out.centre_source + ") falls at pixel (" + num(c.x) + ", " +
                     num(c.y) + "), outside the " + std::to_string(m.nx()) + "x" + std::to_string(m.ny()) +
                     " map");
  }
  g.centre_x_pix = c.x;
  g.centre_y_pix = c.y;
  if (out.wcs) out.centre_sky = out.wcs->pixel_to_sky(c);

  // Spaxel.
  if (options.spaxel_arcsec) {
    g.spaxel_arcsec = *options.spaxel_arcsec;
  } else if (read.spaxel_arcsec) {
    g.spaxel_arcsec = *read.spaxel_arcsec;
  } else if (out.wcs) {
    g.spaxel_arcsec = out.wcs->spaxel_arcsec(c);
  } else {
    throw InputError(where + ": no spaxel size (no celestial WCS or pixel-size card): give " +
                     name("spaxel_arcsec") + " ARCSEC");
  }

  // Position angle: the sky PA of the receding half, turned onto the grid.
  if (options.pa_disk_deg) {
    g.pa_disk_deg = *options.pa_disk_deg;
    out.pa_source = name("pa_disk_deg") + " (grid PA_disk)";
  } else if (options.sky_pa_deg) {
    if (out.wcs) {
      g.pa_disk_deg = out.wcs->pa_disk_from_sky_pa(*options.sky_pa_deg, c);
      out.pa_source = name("sky_pa_deg") + " (sky, North through East) through the WCS";
      // A sky PA on a grid axis (90 on a North-up map) comes back off it by
      // the projection's meridian convergence, ~1e-5 deg near the tangent
      // point: far below any PA's precision, but enough to keep whole spaxel
      // rows (footprint aligned) from tiling. Within 1e-3 deg (a 2e-5
      // spaxel shift at 1000 spaxels) the grid axis is taken.
      const double axis = 90.0 * std::round(g.pa_disk_deg / 90.0);
      if (std::fabs(g.pa_disk_deg - axis) < 1.0e-3 && g.pa_disk_deg != axis) {
        g.pa_disk_deg = axis == 0.0 ? 0.0 : axis;
        out.pa_source += " (on the grid axis to < 0.001 deg: taken on it)";
      }
    } else if (twmock) {
      // twmock's grid is (East, North) by convention (sky_wcs.hpp).
      g.pa_disk_deg = *options.sky_pa_deg;
      out.pa_source = name("sky_pa_deg") + " (twmock grid: +X_grid East, +Y_grid North)";
    } else {
      throw ConfigError(name("sky_pa_deg") + ": " + where +
                        " has no celestial WCS to turn a sky PA into the " + "grid's; give " +
                        name("pa_disk_deg") + " DEG (from +Y_grid towards +X_grid)");
    }
  } else if (read.pa_disk_deg) {
    g.pa_disk_deg = *read.pa_disk_deg;
    out.pa_source = "PA card";
  } else {
    throw InputError(where + ": no position angle: give " + name("sky_pa_deg") +
                     " DEG, the PA (North through East) of the receding half of the major axis");
  }
  if (!std::isfinite(g.pa_disk_deg)) throw ConfigError(name("sky_pa_deg") + ": not a finite angle");
  if (out.wcs) {
    out.sky_pa_deg = out.wcs->sky_pa_from_pa_disk(g.pa_disk_deg, c);
  } else if (twmock) {
    out.sky_pa_deg = g.pa_disk_deg;
  }

  g.incl_deg = options.incl_deg ? options.incl_deg : read.incl_deg;

  // Distance.
  if (options.distance_mpc) {
    g.distance_mpc = *options.distance_mpc;
    out.distance_source = name("distance_mpc");
  } else if (read.distance_mpc) {
    g.distance_mpc = *read.distance_mpc;
    out.distance_source = "DISTMPC card";
  } else if (read.redshift) {
    out.redshift = read.redshift;
    g.distance_mpc = angular_diameter_distance_mpc(*read.redshift);
    out.distance_source = "angular-diameter distance at z = " + num(*read.redshift) + " (" +
                          read.redshift_source + "; " + cosmology_name + ")";
  } else {
    throw InputError(where + ": no distance (the " + std::string(to_string(read.layout)) +
                     " layout has no redshift card): give " + name("distance_mpc") + " MPC");
  }
  if (!(std::isfinite(g.distance_mpc) && g.distance_mpc > 0.0)) {
    throw ConfigError(name("distance_mpc") + " " + num(g.distance_mpc) + ": must be > 0 (Mpc)");
  }

  // Systemic velocity.
  out.vsys_estimate_kms = estimate_systemic_velocity(m);
  double vsys = 0.0;
  if (options.vsys_kms) {
    vsys = *options.vsys_kms;
    out.vsys_source = name("vsys_kms") + " (the TW fit refines the rest)";
    // The TW fit searches Vsys only within its range of the value given: a
    // value the map's own symmetric pairs put further away biases every slit.
    if (out.vsys_estimate_kms && std::fabs(vsys - *out.vsys_estimate_kms) > options.vsys_tolerance_kms) {
      throw ConfigError(name("vsys_kms") + " " + num(vsys) + ": the velocities of " + where +
                        " are point-symmetric about " + num(*out.vsys_estimate_kms) +
                        " km/s (spaxel pairs about the centre), " +
                        num(std::fabs(vsys - *out.vsys_estimate_kms), 3) +
                        " km/s away, beyond the TW fit's Vsys range (+/-" + num(options.vsys_tolerance_kms) +
                        " km/s, tw.xc_vsys.vsys_range_kms): give a value within it, omit " +
                        name("vsys_kms") + " (the reader subtracts its estimate), or check the centre");
    }
  } else if (out.vsys_estimate_kms && std::fabs(*out.vsys_estimate_kms) > options.vsys_tolerance_kms) {
    vsys = *out.vsys_estimate_kms;
    const bool absolute = std::fabs(vsys) > 500.0;
    out.vsys_source = std::string(absolute ? "absolute velocities detected" : "velocity zero point offset") +
                      ": estimated " + num(vsys) + " km/s from point-symmetric spaxel pairs (" + read.frame +
                      "), beyond the TW fit's +/-" + num(options.vsys_tolerance_kms) +
                      " km/s: subtracted, the fit refines the rest";
  } else {
    out.vsys_source =
        "kept (" + read.frame + "; estimate " +
        (out.vsys_estimate_kms ? num(*out.vsys_estimate_kms, 3) + " km/s" : std::string("none")) +
        ", within the TW fit's range)";
  }
  if (!std::isfinite(vsys)) throw ConfigError(name("vsys_kms") + ": not a finite velocity");
  out.vsys_kms = vsys;
  if (vsys != 0.0) {
    for (std::size_t k = 0; k < m.velocity.size(); ++k) {
      if (m.mask.empty() || m.mask[k] != 0) m.velocity.data()[k] -= vsys;
    }
    if (m.losvd) m.losvd->v_min_kms -= vsys;
  }
  out.n_masked = count_masked(m);
  m.validate(where);
  check_map_values(m, where);
  check_pa_against_kinematics(out);
  return out;
}

}  // namespace detail

}  // namespace twcore
