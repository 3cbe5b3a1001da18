// The built-in galaxy's disk-plane fields: the continuity equation for a
// pattern turning at its own speed (per population and in total), the mass
// normalisation, the rotation curve and the parameter checks.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "mock/galaxy_model.hpp"
#include "twcore/error.hpp"
#include "twcore/units.hpp"

namespace {

using Catch::Matchers::Contains;
using Catch::Matchers::WithinRel;
constexpr double pi = twcore::units::pi;

mock::GalaxyModelParams spiral_params() {
  mock::GalaxyModelParams p;
  p.spiral.enabled = true;
  return p;
}

// Residual of d(Sigma)/dt + div(Sigma v) at (x, y) by central differences,
// relative to the size of its terms. d(Sigma)/dt at t = 0 is -Omega_p
// dSigma/dtheta for each population; for the total (population -1), the sum
// over populations with their own pattern speeds.
double continuity_residual(const mock::GalaxyModel& m, int population, double x, double y,
                           double omega_shift = 0.0) {
  const double h = 1.0e-4;  // kpc: truncation error ~ (h/R)^2 ~ 1e-8, roundoff ~ eps R / h ~ 1e-11
  auto flux = [&](double px, double py, double& fx, double& fy) {
    double vx = 0.0, vy = 0.0;
    m.mean_velocity(px, py, vx, vy, population);
    const double s = m.surface_density(px, py, population);
    fx = s * vx;
    fy = s * vy;
  };
  double fxp, fyp, fxm, fym, dummy;
  flux(x + h, y, fxp, dummy);
  flux(x - h, y, fxm, dummy);
  const double dfx_dx = (fxp - fxm) / (2.0 * h);
  flux(x, y + h, dummy, fyp);
  flux(x, y - h, dummy, fym);
  const double dfy_dy = (fyp - fym) / (2.0 * h);
  double dsigma_dt = 0.0, scale_t = 0.0;
  const int first = population < 0 ? 0 : population;
  const int last = population < 0 ? m.n_populations() - 1 : population;
  for (int p = first; p <= last; ++p) {
    const double ds_dx = (m.surface_density(x + h, y, p) - m.surface_density(x - h, y, p)) / (2.0 * h);
    const double ds_dy = (m.surface_density(x, y + h, p) - m.surface_density(x, y - h, p)) / (2.0 * h);
    const double ds_dtheta = x * ds_dy - y * ds_dx;
    const double term = -(m.pattern_speed(p) + omega_shift) * ds_dtheta;
    dsigma_dt += term;
    scale_t += std::fabs(term);
  }
  const double scale = std::fabs(dfx_dx) + std::fabs(dfy_dy) + scale_t;
  return std::fabs(dsigma_dt + dfx_dx + dfy_dy) / scale;
}

// Worst relative residual over a polar grid of points through the bar, the
// arms and the outer disk (radii 0.25 + 0.37 k kept 0.02 kpc or more away
// from the kinks of the amplitude tapers at 4, 4.6, 5, 8 and 12 kpc, and
// from the truncation, where the second derivative jumps).
double worst_residual(const mock::GalaxyModel& m, int population, double omega_shift = 0.0) {
  double worst = 0.0;
  for (double r = 0.25; r < 19.0; r += 0.37) {
    for (int k = 0; k < 17; ++k) {
      const double t = 2.0 * pi * (k + 0.31) / 17.0;
      worst =
          std::max(worst, continuity_residual(m, population, r * std::cos(t), r * std::sin(t), omega_shift));
    }
  }
  return worst;
}

}  // namespace

TEST_CASE("bar population satisfies the continuity equation at Omega_b", "[analytic][property]") {
  const mock::GalaxyModel m{mock::GalaxyModelParams{}};
  REQUIRE(m.n_populations() == 1);
  // 1e-6: the finite-difference error is ~1e-8 (see continuity_residual).
  CHECK(worst_residual(m, 0) < 1.0e-6);
  CHECK(worst_residual(m, -1) < 1.0e-6);
  // The test can fail: the same field is not conserved for a pattern turning
  // 5 km/s/kpc faster.
  CHECK(worst_residual(m, 0, 5.0) > 1.0e-3);
}

