// Cosmic time from the scale factor (cosmic_time.hpp).
#include "mock/cosmic_time.hpp"

#include <algorithm>
#include <cmath>

#include "snapshot/snapshot_detail.hpp"
#include "twcore/error.hpp"
#include "twcore/units.hpp"

namespace mock {

namespace {
constexpr int intervals = 2048;
}  // namespace

CosmicClock::CosmicClock(double omega_m, double omega_lambda, double hubble_param, double a_max)
    : om_(omega_m), ok_(1.0 - omega_m - omega_lambda), ol_(omega_lambda), a_max_(a_max) {
  const auto bad = [&](const char* what) {
    return twcore::InputError(detail::cat("cosmology Omega_m = ", omega_m, ", Omega_Lambda = ", omega_lambda,
                                          ", h = ", hubble_param, ", a = ", a_max, ": ", what));
  };
  if (!(std::isfinite(omega_m) && std::isfinite(omega_lambda) && std::isfinite(hubble_param) &&
        std::isfinite(a_max)))
    throw bad("expected finite numbers");
  if (!(omega_m > 0.0)) throw bad("expected Omega_m > 0");
  if (!(hubble_param > 0.0)) throw bad("expected h > 0");
  if (!(a_max > 0.0 && a_max <= 1.0e3)) throw bad("expected a scale factor in (0, 1000]");
  // 1 / H0 in Gyr: H0 = 100 h km/s/Mpc = 0.1 h km/s/kpc.
  hubble_time_gyr_ = 1.0 / (0.1 * hubble_param * twcore::units::per_gyr_per_kms_per_kpc);
  u_max_ = std::pow(a_max, 1.5);
  du_ = u_max_ / intervals;
  // Four-point Gauss-Legendre on each interval: the integrand is smooth
  // but for Ok u^(2/3) at u = 0.
  static const double x4[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                               0.8611363115940526};
  static const double w4[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                               0.3478548451374538};
  t_.assign(intervals + 1, 0.0);
  dt_.assign(intervals + 1, 0.0);
  for (int k = 0; k <= intervals; ++k) {
    const double r = rate(k * du_);
    if (!std::isfinite(r)) throw bad("H(a)^2 <= 0 before a: not an expanding universe up to a");
    dt_[static_cast<std::size_t>(k)] = r;
    if (k == 0) continue;
    // The first interval on halving sub-intervals towards u = 0, where the
    // curvature term's u^(2/3) is not smooth (1e-7 -> 1e-11 at a = 0.05).
    const int pieces = k == 1 ? 60 : 1;
    double sum = 0.0;
    for (int j = 0; j < pieces; ++j) {
      const double hi = k == 1 ? du_ * std::ldexp(1.0, -j) : k * du_;
      const double lo = k == 1 ? 0.5 * hi : (k - 1) * du_;
      for (int q = 0; q < 4; ++q) {
        const double rq = rate(0.5 * (lo + hi) + 0.5 * (hi - lo) * x4[q]);
        if (!std::isfinite(rq)) throw bad("H(a)^2 <= 0 before a: not an expanding universe up to a");
        sum += 0.5 * (hi - lo) * w4[q] * rq;
      }
    }
    t_[static_cast<std::size_t>(k)] = t_[static_cast<std::size_t>(k - 1)] + sum;
  }
}

double CosmicClock::rate(double u) const {
  const double e2 = om_ + ok_ * std::cbrt(u * u) + ol_ * u * u;
  return e2 > 0.0 ? 2.0 / 3.0 * hubble_time_gyr_ / std::sqrt(e2) : std::nan("");
}

double CosmicClock::time_gyr(double a) const {
  const double u = std::clamp(std::pow(std::max(a, 0.0), 1.5), 0.0, u_max_);
  const double s = u / du_;
  const int k = std::min(static_cast<int>(s), intervals - 1);
  const double f = s - k;
  const auto i = static_cast<std::size_t>(k);
  // Cubic Hermite on [u_k, u_k+1] with the exact slopes dt/du.
  const double h00 = (1.0 + 2.0 * f) * (1.0 - f) * (1.0 - f), h10 = f * (1.0 - f) * (1.0 - f);
  const double h01 = f * f * (3.0 - 2.0 * f), h11 = f * f * (f - 1.0);
  return h00 * t_[i] + h10 * du_ * dt_[i] + h01 * t_[i + 1] + h11 * du_ * dt_[i + 1];
}

}  // namespace mock
