#include "twcore/tw_method.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "tw/tw_internal.hpp"
#include "twcore/bar_region.hpp"
#include "twcore/error.hpp"
#include "twcore/line_fit.hpp"
#include "twcore/units.hpp"

namespace twcore {

const char* to_string(TwMethod method) {
  switch (method) {
    case TwMethod::tw_average:
      return "tw_average";
    case TwMethod::tw_fit:
      return "tw_fit";
    case TwMethod::mk:
      return "mk";
  }
  return "tw_average";
}

const MethodResult* TwResult::method(const std::string& name) const {
  for (const auto& m : methods)
    if (m.name == name) return &m;
  return nullptr;
}

namespace {

std::string fmt_g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.4g", v);
  return buf;
}

void check_inputs(const MapSet& maps, const TwOptions& options) {
  options.validate("tw");
  maps.validate("map set");
  const auto& g = maps.geometry;
  if (!g.incl_deg) {
    throw InputError(
        "map set: no inclination: Omega_p sin i cannot be deprojected; give it (FITS card INCL, "
        "geometry.incl_deg, or twmock measure --incl)");
  }
  if (!std::isfinite(*g.incl_deg) || *g.incl_deg < 0.0 || *g.incl_deg > 90.0) {
    throw InputError("map set: inclination " + std::to_string(*g.incl_deg) + " deg: must be in [0, 90]");
  }
  if (!std::isfinite(g.pa_disk_deg)) throw InputError("map set: PA_disk is not finite");
  if (!std::isfinite(g.centre_x_pix) || !std::isfinite(g.centre_y_pix))
    throw InputError("map set: the centre pixel is not finite");
  auto check_err = [&maps](const std::optional<Image>& e, const char* name) {
    if (!e) return;
    for (int iy = 0; iy < maps.ny(); ++iy)
      for (int ix = 0; ix < maps.nx(); ++ix)
        if (maps.valid(ix, iy) && !((*e)(ix, iy) >= 0.0 && std::isfinite((*e)(ix, iy))))
          throw InputError(std::string("map set: ") + name + " at unmasked spaxel (" + std::to_string(ix) +
                           ", " + std::to_string(iy) + ") is " + std::to_string((*e)(ix, iy)) +
                           ": errors must be finite and >= 0");
  };
  check_err(maps.flux_err, "FLUX_ERR");
  check_err(maps.velocity_err, "VEL_ERR");
  if (maps.losvd) {
    const auto& c = *maps.losvd;
    if (c.nx != maps.nx() || c.ny != maps.ny() || c.nchan < 1 ||
        c.data.size() != static_cast<std::size_t>(c.nx) * c.ny * c.nchan) {
      throw InputError("map set: LOSVD cube is " + std::to_string(c.nx) + "x" + std::to_string(c.ny) + "x" +
                       std::to_string(c.nchan) + " with " + std::to_string(c.data.size()) +
                       " values but the maps are " + std::to_string(maps.nx()) + "x" +
                       std::to_string(maps.ny()) + ": the cube must match the maps");
    }
  }
}

bool has_method(const TwOptions& o, TwMethod m) {
  return std::find(o.methods.begin(), o.methods.end(), m) != o.methods.end();
}

std::optional<double> convergence_distance(const std::vector<ProfilePoint>& prof,
                                           std::optional<double> ProfilePoint::*field, double tol) {
  if (prof.empty()) return std::nullopt;
  const auto end = prof.back().*field;
  if (!end || *end == 0.0) return std::nullopt;
  std::size_t j = prof.size() - 1;
  while (j > 0) {
    const auto v = prof[j - 1].*field;
    if (!v || std::fabs(*v - *end) > tol * std::fabs(*end)) break;
    --j;
  }
  return prof[j].half_length_kpc;
}

std::optional<double> convergence_distance_raw(const std::vector<ProfilePoint>& prof,
                                               double ProfilePoint::*field, double tol) {
  if (prof.empty()) return std::nullopt;
  const double end = prof.back().*field;
  if (end == 0.0) return std::nullopt;
  std::size_t j = prof.size() - 1;
  while (j > 0 && std::fabs(prof[j - 1].*field - end) <= tol * std::fabs(end)) --j;
  return prof[j].half_length_kpc;
}

// Omega sin i = num / den where den is distinguishable from zero.
std::optional<double> safe_ratio(double num, double den, double scale) {
  if (!(std::fabs(den) > 1.0e-12 * scale) || den == 0.0) return std::nullopt;
  return num / den;
}

void compute_profile(const Slit& slit, const MapSet& maps, const ConvergenceOptions& conv, double xc,
                     double vsys, double sin_i, SlitResult& r) {
  r.profile.clear();
  const double l_max = slit.half_length_kpc;
  if (!(l_max > 0.0) || slit.cells.empty()) return;
  const double l_min = std::min(slit.spaxel_kpc, l_max);
  const int n = l_max > l_min ? conv.n_lengths : 1;
  r.profile.reserve(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    const double l = n == 1 ? l_max : l_min + (l_max - l_min) * j / double(n - 1);
    const SlitSums s = slit_sums(slit, maps, l);
    ProfilePoint p;
    p.half_length_kpc = l;
    p.num = s.v_sigma - vsys * s.sigma;
    p.den = s.x_sigma - xc * s.sigma;
    if (sin_i > 0.0) {
      const auto o = safe_ratio(p.num, p.den, std::fabs(s.x_sigma) + std::fabs(xc * s.sigma) + s.sigma * l);
      if (o) p.omega_p = *o / sin_i;
    }
    r.profile.push_back(p);
  }
  r.converge_dist_kpc = convergence_distance(r.profile, &ProfilePoint::omega_p, conv.tolerance);
  r.converge_dist_num_kpc = convergence_distance_raw(r.profile, &ProfilePoint::num, conv.tolerance);
  r.converge_dist_den_kpc = convergence_distance_raw(r.profile, &ProfilePoint::den, conv.tolerance);
}

// Data-driven inner flag (paper Sect. 4.2): outer slits are those past the
// peak of |<X>| on their side of the major axis, or whose Omega_p profile only
// settles near the slit end.
void flag_profile_inner(std::vector<SlitResult>& rs) {
  for (const int side : {1, -1}) {
    int peak_pair = 0;
    double peak = -1.0;
    for (const auto& r : rs) {
      if (r.spec.side != side || !r.x_mean_kpc) continue;
      if (std::fabs(*r.x_mean_kpc) > peak) {
        peak = std::fabs(*r.x_mean_kpc);
        peak_pair = r.spec.pair;
      }
    }
    for (auto& r : rs) {
      if (r.spec.side != side) continue;
      const bool converged = r.converge_dist_kpc && *r.converge_dist_kpc <= 0.9 * r.half_length_kpc;
      r.profile_inner = r.x_mean_kpc && r.spec.pair <= peak_pair && converged;
    }
  }
}

MethodResult average_method(const std::vector<SlitResult>& rs) {
  MethodResult m;
  m.name = "tw_average";
  std::vector<double> om, os;
  int flagged = 0;
  for (const auto& r : rs) {
    if (!r.used || !r.omega_sin_i) continue;
    os.push_back(*r.omega_sin_i);
    if (r.omega_p) om.push_back(*r.omega_p);
    if (r.status == TwStatus::flagged) ++flagged;
  }
  m.n_slits = static_cast<int>(os.size());
  if (os.empty()) {
    m.reason = "no usable slit (none selected, or every selected slit undefined)";
    return m;
  }
  double mean_s = 0.0;
  for (const double v : os) mean_s += v;
  mean_s /= os.size();
  m.omega_sin_i = mean_s;
  m.status = TwStatus::ok;
  if (om.empty()) {
    m.status = TwStatus::undefined;
    m.reason = "inclination 0 deg: Omega_p sin i cannot be deprojected";
    return m;
  }
  double mean = 0.0;
  for (const double v : om) mean += v;
  mean /= om.size();
  m.omega_p = mean;
  if (om.size() >= 2) {
    double ss = 0.0;
    for (const double v : om) ss += (v - mean) * (v - mean);
    m.omega_err = std::sqrt(ss / om.size());  // rms scatter across slits (paper Sect. 4.6)
  } else {
    degrade(m.status, m.reason, TwStatus::flagged, "fewer than two slits for a scatter: no omega_err");
  }
  if (flagged > 0)
    degrade(m.status, m.reason, TwStatus::flagged,
            std::to_string(flagged) + " of " + std::to_string(om.size()) + " slits flagged");
  return m;
}

MethodResult fit_method(const std::string& name, const std::vector<double>& x, const std::vector<double>& v,
                        const LineFit& fit, double sin_i, int flagged) {
  MethodResult m;
  m.name = name;
  m.n_slits = static_cast<int>(x.size());
  m.status = fit.status;
  m.reason = fit.reason;
  if (fit.status == TwStatus::undefined) return m;
  m.omega_sin_i = fit.slope;
  m.intercept_kms = fit.intercept;
  if (sin_i > 0.0) {
    m.omega_p = fit.slope / sin_i;
    if (fit.slope_err) m.omega_err = *fit.slope_err / sin_i;
  } else {
    m.status = TwStatus::undefined;
    m.reason = "inclination 0 deg: Omega_p sin i cannot be deprojected";
  }
  if (flagged > 0)
    degrade(m.status, m.reason, TwStatus::flagged,
            std::to_string(flagged) + " of " + std::to_string(x.size()) + " slits flagged");
  (void)v;
  return m;
}

TwoPatternFit two_pattern_fit(const std::vector<SlitResult>& rs, double sin_i) {
  TwoPatternFit t;
  struct Pt {
    int pair;
    double abs_off, x, v;
  };
  std::vector<Pt> pts;
  for (const auto& r : rs)
    if (r.status != TwStatus::undefined && r.x_mean_kpc && r.v_mean_kms && r.sum_sigma > 0.0)
      pts.push_back({r.spec.pair, std::fabs(r.spec.offset_arcsec), *r.x_mean_kpc, *r.v_mean_kms});
  std::sort(pts.begin(), pts.end(), [](const Pt& a, const Pt& b) { return a.abs_off < b.abs_off; });
  std::vector<double> offs;
  for (const auto& p : pts)
    if (offs.empty() || p.abs_off > offs.back() + 1.0e-9) offs.push_back(p.abs_off);
  if (offs.size() < 2 || pts.size() < 4) {
    t.reason = "needs at least 4 slits at 2 distinct offsets";
    return t;
  }
  auto fit_range = [&](double lo, double hi, LineFit& f) {
    std::vector<double> x, v;
    for (const auto& p : pts)
      if (p.abs_off >= lo && p.abs_off <= hi) {
        x.push_back(p.x);
        v.push_back(p.v);
      }
    f = fit_line_ols(x, v);
    return static_cast<int>(x.size());
  };
  LineFit one;
  const int n = fit_range(-1.0, 1e300, one);
  if (one.status == TwStatus::undefined) {
    t.reason = one.reason;
    return t;
  }
  double best_sse = 1e300;
  LineFit best_in, best_out;
  double best_break = 0.0;
  for (std::size_t m = 0; m + 1 < offs.size(); ++m) {
    LineFit fi, fo;
    const int ni = fit_range(-1.0, offs[m] + 1.0e-9, fi);
    const int no = fit_range(offs[m + 1] - 1.0e-9, 1e300, fo);
    if (ni < 2 || no < 2 || fi.status == TwStatus::undefined || fo.status == TwStatus::undefined) continue;
    if (fi.chi2 + fo.chi2 < best_sse) {
      best_sse = fi.chi2 + fo.chi2;
      best_in = fi;
      best_out = fo;
      best_break = 0.5 * (offs[m] + offs[m + 1]);
    }
  }
  if (!(best_sse < 1e300)) {
    t.reason = "no break leaves two slits with distinct <X> on each side";
    return t;
  }
  const double floor = 1.0e-300;
  t.bic_one = n * std::log(std::max(one.chi2, floor) / n) + 2.0 * std::log(double(n));
  t.bic_two = n * std::log(std::max(best_sse, floor) / n) + 5.0 * std::log(double(n));
  t.preferred = t.bic_two < t.bic_one;
  t.break_offset_arcsec = best_break;
  t.status = TwStatus::ok;
  if (sin_i > 0.0) {
    t.omega_inner = best_in.slope / sin_i;
    t.omega_outer = best_out.slope / sin_i;
  } else {
    t.status = TwStatus::undefined;
    t.reason = "inclination 0 deg: Omega_p sin i cannot be deprojected";
  }
  return t;
}

}  // namespace