TEST_CASE("spiral population satisfies its own continuity equation at Omega_s", "[analytic][property]") {
  const mock::GalaxyModel m{spiral_params()};
  REQUIRE(m.n_populations() == 2);
  CHECK(m.pattern_speed(1) == 20.7);
  // Same 1e-6 bound: the residual is finite-difference error only.
  CHECK(worst_residual(m, 0) < 1.0e-6);
  CHECK(worst_residual(m, 1) < 1.0e-6);
  CHECK(worst_residual(m, -1) < 1.0e-6);  // total: bar at Omega_b plus spiral at Omega_s
  CHECK(worst_residual(m, 1, 5.0) > 1.0e-3);
}

TEST_CASE("with radial streaming the continuity equation still holds", "[analytic][property]") {
  mock::GalaxyModelParams p = spiral_params();
  p.bar_streaming = 1.0;
  p.spiral.streaming = 1.5;
  const mock::GalaxyModel m{p};
  // Same 1e-6 bound: the residual is finite-difference error only.
  CHECK(worst_residual(m, 0) < 1.0e-6);
  CHECK(worst_residual(m, 1) < 1.0e-6);
  CHECK(worst_residual(m, -1) < 1.0e-6);
  CHECK(worst_residual(m, 0, 5.0) > 1.0e-3);
  // Streaming is radial: inward between the bar's major and minor axes
  // (prograde motion from the bar end, inside corotation), outward beyond.
  const double r = 2.3, t = 0.25 * pi;
  double vx = 0.0, vy = 0.0;
  m.mean_velocity(r * std::cos(t), r * std::sin(t), vx, vy, 0);
  const double v_r = vx * std::cos(t) + vy * std::sin(t);
  CHECK(v_r < -5.0);
  m.mean_velocity(r * std::cos(-t), r * std::sin(-t), vx, vy, 0);
  CHECK(vx * std::cos(-t) + vy * std::sin(-t) > 5.0);
  // Without streaming the flow is circular.
  const mock::GalaxyModel circular{spiral_params()};
  circular.mean_velocity(r * std::cos(t), r * std::sin(t), vx, vy, 0);
  CHECK_THAT(vx * std::cos(t) + vy * std::sin(t), Catch::Matchers::WithinAbs(0.0, 1.0e-12));
}

TEST_CASE("the outer m = 2 co-rotates with the bar: continuity at Omega_b, with and without streaming",
          "[analytic][property]") {
  for (const double eps : {0.0, 1.0}) {
    mock::GalaxyModelParams p = spiral_params();
    p.outer_m2.amplitude = 0.35;  // configs/paper/convergence.yaml
    p.bar_streaming = eps;
    const mock::GalaxyModel m{p};
    CAPTURE(eps);
    // Same 1e-6 bound as above: finite-difference error only.
    CHECK(worst_residual(m, 0) < 1.0e-6);
    CHECK(worst_residual(m, -1) < 1.0e-6);
    CHECK(worst_residual(m, 0, 5.0) > 1.0e-3);
  }
  // The m = 2 now reaches 8 kpc, aligned with the bar: at 6 kpc the density
  // along the bar axis over that across it is (1 + A)/(1 - A), A = 0.35
  // sin^2(pi (6 - 4)/4) = 0.35, and beyond 8 kpc the disk is axisymmetric.
  mock::GalaxyModelParams p;
  p.outer_m2.amplitude = 0.35;
  const mock::GalaxyModel m{p};
  CHECK_THAT(m.surface_density(6.0, 0.0) / m.surface_density(0.0, 6.0), WithinRel(1.35 / 0.65, 1e-12));
  CHECK_THAT(m.surface_density(8.5, 0.0) / m.surface_density(0.0, 8.5), WithinRel(1.0, 1e-12));
  // Mass is unchanged: the m = 2 term integrates to zero over theta.
  const mock::GalaxyModel plain{mock::GalaxyModelParams{}};
  CHECK_THAT(m.surface_density(6.0, 0.0) + m.surface_density(0.0, 6.0),
             WithinRel(plain.surface_density(6.0, 0.0) + plain.surface_density(0.0, 6.0), 1e-12));
}

