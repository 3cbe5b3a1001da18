// Method (2): the pattern speed of one snapshot from the particle velocities
// (Dehnen, Semczuk & Schoenrich 2023, MNRAS 518, 2712, Sects. 3.1-3.3).
//
// S = <mu W(R) exp(2i theta)> is a smooth function of the positions, so its
// time derivative is the mean of mu d(W exp(2i theta))/dt, which the
// velocities give exactly; for a pattern turning rigidly at Omega inside a
// window that moves no mass abruptly (W and W' vanish at the edges),
// dS/dt = 2i Omega S on average, hence Omega = Im(dS/dt conj S) / (2 |S|^2).
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "intrinsic/intrinsic_detail.hpp"
#include "mock/pattern_speed.hpp"

namespace mock {

using detail::cat;

namespace {

constexpr std::size_t min_window_particles = 100;

// The estimator over the particles idx, all with r_in <= R < r_out.
PatternSpeedEstimate estimate(const ParticleSet& p, std::vector<std::size_t>& idx, double r_in,
                              double r_out) {
  PatternSpeedEstimate e;
  e.r_inner_kpc = r_in;
  e.r_outer_kpc = r_out;
  e.n = idx.size();
  if (idx.size() < min_window_particles)
    throw twcore::InputError(cat("single-snapshot pattern speed: ", idx.size(), " particles in R = ", r_in,
                                 "-", r_out, " kpc: need at least ", min_window_particles));
  bool moving = false;
  for (const std::size_t i : idx)
    if (p.vx[i] != 0.0f || p.vy[i] != 0.0f) {
      moving = true;
      break;
    }
  if (!moving)
    throw twcore::InputError(cat("single-snapshot pattern speed (method 2): every velocity in R = ", r_in,
                                 "-", r_out,
                                 " kpc is zero, so the snapshot carries no velocities; "
                                 "give a series of snapshots for method (1)"));
  // The median R^2 of the region: the window's peak (Dehnen et al. 2023, Sect. 3.2).
  std::vector<double> r2(idx.size());
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const std::size_t i = idx[k];
    r2[k] = static_cast<double>(p.x[i]) * p.x[i] + static_cast<double>(p.y[i]) * p.y[i];
  }
  std::vector<double> sorted = r2;
  const auto mid = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), mid, sorted.end());
  const double rm2 = *mid;
  e.r_median_kpc = std::sqrt(rm2);
  const double in2 = r_in * r_in - rm2, out2 = r_out * r_out - rm2;  // (Re^2 - Rm^2), < 0 and > 0
  twcore::require<twcore::NumericalError>(
      in2 < 0.0 && out2 > 0.0, cat("single-snapshot pattern speed: degenerate window R = ", r_in, "-", r_out,
                                   " kpc (median R ", e.r_median_kpc, " kpc on an edge)"));
  // Per-particle terms (w, c, s, dc, ds) = mu W (1, cos 2theta, sin 2theta)
  // and the time derivatives of the last two; sums and sums of products.
  constexpr int nv = 5;
  std::array<double, nv> sum{};
  std::array<std::array<double, nv>, nv> prod{};
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const std::size_t i = idx[k];
    const double x = p.x[i], y = p.y[i], vx = p.vx[i], vy = p.vy[i], mu = p.mass[i];
    const double rr = r2[k];
    if (!(rr > 0.0)) continue;
    const double fac = 1.0 / (rr < rm2 ? in2 : out2);
    const double q = std::clamp((rr - rm2) * fac, 0.0, 1.0);
    const double w = 2.0 * (1.0 - q) * (1.0 - q) * (1.0 + 2.0 * q);
    const double dw_dt = -12.0 * q * (1.0 - q) * fac * 2.0 * (x * vx + y * vy);  // dW/dQ dQ/dR^2 dR^2/dt
    const double cos2 = (x * x - y * y) / rr, sin2 = 2.0 * x * y / rr;
    const double dphi = (x * vy - y * vx) / rr;  // dtheta/dt, km/s/kpc
    const std::array<double, nv> v = {mu * w, mu * w * cos2, mu * w * sin2,
                                      mu * (dw_dt * cos2 - 2.0 * dphi * w * sin2),
                                      mu * (dw_dt * sin2 + 2.0 * dphi * w * cos2)};
    for (int a = 0; a < nv; ++a) {
      sum[a] += v[a];
      for (int b = a; b < nv; ++b) prod[a][b] += v[a] * v[b];
    }
  }
  const double n = static_cast<double>(idx.size());
  std::array<double, nv> mean{};
  for (int a = 0; a < nv; ++a) mean[a] = sum[a] / n;
  // Covariance of the means: the sample covariance over n.
  std::array<std::array<double, nv>, nv> cov{};
  for (int a = 0; a < nv; ++a)
    for (int b = a; b < nv; ++b) cov[a][b] = cov[b][a] = (prod[a][b] - n * mean[a] * mean[b]) / (n - 1.0) / n;
  const double w0 = mean[0], c = mean[1], s = mean[2], dc = mean[3], ds = mean[4];
  const double z2 = c * c + s * s;
  if (!(z2 > 0.0) || !(w0 > 0.0))
    throw twcore::NumericalError(cat(
        "single-snapshot pattern speed: the windowed m = 2 sum vanishes in R = ", r_in, "-", r_out, " kpc"));
  const double z = std::sqrt(z2);
  e.angle_rad = 0.5 * std::atan2(s, c);
  e.omega_kms_kpc = (c * ds - s * dc) / (2.0 * z2);
  e.a2 = z / w0;
  // Linear propagation: gradients of psi, Omega and A2 in (w, c, s, dc, ds).
  const std::array<double, nv> g_psi = {0.0, -s / (2.0 * z2), c / (2.0 * z2), 0.0, 0.0};
  const double om = e.omega_kms_kpc;
  const std::array<double, nv> g_om = {0.0, ds / (2.0 * z2) - 2.0 * c * om / z2,
                                       -dc / (2.0 * z2) - 2.0 * s * om / z2, -s / (2.0 * z2), c / (2.0 * z2)};
  const std::array<double, nv> g_a2 = {-e.a2 / w0, c / (z * w0), s / (z * w0), 0.0, 0.0};
  const auto quad = [&](const std::array<double, nv>& g, const std::array<double, nv>& h) {
    double acc = 0.0;
    for (int a = 0; a < nv; ++a)
      for (int b = 0; b < nv; ++b) acc += g[a] * cov[a][b] * h[b];
    return acc;
  };
  const double v_psi = quad(g_psi, g_psi), v_om = quad(g_om, g_om);
  e.angle_err_rad = std::sqrt(std::max(0.0, v_psi));
  e.omega_err_kms_kpc = std::sqrt(std::max(0.0, v_om));
  e.a2_err = std::sqrt(std::max(0.0, quad(g_a2, g_a2)));
  e.correlation = v_psi > 0.0 && v_om > 0.0 ? quad(g_psi, g_om) / std::sqrt(v_psi * v_om) : 0.0;
  return e;
}

}  // namespace

