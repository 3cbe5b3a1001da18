// Uncertainties of the TW variants (docs/TW_METHOD.md, "Uncertainties"):
// jackknife over slit pairs, bootstrap over slits, Monte Carlo over the map
// noise (FLUX_ERR, VEL_ERR) and the user's PA, centre and inclination errors,
// and the statistics of resampled re-observations handed in by the caller
// (the particle bootstrap, which only pipelines can make). Every draw is
// seeded from options.uncertainty.seed and the draw number, so results do not
// depend on the number of threads.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "tw/tw_estimators.hpp"
#include "tw/tw_stages.hpp"
#include "twcore/block_rng.hpp"
#include "twcore/line_fit.hpp"

namespace twcore {

namespace detail {

namespace {

// Independent noises add in quadrature; an absent one adds nothing.
void add_in_quadrature(std::optional<double>& err, const std::optional<double>& more) {
  if (more) err = err ? std::hypot(*err, *more) : *more;
}

// sum (t_k - mean)^2 of at least two values.
double squared_deviations(const std::vector<double>& v) {
  double m = 0.0;
  for (const double x : v) m += x;
  m /= v.size();
  double ss = 0.0;
  for (const double x : v) ss += (x - m) * (x - m);
  return ss;
}

std::optional<double> std_dev(const std::vector<double>& v) {
  if (v.size() < 2) return std::nullopt;
  return std::sqrt(squared_deviations(v) / (v.size() - 1));
}

// Spread of resampled values: the sample standard deviation (bootstrap) or
// the delete-a-group jackknife's sqrt((K - 1)/K sum (t_k - mean)^2).
std::optional<double> spread(const std::vector<double>& v, ErrorMethod kind) {
  if (kind != ErrorMethod::particle_jackknife) return std_dev(v);
  if (v.size() < 2) return std::nullopt;
  return std::sqrt(squared_deviations(v) * (v.size() - 1.0) / v.size());
}

// Consistency thresholds (docs/TW_METHOD.md, "Consistency"). A drift is
// taken as real beyond 2.5 sigma of its noise and beyond 2% of Omega_p: on
// the built-in galaxy, whose profiles are exact at any length, 144 rows of
// 1e6-particle mocks had |drift| <= 0.9% (one at 3.7 sigma), while an oval
// beyond a short bar drifted by 4-15% (2.9-12 sigma); the paper's inner
// slits with spirals are ~5% low. chi2 per dof beyond 3: the slits' errors
// are correlated (PSF, Vsys), so chi2/dof stays below ~1.5 on the built-in
// galaxy. The paper's unfavourable range near the minor axis is 75-105 deg.
constexpr double kDriftSigma = 2.5;
constexpr double kDriftFloor = 0.02;
constexpr double kChi2PerDof = 3.0;
constexpr double kMinorAxisDeg = 15.0;

// Spread over draws of a variant's profile drift (omega_p - omega_p_bar_end).
std::optional<double> drift_spread(const MethodResult& m, std::span<const TwResult> draws, ErrorMethod kind) {
  if (!m.omega_p || !m.omega_p_bar_end) return std::nullopt;
  std::vector<double> drift;
  for (const TwResult& t : draws)
    if (const MethodResult* mr = t.method(m.variant); mr && mr->omega_p && mr->omega_p_bar_end)
      drift.push_back(*mr->omega_p - *mr->omega_p_bar_end);
  return drift.size() == draws.size() ? spread(drift, kind) : std::nullopt;
}

// The slit bootstrap: the used slits drawn with replacement, each variant's
// estimator on every draw (tw_estimators.hpp).
void bootstrap(const TwOptions& options, TwResult& res) {
  const int nb = options.uncertainty.n_bootstrap;
  std::vector<const SlitResult*> pts;
  for (const auto& r : res.slits)
    if (r.used && r.omega_p && r.x_mean_kpc && r.v_mean_kms) pts.push_back(&r);
  if (pts.size() < 2 || res.sin_i <= 0.0) return;
  std::map<TwVariant, std::vector<double>> reps;
  for (int b = 0; b < nb; ++b) {
    BlockRng rng(options.uncertainty.seed, 1, static_cast<std::uint64_t>(b));  // stream 1: slit bootstrap
    SlitSample sample;
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const SlitResult& p = *pts[rng.bounded(pts.size())];
      sample.omega.push_back(*p.omega_p);
      sample.add_moments(*p.x_mean_kpc, *p.v_mean_kms, p.x_mean_err_kpc, p.v_mean_err_kms, p.mk_v_mean_kms);
    }
    for (const auto& m : res.methods)
      if (const auto value = estimate(m.variant, sample, res.sin_i)) reps[m.variant].push_back(*value);
  }
  for (auto& m : res.methods) m.omega_err_bootstrap = std_dev(reps[m.variant]);
}

void monte_carlo(const MapSet& maps, const TwOptions& options, TwResult& res) {
  const auto& u = options.uncertainty;
  const bool noise = maps.flux_err.has_value() || maps.velocity_err.has_value();
  const bool geometry = u.sigma_pa_deg > 0.0 || u.sigma_centre_arcsec > 0.0 || u.sigma_incl_deg > 0.0;
  if (!noise && !geometry) return;  // nothing to vary: no omega_err_monte_carlo
  TwOptions mc = options;
  mc.uncertainty.n_bootstrap = 0;
  mc.uncertainty.n_monte_carlo = 0;
  // A perturbed PA or centre cannot keep whole spaxel rows: lay the realisations'
  // slits with the exact footprint (which equals aligned at the nominal geometry).
  const bool switch_footprint =
      options.footprint == SlitFootprint::aligned && (u.sigma_pa_deg > 0.0 || u.sigma_centre_arcsec > 0.0);
  if (switch_footprint) mc.footprint = SlitFootprint::exact;
  const int n = u.n_monte_carlo;
  std::vector<TwResult> draws(static_cast<std::size_t>(n));
  std::vector<std::string> errors(static_cast<std::size_t>(n));
#pragma omp parallel for schedule(dynamic) if (n >= 16 && !omp_in_parallel())
  for (int r = 0; r < n; ++r) {
    try {
      BlockRng rng(u.seed, 2, static_cast<std::uint64_t>(r));  // stream 2: Monte Carlo
      MapSet m = maps;
      if (maps.flux_err)
        for (std::size_t k = 0; k < m.flux.size(); ++k)
          m.flux.data()[k] += rng.normal() * maps.flux_err->data()[k];
      if (maps.velocity_err)
        for (std::size_t k = 0; k < m.velocity.size(); ++k)
          m.velocity.data()[k] += rng.normal() * maps.velocity_err->data()[k];
      auto& g = m.geometry;
      g.pa_disk_deg += u.sigma_pa_deg * rng.normal();
      const double sc = u.sigma_centre_arcsec / g.spaxel_arcsec;
      g.centre_x_pix += sc * rng.normal();
      g.centre_y_pix += sc * rng.normal();
      if (g.incl_deg) g.incl_deg = std::clamp(*g.incl_deg + u.sigma_incl_deg * rng.normal(), 0.0, 90.0);
      draws[static_cast<std::size_t>(r)] = measure(m, mc, false, {});
    } catch (const std::exception& e) {
      errors[static_cast<std::size_t>(r)] = e.what();
    }
  }
  int failed = 0;
  std::string first_error;
  std::vector<TwResult> ok;
  for (int r = 0; r < n; ++r) {
    if (errors[static_cast<std::size_t>(r)].empty()) {
      ok.push_back(std::move(draws[static_cast<std::size_t>(r)]));
    } else if (failed++ == 0) {
      first_error = errors[static_cast<std::size_t>(r)];
    }
  }
  if (res.radial_tw) {  // the radial TW's bins (radial_tw.cpp)
    std::vector<const RadialTwResult*> radial;
    for (const TwResult& t : ok)
      if (t.radial_tw) radial.push_back(&*t.radial_tw);
    radial_tw_monte_carlo(radial, *res.radial_tw);
  }
  for (std::size_t k = 0; k < res.methods.size() && switch_footprint; ++k)
    note(res.methods[k], Reason::monte_carlo_footprint, "Monte Carlo realisations use the exact footprint (PA/centre perturbed)");
  for (auto& m : res.methods) {
    std::vector<double> v;
    for (const TwResult& t : ok)
      if (const MethodResult* mr = t.method(m.variant); mr && mr->omega_p) v.push_back(*mr->omega_p);
    m.omega_err_monte_carlo = std_dev(v);
    m.drift_err = drift_spread(m, ok, ErrorMethod::monte_carlo);
    if (failed > 0)
      degrade(m.status, m.reason, TwStatus::flagged, Reason::monte_carlo_failures,
              "Monte Carlo: " + std::to_string(failed) + " of " + std::to_string(n) +
                  " realisations failed (first: " + first_error + ")");
  }
}

}  // namespace

void jackknife(const MapSet& maps, const TwOptions& options, const Workspace& ws, TwResult& res) {
  if (!(res.sin_i > 0.0)) return;
  std::set<int> groups;
  for (const auto& r : res.slits)
    if (r.used) groups.insert(r.spec.pair);
  const std::size_t n = groups.size();
  if (n < 2) return;
  const bool refit = options.xc_vsys.mode != XcVsysMode::fixed;
  std::map<TwVariant, std::vector<double>> reps;
  std::map<TwVariant, bool> complete;
  for (const auto& m : res.methods) complete[m.variant] = m.omega_p.has_value();
  for (const int g : groups) {
    const XcVsysFit fit = refit ? centre_and_vsys(maps, options.xc_vsys, ws, g) : res.xc_vsys;
    const double xc = fit.xc_kpc, vsys = fit.vsys_kms;
    SlitSample sample;
    for (std::size_t k = 0; k < res.slits.size(); ++k) {
      const SlitResult& r = res.slits[k];
      if (!r.used || r.spec.pair == g || !r.x_mean_kpc || !r.v_mean_kms) continue;
      const SlitSums& s = ws.sums[k];
      const double den = s.x_sigma - xc * s.sigma;
      if (den != 0.0) sample.omega.push_back((s.v_sigma - vsys * s.sigma) / den / res.sin_i);
      sample.add_moments(*r.x_mean_kpc, *r.v_mean_kms, r.x_mean_err_kpc, r.v_mean_err_kms, r.mk_v_mean_kms);
    }
    for (const auto& m : res.methods) {
      // TW averaging's slits need the refitted Xc/Vsys (the fits' slopes do not).
      const bool centred = m.variant != TwVariant::tw_average || !refit || fit.status != TwStatus::undefined;
      const std::optional<double> value = centred ? estimate(m.variant, sample, res.sin_i) : std::nullopt;
      if (value && std::isfinite(*value))
        reps[m.variant].push_back(*value);
      else
        complete[m.variant] = false;
    }
  }
  for (auto& m : res.methods) {
    if (!complete[m.variant]) continue;
    const std::vector<double>& t = reps[m.variant];
    double mean = 0.0;
    for (const double y : t) mean += y;
    mean /= t.size();
    double ss = 0.0;
    for (const double y : t) ss += (y - mean) * (y - mean);
    m.omega_err_jackknife = std::sqrt(ss * (t.size() - 1.0) / t.size());
  }
}

void uncertainties(const MapSet& maps, const TwOptions& options, TwResult& res) {
  if (options.uncertainty.n_bootstrap > 0) bootstrap(options, res);
  if (options.uncertainty.n_monte_carlo > 0) monte_carlo(maps, options, res);
}

namespace {
bool is_fit(TwVariant v) { return v == TwVariant::tw_fit || v == TwVariant::tw_fit_odr; }
}  // namespace

void consistency(TwResult& res) {
  // chi2 of the used slits' Omega_p about their mean, each with its own
  // error (error maps or resampling). The slits are not independent (the
  // PSF couples neighbours, Vsys couples a pair), so this is a screen with a
  // generous threshold, not a test at a nominal level.
  double sw = 0.0, swx = 0.0;
  int n = 0;
  for (const auto& s : res.slits) {
    if (!s.used || !s.omega_p || !s.omega_err || !(*s.omega_err > 0.0)) continue;
    const double w = 1.0 / (*s.omega_err * *s.omega_err);
    sw += w;
    swx += w * *s.omega_p;
    ++n;
  }
  int used = 0;
  for (const auto& s : res.slits)
    if (s.used && s.omega_p) ++used;
  if (used >= 2) {
    double mean = 0.0, ss = 0.0;
    for (const auto& s : res.slits)
      if (s.used && s.omega_p) mean += *s.omega_p;
    mean /= used;
    for (const auto& s : res.slits)
      if (s.used && s.omega_p) ss += (*s.omega_p - mean) * (*s.omega_p - mean);
    res.slit_rms = std::sqrt(ss / used);
  }
  // The fits: chi2 of <V> about the fitted line, each slit with the noise
  // of its residual; like the slope, it does not depend on Xc and Vsys.
  if (const MethodResult* f = res.method(TwVariant::tw_fit); f && f->omega_sin_i && f->intercept_kms) {
    double chi2_fit = 0.0, sum_r2 = 0.0, sum_e2 = 0.0, sum_x = 0.0, sum_x2 = 0.0;
    int n_fit = 0;
    bool all = true;
    for (const auto& s : res.slits) {
      if (!s.used || !s.x_mean_kpc || !s.v_mean_kms) continue;
      // The resampled noise (+) the error maps' (<V> and b <X>).
      std::optional<double> err = s.fit_residual_err;
      if (s.x_mean_err_kpc && s.v_mean_err_kms)
        add_in_quadrature(err, std::hypot(*s.v_mean_err_kms, *f->omega_sin_i * *s.x_mean_err_kpc));
      if (!err || !(*err > 0.0)) {
        all = false;
        break;
      }
      const double r = *s.v_mean_kms - *f->intercept_kms - *f->omega_sin_i * *s.x_mean_kpc;
      chi2_fit += r * r / (*err * *err);
      sum_r2 += r * r;
      sum_e2 += *err * *err;
      sum_x += *s.x_mean_kpc;
      sum_x2 += *s.x_mean_kpc * *s.x_mean_kpc;
      ++n_fit;
    }
    // The residuals' scatter beyond their noise, as a slope error (the OLS
    // form, s / sqrt(Sxx)), with the pairs as the independent points: a
    // pair's two slits see point-symmetric halves of one pattern.
    const double sxx = sum_x2 - sum_x * sum_x / std::max(1, n_fit);
    const double excess2 = std::max(0.0, (sum_r2 - sum_e2) / std::max(1, n_fit));
    for (auto& m : res.methods)
      if (all && n_fit >= 3 && is_fit(m.variant)) {
        m.chi2_slits = chi2_fit;
        m.chi2_dof = n_fit - 2;
        if (sxx > 0.0 && res.sin_i > 0.0 && m.n_pairs > 0)
          m.scatter_shift = std::sqrt(excess2 / sxx * n_fit / m.n_pairs) / res.sin_i;
      }
  }
  if (n < 2 || n != used) return;
  const double mean = swx / sw;
  double chi2 = 0.0, sum_e2 = 0.0;
  for (const auto& s : res.slits)
    if (s.used && s.omega_p) {
      chi2 += (*s.omega_p - mean) * (*s.omega_p - mean) / (*s.omega_err * *s.omega_err);
      sum_e2 += *s.omega_err * *s.omega_err;
    }
  // The slits' rms beyond their own noise, carried by the mean of the
  // independent pairs: what scatter can shift the average by. A shift that
  // all slits share the scatter cannot see (the drift and thin-disk checks
  // look for that).
  const double excess = std::sqrt(std::max(0.0, *res.slit_rms * *res.slit_rms - sum_e2 / n));
  for (auto& m : res.methods) {
    if (is_fit(m.variant)) continue;  // the line's chi2 above, or none
    m.chi2_slits = chi2;
    m.chi2_dof = n - 1;
    if (m.n_pairs > 0) m.scatter_shift = excess / std::sqrt(static_cast<double>(m.n_pairs));
  }
}

// Where each estimator leaves its error bar in a method's result.
constexpr std::pair<ErrorMethod, std::optional<double> MethodResult::*> error_fields[] = {
    {ErrorMethod::scatter, &MethodResult::omega_err_scatter},
    {ErrorMethod::pair_jackknife, &MethodResult::omega_err_jackknife},
    {ErrorMethod::slit_bootstrap, &MethodResult::omega_err_bootstrap},
    {ErrorMethod::monte_carlo, &MethodResult::omega_err_monte_carlo},
    {ErrorMethod::particle_jackknife, &MethodResult::omega_err_particle_jackknife},
    {ErrorMethod::particle_bootstrap, &MethodResult::omega_err_particle_bootstrap},
};

void adopt_errors(const TwOptions& options, TwResult& res) {
  consistency(res);
  const ErrorMethod wanted = options.uncertainty.omega_err;
  const int min_pairs = options.uncertainty.min_pairs;
  // A measured systematic (the profile drift, the thin-disk shift) flags a
  // row only beyond this share of Omega_p; a smaller one widens the error
  // bar and is noted (docs/TW_METHOD.md, "Consistency").
  const double tolerance = std::max(kDriftFloor, options.uncertainty.flag_tolerance);
  for (auto& m : res.methods) {
    auto value = [&m](ErrorMethod e) -> std::optional<double> {
      for (const auto& [method, field] : error_fields)
        if (method == e) {
          const std::optional<double>& v = m.*field;
          return v && std::isfinite(*v) ? v : std::nullopt;
        }
      return std::nullopt;
    };
    m.omega_err.reset();
    m.omega_err_noise.reset();
    m.omega_err_method.clear();
    if (!m.omega_p) continue;
    ErrorMethod chosen = ErrorMethod::none;
    if (wanted != ErrorMethod::automatic) {
      if (value(wanted)) chosen = wanted;
    } else {
      // Resampled re-observations of the source see the noise every slit
      // shares (docs/TW_METHOD.md); the map noise is added in quadrature.
      for (const ErrorMethod e :
           {ErrorMethod::particle_bootstrap, ErrorMethod::particle_jackknife, ErrorMethod::monte_carlo})
        if (value(e)) {
          chosen = e;
          break;
        }
      // Without any resampling only the slits are left: their scatter (the
      // paper's rms for TW averaging, the formal slope error for the fits)
      // cannot see noise every slit shares, and says so below.
      if (chosen == ErrorMethod::none && value(ErrorMethod::scatter)) chosen = ErrorMethod::scatter;
    }
    if (chosen != ErrorMethod::none) {
      double e = *value(chosen);
      m.omega_err_method = to_string(chosen);
      const bool particles =
          chosen == ErrorMethod::particle_bootstrap || chosen == ErrorMethod::particle_jackknife;
      if (wanted == ErrorMethod::automatic && particles && res.error_maps &&
          value(ErrorMethod::monte_carlo)) {
        e = std::hypot(e, *value(ErrorMethod::monte_carlo));
        m.omega_err_method += res.map_noise_linear ? "+propagated" : "+monte_carlo";
      }
      m.omega_err = e;
      m.omega_err_noise = e;
    }
    // Failed consistency checks are flagged whatever the estimator; the
    // automatic error bar then takes in the inconsistency found (the
    // systematic a noise estimate cannot see).
    const bool automatic = wanted == ErrorMethod::automatic;
    auto widen = [&](double by, const char* what) {
      if (!automatic || !m.omega_err) return;
      m.omega_err = std::hypot(*m.omega_err, by);
      m.omega_err_method += std::string("+") + what;
    };
    // A measured systematic shift of Omega_p (the drift, the slits' scatter,
    // the thin-disk shift): flagged beyond the tolerance, a note within it;
    // the error bar takes it in either way.
    auto systematic = [&](double shift, Reason code, const std::string& flag_text, const std::string& note_text,
                          const char* what) {
      if (shift > tolerance * std::fabs(*m.omega_p))
        degrade(m.status, m.reason, TwStatus::flagged, code, flag_text);
      else
        note(m, code, note_text);
      widen(shift, what);
    };
    const bool drift_tested = m.omega_p && m.omega_p_bar_end && m.drift_err && *m.drift_err > 0.0;
    if (drift_tested) {
      const double drift = *m.omega_p - *m.omega_p_bar_end;
      if (std::fabs(drift) > kDriftSigma * *m.drift_err &&
          std::fabs(drift) > kDriftFloor * std::fabs(*m.omega_p)) {
        const std::string what = "Omega_p profiles drift beyond the bar: " + fmt_g(drift) + " km/s/kpc (" +
                                 fmt_g(100.0 * drift / std::fabs(*m.omega_p)) + "%, " +
                                 fmt_g(std::fabs(drift) / *m.drift_err) +
                                 " sigma) between the full slits and slits cut at 1.2 a_bar";
        systematic(std::fabs(drift), Reason::profile_drift,
                   what + ", as structure beyond the bar with another pattern speed does (paper Sect. 4.1-4.2)",
                   what + ", within tw.uncertainty.flag_tolerance", "profile_drift");
      }
    }
    if (m.chi2_slits && m.chi2_dof >= 2 && *m.chi2_slits > kChi2PerDof * m.chi2_dof) {
      // As for the thin-disk check: the scatter's size decides, not its
      // significance. A shift within the noise error bar is a note alone (on
      // the built-in galaxy, which obeys continuity exactly, the fits passed
      // chi2/dof = 3 in 7 of 72 favourable views: the slits' residuals are
      // correlated through the PSF); beyond it, it widens the error bar;
      // beyond the tolerance, it flags (docs/VALIDATION.md, "Flags").
      const bool fit = is_fit(m.variant);
      const Reason code = fit ? Reason::fit_scatter : Reason::slit_chi2;
      std::string what = (fit ? "the slits scatter about the fitted line beyond their errors (chi2 = "
                              : "the slits disagree beyond their errors (chi2 = ") +
                         fmt_g(*m.chi2_slits) + " for " + std::to_string(m.chi2_dof) + " dof";
      if (m.scatter_shift) what += ", a shift of up to " + fmt_g(*m.scatter_shift) + " km/s/kpc";
      what += ")";
      if (!m.scatter_shift)  // nothing to size the scatter by (no opposite pair)
        degrade(m.status, m.reason, TwStatus::flagged, code, what + ": not one rigid pattern");
      else if (m.omega_err_noise && *m.scatter_shift <= *m.omega_err_noise)
        note(m, code, what + ", within omega_err");
      else
        systematic(*m.scatter_shift, code, what + ": not one rigid pattern",
                   what + ", within tw.uncertainty.flag_tolerance", fit ? "fit_scatter" : "slit_scatter");
    }
    // The thin-disk check: TW on the same view of a razor-thin copy of the
    // source is free of the line-of-sight mixing of z and v_z; a difference
    // beyond the noise error bar (and the drift's 2% floor) is that bias.
    if (m.omega_p && m.omega_p_thin_disk && m.omega_err_noise) {
      const double bias = *m.omega_p - *m.omega_p_thin_disk;
      const std::string shift = "thin-disk check: thickness and vertical motions shift Omega_p by " +
                                fmt_g(bias) + " km/s/kpc (" + fmt_g(100.0 * bias / std::fabs(*m.omega_p)) + "%)";
      if (std::fabs(bias) > kDriftFloor * std::fabs(*m.omega_p)) {
        if (std::fabs(bias) <= *m.omega_err_noise) {
          note(m, Reason::thin_disk, shift + ", within omega_err");
        } else {
          systematic(std::fabs(bias), Reason::thin_disk,
                     shift +
                         " against a razor-thin copy of the particles seen the same way, beyond omega_err (TW "
                         "assumes a thin disk, whose line of sight sees in-plane motion only)",
                     shift + ", beyond the noise but within tw.uncertainty.flag_tolerance", "thin_disk");
        }
      }
    }
    if (res.phi_bar_deg && std::fabs(*res.phi_bar_deg - 90.0) < kMinorAxisDeg)
      degrade(m.status, m.reason, TwStatus::flagged, Reason::minor_axis_bar,
              "bar within " + fmt_g(kMinorAxisDeg) +
                  " deg of the minor axis (phi_bar = " + fmt_g(*res.phi_bar_deg) +
                  " deg): the bar's TW integrals vanish and other structure dominates; omega_err does not "
                  "bound that bias (paper Sect. 4.6)");
    const bool slit_based = chosen == ErrorMethod::scatter || chosen == ErrorMethod::pair_jackknife ||
                            chosen == ErrorMethod::slit_bootstrap;
    auto say = [&m](Reason code, std::string why) {
      degrade(m.status, m.reason, TwStatus::flagged, code, std::move(why));
    };
    const bool york = m.variant == TwVariant::tw_fit_odr && chosen == ErrorMethod::scatter;
    if (wanted == ErrorMethod::automatic && slit_based && !york)
      say(Reason::slit_error_bar, "omega_err from the slits alone (" + m.omega_err_method +
          "): it cannot see noise all slits share (docs/VALIDATION.md, coverage); give error maps or "
          "resample the simulation's particles");
    if (m.n_pairs < min_pairs && (slit_based || chosen == ErrorMethod::none))
      say(Reason::too_few_pairs, "only " + std::to_string(m.n_pairs) + " independent slit pair" + (m.n_pairs == 1 ? "" : "s") +
          " (tw.uncertainty.min_pairs = " + std::to_string(min_pairs) +
          "): the slit scatter is no error bar");
    // One pair leaves no test of the pattern's rigidity between pairs (no
    // chi2, no pair jackknife). Its slits cut at the bar's end still test it
    // along the slit (the profile drift above): with that test made, a note;
    // with none, whatever the error bar's source, a number without a
    // consistency check is flagged. On the test galaxies the rows that only
    // this flag would mark were bad less often than ok rows
    // (docs/VALIDATION.md, "Flags on an N-body bar").
    const bool too_few_said = m.n_pairs < min_pairs && (slit_based || chosen == ErrorMethod::none);
    if (m.n_pairs < 2 && !too_few_said) {
      const std::string pairs = "fewer than two independent slit pairs (" + std::to_string(m.n_pairs) + ")";
      if (drift_tested)
        note(m, Reason::one_pair, pairs + ": no consistency test between pairs; the profile drift is the only one");
      else
        say(Reason::one_pair, pairs + ": no consistency test between pairs, and no profile drift to test");
    }
    if (chosen == ErrorMethod::none)
      say(Reason::no_error_bar,
          wanted == ErrorMethod::automatic
              ? std::string("no omega_err: no resampling of the source (particles) or of the map noise "
                            "(error maps), and fewer than two slits for a scatter")
              : std::string("no omega_err: tw.uncertainty.omega_err = ") + to_string(wanted) +
                    " was not computed (see docs/TW_METHOD.md, Uncertainties)");
  }
}

void apply_thin_disk(const std::vector<TwResult>& thin, TwResult& result) {
  if (thin.size() != 1) return;
  for (auto& m : result.methods)
    if (const MethodResult* t = thin.front().method(m.variant); t && t->omega_p && std::isfinite(*t->omega_p))
      m.omega_p_thin_disk = t->omega_p;
}

void apply_resamples(const std::vector<TwResult>& draws, ErrorMethod kind, bool per_slit, TwResult& result) {
  const std::span<const TwResult> all(draws);
  const std::size_t n = draws.size();
  for (auto& m : result.methods) {
    std::vector<double> v;
    for (const TwResult& t : draws)
      if (const MethodResult* mr = t.method(m.variant); mr && mr->omega_p) v.push_back(*mr->omega_p);
    // A replica where the variant is undefined leaves the spread undefined.
    const std::optional<double> sd = v.size() == n ? spread(v, kind) : std::nullopt;
    // The drift's noise: the map noise's (Monte Carlo) and the particles'.
    if (per_slit) add_in_quadrature(m.drift_err, drift_spread(m, all, kind));
    if (kind == ErrorMethod::particle_jackknife)
      m.omega_err_particle_jackknife = sd;
    else if (kind == ErrorMethod::particle_bootstrap)
      m.omega_err_particle_bootstrap = sd;
    else
      m.omega_err_monte_carlo = sd;
  }
  // Per slit, matched by (pair, side): the spread of Omega_p and of the TW
  // denominator B - Xc S (each replica at its own Xc), added in quadrature
  // to the map noise's (propagated from the error maps) by the first
  // particle resampling only: a second one measures the same noise again.
  if (!per_slit) return;
  int newly_flagged = 0;
  for (auto& s : result.slits) {
    std::vector<double> om, den;
    for (const TwResult& t : draws) {
      for (const auto& d : t.slits) {
        if (d.spec.pair != s.spec.pair || d.spec.side != s.spec.side) continue;
        if (d.omega_p) om.push_back(*d.omega_p);
        if (d.n_spaxels > 0 && d.sum_sigma > 0.0)
          den.push_back(d.sum_x_sigma - t.xc_vsys.xc_kpc * d.sum_sigma);
      }
    }
    if (om.size() == n) {
      if (const auto particle = spread(om, kind)) {
        s.omega_err_adds_map_noise = s.omega_err.has_value();
        add_in_quadrature(s.omega_err, particle);
        s.omega_err_method = kind;
      }
    }
    if (den.size() == n) add_in_quadrature(s.den_err, spread(den, kind));
    // The residual about each replica's own TW fit line.
    std::vector<double> resid;
    for (const TwResult& t : draws) {
      const MethodResult* f = t.method(TwVariant::tw_fit);
      if (!f || !f->omega_sin_i || !f->intercept_kms) break;
      for (const auto& d : t.slits)
        if (d.spec.pair == s.spec.pair && d.spec.side == s.spec.side && d.x_mean_kpc && d.v_mean_kms)
          resid.push_back(*d.v_mean_kms - *f->intercept_kms - *f->omega_sin_i * *d.x_mean_kpc);
    }
    if (resid.size() == n) s.fit_residual_err = spread(resid, kind);
    if (s.used && s.den_err && *s.den_err > 0.0 && s.status != TwStatus::undefined) {
      const double den_s = s.sum_x_sigma - result.xc_vsys.xc_kpc * s.sum_sigma;
      if (std::fabs(den_s) <= *s.den_err) {
        degrade(s.status, s.reason, TwStatus::flagged, Reason::denominator_in_noise,
                "TW denominator within its noise (|int (X - Xc) Sigma| = " +
                    fmt_g(std::fabs(den_s) / *s.den_err) + " sigma, " + to_string(kind) + ")");
        ++newly_flagged;
      }
    }
  }
  // A denominator within its noise concerns the slit's ratio, not a slope.
  if (newly_flagged > 0)
    for (auto& m : result.methods)
      if (m.status != TwStatus::undefined && !is_fit(m.variant))
        degrade(m.status, m.reason, TwStatus::flagged, Reason::denominator_in_noise,
                std::to_string(newly_flagged) + " used slit" + (newly_flagged == 1 ? "" : "s") +
                    " with a TW denominator within its noise");
}

}  // namespace detail

}  // namespace twcore