TEST_CASE("surface density integrates to the disk mass, split by population", "[analytic]") {
  const mock::GalaxyModel m{spiral_params()};
  // Polar midpoint rule: 4000 radial x 256 azimuthal cells (the m = 2 terms
  // integrate to zero exactly over the uniform azimuths); radial midpoint
  // error ~ (dR/h)^2 / 24 ~ 1e-7.
  const int nr = 4000, nt = 256;
  const double r_max = m.params().r_max_kpc;
  const double dr = r_max / nr, dt = 2.0 * pi / nt;
  double mass[2] = {0.0, 0.0};
  for (int ir = 0; ir < nr; ++ir) {
    const double r = (ir + 0.5) * dr;
    for (int it = 0; it < nt; ++it) {
      const double t = (it + 0.5) * dt;
      for (int p = 0; p < 2; ++p)
        mass[p] += m.surface_density(r * std::cos(t), r * std::sin(t), p) * r * dr * dt;
    }
  }
  const double f = m.params().spiral.mass_fraction;
  CHECK_THAT(mass[0], WithinRel(m.params().disk_mass_msun * (1.0 - f), 1.0e-6));
  CHECK_THAT(mass[1], WithinRel(m.params().disk_mass_msun * f, 1.0e-6));
  CHECK(m.surface_density(r_max + 0.1, 0.0) == 0.0);  // truncated beyond r_max
}

TEST_CASE("defaults: corotation at 1.2 bar lengths and a bar that looks like a bar", "[analytic]") {
  const mock::GalaxyModel m{mock::GalaxyModelParams{}};
  const auto& p = m.params();
  // Outside the bar the field is circular: v/R = Omega_c(R).
  const double r_cr = 1.2 * p.bar_half_length_kpc;
  double vx = 0.0, vy = 0.0;
  m.mean_velocity(0.0, r_cr, vx, vy);
  CHECK(vy == 0.0);
  // 1e-3: the defaults (v_flat = 220, r_turn = 2.5) put corotation at 5.521 kpc.
  CHECK_THAT(-vx / r_cr, WithinRel(p.omega_bar_kms_kpc, 1.0e-3));
  // Along the bar the density exceeds the perpendicular direction, and the
  // contrast vanishes beyond the bar.
  const double r = 0.5 * p.bar_half_length_kpc;
  CHECK_THAT(m.surface_density(r, 0.0) / m.surface_density(0.0, r),
             WithinRel((1.0 + p.bar_amplitude) / (1.0 - p.bar_amplitude), 1.0e-12));
  const double r_out = 1.01 * p.bar_half_length_kpc;
  CHECK(m.surface_density(r_out, 0.0) == m.surface_density(0.0, r_out));
  // Stars are slower where they crowd (bar ends, inside corotation).
  double vx_end = 0.0, vy_end = 0.0, vx_side = 0.0, vy_side = 0.0;
  m.mean_velocity(r, 0.0, vx_end, vy_end);
  m.mean_velocity(0.0, r, vx_side, vy_side);
  CHECK(vy_end < -vx_side);
}

TEST_CASE("spiral arms trail for a positive pitch angle", "[analytic]") {
  const mock::GalaxyModel m{spiral_params()};
  // Azimuth of the density maximum of the spiral population at two radii.
  auto ridge = [&](double r) {
    double best = -1.0, at = 0.0;
    for (int k = 0; k < 3600; ++k) {
      const double t = pi * k / 3600.0;  // m = 2: half a turn suffices
      const double s = m.surface_density(r * std::cos(t), r * std::sin(t), 1);
      if (s > best) {
        best = s;
        at = t;
      }
    }
    return at;
  };
  // Rotation is counterclockwise, so a trailing arm's azimuth decreases
  // outward: psi(R) = -ln(R/R0)/tan p; between 7 and 7.5 kpc that is -0.19 rad.
  const double expected = -std::log(7.5 / 7.0) / std::tan(twcore::units::deg_to_rad(20.0));
  double d = ridge(7.5) - ridge(7.0);
  if (d > pi / 2.0) d -= pi;
  if (d < -pi / 2.0) d += pi;
  CHECK_THAT(d, Catch::Matchers::WithinAbs(expected, 2.0 * pi / 3600.0));  // one search step
}

