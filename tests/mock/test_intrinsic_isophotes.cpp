// The face-on image and the ellipse fits of its isophotes, against images
// whose isophotes are exact ellipses.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "mock/intrinsic_profiles.hpp"

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
constexpr double pi = std::numbers::pi;

namespace {

// exp(-m / h) with m^2 = u^2 + (v / q)^2, (u, v) the position in the frame
// turned by pa: every isophote is an ellipse of axis ratio q at pa.
mock::FaceOnImage elliptical_image(double q, double pa, int n, double half) {
  mock::FaceOnImage img;
  img.n = n;
  img.half_size_kpc = half;
  img.sigma.resize(static_cast<std::size_t>(n) * n);
  const double dx = img.pixel_kpc();
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = -half + (i + 0.5) * dx, y = -half + (j + 0.5) * dx;
      const double u = std::cos(pa) * x + std::sin(pa) * y, v = -std::sin(pa) * x + std::cos(pa) * y;
      img.sigma[static_cast<std::size_t>(j) * n + i] = std::exp(-std::hypot(u, v / q) / 1.5);
    }
  return img;
}

}  // namespace

TEST_CASE("isophote fits recover the ellipticity and position angle of exact elliptical isophotes",
          "[intrinsic][isophotes][analytic]") {
  const auto [q, pa] = GENERATE(std::pair{0.5, 0.4}, std::pair{0.8, -1.2}, std::pair{0.3, 1.5});
  INFO("q = " << q << ", pa = " << pa);
  const mock::FaceOnImage img = elliptical_image(q, pa, 256, 6.0);
  mock::IsophoteOptions o;
  o.sma_min_kpc = 0.5;
  o.sma_max_kpc = 4.0;
  o.sma_step_kpc = 0.5;
  o.ellipticity0 = 0.2;
  o.pa0_rad = 0.0;  // far from the truth: the fit must turn the ellipse
  const auto iso = mock::fit_isophotes(img, o);
  REQUIRE(iso.size() == 8);
  for (const auto& i : iso) {
    INFO("sma " << i.sma_kpc);
    CHECK(i.converged);
    // Bilinear interpolation of pixels 0.047 kpc on a profile of scale
    // 1.5 kpc leaves ~1e-4 relative errors in the samples; 5e-3 in eps and
    // 0.5 deg in pa are well above what that can shift.
    CHECK_THAT(i.ellipticity, WithinAbs(1.0 - q, 5e-3));
    CHECK_THAT(mock::angle_difference(i.pa_rad, pa, pi), WithinAbs(0.0, 0.5 * pi / 180.0));
    // Intensity exp(-a/h) of the isophote: bilinear interpolation is
    // worst near the cusp of exp(-m/h) at the centre (for q = 0.3 the
    // innermost ellipse's minor axis is 3 pixels), ~3e-3 there.
    CHECK_THAT(i.intensity, WithinRel(std::exp(-i.sma_kpc / 1.5), 5e-3));
    CHECK(i.gradient < 0.0);
  }
}

TEST_CASE("a round image gives round isophotes", "[intrinsic][isophotes][analytic]") {
  const mock::FaceOnImage img = elliptical_image(1.0, 0.0, 200, 5.0);
  mock::IsophoteOptions o;
  o.sma_min_kpc = 0.5;
  o.sma_max_kpc = 3.5;
  o.sma_step_kpc = 0.5;
  for (const auto& i : mock::fit_isophotes(img, o)) CHECK(i.ellipticity < 5e-3);
}

TEST_CASE("the face-on image conserves mass and puts it where the particles are", "[intrinsic][isophotes]") {
  mock::ParticleSet p;
  p.push_back(0.3f, -0.2f, 0.0f, 0.0f, 0.0f, 0.0f, 2.0f, 2);
  p.push_back(-1.1f, 0.7f, 0.5f, 0.0f, 0.0f, 0.0f, 3.0f, 2);
  p.push_back(9.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 1.0f, 2);  // off the image
  for (const double smooth : {0.0, 1.5}) {
    const mock::FaceOnImage img = mock::face_on_image(p, 2.0, 64, smooth);
    double mass = 0.0, mx = 0.0, my = 0.0;
    const double dx = img.pixel_kpc();
    for (int j = 0; j < img.n; ++j)
      for (int i = 0; i < img.n; ++i) {
        const double s = img.sigma[static_cast<std::size_t>(j) * img.n + i] * dx * dx;
        mass += s;
        mx += s * (-2.0 + (i + 0.5) * dx);
        my += s * (-2.0 + (j + 0.5) * dx);
      }
    // Cloud in cell keeps the mass and the centre of mass of each particle
    // (both well inside the image, where the 4-sigma smoothing kernel is whole).
    CHECK_THAT(mass, WithinRel(5.0, 1e-12));
    CHECK_THAT(mx / mass, WithinAbs((2.0 * 0.3 + 3.0 * -1.1) / 5.0, 1e-6));
    CHECK_THAT(my / mass, WithinAbs((2.0 * -0.2 + 3.0 * 0.7) / 5.0, 1e-6));
  }
}
