// The built-in galaxy at a time t: particles carried along the mean flow
// (model_evolution.hpp; docs/MODEL.md derives the orbit equation).
#include <algorithm>
#include <cmath>
#include <exception>
#include <string>

#include "mock/model_evolution.hpp"
#include "model/model_internal.hpp"
#include "twcore/error.hpp"
#include "twcore/units.hpp"

namespace mock {
namespace {

// Without radial streaming the pattern-frame flow is azimuthal,
// u_theta = (Omega_c - Omega_p) R / (1 + A cos 2chi), chi = theta - phi(R),
// so R is constant and (1 + A cos 2chi) dchi = (Omega_c - Omega_p) dt:
//   chi + (A/2) sin 2chi = chi0 + (A/2) sin 2chi0 + (Omega_c - Omega_p) t.
// The left side is increasing (A < 1) and within A/2 of chi: Newton's
// method safeguarded by that bracket.
double solve_chi(double rhs, double a) {
  double lo = rhs - 0.5 * a, hi = rhs + 0.5 * a, chi = rhs;
  for (int it = 0; it < 60; ++it) {
    const double f = chi + 0.5 * a * std::sin(2.0 * chi) - rhs;
    if (f == 0.0) break;
    (f > 0.0 ? hi : lo) = chi;
    double next = chi - f / (1.0 + a * std::cos(2.0 * chi));
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::fabs(next - chi) < 1.0e-15 * (1.0 + std::fabs(chi))) {
      chi = next;
      break;
    }
    chi = next;
  }
  return chi;
}

// Pattern-frame velocity of the population at (x, y) (its pattern at t = 0).
void frame_velocity(const detail::Population& pop, double x, double y, double& ux, double& uy) {
  pop.mean_velocity(x, y, ux, uy);
  ux += pop.pattern_speed() * y;  // minus Omega_p z x r
  uy -= pop.pattern_speed() * x;
}

// RK4 along the pattern-frame flow for tau (in kpc/(km/s)), steps of at most
// 0.01 rad of the local angular speed.
void advect_rk4(const detail::Population& pop, double& x, double& y, double tau) {
  double left = tau;
  for (int guard = 0; guard < 10000000 && left != 0.0; ++guard) {
    double ux = 0.0, uy = 0.0;
    frame_velocity(pop, x, y, ux, uy);
    const double r = std::max(std::hypot(x, y), 1.0e-3);
    const double rate = std::hypot(ux, uy) / r;
    double h = rate > 0.0 ? 0.01 / rate : std::fabs(left);
    h = std::min(h, std::fabs(left));
    if (left < 0.0) h = -h;
    double k1x = ux, k1y = uy, k2x, k2y, k3x, k3y, k4x, k4y;
    frame_velocity(pop, x + 0.5 * h * k1x, y + 0.5 * h * k1y, k2x, k2y);
    frame_velocity(pop, x + 0.5 * h * k2x, y + 0.5 * h * k2y, k3x, k3y);
    frame_velocity(pop, x + h * k3x, y + h * k3y, k4x, k4y);
    x += h * (k1x + 2.0 * k2x + 2.0 * k3x + k4x) / 6.0;
    y += h * (k1y + 2.0 * k2y + 2.0 * k3y + k4y) / 6.0;
    left -= h;
  }
}

}  // namespace

ParticleSet model_at_time(const GalaxyModel& model, const ParticleSet& in, double t_gyr) {
  twcore::require<twcore::ConfigError>(std::isfinite(t_gyr), "model_at_time: the time must be finite");
  const std::vector<detail::Population> pops = detail::make_populations(model.params());
  // Omega [km/s/kpc] * t [kpc/(km/s)] is an angle in radians.
  const double tau = t_gyr * twcore::units::per_gyr_per_kms_per_kpc;
  for (std::size_t i = 0; i < in.size(); ++i)
    if (in.type[i] != 2 && !(in.type[i] == 4 && pops.size() == 2))
      throw twcore::InputError("model_at_time: particle " + std::to_string(i) + " has type " +
                               std::to_string(in.type[i]) +
                               ": expected the model's populations (type 2 the bar" +
                               (pops.size() == 2 ? ", type 4 the spiral)" : "; the spiral is off)"));
  ParticleSet out = in;
  const auto n = static_cast<long long>(in.size());
  std::exception_ptr error;
#pragma omp parallel for schedule(static, 4096)
  for (long long ii = 0; ii < n; ++ii) {
    try {
      const auto i = static_cast<std::size_t>(ii);
      const detail::Population& pop = pops[in.type[i] == 2 ? 0 : 1];
      const double x0 = in.x[i], y0 = in.y[i];
      double vx0 = 0.0, vy0 = 0.0;
      pop.mean_velocity(x0, y0, vx0, vy0);
      // Pattern-frame position at t (the pattern frame coincides with the inertial one at t = 0).
      double x = x0, y = y0;
      const double r = std::hypot(x0, y0);
      const double a = pop.amplitude(r);
      const bool bar = pop.kind() == detail::Population::Kind::bar;
      const double eps = bar ? model.params().bar_streaming : model.params().spiral.streaming;
      if (r > 0.0 && (a == 0.0 || eps == 0.0)) {
        const double shift = a > 0.0 ? pop.phase(r) : 0.0;
        const double chi0 = std::atan2(y0, x0) - shift;
        const double rhs =
            chi0 + 0.5 * a * std::sin(2.0 * chi0) + (pop.omega_c(r) - pop.pattern_speed()) * tau;
        const double chi = a > 0.0 ? solve_chi(rhs, a) : rhs;
        x = r * std::cos(chi + shift);
        y = r * std::sin(chi + shift);
      } else if (r > 0.0) {
        advect_rk4(pop, x, y, tau);
      }
      double vx = 0.0, vy = 0.0;
      pop.mean_velocity(x, y, vx, vy);
      // Back to the inertial frame: the pattern has turned by Omega_p t.
      const double ang = pop.pattern_speed() * tau, c = std::cos(ang), s = std::sin(ang);
      out.x[i] = static_cast<float>(c * x - s * y);
      out.y[i] = static_cast<float>(s * x + c * y);
      out.vx[i] = static_cast<float>(c * vx - s * vy + (in.vx[i] - vx0));
      out.vy[i] = static_cast<float>(s * vx + c * vy + (in.vy[i] - vy0));
    } catch (...) {
#pragma omp critical(model_at_time_error)
      if (!error) error = std::current_exception();
    }
  }
  if (error) std::rethrow_exception(error);
  return out;
}

}  // namespace mock
