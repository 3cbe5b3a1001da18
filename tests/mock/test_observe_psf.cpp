// PSF kernels and the FFT convolver: normalisation, FWHM, FFT vs direct
// convolution, fused convolution + rebinning, caching and threads.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "mock/psf.hpp"
#include "mock/psf_convolver.hpp"
#include "mock/rebin.hpp"

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using namespace mock;

namespace {

PsfOptions make_psf(PsfType type, double fwhm, double beta = 4.765) {
  PsfOptions p;
  p.type = type;
  p.fwhm_arcsec = fwhm;
  p.beta = beta;
  return p;
}

twcore::Image random_image(int nx, int ny, unsigned seed, double offset = 0.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  twcore::Image im(nx, ny);
  for (double& v : im.values()) v = u(rng) + offset;
  return im;
}

// Brute-force linear convolution, output the size of the input.
twcore::Image direct(const twcore::Image& in, const PsfKernel& k) {
  twcore::Image out(in.nx(), in.ny());
  const int h = k.half_width;
  for (int y = 0; y < in.ny(); ++y) {
    for (int x = 0; x < in.nx(); ++x) {
      double s = 0.0;
      for (int dy = -h; dy <= h; ++dy) {
        for (int dx = -h; dx <= h; ++dx) {
          const int sx = x - dx, sy = y - dy;
          if (sx >= 0 && sx < in.nx() && sy >= 0 && sy < in.ny()) s += k(dx, dy) * in(sx, sy);
        }
      }
      out(x, y) = s;
    }
  }
  return out;
}

double max_abs(const twcore::Image& im) {
  double m = 0.0;
  for (const double v : im.values()) m = std::max(m, std::fabs(v));
  return m;
}

// FWHM (in pixels) of an image peaked at (cx, cy), from the half-maximum
// crossing along +x, linearly interpolated.
double measured_fwhm(const twcore::Image& im, int cx, int cy) {
  const double half = 0.5 * im(cx, cy);
  for (int x = cx; x + 1 < im.nx(); ++x) {
    if (im(x + 1, cy) < half) {
      const double f = (im(x, cy) - half) / (im(x, cy) - im(x + 1, cy));
      return 2.0 * (x - cx + f);
    }
  }
  return 0.0;
}

ConvolverOptions fast_plans() {
  ConvolverOptions o;
  o.measure = false;  // many shapes: estimate plans are made in microseconds
  return o;
}

}  // namespace

TEST_CASE("PSF kernels are even and sum to 1", "[analytic][psf]") {
  for (const PsfType t : {PsfType::gaussian, PsfType::moffat, PsfType::manga}) {
    const PsfKernel k = make_psf_kernel(make_psf(t, 1.3), 0.08);
    double sum = 0.0;
    for (const double v : k.values) sum += v;
    // Normalised by construction: the sum of ~10^4 positive terms rounds at ~1e-15.
    CHECK_THAT(sum, WithinAbs(1.0, 1e-13));
    CHECK(k(3, -2) == k(-3, 2));
    CHECK(k(5, 1) == k(-5, 1));
    CHECK(k(0, 0) > k(1, 0));
    // The kernel reaches where the profile is 1e-6 of its peak.
    CHECK(k.half_width == static_cast<int>(std::ceil(psf_radius_arcsec(make_psf(t, 1.3)) / 0.08)));
  }
  const PsfKernel id = make_psf_kernel(make_psf(PsfType::gaussian, 0.0), 0.08);
  CHECK(id.values == std::vector<double>{1.0});
  CHECK(psf_is_identity(make_psf(PsfType::none, 2.0)));
}

TEST_CASE("MaNGA double Gaussian: s = FWHM / 1.05 gives the requested FWHM", "[analytic][psf]") {
  // Solving 0.9 exp(-4 ln2 u^2) + 0.1 exp(-ln2 u^2) = 1/2 gives FWHM / s = 1.0519...
  CHECK_THAT(1.0 / manga_fwhm_factor(), WithinAbs(1.05, 0.003));
  const PsfOptions p = make_psf(PsfType::manga, 2.0);
  CHECK_THAT(psf_profile(p, 1.0), WithinAbs(0.5, 1e-12));
  CHECK_THAT(psf_profile(make_psf(PsfType::moffat, 2.0), 1.0), WithinAbs(0.5, 1e-12));
  CHECK_THAT(psf_profile(make_psf(PsfType::gaussian, 2.0), 1.0), WithinAbs(0.5, 1e-12));
}

