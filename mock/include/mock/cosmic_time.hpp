#pragma once
// Cosmic time from the scale factor in a Friedmann model of pressureless
// matter, curvature and a cosmological constant (no radiation: at the
// formation epochs of star particles, a > 1e-3, it changes t by < 1e-4):
//   t(a) = int_0^a da' / (a' H(a')),  H(a) = H0 sqrt(Om a^-3 + Ok a^-2 + OL),
// Ok = 1 - Om - OL, H0 = 100 h km/s/Mpc. With u = a^(3/2) the integrand is
// smooth at a = 0: t = 2 / (3 H0) int_0^(a^3/2) du / sqrt(Om + Ok u^(2/3) + OL u^2).
// For flat LCDM this is t = 2 / (3 H0 sqrt(OL)) asinh(sqrt(OL / Om) a^(3/2))
// (tests/mock/test_cosmic_time.cpp checks the two agree).
#include <vector>

namespace mock {

class CosmicClock {
 public:
  // Tabulated on a in [0, a_max]. InputError naming the values when
  // Om <= 0, h <= 0, a_max <= 0, a value is not finite, or H^2 <= 0
  // somewhere on [0, a_max] (a universe that recollapses before a_max).
  CosmicClock(double omega_m, double omega_lambda, double hubble_param, double a_max);

  // Cosmic time at scale factor a in [0, a_max], Gyr (cubic Hermite
  // interpolation of the tabulated integral, with the exact derivative:
  // relative error < 1e-9 with the table's 2048 intervals).
  double time_gyr(double a) const;
  double a_max() const { return a_max_; }

 private:
  double rate(double u) const;  // dt/du in Gyr
  double om_, ok_, ol_, hubble_time_gyr_, a_max_, u_max_, du_;
  std::vector<double> t_, dt_;  // t and dt/du at the nodes
};

}  // namespace mock
