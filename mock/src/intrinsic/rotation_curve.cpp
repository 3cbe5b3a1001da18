// Re, the rotation curve Omega_c(R) from the particles, and corotation.
#include <algorithm>
#include <cmath>
#include <utility>

#include "intrinsic/intrinsic_detail.hpp"
#include "mock/intrinsic_profiles.hpp"

namespace mock {

using detail::cat;

double cylindrical_mass_radius(const ParticleSet& p, double fraction) {
  twcore::require<twcore::ConfigError>(
      fraction > 0.0 && fraction <= 1.0,
      cat("cylindrical_mass_radius: fraction ", fraction, ": must be in (0, 1]"));
  std::vector<std::pair<float, float>> rm(p.size());
  double total = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    rm[i] = {p.x[i] * p.x[i] + p.y[i] * p.y[i], p.mass[i]};
    total += p.mass[i];
  }
  twcore::require<twcore::InputError>(total > 0.0, "projected radius: the particles have zero total mass");
  std::sort(rm.begin(), rm.end());
  double cum = 0.0;
  for (const auto& [r2, m] : rm) {
    cum += m;
    if (cum >= fraction * total) return std::sqrt(static_cast<double>(r2));
  }
  return std::sqrt(static_cast<double>(rm.back().first));
}

double projected_half_mass_radius(const ParticleSet& p) { return cylindrical_mass_radius(p, 0.5); }

std::vector<RotationAnnulus> rotation_curve(const ParticleSet& p, std::span<const double> edges,
                                            bool asymmetric_drift) {
  detail::check_edges(edges, "rotation_curve");
  struct Sums {
    double m = 0, m2 = 0, mr = 0, mvp = 0, mvp2 = 0, mvr = 0, mvr2 = 0;
    std::size_t n = 0;
  };
  std::vector<Sums> sums(edges.size() - 1);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double x = p.x[i], y = p.y[i], r = std::hypot(x, y);
    const std::size_t k = detail::annulus_of(edges, r);
    if (k >= sums.size() || !(r > 0.0)) continue;
    const double m = p.mass[i];
    const double vp = (x * p.vy[i] - y * p.vx[i]) / r, vr = (x * p.vx[i] + y * p.vy[i]) / r;
    Sums& s = sums[k];
    s.m += m;
    s.m2 += m * m;
    s.mr += m * r;
    s.mvp += m * vp;
    s.mvp2 += m * vp * vp;
    s.mvr += m * vr;
    s.mvr2 += m * vr * vr;
    ++s.n;
  }
  std::vector<RotationAnnulus> out(sums.size());
  for (std::size_t k = 0; k < sums.size(); ++k) {
    const Sums& s = sums[k];
    RotationAnnulus& a = out[k];
    a.r_inner_kpc = edges[k];
    a.r_outer_kpc = edges[k + 1];
    a.n = s.n;
    a.r_mean_kpc = s.m > 0.0 ? s.mr / s.m : 0.5 * (edges[k] + edges[k + 1]);
    if (!(s.m > 0.0)) continue;
    a.v_phi_kms = s.mvp / s.m;
    a.sigma_phi_kms = std::sqrt(std::max(0.0, s.mvp2 / s.m - a.v_phi_kms * a.v_phi_kms));
    const double vr = s.mvr / s.m;
    a.sigma_r_kms = std::sqrt(std::max(0.0, s.mvr2 / s.m - vr * vr));
    const double n_eff = s.m * s.m / s.m2;  // Kish's effective number for unequal masses
    a.v_phi_err_kms = n_eff > 1.0 ? a.sigma_phi_kms / std::sqrt(n_eff - 1.0) : 0.0;
    a.v_c_kms = a.v_phi_kms;
  }
  if (asymmetric_drift) {
    // v_c^2 = v_phi^2 + sigma_phi^2 - sigma_R^2 (1 + dln(Sigma sigma_R^2)/dlnR), the
    // logarithmic slope by central differences over the neighbouring annuli.
    const auto log_term = [&](std::size_t k) {
      const double area = edges[k + 1] * edges[k + 1] - edges[k] * edges[k];
      return std::log(sums[k].m / area * out[k].sigma_r_kms * out[k].sigma_r_kms);
    };
    for (std::size_t k = 1; k + 1 < out.size(); ++k) {
      if (out[k - 1].n < 2 || out[k].n < 2 || out[k + 1].n < 2 || !(out[k - 1].sigma_r_kms > 0.0) ||
          !(out[k + 1].sigma_r_kms > 0.0))
        continue;
      const double slope = (log_term(k + 1) - log_term(k - 1)) /
                           (std::log(out[k + 1].r_mean_kpc) - std::log(out[k - 1].r_mean_kpc));
      const double vc2 = out[k].v_phi_kms * out[k].v_phi_kms + out[k].sigma_phi_kms * out[k].sigma_phi_kms -
                         out[k].sigma_r_kms * out[k].sigma_r_kms * (1.0 + slope);
      if (vc2 > 0.0 && std::isfinite(vc2)) out[k].v_c_kms = std::sqrt(vc2);
    }
  }
  for (RotationAnnulus& a : out) {
    if (!(a.r_mean_kpc > 0.0)) continue;
    a.omega_c_kms_kpc = a.v_c_kms / a.r_mean_kpc;
    a.omega_c_err_kms_kpc = a.v_phi_err_kms / a.r_mean_kpc;
  }
  return out;
}

std::optional<Corotation> corotation_radius(const std::vector<RotationAnnulus>& curve, double omega,
                                            double omega_err, std::size_t min_particles) {
  std::optional<std::size_t> prev;
  for (std::size_t k = 0; k < curve.size(); ++k) {
    const RotationAnnulus& a = curve[k];
    if (a.n < std::max<std::size_t>(min_particles, 2)) continue;
    if (a.omega_c_kms_kpc < omega) {
      if (!prev) return std::nullopt;  // Omega_c below Omega_p already in the innermost usable annulus
      const RotationAnnulus& b = curve[*prev];
      const double slope = (a.omega_c_kms_kpc - b.omega_c_kms_kpc) / (a.r_mean_kpc - b.r_mean_kpc);
      const double t = (omega - b.omega_c_kms_kpc) / (a.omega_c_kms_kpc - b.omega_c_kms_kpc);
      Corotation c;
      c.r_kpc = b.r_mean_kpc + t * (a.r_mean_kpc - b.r_mean_kpc);
      const double curve_err = (1.0 - t) * b.omega_c_err_kms_kpc + t * a.omega_c_err_kms_kpc;
      c.r_err_kpc = std::hypot(omega_err, curve_err) / std::fabs(slope);
      return c;
    }
    prev = k;
  }
  return std::nullopt;
}

}  // namespace mock
