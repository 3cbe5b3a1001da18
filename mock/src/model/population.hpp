#pragma once
// One population of the built-in galaxy: an exponential disk with an m = 2
// perturbation turning rigidly at its own pattern speed Omega_p
// (docs/MODEL.md derives all of this).
//
// Density, co-rotating frame:  Sigma = Sigma0(R) [1 + A(R) cos 2 chi],  chi = theta - phi(R).
// Steady continuity in the frame turning at Omega_p, div(Sigma u) = 0 with
// u = v - Omega_p z x r, holds for any stream function Psi:
//   Sigma u_R = (1/R) dPsi/dtheta,   Sigma u_theta = -dPsi/dR.
// We take Psi = Psi0(R) + Sigma0(R) q(R) cos 2 chi with
//   -Psi0' = Sigma0 (Omega_c - Omega_p) R              (the circular flow; q = 0 is the
//                                                        recipe v_R = 0 of the brief)
//   q = eps A R^2 (Omega_c - Omega_p) / 2              (eps = streaming: radial
//                                                        streaming along the pattern)
// so that, dividing by Sigma,
//   u_R     = -eps A R (Omega_c - Omega_p) sin 2chi / (1 + A cos 2chi)
//   u_theta = [(Omega_c - Omega_p) R - (q' - q/h) cos 2chi - 2 q phi' sin 2chi] / (1 + A cos 2chi).
// Psi's m = 2 part vanishes outside the amplitude taper, so full-slit TW
// integrals are unchanged by eps; with eps = 0 the rotating-frame flux is
// azimuthal and axisymmetric in size, and TW is exact on every slit.
#include <cmath>

#include "mock/galaxy_model_params.hpp"
#include "twcore/units.hpp"

namespace mock::detail {

class Population {
 public:
  enum class Kind { bar, spiral };

  // The bar population carries disk mass * (1 - spiral fraction) (all of it
  // without the spiral); the spiral population the rest.
  Population(const GalaxyModelParams& p, Kind kind) : kind_(kind) {
    const double h = p.scale_length_kpc;
    const double xmax = p.r_max_kpc / h;
    // Mass of an exponential disk truncated at r_max: 2 pi Sigma_c h^2 norm.
    const double norm = 1.0 - (1.0 + xmax) * std::exp(-xmax);
    const double fraction = p.spiral.enabled ? p.spiral.mass_fraction : 0.0;
    mass_ = p.disk_mass_msun * (kind == Kind::bar ? 1.0 - fraction : fraction);
    sigma_c_ = mass_ / (2.0 * twcore::units::pi * h * h * norm);
    inv_h_ = 1.0 / h;
    r_max_ = p.r_max_kpc;
    v_flat_ = p.v_flat_kms;
    r_turn2_ = p.r_turn_kpc * p.r_turn_kpc;
    if (kind == Kind::bar) {
      omega_p_ = p.omega_bar_kms_kpc;
      amp_ = p.bar_amplitude;
      streaming_ = p.bar_streaming;
      r_in_ = 0.0;
      r_out_ = p.bar_half_length_kpc;
      amp2_ = p.outer_m2.amplitude;
      r2_in_ = p.outer_m2.r_inner_kpc;
      r2_out_ = p.outer_m2.r_outer_kpc;
    } else {
      omega_p_ = p.spiral.omega_kms_kpc;
      amp_ = p.spiral.amplitude;
      streaming_ = p.spiral.streaming;
      r_in_ = p.spiral.r_inner_kpc;
      r_out_ = p.spiral.r_outer_kpc;
      r0_ = p.spiral.r0_kpc;
      inv_tan_pitch_ = 1.0 / std::tan(twcore::units::deg_to_rad(p.spiral.pitch_deg));
    }
    k_taper_ = twcore::units::pi / (r_out_ - r_in_);
    k2_taper_ = twcore::units::pi / (r2_out_ - r2_in_);
  }

  Kind kind() const { return kind_; }
  double mass() const { return mass_; }
  double pattern_speed() const { return omega_p_; }

