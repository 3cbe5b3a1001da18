#pragma once
// The one home of the face-on Fourier sums over particles,
// S_m = sum_j mu_j exp(i m theta_j), m = 0..max_fourier_mode, accumulated in
// double, with the m = 2 moments of M2Sums for the errors. Used by the bar
// alignment (snapshot/bar.cpp) and the intrinsic analysis
// (intrinsic/fourier_profile.cpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstddef>
#include <span>
#include <vector>

#include "mock/intrinsic_profiles.hpp"
#include "mock/particles.hpp"

namespace mock::detail {

struct FourierSum {
  std::array<std::complex<double>, max_fourier_mode + 1> s{};  // s[0] = sum mu
  M2Sums m2;
  double mr = 0.0;  // sum mu R (for the mass-weighted mean radius)

  // u = exp(i theta) = (x + i y) / R.
  void add(double mu, double x, double y, double r, int max_m) {
    const std::complex<double> u(x / r, y / r);
    std::complex<double> p(1.0, 0.0);
    s[0] += mu;
    for (int m = 1; m <= max_m; ++m) {
      p *= u;
      s[static_cast<std::size_t>(m)] += mu * p;
    }
    const std::complex<double> e2 = u * u;
    m2.add(mu, e2.real(), e2.imag());
    mr += mu * r;
  }
  double mass() const { return m2.mass; }
  std::size_t n() const { return m2.n; }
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
