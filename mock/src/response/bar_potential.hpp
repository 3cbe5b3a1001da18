#pragma once
// The response galaxy's potential (docs/MODEL.md, "The response galaxy"):
// a cored logarithmic sphere, whose circular speed in the plane is the
// kinematic model's rotation curve v_flat R / sqrt(R^2 + r_turn^2), plus a
// quadrupole bar turning at Omega_b and grown smoothly from zero.
//
//   Phi_0 = (v0^2 / 2) ln(r_t^2 + r^2)
//   Phi_b = -g(t) A v0^2 r_b^2 (x'^2 - y'^2) / (r_b^2 + r^2)^2,
//
// (x', y') the bar frame, x' along the bar, at angle Omega_b t from +x;
// r^2 = x^2 + y^2 + z^2. Near the centre Phi_b ~ -A v0^2 (x'^2 - y'^2) / r_b^2
// (smooth, harmonic-like); its m = 2 amplitude in the plane peaks at R = r_b
// and falls as r^-2 beyond. g(t) is the quintic ramp of Dehnen (2000, AJ
// 119, 800, Eq. 4): 0 before t = 0, 1 after the growth time, C2 in between.
// Units: kpc, km/s, time in kpc / (km/s).
#include <cmath>

#include "mock/galaxy_model_params.hpp"
#include "twcore/units.hpp"

namespace mock::detail {

class BarPotential {
 public:
  explicit BarPotential(const GalaxyModelParams& p)
      : v0sq_(p.v_flat_kms * p.v_flat_kms),
        rt2_(p.r_turn_kpc * p.r_turn_kpc),
        rb2_(p.response.bar_radius_kpc * p.response.bar_radius_kpc),
        amp_(p.response.bar_strength * p.v_flat_kms * p.v_flat_kms * p.response.bar_radius_kpc *
             p.response.bar_radius_kpc),
        omega_b_(p.omega_bar_kms_kpc),
        t_grow_(p.response.grow_gyr * twcore::units::per_gyr_per_kms_per_kpc) {}

  double omega_b() const { return omega_b_; }

  // Growth factor g(t) in [0, 1].
  double growth(double t) const {
    if (t_grow_ <= 0.0 || t >= t_grow_) return 1.0;
    if (t <= 0.0) return 0.0;
    const double xi = 2.0 * t / t_grow_ - 1.0;
    const double xi2 = xi * xi;
    return ((3.0 / 16.0) * xi2 * xi2 - (5.0 / 8.0) * xi2 + 15.0 / 16.0) * xi + 0.5;
  }

  // Potential at (x, y, z), time t.
  double potential(double x, double y, double z, double t) const {
    const double r2 = x * x + y * y + z * z;
    double xb = 0.0, yb = 0.0;
    to_bar(x, y, t, xb, yb);
    const double d = rb2_ + r2;
    return 0.5 * v0sq_ * std::log(rt2_ + r2) - growth(t) * amp_ * (xb * xb - yb * yb) / (d * d);
  }

  // Acceleration -grad Phi at (x, y, z), time t.
  void acceleration(double x, double y, double z, double t, double& ax, double& ay, double& az) const {
    acceleration(x, y, z, std::cos(omega_b_ * t), std::sin(omega_b_ * t), growth(t), ax, ay, az);
  }
  // The same with the bar angle's cosine and sine (c, s) and the growth
  // factor g given (the integrator advances them by recurrence).
  void acceleration(double x, double y, double z, double c, double s, double g, double& ax, double& ay,
                    double& az) const {
    const double r2 = x * x + y * y + z * z;
    const double k0 = v0sq_ / (rt2_ + r2);
    ax = -k0 * x;
    ay = -k0 * y;
    az = -k0 * z;
    if (g == 0.0 || amp_ == 0.0) return;
    const double xb = c * x + s * y, yb = -s * x + c * y;
    const double d = rb2_ + r2, inv_d2 = 1.0 / (d * d);
    const double q = xb * xb - yb * yb;
    const double ga = g * amp_ * inv_d2;
    // d/dx' and d/dy' of -A' Q / D^2 with D = r_b^2 + r^2 (dD/dx' = 2 x'):
    //   dPhi/dx' = -A' (2 x' - 4 Q x' / D) / D^2, dPhi/dy' = -A' (-2 y' - 4 Q y' / D) / D^2,
    //   dPhi/dz = A' 4 Q z / D^3.
    const double four_q_over_d = 4.0 * q / d;
    const double dxb = -ga * (2.0 * xb - four_q_over_d * xb);
    const double dyb = -ga * (-2.0 * yb - four_q_over_d * yb);
    // Back to the inertial frame: grad_x = R(psi) grad_x'.
    ax -= c * dxb - s * dyb;
    ay -= s * dxb + c * dyb;
    az -= ga * four_q_over_d * z;
  }

  // Circular speed of the axisymmetric part in the plane.
  double v_circ(double r) const { return std::sqrt(v0sq_ * r * r / (rt2_ + r * r)); }

 private:
  void to_bar(double x, double y, double t, double& xb, double& yb) const {
    const double c = std::cos(omega_b_ * t), s = std::sin(omega_b_ * t);
    xb = c * x + s * y;
    yb = -s * x + c * y;
  }

  double v0sq_, rt2_, rb2_, amp_, omega_b_, t_grow_;
};

}  // namespace mock::detail
