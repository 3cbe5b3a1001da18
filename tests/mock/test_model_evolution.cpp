// The built-in galaxy at a time t (mock/model_evolution.hpp): the patterns
// turned by their own pattern speeds, particles carried along the mean flow.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "mock/galaxy_model.hpp"
#include "mock/intrinsic_profiles.hpp"
#include "mock/model_evolution.hpp"
#include "twcore/units.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
constexpr double pi = std::numbers::pi;
using twcore::units::per_gyr_per_kms_per_kpc;

namespace {

mock::GalaxyModelParams params(long long n, double streaming = 0.0, bool spiral = false) {
  mock::GalaxyModelParams p;
  p.n_particles = n;
  p.seed = 9;
  p.bar_streaming = streaming;
  p.spiral.enabled = spiral;
  return p;
}

// The bar population's m = 2 sums in 1-kpc annuli from 1 to 4 kpc.
std::vector<mock::FourierAnnulus> bar_modes(const mock::ParticleSet& p) {
  mock::ParticleSet bar;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == 2) bar.push_back(p.x[i], p.y[i], p.z[i], p.vx[i], p.vy[i], p.vz[i], p.mass[i], 2);
  return mock::fourier_profile(bar, std::vector<double>{1.0, 2.0, 3.0, 4.0});
}

}  // namespace

TEST_CASE("model_at_time(0) is the realisation itself", "[model][evolution]") {
  const mock::GalaxyModel model(params(20000));
  const mock::ParticleSet p = model.sample();
  const mock::ParticleSet q = mock::model_at_time(model, p, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    CHECK(q.x[i] == p.x[i]);
    CHECK(q.y[i] == p.y[i]);
    CHECK(q.vx[i] == p.vx[i]);
  }
}

TEST_CASE("the bar pattern turns by Omega_b t and keeps its amplitude", "[model][evolution]") {
  const double eps = GENERATE(0.0, 1.0);  // circular streamlines (exact orbits) and radial streaming (RK4)
  INFO("bar_streaming " << eps);
  // RK4 steps cost ~100 field evaluations per particle here: fewer particles for it.
  const mock::GalaxyModel model(params(eps == 0.0 ? 300000 : 100000, eps));
  const mock::ParticleSet p = model.sample();
  const double t = 0.04;  // Gyr: the bar turns 1.5 rad, particles near the centre by more
  const mock::ParticleSet q = mock::model_at_time(model, p, t);
  const auto before = bar_modes(p), after = bar_modes(q);
  const double turn = model.params().omega_bar_kms_kpc * per_gyr_per_kms_per_kpc * t;
  for (std::size_t k = 0; k < after.size(); ++k) {
    INFO("annulus " << k);
    // The density at t is the pattern turned by Omega_b t: phi2 advances by
    // 2 Omega_b t and A2 is the model's, both within 4 of their errors.
    CHECK(std::fabs(mock::angle_difference(after[k].phi_rad[2], 2.0 * turn, 2.0 * pi)) <
          4.0 * after[k].phi2_err_rad);
    CHECK(std::fabs(after[k].a[2] - before[k].a[2]) < 4.0 * std::hypot(after[k].a2_err, before[k].a2_err));
    if (eps == 0.0) CHECK(after[k].n == before[k].n);  // circular streamlines: every R is kept
  }
  // Velocities: the mean field at the new place, at t, plus the particle's own random part.
  for (std::size_t i = 0; i < p.size(); i += 997) {
    double vx0 = 0.0, vy0 = 0.0, vx1 = 0.0, vy1 = 0.0;
    model.mean_velocity(p.x[i], p.y[i], vx0, vy0, 0);
    // Field at t: the t = 0 field turned with the pattern.
    const double c = std::cos(turn), s = std::sin(turn);
    const double xb = c * q.x[i] + s * q.y[i], yb = -s * q.x[i] + c * q.y[i];
    double ux = 0.0, uy = 0.0;
    model.mean_velocity(xb, yb, ux, uy, 0);
    vx1 = c * ux - s * uy;
    vy1 = s * ux + c * uy;
    // float storage: 1e-4 km/s of ~200 km/s.
    CHECK_THAT(q.vx[i] - vx1, WithinAbs(p.vx[i] - vx0, 2e-4 * 250.0));
    CHECK_THAT(q.vy[i] - vy1, WithinAbs(p.vy[i] - vy0, 2e-4 * 250.0));
    CHECK(q.z[i] == p.z[i]);
    CHECK(q.vz[i] == p.vz[i]);
  }
}

TEST_CASE("the Runge-Kutta path agrees with the exact orbits", "[model][evolution]") {
  // A streaming of 1e-12 takes the RK4 branch on flow lines that are circles
  // to 1e-12: its positions must match the exact solution's.
  const mock::GalaxyModel exact(params(5000, 0.0)), rk(params(5000, 1e-12));
  const mock::ParticleSet p = exact.sample();
  const mock::ParticleSet a = mock::model_at_time(exact, p, 0.3), b = mock::model_at_time(rk, p, 0.3);
  double worst = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    worst = std::max(worst, std::hypot(double(a.x[i]) - b.x[i], double(a.y[i]) - b.y[i]));
  // Steps of 0.01 rad: RK4's error per orbit ~1e-10 of R; float positions round at ~1e-6 kpc.
  CHECK(worst < 1e-5);
}

TEST_CASE("the spiral population turns at Omega_s", "[model][evolution]") {
  const mock::GalaxyModel model(params(400000, 0.0, true));
  const mock::ParticleSet p = model.sample();
  const double t = 0.08;
  const mock::ParticleSet q = mock::model_at_time(model, p, t);
  mock::ParticleSet arms0, arms1;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == 4) {
      arms0.push_back(p.x[i], p.y[i], 0.0f, 0.0f, 0.0f, 0.0f, p.mass[i], 4);
      arms1.push_back(q.x[i], q.y[i], 0.0f, 0.0f, 0.0f, 0.0f, q.mass[i], 4);
    }
  const std::vector<double> edges = {7.0, 9.0};
  const auto m0 = mock::fourier_profile(arms0, edges).front(),
             m1 = mock::fourier_profile(arms1, edges).front();
  const double turn = model.params().spiral.omega_kms_kpc * per_gyr_per_kms_per_kpc * t;
  CHECK(std::fabs(mock::angle_difference(m1.phi_rad[2] - m0.phi_rad[2], 2.0 * turn, 2.0 * pi)) <
        4.0 * std::hypot(m0.phi2_err_rad, m1.phi2_err_rad));
}

TEST_CASE("model_at_time rejects particles of other types", "[model][evolution][input]") {
  const mock::GalaxyModel model(params(100));
  mock::ParticleSet p = model.sample();
  p.type[7] = 1;
  CHECK_THROWS_WITH(mock::model_at_time(model, p, 0.1), Contains("particle 7 has type 1"));
}
