// Fourier modes of the face-on disk in annuli, and the bar region.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "intrinsic/fourier_sum.hpp"
#include "intrinsic/intrinsic_detail.hpp"
#include "mock/intrinsic_profiles.hpp"
#include "twcore/error.hpp"
#include "twcore/units.hpp"

namespace mock {

using detail::cat;

void M2Sums::errors(double& a2_err, double& phi2_err) const {
  a2_err = phi2_err = 0.0;
  const double nd = static_cast<double>(n);
  const double z2 = c * c + s * s;
  if (n < 2 || !(mass > 0.0) || !(z2 > 0.0)) return;
  // Covariance of the totals: n times the per-particle covariance, from the
  // sums (sum ab - sum a sum b / n), times n / (n - 1) for the unbiased sample value.
  const double f = nd / (nd - 1.0);
  auto cov = [&](double sab, double sa, double sb) { return f * (sab - sa * sb / nd); };
  const double v_mm = cov(mu2, mass, mass), v_cc = cov(cc, c, c), v_ss = cov(ss, s, s);
  const double v_cs = cov(cs, c, s), v_mc = cov(mc, mass, c), v_ms = cov(ms, mass, s);
  const double z = std::sqrt(z2);
  // A2 = Z / M: dA/dM = -A/M, dA/dC = C/(Z M), dA/dS = S/(Z M).
  const double a = z / mass, jm = -a / mass, jc = c / (z * mass), js = s / (z * mass);
  const double var_a = jm * jm * v_mm + jc * jc * v_cc + js * js * v_ss +
                       2.0 * (jm * jc * v_mc + jm * js * v_ms + jc * js * v_cs);
  // phi2 = atan2(S, C): d/dC = -S/Z^2, d/dS = C/Z^2.
  const double pc = -s / z2, ps = c / z2;
  const double var_p = pc * pc * v_cc + ps * ps * v_ss + 2.0 * pc * ps * v_cs;
  a2_err = std::sqrt(std::max(0.0, var_a));
  phi2_err = std::sqrt(std::max(0.0, var_p));
}

double angle_difference(double a, double b, double period) {
  double d = std::fmod(a - b, period);
  if (d > 0.5 * period) d -= period;
  if (d <= -0.5 * period) d += period;
  return d;
}

std::vector<double> annulus_edges(double r_max_kpc, double width_kpc) {
  twcore::require<twcore::ConfigError>(std::isfinite(r_max_kpc) && r_max_kpc > 0.0,
                                       cat("annulus_edges: r_max = ", r_max_kpc, " kpc: must be > 0"));
  twcore::require<twcore::ConfigError>(
      std::isfinite(width_kpc) && width_kpc > 0.0 && width_kpc <= r_max_kpc,
      cat("annulus_edges: width = ", width_kpc, " kpc: must be in (0, r_max = ", r_max_kpc, "]"));
  const auto n = static_cast<std::size_t>(std::ceil(r_max_kpc / width_kpc - 1.0e-9));
  twcore::require<twcore::ConfigError>(n <= 100000, cat("annulus_edges: ", n, " annuli: at most 100000"));
  std::vector<double> edges(n + 1);
  for (std::size_t k = 0; k <= n; ++k) edges[k] = width_kpc * static_cast<double>(k);
  return edges;
}

std::vector<FourierAnnulus> fourier_profile(const ParticleSet& particles, std::span<const double> edges) {
  detail::check_edges(edges, "fourier_profile");
  const std::vector<detail::FourierSum> sums = detail::annulus_sums(particles, edges, max_fourier_mode);
  std::vector<FourierAnnulus> out(sums.size());
  for (std::size_t k = 0; k < sums.size(); ++k) {
    const detail::FourierSum& s = sums[k];
    FourierAnnulus& a = out[k];
    a.r_inner_kpc = edges[k];
    a.r_outer_kpc = edges[k + 1];
    a.n = s.n();
    a.mass_msun = s.mass();
    a.sigma_msun_kpc2 =
        a.mass_msun / (std::numbers::pi * (a.r_outer_kpc * a.r_outer_kpc - a.r_inner_kpc * a.r_inner_kpc));
    a.r_mean_kpc = a.mass_msun > 0.0 ? s.mr / a.mass_msun : 0.5 * (a.r_inner_kpc + a.r_outer_kpc);
    for (int m = 0; m <= max_fourier_mode; ++m) {
      const auto mi = static_cast<std::size_t>(m);
      a.a[mi] = a.mass_msun > 0.0 ? std::abs(s.s[mi]) / a.mass_msun : 0.0;
      a.phi_rad[mi] = a.mass_msun > 0.0 && m > 0 ? std::arg(s.s[mi]) : 0.0;
    }
    a.m2 = s.m2;
    a.m2.errors(a.a2_err, a.phi2_err_rad);
  }
  return out;
}

void BarRegionOptions::validate() const {
  twcore::require<twcore::ConfigError>(min_a2 > 0.0 && min_a2 < 1.0,
                                       cat("bar region: min_a2 = ", min_a2, ": must be in (0, 1)"));
  twcore::require<twcore::ConfigError>(
      max_phase_width_deg > 0.0 && max_phase_width_deg < 90.0,
      cat("bar region: max_phase_width_deg = ", max_phase_width_deg, ": must be in (0, 90)"));
  twcore::require<twcore::ConfigError>(min_annulus_particles >= 2,
                                       "bar region: min_annulus_particles must be >= 2");
}

void region_bar_angle(const std::vector<FourierAnnulus>& profile, std::size_t first, std::size_t last,
                      double& angle_rad, double& angle_err_rad) {
  twcore::require(first <= last && last < profile.size(), "region_bar_angle: annuli out of range");
  M2Sums sum;
  for (std::size_t k = first; k <= last; ++k) sum += profile[k].m2;
  double a2_err = 0.0, phi2_err = 0.0;
  sum.errors(a2_err, phi2_err);
  angle_rad = 0.5 * sum.phi2();
  angle_err_rad = 0.5 * phi2_err;
}

BarRegion find_bar_region(const std::vector<FourierAnnulus>& profile, const BarRegionOptions& o) {
  o.validate();
  const auto usable = [&](std::size_t k) { return profile[k].n >= o.min_annulus_particles; };
  std::optional<std::size_t> peak;
  for (std::size_t k = 0; k < profile.size(); ++k)
    if (usable(k) && (!peak || profile[k].a[2] > profile[*peak].a[2])) peak = k;
  if (!peak)
    throw twcore::InputError(cat("no bar: no annulus holds ", o.min_annulus_particles,
                                 " particles, too few for an m = 2 amplitude"));
  const FourierAnnulus& top = profile[*peak];
  if (top.a[2] < o.min_a2)
    throw twcore::InputError(cat("no bar: the largest m = 2 amplitude is A2 = ", top.a[2], " (at R = ",
                                 top.r_inner_kpc, "-", top.r_outer_kpc, " kpc), below min_a2 = ", o.min_a2,
                                 ": no bar angle, length, pattern speed or corotation"));
  // Grow [first, last] from the peak towards the side whose addition keeps
  // the run's spread of bar angles smaller, while A2 stays above the threshold.
  const double threshold = std::max(o.min_a2, 0.5 * top.a[2]);
  const double max_width = twcore::units::deg_to_rad(o.max_phase_width_deg);
  const double ref = top.bar_angle_rad();
  const auto rel = [&](std::size_t k) {
    return angle_difference(profile[k].bar_angle_rad(), ref, std::numbers::pi);
  };
  std::size_t first = *peak, last = *peak;
  double lo = 0.0, hi = 0.0;  // range of rel() over the run
  const auto width_with = [&](std::optional<std::size_t> k) {
    if (!k || !usable(*k) || profile[*k].a[2] <= threshold) return 2.0 * std::numbers::pi;  // not possible
    const double d = rel(*k);
    return std::max(hi, d) - std::min(lo, d);
  };
  for (;;) {
    const std::optional<std::size_t> in = first > 0 ? std::optional<std::size_t>(first - 1) : std::nullopt;
    const std::optional<std::size_t> out =
        last + 1 < profile.size() ? std::optional<std::size_t>(last + 1) : std::nullopt;
    const double w_in = width_with(in), w_out = width_with(out);
    if (std::min(w_in, w_out) >= max_width) break;
    const std::size_t k = w_in < w_out ? *in : *out;
    (w_in < w_out ? first : last) = k;
    lo = std::min(lo, rel(k));
    hi = std::max(hi, rel(k));
  }
  BarRegion b;
  b.first = first;
  b.last = last;
  b.peak = *peak;
  b.r_inner_kpc = profile[first].r_inner_kpc;
  b.r_outer_kpc = profile[last].r_outer_kpc;
  b.a2_max = top.a[2];
  b.a2_max_radius_kpc = top.r_mean_kpc;
  for (std::size_t k = first; k <= last; ++k) b.n += profile[k].n;
  if (b.n < o.min_particles)
    throw twcore::InputError(cat("no bar: the bar region R = ", b.r_inner_kpc, "-", b.r_outer_kpc,
                                 " kpc (A2 > ", threshold, ") holds ", b.n, " particles, fewer than ",
                                 o.min_particles));
  region_bar_angle(profile, first, last, b.angle_rad, b.angle_err_rad);
  return b;
}

}  // namespace mock
