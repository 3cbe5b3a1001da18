// Linear resampling (docs/TW_METHOD.md, "Uncertainties: linear resampling"):
// everything between a source and a slit's sums S, B, A is linear, so a
// replica of the source (a particle group left out) or a perturbation of
// the map noise changes a measurement only through its slits' sums. Here the
// nonlinear steps of the nominal measurement (slit layout and mask, inner
// and used slits, Xc) are held, Vsys is refitted at the nominal Xc in
// closed form (tw.xc_vsys.mode light; held for paper_box), and the variants
// are recomputed from the sums.
#include "tw/tw_linear.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "tw/tw_estimators.hpp"
#include "twcore/line_fit.hpp"

namespace twcore::detail {

namespace {

PairTerms terms_of(const std::vector<SlitSums>& sums, const PairIndex& p) {
  const SlitSums& a = sums[static_cast<std::size_t>(p.plus)];
  const SlitSums& b = sums[static_cast<std::size_t>(p.minus)];
  return {a.v_sigma, a.x_sigma, a.sigma, b.v_sigma, b.x_sigma, b.sigma};
}

// Vsys of `sums` at the held Xc: the closed form of the light mode (xc_vsys.hpp,
// vsys_at_xc); the nominal value where it is undetermined, fixed or paper_box.
double refit_vsys(const TwOptions& options, const Workspace& ws, const std::vector<SlitSums>& sums,
                  const XcVsysFit& nominal) {
  if (options.xc_vsys.mode != XcVsysMode::light || nominal.status == TwStatus::undefined)
    return nominal.vsys_kms;
  std::vector<PairTerms> terms;
  terms.reserve(ws.centre_pairs.size());
  for (const PairIndex& p : ws.centre_pairs) terms.push_back(terms_of(sums, p));
  return vsys_at_xc(terms, nominal.xc_kpc).value_or(nominal.vsys_kms);
}

// Omega sin i = (A - Vsys S) / (B - Xc S), none where the denominator
// vanishes to round-off (as per_slit_tw's safe_ratio).
std::optional<double> ratio(const SlitSums& s, double xc, double vsys, double spaxel_kpc) {
  const double den = s.x_sigma - xc * s.sigma;
  const double scale = std::fabs(s.x_sigma) + std::fabs(xc * s.sigma) + s.sigma * spaxel_kpc;
  if (!(std::fabs(den) > 1.0e-12 * scale) || den == 0.0) return std::nullopt;
  return (s.v_sigma - vsys * s.sigma) / den;
}

}  // namespace

TwResult linear_replica(const TwOptions& options, const Workspace& ws, const TwResult& nominal,
                        ReplicaSums sums) {
  TwResult t;
  t.footprint = nominal.footprint;
  t.incl_deg = nominal.incl_deg;
  t.sin_i = nominal.sin_i;
  t.pa_disk_deg = nominal.pa_disk_deg;
  t.phi_bar_deg = nominal.phi_bar_deg;
  t.xc_vsys = nominal.xc_vsys;
  t.xc_vsys.vsys_kms = refit_vsys(options, ws, sums.full, nominal.xc_vsys);
  const bool bar_end = !sums.bar_end.empty() && !ws.bar_end_sums.empty();
  const double xc = t.xc_vsys.xc_kpc, vsys = t.xc_vsys.vsys_kms;
  const double vsys_b = bar_end ? refit_vsys(options, ws, sums.bar_end, ws.bar_end_fit) : 0.0;
  const double xc_b = ws.bar_end_fit.xc_kpc;
  t.slits.resize(nominal.slits.size());
  for (std::size_t k = 0; k < nominal.slits.size(); ++k) {
    const SlitResult& n = nominal.slits[k];
    SlitResult& r = t.slits[k];
    const SlitSums& s = sums.full[k];
    r.spec = n.spec;
    r.offset_kpc = n.offset_kpc;
    r.half_length_kpc = n.half_length_kpc;
    r.inner = n.inner;
    r.selected = n.selected;
    r.n_spaxels = s.n_cells;
    r.sum_sigma = s.sigma;
    r.sum_x_sigma = s.x_sigma;
    r.sum_v_sigma = s.v_sigma;
    r.status = n.status == TwStatus::undefined ? TwStatus::undefined : TwStatus::ok;
    if (r.status == TwStatus::undefined || s.n_cells == 0 || !(s.sigma > 0.0)) continue;
    r.x_mean_kpc = s.x_sigma / s.sigma;
    r.v_mean_kms = s.v_sigma / s.sigma;
    const double spaxel_kpc = ws.slits[k].spaxel_kpc;
    r.omega_sin_i = ratio(s, xc, vsys, spaxel_kpc);
    if (r.omega_sin_i && t.sin_i > 0.0) r.omega_p = *r.omega_sin_i / t.sin_i;
    if (bar_end && r.omega_p)
      if (const auto rb = ratio(sums.bar_end[k], xc_b, vsys_b, spaxel_kpc)) r.omega_p_bar_end = *rb / t.sin_i;
    r.used = n.used && r.omega_sin_i.has_value();
  }
  Workspace w;
  if (bar_end) w.bar_end_sums = std::move(sums.bar_end);
  variants(options, false, w, t);
  return t;
}

std::vector<TwResult> linear_replicas(const TwOptions& options, const Workspace& ws, const TwResult& nominal,
                                      std::vector<ReplicaSums> sums) {
  std::vector<TwResult> out;
  out.reserve(sums.size());
  for (ReplicaSums& s : sums) out.push_back(linear_replica(options, ws, nominal, std::move(s)));
  return out;
}

namespace {

// Each variant's Omega_p and its drift (Omega_p - Omega_p at the bar end)
// from the used slits' sums, as variants() computes them, with the
// nominal <X>, <V> errors (ODR) and MK spectra held.
struct Values {
  std::vector<std::optional<double>> omega, drift;
};

Values evaluate(const TwOptions& options, const Workspace& ws, const TwResult& nominal,
                const std::vector<std::size_t>& used, const std::vector<SlitSums>& full,
                const std::vector<SlitSums>& bar) {
  const double sin_i = nominal.sin_i;
  const double xc = nominal.xc_vsys.xc_kpc, vsys = refit_vsys(options, ws, full, nominal.xc_vsys);
  const bool with_bar = !bar.empty();
  const double xc_b = ws.bar_end_fit.xc_kpc;
  const double vsys_b = with_bar ? refit_vsys(options, ws, bar, ws.bar_end_fit) : 0.0;
  SlitSample sample;
  std::vector<double> bx, bv;
  double bar_sum = 0.0;
  int n_bar = 0;
  for (const std::size_t k : used) {
    const SlitResult& n = nominal.slits[k];
    const SlitSums& s = full[k];
    if (!(s.sigma > 0.0)) continue;
    const double sp = ws.slits[k].spaxel_kpc;
    if (const auto om = ratio(s, xc, vsys, sp)) {
      sample.omega.push_back(*om / sin_i);
      if (with_bar)
        if (const auto rb = ratio(bar[k], xc_b, vsys_b, sp)) {
          bar_sum += *rb / sin_i;
          ++n_bar;
        }
    }
    const double x = s.x_sigma / s.sigma;
    sample.add_moments(x, s.v_sigma / s.sigma, n.x_mean_err_kpc, n.v_mean_err_kms, n.mk_v_mean_kms);
    if (with_bar && bar[k].sigma > 0.0) {
      bx.push_back(bar[k].x_sigma / bar[k].sigma);
      bv.push_back(bar[k].v_sigma / bar[k].sigma);
    }
  }
  const LineFit bar_fit = fit_line_ols(bx, bv);
  Values out;
  for (const MethodResult& m : nominal.methods) {
    std::optional<double> om = m.omega_p ? estimate(m.variant, sample, sin_i) : std::nullopt;
    std::optional<double> end;
    if (om && m.variant == TwVariant::tw_average && n_bar == static_cast<int>(sample.omega.size()) &&
        n_bar > 0)
      end = bar_sum / n_bar;
    else if (om && m.variant != TwVariant::tw_average && bar_fit.status != TwStatus::undefined &&
             bx.size() == sample.x.size())
      end = bar_fit.slope / sin_i;
    out.omega.push_back(om);
    out.drift.push_back(om && end ? std::optional<double>(*om - *end) : std::nullopt);
  }
  return out;
}

// The covariance of a slit's (S, B, A) under the map noise (slits.hpp:
// dS = sum w dF, dB = sum w X dF, dA = sum w (V dF + F dV)).
void covariance(const SlitSums& s, double c[3][3]) {
  c[0][0] = s.e_ff;
  c[0][1] = c[1][0] = s.e_ffx;
  c[0][2] = c[2][0] = s.e_ffv;
  c[1][1] = s.e_ffxx;
  c[1][2] = c[2][1] = s.e_ffxv;
  c[2][2] = s.e_ffvv + s.e_vv;
}

double& component(SlitSums& s, int i) { return i == 0 ? s.sigma : (i == 1 ? s.x_sigma : s.v_sigma); }

}  // namespace

void linear_map_noise(const TwOptions& options, const Workspace& ws, TwResult& res) {
  if (!(res.sin_i > 0.0)) return;
  std::vector<std::size_t> used;
  for (std::size_t k = 0; k < res.slits.size(); ++k)
    if (res.slits[k].used) used.push_back(k);
  if (used.empty()) return;
  const bool with_bar = !ws.bar_end_sums.empty();
  std::vector<SlitSums> full = ws.sums, bar = ws.bar_end_sums;  // perturbed in place, one sum at a time
  const std::size_t nm = res.methods.size();
  // var(f) = sum over slits of g^T C g, g the gradient of f in the slit's
  // sums (central differences, a step of 1e-3 of each sum's noise: the
  // estimators are smooth there, and the step is far above round-off).
  // The slits' noises are independent (distinct spaxels); a slit's cut
  // sums share the noise of the cells they keep, so cov(full, cut) is the
  // cut sums' own (exact for whole-spaxel footprints; the exact footprint's
  // clipped end cells are counted at their cut weight).
  std::vector<double> var(nm, 0.0), var_drift(nm, 0.0);
  std::vector<char> ok(nm, 1), ok_drift(nm, 1);
  const int dim = with_bar ? 6 : 3;
  for (const std::size_t k : used) {
    double cf[3][3], cb[3][3];
    covariance(ws.sums[k], cf);
    if (with_bar) covariance(ws.bar_end_sums[k], cb);
    double cov[6][6] = {};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        cov[i][j] = cf[i][j];
        if (!with_bar) continue;
        cov[i][j + 3] = cov[i + 3][j] = cov[i + 3][j + 3] = cb[i][j];
      }
    std::vector<std::vector<double>> g(nm, std::vector<double>(6, 0.0)), gd = g;
    for (int i = 0; i < dim; ++i) {
      if (!(cov[i][i] > 0.0)) continue;
      const double h = 1.0e-3 * std::sqrt(cov[i][i]);
      SlitSums& target = i < 3 ? full[k] : bar[k];
      double& x = component(target, i % 3);
      const double x0 = x;
      x = x0 + h;
      const Values up = evaluate(options, ws, res, used, full, bar);
      x = x0 - h;
      const Values down = evaluate(options, ws, res, used, full, bar);
      x = x0;
      for (std::size_t m = 0; m < nm; ++m) {
        if (up.omega[m] && down.omega[m])
          g[m][i] = (*up.omega[m] - *down.omega[m]) / (2.0 * h);
        else
          ok[m] = 0;
        if (up.drift[m] && down.drift[m])
          gd[m][i] = (*up.drift[m] - *down.drift[m]) / (2.0 * h);
        else
          ok_drift[m] = 0;
      }
    }
    for (std::size_t m = 0; m < nm; ++m)
      for (int i = 0; i < dim; ++i)
        for (int j = 0; j < dim; ++j) {
          var[m] += g[m][i] * cov[i][j] * g[m][j];
          var_drift[m] += gd[m][i] * cov[i][j] * gd[m][j];
        }
  }
  for (std::size_t m = 0; m < nm; ++m) {
    MethodResult& r = res.methods[m];
    if (!r.omega_p) continue;
    if (ok[m]) r.omega_err_monte_carlo = std::sqrt(std::max(0.0, var[m]));
    if (ok_drift[m] && r.omega_p_bar_end) r.drift_err = std::sqrt(std::max(0.0, var_drift[m]));
  }
  res.map_noise_linear = true;
}

}  // namespace twcore::detail