TEST_CASE("a point mass convolved gives the PSF with the requested FWHM", "[analytic][psf]") {
  PsfConvolver conv(fast_plans());
  const double pixel = 0.04;
  for (const PsfType t : {PsfType::gaussian, PsfType::moffat, PsfType::manga}) {
    for (const double fwhm : {1.0, 2.0}) {
      const PsfOptions p = make_psf(t, fwhm);
      const PsfKernel& k = *conv.kernel(p, pixel);
      const int n = 2 * k.half_width + 21;
      const int c = n / 2;
      twcore::Image im(n, n);
      im(c, c) = 3.0;
      twcore::Image* maps[] = {&im};
      conv.convolve(k, maps);
      CHECK_THAT(im(c + 4, c - 7), WithinAbs(3.0 * k(4, -7), 1e-14));
      double total = 0.0;
      for (const double v : im.values()) total += v;
      CHECK_THAT(total, WithinRel(3.0, 1e-12));  // the whole kernel lies inside the map
      // Pixel integration and linear interpolation shift the half-maximum
      // crossing by O((pixel / FWHM)^2) ~ 4e-4 of the FWHM at worst here.
      CHECK_THAT(measured_fwhm(im, c, c) * pixel, WithinRel(fwhm, 1e-3));
    }
  }
}

TEST_CASE("FFT convolution equals direct convolution on odd grids", "[differential][psf]") {
  PsfConvolver conv(fast_plans());
  struct Case {
    int nx, ny;
    double fwhm_pix;
  };
  for (const Case cs :
       {Case{37, 29, 3.0}, Case{21, 45, 6.5}, Case{15, 13, 8.0}}) {  // last: kernel wider than the map
    for (const PsfType type : {PsfType::gaussian, PsfType::moffat, PsfType::manga}) {
      const PsfKernel k = make_psf_kernel(make_psf(type, cs.fwhm_pix), 1.0);
      const twcore::Image a0 = random_image(cs.nx, cs.ny, 1), b0 = random_image(cs.nx, cs.ny, 2, 0.5),
                          c0 = random_image(cs.nx, cs.ny, 3);
      twcore::Image a = a0, b = b0, c = c0;
      twcore::Image* maps[] = {&a, &b, &c};  // a pair (packed complex) and a single (r2c)
      conv.convolve(k, maps);
      const twcore::Image da = direct(a0, k), db = direct(b0, k), dc = direct(c0, k);
      // Double-precision FFT rounding is ~1e-16 x log N of the largest value;
      // any wrap-around would be O(1).
      const double tol = 1e-10 * max_abs(db);
      for (std::size_t i = 0; i < a.size(); ++i) {
        REQUIRE_THAT(a.values()[i], WithinAbs(da.values()[i], tol));
        REQUIRE_THAT(b.values()[i], WithinAbs(db.values()[i], tol));
        REQUIRE_THAT(c.values()[i], WithinAbs(dc.values()[i], tol));
      }
    }
  }
}

TEST_CASE("fused convolution + rebinning equals convolution then block sums", "[differential][psf]") {
  PsfConvolver conv(fast_plans());
  for (const int ratio : {1, 3, 4}) {
    const PsfKernel k = make_psf_kernel(make_psf(PsfType::moffat, 5.0, 3.0), 1.0);
    const int h = k.half_width;
    const int nsp = 7, margin = h + 2;
    const int n = ratio * nsp + 2 * margin + 1;  // odd, window off-centre by one pixel
    const twcore::Image a0 = random_image(n, n + 2, 4), b0 = random_image(n, n + 2, 5),
                        c0 = random_image(n, n + 2, 6);
    twcore::Image a = a0, b = b0, c = c0;
    twcore::Image* maps[] = {&a, &b, &c};
    conv.convolve(k, maps);
    const BlockWindow w{ratio, margin, margin + 1, nsp, nsp + 1};
    const twcore::Image* in[] = {&a0, &b0, &c0};
    const auto fused = conv.convolve_rebin(k, in, w);
    REQUIRE(fused.size() == 3);
    const twcore::Image* full[] = {&a, &b, &c};
    for (int m = 0; m < 3; ++m) {
      const twcore::Image ref = rebin_block(*full[m], ratio, w.x0, w.y0, w.nx, w.ny);
      const double tol = 1e-12 * max_abs(ref) * ratio * ratio;  // FFT rounding, as above
      for (std::size_t i = 0; i < ref.size(); ++i)
        REQUIRE_THAT(fused[m].values()[i], WithinAbs(ref.values()[i], tol));
    }
  }
}

