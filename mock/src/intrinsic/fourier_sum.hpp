#pragma once
// The one home of the face-on Fourier sums over particles,
// S_m = sum_j mu_j exp(i m theta_j), m = 0..max_m, accumulated in double,
// with the second moments of the m = 2 terms that the statistical errors of
// A2 and phi2 need (the particles as independent draws; Dehnen, Semczuk &
// Schoenrich 2023, Sect. 3.3). Used by the bar alignment (snapshot/bar.cpp)
// and the intrinsic analysis (intrinsic/fourier_profile.cpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstddef>
#include <span>
#include <vector>

#include "mock/particles.hpp"

namespace mock::detail {

inline constexpr int max_fourier_m = 6;

struct FourierSum {
  std::array<std::complex<double>, max_fourier_m + 1> s{};  // s[0] = sum mu
  double mu2 = 0.0;                                         // sum mu^2
  // Second moments of c = mu cos 2theta, s = mu sin 2theta (for the errors).
  double cc = 0.0, ss = 0.0, cs = 0.0, mc = 0.0, ms = 0.0;
  double mr = 0.0;  // sum mu R (mass-weighted mean radius)
  std::size_t n = 0;

  // u = exp(i theta) = (x + i y) / R.
  void add(double mu, double x, double y, double r, int max_m) {
    const std::complex<double> u(x / r, y / r);
    std::complex<double> p(1.0, 0.0);
    s[0] += mu;
    for (int m = 1; m <= max_m; ++m) {
      p *= u;
      s[static_cast<std::size_t>(m)] += mu * p;
    }
    const std::complex<double> e2 = max_m >= 2 ? u * u : std::complex<double>();
    const double c = mu * e2.real(), sn = mu * e2.imag();
    mu2 += mu * mu;
    cc += c * c;
    ss += sn * sn;
    cs += c * sn;
    mc += mu * c;
    ms += mu * sn;
    mr += mu * r;
    ++n;
  }
  void merge(const FourierSum& o) {
    for (std::size_t m = 0; m < s.size(); ++m) s[m] += o.s[m];
    mu2 += o.mu2;
    cc += o.cc;
    ss += o.ss;
    cs += o.cs;
    mc += o.mc;
    ms += o.ms;
    mr += o.mr;
    n += o.n;
  }
  double mass() const { return s[0].real(); }
  // A_m = |S_m| / S_0 (0 without mass).
  double amplitude(int m) const { return mass() > 0.0 ? std::abs(s[static_cast<std::size_t>(m)]) / mass() : 0.0; }
  // arg S_m in (-pi, pi] (0 without mass): the m-fold pattern's maxima lie at arg / m + 2 pi k / m.
  double phase(int m) const { return mass() > 0.0 ? std::arg(s[static_cast<std::size_t>(m)]) : 0.0; }

  // Statistical errors of A2 and arg S_2 from the sample covariance of
  // (mu, mu cos 2theta, mu sin 2theta) propagated through A2 = |S_2| / S_0 and
  // arg S_2 (the totals' covariance is n times the per-particle covariance).
  void m2_errors(double& a2_err, double& phase_err) const {
    a2_err = phase_err = 0.0;
    const double n_d = static_cast<double>(n);
    const double z2 = std::norm(s[2]);
    if (n < 2 || !(mass() > 0.0) || !(z2 > 0.0)) return;
    const double m0 = mass(), c = s[2].real(), sn = s[2].imag(), z = std::sqrt(z2);
    // Covariances of the totals: n * (E[ab] - E[a]E[b]) with the sample means.
    auto cov = [&](double sab, double sa, double sb) { return sab - sa * sb / n_d; };
    const double v_mm = cov(mu2, m0, m0), v_cc = cov(cc, c, c), v_ss = cov(ss, sn, sn);
    const double v_cs = cov(cs, c, sn), v_mc = cov(mc, m0, c), v_ms = cov(ms, m0, sn);
    const double scale = n_d / (n_d - 1.0);  // unbiased sample covariance
    // A2: dA/dM0 = -A/M0, dA/dC = C/(Z M0), dA/dS = S/(Z M0).
    const double a = z / m0, ja = -a / m0, jc = c / (z * m0), js = sn / (z * m0);
    const double var_a = ja * ja * v_mm + jc * jc * v_cc + js * js * v_ss + 2.0 * ja * jc * v_mc +
                         2.0 * ja * js * v_ms + 2.0 * jc * js * v_cs;
    // arg S2: d/dC = -S/Z^2, d/dS = C/Z^2.
    const double pc = -sn / z2, ps = c / z2;
    const double var_p = pc * pc * v_cc + ps * ps * v_ss + 2.0 * pc * ps * v_cs;
    a2_err = std::sqrt(std::max(0.0, var_a * scale));
    phase_err = std::sqrt(std::max(0.0, var_p * scale));
  }
};

// Sums in annuli [edges[k], edges[k+1]) of cylindrical R about the origin
// (increasing edges; particles at R = 0 have no angle and are skipped).
inline std::vector<FourierSum> annulus_sums(const ParticleSet& p, std::span<const double> edges, int max_m) {
  std::vector<FourierSum> sums(edges.size() > 1 ? edges.size() - 1 : 0);
  if (sums.empty()) return sums;
  const double lo2 = edges.front() * edges.front(), hi2 = edges.back() * edges.back();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double x = p.x[i], y = p.y[i];
    const double r2 = x * x + y * y;
    if (r2 <= 0.0 || r2 < lo2 || r2 >= hi2) continue;
    const double r = std::sqrt(r2);
    const auto it = std::upper_bound(edges.begin(), edges.end(), r);
    const auto k = static_cast<std::size_t>(it - edges.begin()) - 1;
    if (k >= sums.size()) continue;  // rounding at the outer edge
    sums[k].add(p.mass[i], x, y, r, max_m);
  }
  return sums;
}

}  // namespace mock::detail
