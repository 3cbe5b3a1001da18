// bench_observe: timings of the mock observation engine (docs/PERFORMANCE.md,
// "Mock observation"). Median of repeated runs after a warm-up.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "mock/cube.hpp"
#include "mock/observe.hpp"
#include "mock/photometry.hpp"
#include "mock/rebin.hpp"
#include "pipelines/particle_resampling.hpp"
#include "twcore/tw_method.hpp"

using namespace mock;

namespace {

// Minimum wall time and minimum process CPU time of repeated runs (the
// least disturbed by other jobs on a shared machine), after a warm-up
// (plans, transforms, page faults). Printed as "wall / cpu".
std::string timing(const std::function<void()>& f, int reps) {
  f();
  double wall = 1e300, cpu = 1e300;
  for (int r = 0; r < reps; ++r) {
    timespec c0{}, c1{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c0);
    const auto a = std::chrono::steady_clock::now();
    f();
    wall = std::min(wall,
                    std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count());
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c1);
    cpu = std::min(cpu, (c1.tv_sec - c0.tv_sec) * 1e3 + (c1.tv_nsec - c0.tv_nsec) * 1e-6);
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%8.2f / %8.2f ms", wall, cpu);
  return buf;
}

// Exponential disk (scale length 1.9 kpc, sech^2-like thickness), flat rotation.
ParticleSet disk(std::size_t n) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  ParticleSet p;
  p.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = -1.9 * std::log((1.0 - u(rng)) * (1.0 - u(rng))), a = 2.0 * 3.141592653589793 * u(rng);
    const double x = r * std::cos(a), y = r * std::sin(a), v = 220.0 * r / std::sqrt(r * r + 2.25);
    p.push_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(0.2 * g(rng)),
                static_cast<float>(-v * std::sin(a) + 30.0 * g(rng)),
                static_cast<float>(v * std::cos(a) + 30.0 * g(rng)), static_cast<float>(20.0 * g(rng)),
                4.25e4f, 2);
  }
  return p;
}

}  // namespace