TEST_CASE("the convolver caches plans and kernel transforms", "[property][psf]") {
  PsfConvolver conv(fast_plans());
  const auto k1 = conv.kernel(make_psf(PsfType::gaussian, 2.0), 0.08);
  const auto k2 = conv.kernel(make_psf(PsfType::gaussian, 2.0), 0.08);
  CHECK(k1.get() == k2.get());
  twcore::Image a(151, 151), b(151, 151);
  a(75, 75) = 1.0;
  twcore::Image* maps[] = {&a, &b};
  conv.convolve(*k1, maps);
  const std::size_t plans = conv.n_cached_plans(), transforms = conv.n_cached_transforms();
  conv.convolve(*k1, maps);
  CHECK(conv.n_cached_plans() == plans);
  CHECK(conv.n_cached_transforms() == transforms);
  CHECK(transforms == 1);
}

TEST_CASE("concurrent convolutions from several threads equal serial ones", "[property][psf]") {
  PsfConvolver conv(fast_plans());
  const PsfKernel k = make_psf_kernel(make_psf(PsfType::manga, 9.0), 1.0);
  const int nmaps = 8;
  std::vector<twcore::Image> serial, threaded;
  for (int m = 0; m < nmaps; ++m) serial.push_back(random_image(61, 61, 10 + m));
  threaded = serial;
  for (int m = 0; m < nmaps; m += 2) {
    twcore::Image* maps[] = {&serial[m], &serial[m + 1]};
    conv.convolve(k, maps);
  }
  omp_set_num_threads(2);
#pragma omp parallel for schedule(dynamic, 1)
  for (int m = 0; m < nmaps; m += 2) {
    twcore::Image* maps[] = {&threaded[m], &threaded[m + 1]};
    conv.convolve(k, maps);
  }
  for (int m = 0; m < nmaps; ++m) CHECK(serial[m].values()[100] == threaded[m].values()[100]);
  for (int m = 0; m < nmaps; ++m) {
    bool same = true;
    for (std::size_t i = 0; i < serial[m].size(); ++i)
      same = same && serial[m].values()[i] == threaded[m].values()[i];
    CHECK(same);
  }
}

TEST_CASE("FFTW threads (fftw3_omp) give the single-thread result", "[property][psf]") {
  ConvolverOptions threaded = fast_plans();
  threaded.fft_threads = 2;
  PsfConvolver one(fast_plans()), two(threaded);
  const PsfKernel k = make_psf_kernel(make_psf(PsfType::gaussian, 7.0), 1.0);
  const twcore::Image a0 = random_image(201, 181, 30), b0 = random_image(201, 181, 31);
  twcore::Image a1 = a0, b1 = b0, a2 = a0, b2 = b0;
  twcore::Image* m1[] = {&a1, &b1};
  twcore::Image* m2[] = {&a2, &b2};
  one.convolve(k, m1);
  two.convolve(k, m2);
  // Threaded FFTW may split the transform differently: equal to rounding.
  const double tol = 1e-12 * max_abs(a1);
  for (std::size_t i = 0; i < a1.size(); ++i) {
    REQUIRE_THAT(a2.values()[i], WithinAbs(a1.values()[i], tol));
    REQUIRE_THAT(b2.values()[i], WithinAbs(b1.values()[i], tol));
  }
  CHECK_NOTHROW(PsfConvolver(ConvolverOptions{true, 0}));  // 0: OpenMP's default (mock/threads.hpp)
  CHECK_THROWS_WITH(PsfConvolver(ConvolverOptions{true, -1}), Catch::Contains("fft_threads = -1"));
}
