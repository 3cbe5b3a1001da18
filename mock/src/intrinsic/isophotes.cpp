// The face-on surface-density image and the ellipse fits of its isophotes
// (Jedrzejewski 1987, MNRAS 226, 747; the method of IRAF's Ellipse task,
// written here from the paper, with the centre held fixed).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "intrinsic/intrinsic_detail.hpp"
#include "mock/intrinsic_profiles.hpp"

namespace mock {

using detail::cat;

double FaceOnImage::sample(double x, double y) const {
  const double dx = pixel_kpc();
  if (n == 0 || !(dx > 0.0)) return 0.0;
  // Pixel centres at -L + (k + 1/2) dx: continuous index u = (x + L) / dx - 1/2.
  const double u = (x + half_size_kpc) / dx - 0.5, v = (y + half_size_kpc) / dx - 0.5;
  if (!(u >= 0.0 && v >= 0.0 && u <= n - 1 && v <= n - 1)) return 0.0;
  const int i = std::min(static_cast<int>(u), n - 2), j = std::min(static_cast<int>(v), n - 2);
  const double fu = u - i, fv = v - j;
  const auto at = [&](int a, int b) { return sigma[static_cast<std::size_t>(b) * n + a]; };
  return (1.0 - fv) * ((1.0 - fu) * at(i, j) + fu * at(i + 1, j)) +
         fv * ((1.0 - fu) * at(i, j + 1) + fu * at(i + 1, j + 1));
}

FaceOnImage face_on_image(const ParticleSet& p, double half_size_kpc, int n_pixels, double smoothing_pixels) {
  twcore::require<twcore::ConfigError>(std::isfinite(half_size_kpc) && half_size_kpc > 0.0,
                                       cat("face_on_image: half size ", half_size_kpc, " kpc: must be > 0"));
  twcore::require<twcore::ConfigError>(n_pixels >= 8 && n_pixels <= 8192,
                                       cat("face_on_image: ", n_pixels, " pixels: must be in [8, 8192]"));
  twcore::require<twcore::ConfigError>(
      std::isfinite(smoothing_pixels) && smoothing_pixels >= 0.0 && smoothing_pixels <= 0.1 * n_pixels,
      cat("face_on_image: smoothing ", smoothing_pixels, " pixels: must be in [0, n_pixels / 10]"));
  FaceOnImage img;
  img.n = n_pixels;
  img.half_size_kpc = half_size_kpc;
  const auto n = static_cast<std::size_t>(n_pixels);
  img.sigma.assign(n * n, 0.0);
  const double dx = img.pixel_kpc();
  // Cloud in cell: each particle's mass shared by the four nearest pixel centres.
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double u = (p.x[k] + half_size_kpc) / dx - 0.5, v = (p.y[k] + half_size_kpc) / dx - 0.5;
    if (!(u > -1.0 && v > -1.0 && u < n_pixels && v < n_pixels)) continue;
    const int i = static_cast<int>(std::floor(u)), j = static_cast<int>(std::floor(v));
    const double fu = u - i, fv = v - j, m = p.mass[k];
    const double w[2][2] = {{(1 - fu) * (1 - fv), fu * (1 - fv)}, {(1 - fu) * fv, fu * fv}};
    for (int b = 0; b < 2; ++b)
      for (int a = 0; a < 2; ++a) {
        const int ia = i + a, jb = j + b;
        if (ia >= 0 && jb >= 0 && ia < n_pixels && jb < n_pixels)
          img.sigma[static_cast<std::size_t>(jb) * n + static_cast<std::size_t>(ia)] += m * w[b][a];
      }
  }
  const double inv_area = 1.0 / (dx * dx);
  for (double& s : img.sigma) s *= inv_area;
  if (smoothing_pixels > 0.0) {
    // Separable Gaussian, truncated at 4 sigma and normalised; zero beyond the image.
    const int half = static_cast<int>(std::ceil(4.0 * smoothing_pixels));
    std::vector<double> kern(static_cast<std::size_t>(2 * half + 1));
    double sum = 0.0;
    for (int d = -half; d <= half; ++d)
      sum += kern[static_cast<std::size_t>(d + half)] =
          std::exp(-0.5 * d * d / (smoothing_pixels * smoothing_pixels));
    for (double& w : kern) w /= sum;
    std::vector<double> tmp(n * n, 0.0);
    for (int axis = 0; axis < 2; ++axis) {
      std::fill(tmp.begin(), tmp.end(), 0.0);
      for (int j = 0; j < n_pixels; ++j)
        for (int i = 0; i < n_pixels; ++i) {
          double acc = 0.0;
          for (int d = -half; d <= half; ++d) {
            const int ii = axis == 0 ? i + d : i, jj = axis == 0 ? j : j + d;
            if (ii < 0 || jj < 0 || ii >= n_pixels || jj >= n_pixels) continue;
            acc +=
                kern[static_cast<std::size_t>(d + half)] * img.sigma[static_cast<std::size_t>(jj) * n + ii];
          }
          tmp[static_cast<std::size_t>(j) * n + i] = acc;
        }
      img.sigma.swap(tmp);
    }
  }
  return img;
}