PatternSpeedEstimate pattern_speed_single(const ParticleSet& p, double r_in, double r_out) {
  twcore::require<twcore::ConfigError>(
      std::isfinite(r_in) && std::isfinite(r_out) && r_in >= 0.0 && r_out > r_in,
      cat("single-snapshot pattern speed: window R = ", r_in, "-", r_out,
          " kpc: expected 0 <= r_inner < r_outer"));
  std::vector<std::size_t> idx;
  const double lo2 = r_in * r_in, hi2 = r_out * r_out;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r2 = static_cast<double>(p.x[i]) * p.x[i] + static_cast<double>(p.y[i]) * p.y[i];
    if (r2 >= lo2 && r2 < hi2 && r2 > 0.0) idx.push_back(i);
  }
  return estimate(p, idx, r_in, r_out);
}

std::vector<PatternSpeedEstimate> pattern_speed_profile(const ParticleSet& p, std::span<const double> edges) {
  detail::check_edges(edges, "pattern_speed_profile");
  std::vector<std::vector<std::size_t>> bins(edges.size() - 1);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = std::hypot(static_cast<double>(p.x[i]), static_cast<double>(p.y[i]));
    const std::size_t k = detail::annulus_of(edges, r);
    if (k < bins.size() && r > 0.0) bins[k].push_back(i);
  }
  std::vector<PatternSpeedEstimate> out;
  for (std::size_t k = 0; k < bins.size(); ++k) {
    if (bins[k].size() < min_window_particles) continue;
    try {
      out.push_back(estimate(p, bins[k], edges[k], edges[k + 1]));
    } catch (const twcore::NumericalError&) {
      // A window without any m = 2 signal has no pattern speed: skipped.
    }
  }
  return out;
}

}  // namespace mock
