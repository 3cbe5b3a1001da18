// The response galaxy (response_model.hpp; docs/MODEL.md): initial tracer
// disk, bar growth and leapfrog integration, one particle at a time.
#include "mock/response_model.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <string>

#include "mock/galaxy_model.hpp"
#include "model/rng.hpp"
#include "response/bar_potential.hpp"
#include "twcore/error.hpp"
#include "twcore/units.hpp"

namespace mock {
namespace {

constexpr long long kBlock = 1024;
constexpr std::uint8_t kTypeDisk = 2;
constexpr double kGyr = twcore::units::per_gyr_per_kms_per_kpc;  // 1 Gyr in kpc / (km/s)

struct State {
  double x, y, z, vx, vy, vz;
};

// Initial conditions: an exponential disk (R from Gamma(2, h), truncated at
// r_max), sech^2(z/z0) thickness, on circular orbits of the axisymmetric
// potential with epicyclic dispersions sigma_R = dispersion_kms,
// sigma_phi = sigma_R kappa / (2 Omega), sigma_z = nu z0 (the vertical
// frequency at the plane). Not an exact equilibrium; the integration
// phase-mixes it.
State initial_state(const GalaxyModelParams& p, detail::BlockRng& rng) {
  const double h = p.scale_length_kpc;
  double r = 0.0;
  do {
    r = -h * std::log(rng.uniform() * rng.uniform());
  } while (r > p.r_max_kpc);
  const double theta = 2.0 * twcore::units::pi * rng.uniform();
  const double z = p.scale_height_kpc * std::atanh(2.0 * rng.uniform() - 1.0);
  const double v0 = p.v_flat_kms, rt2 = p.r_turn_kpc * p.r_turn_kpc;
  const double d = r * r + rt2;
  const double vc = v0 * r / std::sqrt(d);
  const double omega = v0 / std::sqrt(d);
  const double kappa = v0 * std::sqrt(2.0 * r * r + 4.0 * rt2) / d;
  const double nu = v0 / std::sqrt(d);
  double g1 = 0.0, g2 = 0.0, g3 = 0.0, g4 = 0.0;
  rng.normal_pair(g1, g2);
  rng.normal_pair(g3, g4);
  const double sigma_r = p.dispersion_kms;
  const double v_r = sigma_r * g1;
  const double v_t = vc + sigma_r * kappa / (2.0 * omega) * g2;
  const double c = std::cos(theta), s = std::sin(theta);
  return {r * c, r * s, z, v_r * c - v_t * s, v_r * s + v_t * c, nu * p.scale_height_kpc * g3};
}

// Leapfrog (kick-drift-kick) of one particle from t0 to t1 in n equal steps,
// in the inertial frame with the rotating, growing potential. One force
// evaluation per step: the closing half-kick's acceleration opens the next.
// The bar angle's cosine and sine advance by rotation (a rounding drift of
// ~1e-16 per step, against two trigonometric calls per step).
void integrate(const detail::BarPotential& pot, State& s, double t0, double t1, long long n) {
  if (n <= 0 || t1 <= t0) return;
  const double dt = (t1 - t0) / static_cast<double>(n);
  const double cd = std::cos(pot.omega_b() * dt), sd = std::sin(pot.omega_b() * dt);
  double c = std::cos(pot.omega_b() * t0), sn = std::sin(pot.omega_b() * t0);
  double ax = 0.0, ay = 0.0, az = 0.0;
  pot.acceleration(s.x, s.y, s.z, c, sn, pot.growth(t0), ax, ay, az);
  for (long long k = 1; k <= n; ++k) {
    s.vx += 0.5 * dt * ax;
    s.vy += 0.5 * dt * ay;
    s.vz += 0.5 * dt * az;
    s.x += dt * s.vx;
    s.y += dt * s.vy;
    s.z += dt * s.vz;
    const double c_next = c * cd - sn * sd;
    sn = sn * cd + c * sd;
    c = c_next;
    pot.acceleration(s.x, s.y, s.z, c, sn, pot.growth(t0 + dt * static_cast<double>(k)), ax, ay, az);
    s.vx += 0.5 * dt * ax;
    s.vy += 0.5 * dt * ay;
    s.vz += 0.5 * dt * az;
  }
}

void store(const State& s, double c, double sn, float mass, ParticleSet& out, std::size_t k) {
  // Rotate by -angle (c = cos, sn = sin of the angle) into the output frame.
  out.x[k] = static_cast<float>(c * s.x + sn * s.y);
  out.y[k] = static_cast<float>(-sn * s.x + c * s.y);
  out.z[k] = static_cast<float>(s.z);
  out.vx[k] = static_cast<float>(c * s.vx + sn * s.vy);
  out.vy[k] = static_cast<float>(-sn * s.vx + c * s.vy);
  out.vz[k] = static_cast<float>(s.vz);
  out.mass[k] = mass;
  out.type[k] = kTypeDisk;
}

}  // namespace

ResponseModel::ResponseModel(const GalaxyModelParams& params) : params_(params) {
  params_.validate("model");
  if (params_.kind != ModelKind::response)
    throw twcore::ConfigError("ResponseModel: model.kind must be response");
}

ParticleSet ResponseModel::sample() const { return std::move(sample_at({0.0}).front()); }

std::vector<ParticleSet> ResponseModel::sample_at(const std::vector<double>& later_gyr) const {
  for (std::size_t k = 0; k < later_gyr.size(); ++k) {
    // <= 100 Gyr, as grow_gyr and settle_gyr: the step counts stay small integers.
    if (!(std::isfinite(later_gyr[k]) && later_gyr[k] >= 0.0 && later_gyr[k] <= 100.0 &&
          (k == 0 || later_gyr[k] >= later_gyr[k - 1])))
      throw twcore::ConfigError(
          "ResponseModel::sample_at: times after the end must be in [0, 100] Gyr and "
          "ascending; got " +
          std::to_string(later_gyr[k]) + " Gyr at index " + std::to_string(k));
  }
  const GalaxyModelParams& p = params_;
  const detail::BarPotential pot(p);
  const long long n = p.n_particles;
  const double t_end = (p.response.grow_gyr + p.response.settle_gyr) * kGyr;
  // The output frame turns with the bar at t_end: bar along +x then.
  const double frame = p.omega_bar_kms_kpc * t_end;
  const double fc = std::cos(frame), fs = std::sin(frame);
  const float mass = static_cast<float>(p.disk_mass_msun / static_cast<double>(n));
  const double two_pi = 2.0 * twcore::units::pi;
  std::vector<ParticleSet> out(later_gyr.size());
  for (auto& set : out) set.resize(static_cast<std::size_t>(n));

  std::exception_ptr error;
  const long long n_blocks = (n + kBlock - 1) / kBlock;
#pragma omp parallel for schedule(dynamic, 1)
  for (long long b = 0; b < n_blocks; ++b) {
    try {
      detail::BlockRng rng(p.seed, 7, static_cast<std::uint64_t>(b));  // stream 7: the response galaxy
      for (long long i = b * kBlock; i < std::min(n, (b + 1) * kBlock); ++i) {
        State s = initial_state(p, rng);
        // Step: a fraction of the circular period at half the starting
        // radius (orbits in the bar dive inward), never below that at the
        // centre, 2 pi r_turn / v_flat.
        const double r_half = 0.5 * std::hypot(s.x, s.y);
        const double period =
            two_pi * std::sqrt(r_half * r_half + p.r_turn_kpc * p.r_turn_kpc) / p.v_flat_kms;
        const double dt = period / p.response.steps_per_orbit;
        integrate(pot, s, 0.0, t_end, static_cast<long long>(std::ceil(t_end / dt - 1e-9)));
        double t = t_end;
        for (std::size_t k = 0; k < later_gyr.size(); ++k) {
          const double t_next = t_end + later_gyr[k] * kGyr;
          integrate(pot, s, t, t_next, static_cast<long long>(std::ceil((t_next - t) / dt - 1e-9)));
          t = t_next;
          store(s, fc, fs, mass, out[k], static_cast<std::size_t>(i));
        }
      }
    } catch (...) {
#pragma omp critical(mock_response_sample_error)
      if (!error) error = std::current_exception();
    }
  }
  if (error) std::rethrow_exception(error);
  return out;
}

double ResponseModel::potential(double x, double y, double z) const {
  GalaxyModelParams grown = params_;
  grown.response.grow_gyr = 0.0;  // fully grown at t = 0, bar along +x
  return detail::BarPotential(grown).potential(x, y, z, 0.0);
}

double ResponseModel::jacobi_energy(double x, double y, double z, double vx, double vy, double vz,
                                    double bar_angle_rad) const {
  // Into the bar frame (rotation preserves v^2 and x v_y - y v_x).
  const double c = std::cos(bar_angle_rad), s = std::sin(bar_angle_rad);
  const double xb = c * x + s * y, yb = -s * x + c * y;
  return 0.5 * (vx * vx + vy * vy + vz * vz) + potential(xb, yb, z) -
         params_.omega_bar_kms_kpc * (x * vy - y * vx);
}

ParticleSet sample_builtin_galaxy(const GalaxyModelParams& params) {
  if (params.kind == ModelKind::response) return ResponseModel(params).sample();
  return GalaxyModel(params).sample();
}

}  // namespace mock