namespace detail {

TwResult measure(const MapSet& maps, const TwOptions& options, bool extras) {
  check_inputs(maps, options);
  TwResult res;
  const auto& g = maps.geometry;
  res.footprint = options.footprint;
  res.incl_deg = *g.incl_deg;
  res.pa_disk_deg = g.pa_disk_deg;
  // sin i exactly 0 for i = 0 (std::sin(0.0) == 0.0).
  res.sin_i = std::sin(units::deg_to_rad(res.incl_deg));
  const double sin_i = res.sin_i;
  const double kpc_per_arcsec = g.spaxel_kpc() / g.spaxel_arcsec;

  const std::vector<Slit> slits = lay_slits(maps, options);
  std::vector<SlitSums> sums;
  sums.reserve(slits.size());
  res.slits.resize(slits.size());
  for (std::size_t k = 0; k < slits.size(); ++k) {
    const Slit& sl = slits[k];
    SlitResult& r = res.slits[k];
    const SlitSums s = slit_sums(sl, maps);
    sums.push_back(s);
    r.spec = sl.spec;
    r.offset_kpc = sl.spec.offset_arcsec * kpc_per_arcsec;
    r.half_length_kpc = sl.half_length_kpc;
    r.length_limit = sl.length_limit;
    r.n_spaxels = s.n_cells;
    r.sum_sigma = s.sigma;
    r.sum_x_sigma = s.x_sigma;
    r.sum_v_sigma = s.v_sigma;
    if (s.n_cells == 0) {
      degrade(r.status, r.reason, TwStatus::undefined,
              "empty slit: no valid spaxel within the usable half-length (" + sl.length_limit + ")");
    } else if (!(s.sigma > 0.0)) {
      degrade(r.status, r.reason, TwStatus::undefined, "no positive flux in the slit");
    } else {
      r.x_mean_kpc = s.x_sigma / s.sigma;
      r.v_mean_kms = s.v_sigma / s.sigma;
      if (maps.flux_err) r.x_mean_err_kpc = std::sqrt(std::max(0.0, s.var_den(*r.x_mean_kpc))) / s.sigma;
      if (s.has_noise) r.v_mean_err_kms = std::sqrt(std::max(0.0, s.var_num(*r.v_mean_kms))) / s.sigma;
    }
  }

  // Merrifield & Kuijken (1995): <V> as the first moment of the slit spectrum
  // collapsed along the slit.
  if (maps.losvd && has_method(options, TwMethod::mk)) {
    const LosvdCube& cube = *maps.losvd;
    const std::size_t npix = static_cast<std::size_t>(cube.nx) * cube.ny;
    std::vector<double> spec(static_cast<std::size_t>(cube.nchan));
    for (std::size_t k = 0; k < slits.size(); ++k) {
      if (res.slits[k].status == TwStatus::undefined) continue;
      std::fill(spec.begin(), spec.end(), 0.0);
      for (const SlitCell& cell : slits[k].cells)
        for (int c = 0; c < cube.nchan; ++c) spec[c] += cell.weight * cube.data[c * npix + cell.index];
      double m0 = 0.0, m1 = 0.0;
      for (int c = 0; c < cube.nchan; ++c) {
        m0 += spec[c];
        m1 += spec[c] * cube.channel_centre_kms(c);
      }
      if (m0 > 0.0) res.slits[k].mk_v_mean_kms = m1 / m0;
    }
  }

  // Bar angle and the projected bar extent (paper Sect. 4.2).
  if (options.bar_half_length_kpc > 0.0) {
    if (options.phi_bar_deg) {
      res.phi_bar_deg = options.phi_bar_deg;
      res.phi_bar_source = "options";
    } else if (maps.provenance.phi_bar_deg) {
      res.phi_bar_deg = maps.provenance.phi_bar_deg;
      res.phi_bar_source = "provenance";
    } else {
      res.phi_bar_deg = measure_phi_bar_deg(maps, options.bar_half_length_kpc, res.incl_deg);
      res.phi_bar_source = res.phi_bar_deg ? "measured" : "none";
    }
    if (res.phi_bar_deg)
      res.inner_extent_kpc = projected_bar_extent_kpc(options.bar_half_length_kpc, *res.phi_bar_deg,
                                                      res.incl_deg, options.bar_ellipticity);
  } else {
    res.phi_bar_source = "none";
  }

  const double xc_fixed = options.xc_vsys.xc_pc * units::kpc_per_pc;
  const double vsys_fixed = options.xc_vsys.vsys_kms;
  if (res.inner_extent_kpc) {
    res.inner_rule = options.bar_ellipticity == 1.0
                         ? "|offset| <= a_bar |sin phi_bar| cos i = " + fmt_g(*res.inner_extent_kpc) + " kpc"
                         : "|offset| <= cos i sqrt(a^2 sin^2 phi_bar + b^2 cos^2 phi_bar), b = a (1 - " +
                               fmt_g(options.bar_ellipticity) + ") = " + fmt_g(*res.inner_extent_kpc) +
                               " kpc";
    for (auto& r : res.slits) r.inner = std::fabs(r.offset_kpc) <= *res.inner_extent_kpc * (1.0 + 1.0e-12);
  } else {
    // Data-driven only: profiles about the fixed Xc, Vsys.
    res.inner_rule = "data-driven (no bar half-length or bar angle): up to the |<X>| peak, converged";
    for (std::size_t k = 0; k < slits.size(); ++k)
      compute_profile(slits[k], maps, options.convergence, xc_fixed, vsys_fixed, sin_i > 0.0 ? sin_i : 1.0,
                      res.slits[k]);
    flag_profile_inner(res.slits);
    for (auto& r : res.slits) r.inner = r.profile_inner;
  }
  for (auto& r : res.slits) {
    r.selected = options.slits == SlitSelection::inner ? r.inner : true;
  }

  // Xc and Vsys from the inner opposite pairs (paper Sect. 3.4: outer slits,
  // with <X> near zero, put poles all over the (Xc, Vsys) box).
  std::vector<PairTerms> pairs;
  double light_b = 0.0, light_s = 0.0;
  {
    std::map<int, std::pair<int, int>> by_pair;  // pair -> (index of +, index of -)
    for (std::size_t k = 0; k < res.slits.size(); ++k) {
      const auto& r = res.slits[k];
      if (!r.inner || !r.x_mean_kpc) continue;
      auto& e = by_pair.try_emplace(r.spec.pair, -1, -1).first->second;
      (r.spec.side > 0 ? e.first : e.second) = static_cast<int>(k);
    }
    for (const auto& [pair, idx] : by_pair) {
      if (idx.first < 0 || idx.second < 0) continue;
      const SlitSums& p = sums[static_cast<std::size_t>(idx.first)];
      const SlitSums& m = sums[static_cast<std::size_t>(idx.second)];
      pairs.push_back({p.v_sigma, p.x_sigma, p.sigma, m.v_sigma, m.x_sigma, m.sigma});
      light_b += p.x_sigma + m.x_sigma;
      light_s += p.sigma + m.sigma;
    }
  }
  res.xc_vsys = fit_xc_vsys(pairs, options.xc_vsys, light_s > 0.0 ? light_b / light_s : 0.0);
  const double xc = res.xc_vsys.xc_kpc;
  const double vsys = res.xc_vsys.vsys_kms;

  // Per-slit TW (paper Eq. 1a).
  for (std::size_t k = 0; k < slits.size(); ++k) {
    SlitResult& r = res.slits[k];
    const SlitSums& s = sums[k];
    if (r.status == TwStatus::undefined) continue;
    const double num = s.v_sigma - vsys * s.sigma;
    const double den = s.x_sigma - xc * s.sigma;
    const double scale = std::fabs(s.x_sigma) + std::fabs(xc * s.sigma) + s.sigma * slits[k].spaxel_kpc;
    const auto ratio = safe_ratio(num, den, scale);
    if (!ratio) {
      degrade(r.status, r.reason, TwStatus::undefined,
              "TW denominator zero to round-off (slit symmetric about the minor axis)");
      continue;
    }
    if (s.has_noise && maps.flux_err) {
      const double sd = std::sqrt(std::max(0.0, s.var_den(xc)));
      if (std::fabs(den) <= sd) {
        degrade(r.status, r.reason, TwStatus::undefined,
                "TW denominator indistinguishable from zero given the noise (|int (X - Xc) Sigma| = " +
                    fmt_g(std::fabs(den) / sd) + " sigma)");
        continue;
      }
    }
    r.omega_sin_i = *ratio;
    if (sin_i > 0.0) {
      r.omega_p = *ratio / sin_i;
    } else {
      degrade(r.status, r.reason, TwStatus::undefined,
              "inclination 0 deg: Omega_p sin i cannot be deprojected");
    }
    if (s.has_noise) {
      const double sn = std::sqrt(std::max(0.0, s.var_num(vsys)));
      const double sd = std::sqrt(std::max(0.0, s.var_den(xc)));
      if (r.omega_p) {
        const double e = std::hypot(sn / den, *ratio * sd / den);
        r.omega_err = e / sin_i;
      }
      const bool x_weak = sd > 0.0 && std::fabs(den) < 3.0 * sd;
      const bool v_weak = sn > 0.0 && std::fabs(num) < 3.0 * sn;
      if (x_weak || v_weak) {
        degrade(r.status, r.reason, TwStatus::flagged,
                std::string(x_weak && v_weak ? "<X> and <V>" : (x_weak ? "<X>" : "<V>")) +
                    " not significantly different from zero (< 3 sigma)");
      }
    }
  }

  if (extras) {
    for (std::size_t k = 0; k < slits.size(); ++k)
      compute_profile(slits[k], maps, options.convergence, xc, vsys, sin_i > 0.0 ? sin_i : 1.0, res.slits[k]);
    if (sin_i == 0.0)
      for (auto& r : res.slits) r.converge_dist_kpc.reset();
    flag_profile_inner(res.slits);
    for (auto& r : res.slits) {
      if (r.status == TwStatus::undefined || !r.omega_p) continue;
      if (!r.converge_dist_kpc || *r.converge_dist_kpc > 0.9 * r.half_length_kpc) {
        degrade(r.status, r.reason, TwStatus::flagged,
                "Omega_p profile not converged: within " + fmt_g(100.0 * options.convergence.tolerance) +
                    "% of its end value only beyond 0.9 L");
      }
    }
  }

  // A slit undefined only because i = 0 still carries Omega_p sin i.
  for (auto& r : res.slits) r.used = r.selected && r.omega_sin_i.has_value();

  // The variants (paper Sect. 2.1).
  std::vector<double> fx, fv, fsx, fsv, mkv, mkx;
  int flagged = 0, mk_flagged = 0;
  bool all_errors = true;
  for (const auto& r : res.slits) {
    if (!r.used || !r.x_mean_kpc || !r.v_mean_kms) continue;
    fx.push_back(*r.x_mean_kpc);
    fv.push_back(*r.v_mean_kms);
    if (r.x_mean_err_kpc && r.v_mean_err_kms) {
      fsx.push_back(*r.x_mean_err_kpc);
      fsv.push_back(*r.v_mean_err_kms);
    } else {
      all_errors = false;
    }
    if (r.status == TwStatus::flagged) ++flagged;
    if (r.mk_v_mean_kms) {
      mkx.push_back(*r.x_mean_kpc);
      mkv.push_back(*r.mk_v_mean_kms);
      if (r.status == TwStatus::flagged) ++mk_flagged;
    }
  }
  const LineFit ols = fit_line_ols(fx, fv);
  for (const TwMethod m : options.methods) {
    if (m == TwMethod::tw_average) {
      res.methods.push_back(average_method(res.slits));
    } else if (m == TwMethod::tw_fit) {
      res.methods.push_back(fit_method("tw_fit", fx, fv, ols, sin_i, flagged));
      if (all_errors && !fx.empty()) {
        res.methods.push_back(
            fit_method("tw_fit_odr", fx, fv, fit_line_york(fx, fv, fsx, fsv), sin_i, flagged));
      } else {
        MethodResult odr;
        odr.name = "tw_fit_odr";
        odr.n_slits = static_cast<int>(fx.size());
        odr.reason = fx.empty()
                         ? "no usable slit"
                         : "orthogonal-distance fit needs errors on <X> and <V>: no FLUX_ERR / VEL_ERR maps";
        res.methods.push_back(odr);
      }
    } else if (m == TwMethod::mk) {
      if (maps.losvd) {
        MethodResult mk = fit_method("mk", mkx, mkv, fit_line_ols(mkx, mkv), sin_i, mk_flagged);
        if (mkx.size() < fx.size())
          degrade(mk.status, mk.reason, TwStatus::flagged,
                  std::to_string(fx.size() - mkx.size()) + " slits with an empty collapsed spectrum");
        res.methods.push_back(mk);
      } else {
        MethodResult mk = fit_method("mk", fx, fv, ols, sin_i, flagged);
        degrade(mk.status, mk.reason, TwStatus::flagged,
                "no LOSVD cube: MK reported identical to TW fitting (<V> from the velocity map)");
        res.methods.push_back(mk);
      }
    }
  }
  res.two_pattern = two_pattern_fit(res.slits, sin_i);

  if (extras) add_uncertainties(maps, options, res);
  return res;
}

}  // namespace detail

TwResult measure_tw(const MapSet& maps, const TwOptions& options) {
  return detail::measure(maps, options, true);
}

TwResult measure_tw_core(const MapSet& maps, const TwOptions& options) {
  return detail::measure(maps, options, false);
}

}  // namespace twcore