TEST_CASE("invalid parameters are rejected with the key, the value and the rule", "[input]") {
  auto expect_error = [](auto modify, const std::string& fragment) {
    mock::GalaxyModelParams p;
    modify(p);
    CHECK_THROWS_WITH(mock::GalaxyModel{p}, Contains(fragment));
    CHECK_THROWS_AS(mock::GalaxyModel{p}, twcore::ConfigError);
  };
  expect_error([](auto& p) { p.bar_amplitude = 1.0; }, "model.bar_amplitude = 1: must be in [0, 1)");
  expect_error([](auto& p) { p.bar_amplitude = std::nan(""); }, "model.bar_amplitude = nan");
  expect_error([](auto& p) { p.n_particles = 0; }, "model.n_particles = 0: must be in [1, 10000000000]");
  expect_error([](auto& p) { p.disk_mass_msun = -1.0; }, "model.disk_mass_msun = -1: must be > 0");
  expect_error([](auto& p) { p.scale_length_kpc = 0.0; }, "model.scale_length_kpc = 0");
  expect_error([](auto& p) { p.scale_height_kpc = -0.1; }, "model.scale_height_kpc = -0.1");
  expect_error([](auto& p) { p.r_turn_kpc = 0.0; }, "model.r_turn_kpc = 0");
  expect_error([](auto& p) { p.dispersion_kms = -3.0; }, "model.dispersion_kms = -3");
  expect_error([](auto& p) { p.bar_half_length_kpc = 0.0; }, "model.bar_half_length_kpc = 0");
  expect_error([](auto& p) { p.spiral.pitch_deg = 90.0; }, "model.spiral.pitch_deg = 90");
  expect_error([](auto& p) { p.spiral.amplitude = 1.5; }, "model.spiral.amplitude = 1.5");
  expect_error([](auto& p) { p.spiral.mass_fraction = 0.0; }, "model.spiral.mass_fraction = 0");
  expect_error([](auto& p) { p.spiral.r_outer_kpc = 4.0; },
               "model.spiral.r_outer_kpc = 4: must be > r_inner_kpc = 5");
  expect_error(
      [](auto& p) {
        p.spiral.enabled = true;
        p.n_particles = 1;
      },
      "model.n_particles = 1: must be >= 2 when model.spiral.enabled");
  expect_error([](auto& p) { p.bar_streaming = INFINITY; }, "model.bar_streaming = inf: must be finite");
  expect_error(
      [](auto& p) {
        p.bar_streaming = 1.0;
        p.r_max_kpc = 4.0;
      },
      "model.bar_half_length_kpc = 4.6: must be <= r_max_kpc = 4 when bar_streaming != 0");
  expect_error(
      [](auto& p) {
        p.spiral.enabled = true;
        p.spiral.streaming = 1.0;
        p.r_max_kpc = 10.0;
      },
      "model.spiral.r_outer_kpc = 12: must be <= model.r_max_kpc = 10");
  expect_error([](auto& p) { p.outer_m2.amplitude = 0.5; },
               "model.outer_m2.amplitude = 0.5: must be < 1 - bar_amplitude = 0.4 where it overlaps the bar");
  expect_error([](auto& p) { p.outer_m2.r_outer_kpc = 3.0; },
               "model.outer_m2.r_outer_kpc = 3: must be > r_inner_kpc = 4");
  expect_error(
      [](auto& p) {
        p.outer_m2.amplitude = 0.3;
        p.bar_streaming = 1.0;
        p.r_max_kpc = 7.0;
      },
      "model.outer_m2.r_outer_kpc = 8: must be <= model.r_max_kpc = 7 when bar_streaming != 0");
  // Beyond the bar the outer m = 2 alone bounds A(R).
  mock::GalaxyModelParams outer;
  outer.outer_m2.amplitude = 0.9;
  outer.outer_m2.r_inner_kpc = 4.6;
  CHECK_NOTHROW(mock::GalaxyModel{outer});
  // A scale height of 0 (razor-thin) is allowed.
  mock::GalaxyModelParams thin;
  thin.scale_height_kpc = 0.0;
  CHECK_NOTHROW(mock::GalaxyModel{thin});
}

TEST_CASE("population indices are checked", "[input]") {
  const mock::GalaxyModel m{mock::GalaxyModelParams{}};
  CHECK_THROWS_AS(m.surface_density(1.0, 0.0, 1), twcore::ConfigError);
  CHECK_THROWS_WITH(m.pattern_speed(-1), Contains("population = -1"));
  CHECK_THROWS_WITH(m.analytic_maps(mock::ViewParams{}, mock::AnalyticGrid{}, 1),
                    Contains("model.spiral.enabled is false"));
}