void IsophoteOptions::validate() const {
  twcore::require<twcore::ConfigError>(sma_min_kpc > 0.0 && sma_max_kpc >= sma_min_kpc && sma_step_kpc > 0.0,
                                       cat("isophotes: sma from ", sma_min_kpc, " to ", sma_max_kpc, " step ",
                                           sma_step_kpc, " kpc: expected 0 < min <= max and step > 0"));
  twcore::require<twcore::ConfigError>(
      ellipticity0 >= 0.0 && ellipticity0 < 0.95,
      cat("isophotes: ellipticity0 = ", ellipticity0, ": must be in [0, 0.95)"));
  twcore::require<twcore::ConfigError>(max_iterations >= 1, "isophotes: max_iterations must be >= 1");
  twcore::require<twcore::ConfigError>(convergence > 0.0, "isophotes: convergence must be > 0");
}

namespace {

// Intensity samples along an ellipse, uniform in the eccentric anomaly E,
// and their mean and sin 2E, cos 2E harmonics.
struct EllipseSample {
  double mean = 0.0, a2 = 0.0, b2 = 0.0, rms = 0.0;
};

EllipseSample sample_ellipse(const FaceOnImage& img, double sma, double eps, double pa) {
  const int n =
      std::clamp(static_cast<int>(std::lround(2.0 * std::numbers::pi * sma / img.pixel_kpc())), 64, 720);
  const double b = sma * (1.0 - eps), c = std::cos(pa), s = std::sin(pa);
  std::vector<double> values(static_cast<std::size_t>(n));
  EllipseSample out;
  for (int k = 0; k < n; ++k) {
    const double e = 2.0 * std::numbers::pi * k / n;
    const double u = sma * std::cos(e), v = b * std::sin(e);
    const double val = img.sample(c * u - s * v, s * u + c * v);
    values[static_cast<std::size_t>(k)] = val;
    out.mean += val;
    out.a2 += val * std::sin(2.0 * e);
    out.b2 += val * std::cos(2.0 * e);
  }
  out.mean /= n;
  out.a2 *= 2.0 / n;
  out.b2 *= 2.0 / n;
  double var = 0.0;
  for (const double v : values) var += (v - out.mean) * (v - out.mean);
  out.rms = std::sqrt(var / n);
  return out;
}

double wrap_pa(double pa) { return angle_difference(pa, 0.0, std::numbers::pi); }

}  // namespace

std::vector<Isophote> fit_isophotes(const FaceOnImage& img, const IsophoteOptions& o) {
  o.validate();
  std::vector<Isophote> out;
  double eps = o.ellipticity0, pa = wrap_pa(o.pa0_rad);
  for (double sma = o.sma_min_kpc; sma <= o.sma_max_kpc * (1.0 + 1.0e-9); sma += o.sma_step_kpc) {
    Isophote iso;
    iso.sma_kpc = sma;
    double best_score = std::numeric_limits<double>::infinity();
    double best_eps = eps, best_pa = pa;
    for (int it = 1; it <= o.max_iterations; ++it) {
      const EllipseSample here = sample_ellipse(img, sma, eps, pa);
      // The radial gradient along the semi-major axis, from an ellipse 10% larger.
      const EllipseSample outer = sample_ellipse(img, 1.1 * sma, eps, pa);
      const double g = (outer.mean - here.mean) / (0.1 * sma);
      iso.iterations = it;
      if (!(g < 0.0) || !(here.mean > 0.0)) break;  // no declining isophote to follow
      const double largest = std::max(std::fabs(here.a2), std::fabs(here.b2));
      // Score: the larger harmonic as a displacement (kpc); keep the best geometry.
      const double score = largest / std::fabs(g);
      if (score < best_score) {
        best_score = score;
        best_eps = eps;
        best_pa = pa;
        iso.intensity = here.mean;
        iso.gradient = g;
      }
      if (largest < o.convergence * here.rms || score < 1.0e-6 * sma) {
        iso.converged = true;
        break;
      }
      // Jedrzejewski (1987), Eqs. (7)-(8) in our notation: sin 2E (a2) moves the
      // position angle, cos 2E (b2) the ellipticity; the larger one is corrected.
      if (std::fabs(here.a2) >= std::fabs(here.b2)) {
        const double q = 1.0 - eps;
        double d = here.a2 * 2.0 * q / (sma * g * (q * q - 1.0));
        if (!std::isfinite(d)) d = 0.0;
        pa = wrap_pa(pa + std::clamp(d, -0.3, 0.3));
      } else {
        const double d = std::clamp(here.b2 * 2.0 * (1.0 - eps) / (sma * g), -0.1, 0.1);
        eps -= d;
        if (eps < 0.0) {  // the major axis is the other one
          eps = -eps;
          pa = wrap_pa(pa + 0.5 * std::numbers::pi);
        }
        eps = std::min(eps, 0.95);
      }
    }
    iso.ellipticity = best_eps;
    iso.pa_rad = best_pa;
    eps = best_eps;
    pa = best_pa;
    // No declining isophote here (a local bump, or beyond the image): skip it,
    // keeping the previous geometry for the next.
    if (best_score == std::numeric_limits<double>::infinity()) continue;
    out.push_back(iso);
  }
  return out;
}

}  // namespace mock