int main() {
  std::printf("times: best wall / best process CPU of repeated runs\n");
  const ParticleSet p = disk(1000000);
  ObservationOptions opt;  // paper defaults: 2 arcsec Gaussian, 0.4 arcsec spaxels, 100 Mpc
  const FineGrid grid = make_fine_grid(opt);
  std::printf("fine grid %d^2 (%d x %d spaxels + %d margin), 1e6 particles\n", grid.n_fine(), grid.n_spaxels,
              grid.n_spaxels, grid.margin_spaxels);
  const ViewParams view{45.0, 45.0, 90.0, 0.0};
  Projector proj;
  FineMaps fine;
  for (const int threads : {1, 2}) {
    omp_set_num_threads(threads);
    for (const DepositScheme s : {DepositScheme::ngp, DepositScheme::cic}) {
      for (const bool v2 : {false, true}) {
        const std::string t = timing([&] { proj.project(p, view, grid, s, v2, fine); }, 15);
        std::printf("projection + deposit  %s%s  %d thread(s):      %s\n",
                    s == DepositScheme::ngp ? "NGP" : "CIC", v2 ? " +V^2" : "     ", threads, t.c_str());
      }
    }
  }
  omp_set_num_threads(1);
  proj.project(p, view, grid, DepositScheme::ngp, false, fine);
  // The campaign default (FFTW_ESTIMATE: the same plans in every run) and
  // the opt-in --fft-measure (FFTW_MEASURE: chosen by timing), same shapes.
  PsfConvolver estimate({false, 1}), conv({true, 1});
  const auto k = conv.kernel(opt.psf, grid.fine_pixel_arcsec());
  const int o = grid.fov_origin_fine();
  const BlockWindow w{grid.ratio, o, o, grid.n_spaxels, grid.n_spaxels};
  const twcore::Image* pair[] = {&fine.sigma, &fine.vsigma};
  std::printf(
      "2 arcsec Gaussian kernel %d^2, padded FFT %d^2 (fused), %d^2 (full)\n", k->size(),
      PsfConvolver::padded_size(grid.n_fine(), o, grid.ratio * grid.n_spaxels, k->half_width, grid.ratio),
      PsfConvolver::padded_size(grid.n_fine(), 0, grid.n_fine(), k->half_width, 1));
  for (PsfConvolver* c : {&estimate, &conv}) {
    const char* plans = c == &conv ? "MEASURE " : "ESTIMATE";
    const auto kc = c->kernel(opt.psf, grid.fine_pixel_arcsec());
    std::printf("PSF + rebin of Sigma and V Sigma (fused, 1 thread, FFTW_%s):  %s\n", plans,
                timing([&] { c->convolve_rebin(*kc, pair, w); }, 15).c_str());
    twcore::Image a = fine.sigma, b = fine.vsigma;
    twcore::Image* both[] = {&a, &b};
    std::printf("PSF of Sigma and V Sigma, full fine maps (1 thread, FFTW_%s): %s\n", plans,
                timing([&] { c->convolve(*kc, both); }, 15).c_str());
    twcore::Image* one[] = {&a};
    std::printf("PSF of one map, full fine map, r2c (1 thread, FFTW_%s):       %s\n", plans,
                timing([&] { c->convolve(*kc, one); }, 15).c_str());
  }
  std::printf("rebin_block of two fine maps (1 thread):             %s\n",
              timing(
                  [&] {
                    rebin_block(fine.sigma, grid.ratio, o, o, grid.n_spaxels, grid.n_spaxels);
                    rebin_block(fine.vsigma, grid.ratio, o, o, grid.n_spaxels, grid.n_spaxels);
                  },
                  15)
                  .c_str());
  for (const int threads : {1, 2}) {
    omp_set_num_threads(threads);
    std::printf("full view: observe() NGP, 2 arcsec, %d thread(s):   %s\n", threads,
                timing([&] { observe(p, view, opt, conv, proj); }, 9).c_str());
  }
  {
    // A campaign's view, observed (noise on, as campaigns default) and
    // measured, without and with the default error bars (issue 28): the
    // particle jackknife (linear, or re-observed) and the map noise, and
    // the thin-disk check, which is a consistency check, not an error bar.
    ObservationOptions noisy = opt;
    noisy.noise.enabled = true;
    const auto shared = std::make_shared<const ParticleSet>(p);
    pipelines::ParticleResampler resampler;
    struct Case {
      const char* name;
      int groups, n_monte_carlo;
      bool thin_disk;
      twcore::ParticleResampling resampling;
    };
    const Case cases[] = {
        {"no error bars, no thin-disk check", 0, 0, false, twcore::ParticleResampling::linear},
        {"no error bars (thin-disk check on)", 0, 0, true, twcore::ParticleResampling::linear},
        {"default error bars (linear) + thin-disk", 16, 20, true, twcore::ParticleResampling::linear},
        {"default error bars, no thin-disk check", 16, 20, false, twcore::ParticleResampling::linear},
        {"reobserve error bars + thin-disk", 16, 20, true, twcore::ParticleResampling::reobserve},
    };
    for (const int threads : {1, 2}) {
      omp_set_num_threads(threads);
      for (const Case& c : cases) {
        twcore::TwOptions tw;
        tw.phi_bar_deg = view.phi_bar_deg;
        tw.uncertainty.particle_groups = c.groups;
        tw.uncertainty.n_monte_carlo = c.n_monte_carlo;
        tw.uncertainty.thin_disk_check = c.thin_disk;
        tw.uncertainty.resampling = c.resampling;
        const pipelines::TaskObservation task{&view, &grid, &noisy, &estimate, nullptr, nullptr};
        const std::string t = timing(
            [&] {
              twcore::MapSet maps = observe(p, view, noisy, estimate, proj);
              apply_photometry(maps, noisy.noise);
              const auto rs = resampler.resamplings(shared, task, tw.uncertainty, tw.methods);
              (void)twcore::measure_tw(maps, tw, rs);
            },
            9);
        std::printf("view + TW, %-40s %d thread(s): %s\n", c.name, threads, t.c_str());
      }
    }
  }
  opt.cube.enabled = true;
  for (const int threads : {1, 2}) {
    omp_set_num_threads(threads);
    CubeStats st;
    const std::string t =
        timing([&] { observe_cube(p, view, grid, opt.deposit, opt.cube, opt.psf, conv, &st); }, 3);
    std::printf("LOSVD cube (%d channels of %.0f km/s), %d thread(s): %s\n", opt.cube.n_channels(),
                opt.cube.channel_kms, threads, t.c_str());
  }
  return 0;
}