  // Axisymmetric part (Msun/kpc^2); zero beyond the truncation radius.
  double sigma0(double r) const { return r <= r_max_ ? sigma_c_ * std::exp(-r * inv_h_) : 0.0; }
  // Circular angular velocity of the rotation curve (km/s/kpc); finite at R = 0.
  double omega_c(double r) const { return v_flat_ / std::sqrt(r * r + r_turn2_); }
  // A(R): a sin^2 bump vanishing (with its slope) at r_in and r_out, so the
  // m = 2 term is smooth everywhere (~R^2 near the centre for the bar); for
  // the bar, plus the optional outer m = 2 bump (model.outer_m2).
  double amplitude(double r) const {
    return bump(r, amp_, r_in_, r_out_, k_taper_) + bump(r, amp2_, r2_in_, r2_out_, k2_taper_);
  }
  // dA/dR (the streaming term needs it).
  double amplitude_slope(double r) const {
    return bump_slope(r, amp_, r_in_, r_out_, k_taper_) + bump_slope(r, amp2_, r2_in_, r2_out_, k2_taper_);
  }
  // phi(R): the azimuth of the density maximum. Bar: along +x. Spiral: a
  // logarithmic spiral, phi = -ln(R/R0) / tan p (trailing for p > 0 and
  // rotation along +z). Only called where amplitude(R) > 0, so R > 0.
  double phase(double r) const { return kind_ == Kind::bar ? 0.0 : -std::log(r / r0_) * inv_tan_pitch_; }

  // A(R) cos 2(theta - phi(R)), pattern at t = 0.
  double m2_polar(double r, double theta) const {
    const double a = amplitude(r);
    if (a == 0.0) return 0.0;
    return a * std::cos(2.0 * (theta - phase(r)));
  }
  double sigma_polar(double r, double theta) const { return sigma0(r) * (1.0 + m2_polar(r, theta)); }
  double sigma(double x, double y) const { return sigma_polar(std::hypot(x, y), std::atan2(y, x)); }

  // Inertial-frame mean velocity (v_R, v_theta) at (R, theta), t = 0.
  void mean_velocity_polar(double r, double theta, double& v_r, double& v_theta) const {
    const double dw = omega_c(r) - omega_p_;
    const double a = amplitude(r);
    if (a == 0.0) {  // circular rotation outside the perturbation
      v_r = 0.0;
      v_theta = omega_c(r) * r;
      return;
    }
    const double chi2 = 2.0 * (theta - phase(r));
    const double c = std::cos(chi2), s = std::sin(chi2);
    const double inv = 1.0 / (1.0 + a * c);
    double u_t = dw * r;
    v_r = 0.0;
    if (streaming_ != 0.0) {
      // q = eps A R^2 dw / 2 and its derivative; Sigma0'/Sigma0 = -1/h.
      const double da = amplitude_slope(r);
      const double domega_c = -omega_c(r) * r / (r * r + r_turn2_);
      const double q = 0.5 * streaming_ * a * r * r * dw;
      const double dq = 0.5 * streaming_ * (da * r * r * dw + 2.0 * a * r * dw + a * r * r * domega_c);
      // 2 q phi': bar phi' = 0; spiral phi' = -1 / (R tan p), so 2 q phi' = -eps A R dw / tan p.
      const double two_q_dphi = kind_ == Kind::bar ? 0.0 : -streaming_ * a * r * dw * inv_tan_pitch_;
      u_t -= (dq - q * inv_h_) * c + two_q_dphi * s;
      v_r = -streaming_ * a * r * dw * s * inv;
    }
    v_theta = omega_p_ * r + u_t * inv;
  }
  void mean_velocity(double x, double y, double& vx, double& vy) const {
    const double r = std::hypot(x, y);
    if (r == 0.0) {
      vx = vy = 0.0;
      return;
    }
    double v_r = 0.0, v_t = 0.0;
    mean_velocity_polar(r, std::atan2(y, x), v_r, v_t);
    const double c = x / r, s = y / r;
    vx = v_r * c - v_t * s;
    vy = v_r * s + v_t * c;
  }

 private:
  static double bump(double r, double amp, double r_in, double r_out, double k) {
    if (amp == 0.0 || r <= r_in || r >= r_out) return 0.0;
    const double s = std::sin(k * (r - r_in));
    return amp * s * s;
  }
  static double bump_slope(double r, double amp, double r_in, double r_out, double k) {
    if (amp == 0.0 || r <= r_in || r >= r_out) return 0.0;
    return amp * k * std::sin(2.0 * k * (r - r_in));  // d/dR of amp sin^2(k (R - r_in))
  }

  Kind kind_;
  double mass_ = 0.0;
  double sigma_c_ = 0.0;
  double inv_h_ = 1.0;
  double r_max_ = 0.0;
  double v_flat_ = 0.0;
  double r_turn2_ = 1.0;
  double omega_p_ = 0.0;
  double amp_ = 0.0;
  double streaming_ = 0.0;
  double r_in_ = 0.0;
  double r_out_ = 1.0;
  double k_taper_ = 1.0;
  double amp2_ = 0.0;  // outer m = 2 of the bar population (model.outer_m2)
  double r2_in_ = 0.0;
  double r2_out_ = 1.0;
  double k2_taper_ = 1.0;
  double r0_ = 1.0;
  double inv_tan_pitch_ = 0.0;
};

}  // namespace mock::detail
