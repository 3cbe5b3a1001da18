// The TW measurement as named stages (tw_stages.hpp): slit moments, MK
// collapse, bar angle, inner slits, centre and Vsys, per-slit TW; the
// convergence, variants and uncertainties live beside this file.
#include "twcore/tw_method.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "tw/tw_linear.hpp"
#include "tw/tw_stages.hpp"
#include "twcore/bar_region.hpp"
#include "twcore/error.hpp"
#include "twcore/units.hpp"

namespace twcore {

const MethodResult* TwResult::method(const std::string& name) const {
  for (const auto& m : methods)
    if (m.name == name) return &m;
  return nullptr;
}

const MethodResult* TwResult::method(TwVariant variant) const {
  for (const auto& m : methods)
    if (m.variant == variant) return &m;
  return nullptr;
}

MethodResult* TwResult::method(TwVariant variant) {
  for (auto& m : methods)
    if (m.variant == variant) return &m;
  return nullptr;
}

namespace detail {

std::string fmt_g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.4g", v);
  return buf;
}

namespace {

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

// Omega sin i = num / den where den is distinguishable from zero.
std::optional<double> safe_ratio(double num, double den, double scale) {
  if (!(std::fabs(den) > 1.0e-12 * scale) || den == 0.0) return std::nullopt;
  return num / den;
}

}  // namespace

void slit_moments(const MapSet& maps, const TwOptions& options, Workspace& ws, TwResult& res) {
  const auto& g = maps.geometry;
  const double kpc_per_arcsec = g.spaxel_kpc() / g.spaxel_arcsec;
  ws.slits = lay_slits(maps, options);
  ws.sums.clear();
  ws.sums.reserve(ws.slits.size());
  ws.bar_end_sums.clear();
  res.slits.assign(ws.slits.size(), SlitResult{});
  for (std::size_t k = 0; k < ws.slits.size(); ++k) {
    const Slit& sl = ws.slits[k];
    SlitResult& r = res.slits[k];
    const SlitSums s = slit_sums(sl, maps);
    ws.sums.push_back(s);
    if (options.bar_half_length_kpc > 0.0) {
      const double l_bar = 1.2 * options.bar_half_length_kpc;
      ws.bar_end_sums.push_back(l_bar < sl.half_length_kpc ? slit_sums(sl, maps, l_bar) : s);
    }
    r.spec = sl.spec;
    r.offset_kpc = sl.spec.offset_arcsec * kpc_per_arcsec;
    r.half_length_kpc = sl.half_length_kpc;
    r.length_limit = sl.length_limit;
    r.n_spaxels = s.n_cells;
    r.sum_sigma = s.sigma;
    r.sum_x_sigma = s.x_sigma;
    r.sum_v_sigma = s.v_sigma;
    if (s.n_cells == 0) {
      degrade(r.status, r.reason, TwStatus::undefined, Reason::empty_slit,
              std::string("empty slit: no valid spaxel within the usable half-length (") +
                  to_string(sl.length_limit) + ")");
      continue;
    }
    if (!(s.sigma > 0.0)) {
      degrade(r.status, r.reason, TwStatus::undefined, Reason::no_flux, "no positive flux in the slit");
      continue;
    }
    r.x_mean_kpc = s.x_sigma / s.sigma;
    r.v_mean_kms = s.v_sigma / s.sigma;
    if (maps.flux_err) r.x_mean_err_kpc = std::sqrt(std::max(0.0, s.var_den(*r.x_mean_kpc))) / s.sigma;
    if (s.has_noise) r.v_mean_err_kms = std::sqrt(std::max(0.0, s.var_num(*r.v_mean_kms))) / s.sigma;
    // A masked region cutting the slit shortens both ends (slits.hpp): the
    // integrals may stop before the disk is axisymmetric (paper Sect. 4.1).
    if (sl.length_limit == LengthLimit::masked_spaxel) {
      r.fit_flagged = true;
      degrade(r.status, r.reason, TwStatus::flagged, Reason::truncated_slit,
              "truncated slit: a masked spaxel cuts it at L = " + fmt_g(sl.half_length_kpc) + " kpc (of " +
                  fmt_g(options.half_length_kpc) + " kpc requested)");
    }
  }
}

void mk_collapse(const MapSet& maps, const Workspace& ws, TwResult& res) {
  // Merrifield & Kuijken (1995): <V> as the first moment of the slit spectrum
  // collapsed along the slit.
  const LosvdCube& cube = *maps.losvd;
  const std::size_t npix = static_cast<std::size_t>(cube.nx) * cube.ny;
  std::vector<double> spec(static_cast<std::size_t>(cube.nchan));
  for (std::size_t k = 0; k < ws.slits.size(); ++k) {
    if (res.slits[k].status == TwStatus::undefined) continue;
    std::fill(spec.begin(), spec.end(), 0.0);
    for (const SlitCell& cell : ws.slits[k].cells)
      for (int c = 0; c < cube.nchan; ++c) spec[c] += cell.weight * cube.data[c * npix + cell.index];
    double m0 = 0.0, m1 = 0.0;
    for (int c = 0; c < cube.nchan; ++c) {
      m0 += spec[c];
      m1 += spec[c] * cube.channel_centre_kms(c);
    }
    if (m0 > 0.0) res.slits[k].mk_v_mean_kms = m1 / m0;
  }
}

void bar_angle(const MapSet& maps, const TwOptions& options, TwResult& res) {
  res.phi_bar_source = "none";
  if (!(options.bar_half_length_kpc > 0.0)) return;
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
}

void inner_slits(const MapSet& maps, const TwOptions& options, const Workspace& ws, TwResult& res) {
  if (res.inner_extent_kpc) {
    // The whole band within the bar's projected extent (paper Sect. 4.2:
    // slits "located within the bar region"): a slit straddling the bar's
    // edge has |<X>| near zero, a pole that a 1-2 deg PA error crosses.
    const double kpc_per_arcsec = maps.geometry.spaxel_kpc() / maps.geometry.spaxel_arcsec;
    res.inner_rule = "|offset| + w/2 <= cos i sqrt(a^2 sin^2 phi_bar + b^2 cos^2 phi_bar) = " +
                     fmt_g(*res.inner_extent_kpc) + " kpc (a = " + fmt_g(options.bar_half_length_kpc) +
                     " kpc, ellipticity " + fmt_g(options.bar_ellipticity) + ")";
    for (auto& r : res.slits)
      r.inner = std::fabs(r.offset_kpc) + 0.5 * r.spec.width_arcsec * kpc_per_arcsec <=
                *res.inner_extent_kpc * (1.0 + 1.0e-12);
  } else {
    // Data-driven only: profiles about the fixed Xc, Vsys.
    res.inner_rule = "data-driven (no bar half-length or bar angle): up to the |<X>| peak, converged";
    convergence(maps, options.convergence, ws, options.xc_vsys.xc_pc * units::kpc_per_pc,
                options.xc_vsys.vsys_kms, false, res);
    flag_profile_inner(res.slits);
    for (auto& r : res.slits) r.inner = r.profile_inner;
  }
  for (auto& r : res.slits) r.selected = options.slits == SlitSelection::inner ? r.inner : true;
}

namespace {

// Inner opposite pairs with both slits' sums defined (paper Sect. 3.4: outer
// slits, with <X> near zero, put poles all over the (Xc, Vsys) plane).
std::vector<PairIndex> inner_pairs(const TwResult& res) {
  std::map<int, PairIndex> by_pair;
  for (std::size_t k = 0; k < res.slits.size(); ++k) {
    const auto& r = res.slits[k];
    if (!r.inner || !r.x_mean_kpc) continue;
    auto& e = by_pair.try_emplace(r.spec.pair, PairIndex{r.spec.pair}).first->second;
    (r.spec.side > 0 ? e.plus : e.minus) = static_cast<int>(k);
  }
  std::vector<PairIndex> out;
  for (const auto& [pair, idx] : by_pair)
    if (idx.plus >= 0 && idx.minus >= 0) out.push_back(idx);
  return out;
}

}  // namespace

namespace {

PairTerms pair_terms(const std::vector<SlitSums>& sums, const PairIndex& p) {
  const SlitSums& a = sums[static_cast<std::size_t>(p.plus)];
  const SlitSums& b = sums[static_cast<std::size_t>(p.minus)];
  return {a.v_sigma, a.x_sigma, a.sigma, b.v_sigma, b.x_sigma, b.sigma};
}

}  // namespace

XcVsysFit bar_end_xc_vsys(const XcVsysOptions& options, const Workspace& ws, const XcVsysFit& full) {
  std::vector<PairTerms> terms;
  for (const PairIndex& p : ws.centre_pairs) terms.push_back(pair_terms(ws.bar_end_sums, p));
  // The light centre is the disk's, whatever the slits' length; Vsys (and,
  // in paper_box, Xc) is refitted on the cut sums.
  return fit_xc_vsys(terms, options, full.xc_kpc);
}

XcVsysFit centre_and_vsys(const MapSet& maps, const XcVsysOptions& options, const Workspace& ws,
                          int exclude_pair) {
  std::vector<PairTerms> terms;
  std::vector<const Slit*> light;
  for (const PairIndex& p : ws.centre_pairs) {
    if (p.pair == exclude_pair) continue;
    terms.push_back(pair_terms(ws.sums, p));
    light.push_back(&ws.slits[static_cast<std::size_t>(p.plus)]);
    light.push_back(&ws.slits[static_cast<std::size_t>(p.minus)]);
  }
  std::optional<double> xc_light;
  int iterations = 0;
  if (options.mode == XcVsysMode::light && !light.empty())
    xc_light = light_centre_kpc(light, maps, &iterations);
  XcVsysFit fit = fit_xc_vsys(terms, options, xc_light);
  if (options.mode == XcVsysMode::light) fit.n_evaluations = iterations;
  return fit;
}

void per_slit_tw(const MapSet& maps, const Workspace& ws, TwResult& res) {
  const double xc = res.xc_vsys.xc_kpc, vsys = res.xc_vsys.vsys_kms, sin_i = res.sin_i;
  for (std::size_t k = 0; k < ws.slits.size(); ++k) {
    SlitResult& r = res.slits[k];
    const SlitSums& s = ws.sums[k];
    if (r.status == TwStatus::undefined) continue;
    const double num = s.v_sigma - vsys * s.sigma;
    const double den = s.x_sigma - xc * s.sigma;
    const double scale = std::fabs(s.x_sigma) + std::fabs(xc * s.sigma) + s.sigma * ws.slits[k].spaxel_kpc;
    const auto ratio = safe_ratio(num, den, scale);
    if (!ratio) {
      degrade(r.status, r.reason, TwStatus::undefined, Reason::zero_denominator,
              "TW denominator zero to round-off (slit symmetric about the minor axis)");
      continue;
    }
    if (s.has_noise && maps.flux_err) {
      const double sd = std::sqrt(std::max(0.0, s.var_den(xc)));
      r.den_err = sd;
      if (std::fabs(den) <= sd) {
        degrade(r.status, r.reason, TwStatus::undefined, Reason::denominator_in_noise,
                "TW denominator indistinguishable from zero given the noise (|int (X - Xc) Sigma| = " +
                    fmt_g(std::fabs(den) / sd) + " sigma)");
        continue;
      }
    }
    r.omega_sin_i = *ratio;
    if (sin_i > 0.0) {
      r.omega_p = *ratio / sin_i;
    } else {
      degrade(r.status, r.reason, TwStatus::undefined, Reason::zero_inclination,
              "inclination 0 deg: Omega_p sin i cannot be deprojected");
    }
    if (!ws.bar_end_sums.empty() && sin_i > 0.0) {
      const SlitSums& b = ws.bar_end_sums[k];
      const double xc_b = ws.bar_end_fit.xc_kpc, vsys_b = ws.bar_end_fit.vsys_kms;
      const double den_b = b.x_sigma - xc_b * b.sigma;
      if (const auto rb = safe_ratio(b.v_sigma - vsys_b * b.sigma, den_b, scale))
        r.omega_p_bar_end = *rb / sin_i;
    }
    if (*ratio < 0.0)
      degrade(
          r.status, r.reason, TwStatus::flagged, Reason::negative_omega,
          "negative Omega_p: the slit's TW integrals have opposite signs (counter-rotating pattern, wrong "
          "PA or centre, or noise)");
    if (s.has_noise) {
      const double sn = std::sqrt(std::max(0.0, s.var_num(vsys)));
      const double sd = std::sqrt(std::max(0.0, s.var_den(xc)));
      if (r.omega_p) {
        r.omega_err = std::hypot(sn / den, *ratio * sd / den) / sin_i;
        r.omega_err_method = ErrorMethod::propagated;
      }
      const bool x_weak = sd > 0.0 && std::fabs(den) < 3.0 * sd;
      const bool v_weak = sn > 0.0 && std::fabs(num) < 3.0 * sn;
      if (x_weak || v_weak) {
        degrade(r.status, r.reason, TwStatus::flagged, Reason::weak_moments,
                std::string(x_weak && v_weak ? "<X> and <V>" : (x_weak ? "<X>" : "<V>")) +
                    " not significantly different from zero (< 3 sigma)");
      }
    }
  }
}

TwResult measure(const MapSet& maps, const TwOptions& options, bool extras,
                 std::span<const Resampling> resamplings) {
  check_inputs(maps, options);
  TwResult res;
  const auto& g = maps.geometry;
  res.footprint = options.footprint;
  res.incl_deg = *g.incl_deg;
  res.pa_disk_deg = g.pa_disk_deg;
  // sin i exactly 0 for i = 0 (std::sin(0.0) == 0.0).
  res.sin_i = std::sin(units::deg_to_rad(res.incl_deg));

  Workspace ws;
  slit_moments(maps, options, ws, res);
  if (maps.losvd && has_method(options, TwMethod::mk)) mk_collapse(maps, ws, res);
  bar_angle(maps, options, res);
  inner_slits(maps, options, ws, res);
  ws.centre_pairs = inner_pairs(res);
  res.xc_vsys = centre_and_vsys(maps, options.xc_vsys, ws);
  if (!ws.bar_end_sums.empty()) ws.bar_end_fit = bar_end_xc_vsys(options.xc_vsys, ws, res.xc_vsys);
  per_slit_tw(maps, ws, res);
  if (extras) {
    convergence(maps, options.convergence, ws, res.xc_vsys.xc_kpc, res.xc_vsys.vsys_kms, true, res);
    flag_profile_inner(res.slits);
  }
  if (has_method(options, TwMethod::twr)) {
    // Every slit with light enters, inner and outer, both sides (radial_tw.hpp).
    std::vector<char> usable(res.slits.size());
    for (std::size_t k = 0; k < res.slits.size(); ++k) usable[k] = res.slits[k].x_mean_kpc.has_value();
    res.radial_tw = radial_tw(maps, ws.slits, ws.sums, usable, res.xc_vsys.xc_kpc, res.xc_vsys.vsys_kms,
                              res.incl_deg, options.twr);
  }
  // A slit undefined only because i = 0 still carries Omega_p sin i.
  for (auto& r : res.slits) r.used = r.selected && r.omega_sin_i.has_value();
  variants(options, maps.losvd.has_value(), ws, res);
  variant_flags(options, res);
  jackknife(maps, options, ws, res);
  if (extras) {
    // The Monte Carlo realisations solve the radial TW with this measurement's
    // bins and regularisation strength (its bins' omega_err_monte_carlo).
    TwOptions mc = options;
    if (res.radial_tw) {
      mc.twr.bins_kpc = res.radial_tw->edges_kpc;
      mc.twr.lambda = res.radial_tw->lambda;
    }
    // Linear resampling: the map noise to first order through the slits'
    // sums (tw_linear.hpp), the draws only for PA, centre or inclination errors.
    const auto& u = options.uncertainty;
    const bool linear = std::any_of(resamplings.begin(), resamplings.end(),
                                    [](const Resampling& r) { return static_cast<bool>(r.sums); }) &&
                        !(u.sigma_pa_deg > 0.0 || u.sigma_centre_arcsec > 0.0 || u.sigma_incl_deg > 0.0);
    if (linear) mc.uncertainty.n_monte_carlo = 0;
    uncertainties(maps, mc, res);
    if (linear && u.n_monte_carlo > 0) linear_map_noise(options, ws, res);
    TwOptions core = options;
    core.uncertainty.n_bootstrap = 0;
    core.uncertainty.n_monte_carlo = 0;
    if (res.radial_tw) {
      // Replicas keep this measurement's bins and regularisation strength.
      core.twr.bins_kpc = res.radial_tw->edges_kpc;
      core.twr.lambda = res.radial_tw->lambda;
    }
    bool first = true;
    const double bar_end_kpc = options.bar_half_length_kpc > 0.0 ? 1.2 * options.bar_half_length_kpc : 0.0;
    for (const Resampling& r : resamplings) {
      if (!r.replicas && !r.sums) continue;
      const std::vector<TwResult> draws =
          r.sums ? linear_replicas(core, ws, res, r.sums(ws.slits, bar_end_kpc)) : r.replicas(core);
      if (r.thin_disk) {
        apply_thin_disk(draws, res);
        continue;
      }
      apply_resamples(draws, r.kind, first, res);
      first = false;
      if (res.radial_tw) {
        std::vector<const RadialTwResult*> radial;
        for (const TwResult& t : draws)
          if (t.radial_tw) radial.push_back(&*t.radial_tw);
        if (radial.size() == draws.size())
          radial_tw_resamples(radial, r.kind == ErrorMethod::particle_jackknife, *res.radial_tw);
      }
    }
  }
  if (res.radial_tw) radial_tw_adopt_errors(*res.radial_tw);
  res.error_maps = maps.flux_err.has_value() || maps.velocity_err.has_value();
  adopt_errors(options, res);
  // Two patterns found by the radial TW flag the single-speed rows.
  if (res.radial_tw)
    if (std::string why = radial_two_pattern_reason(*res.radial_tw); !why.empty())
      for (auto& m : res.methods)
        if (m.status != TwStatus::undefined) degrade(m.status, m.reason, TwStatus::flagged, Reason::two_patterns, why);
  return res;
}

}  // namespace detail

std::vector<TwMethod> default_methods(const MapSet& maps) {
  std::vector<TwMethod> methods = {TwMethod::tw_average, TwMethod::tw_fit};
  if (maps.losvd) methods.push_back(TwMethod::mk);
  return methods;
}

TwResult measure_tw(const MapSet& maps, const TwOptions& options, std::span<const Resampling> resamplings) {
  return detail::measure(maps, options, true, resamplings);
}

TwResult measure_tw_core(const MapSet& maps, const TwOptions& options) {
  return detail::measure(maps, options, false, {});
}

}  // namespace twcore
