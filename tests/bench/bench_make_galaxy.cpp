// Times GalaxyModel::sample() for the default 1e6-particle model (and with
// the spiral population) on 1 and 2 OpenMP threads, and analytic_maps() on
// the default grid; best of 5 runs. And ResponseModel::sample() (1e5).
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>

#include "mock/galaxy_model.hpp"
#include "mock/response_model.hpp"

namespace {

struct Timing {
  double wall = 1.0e30;  // best wall-clock time
  double cpu = 1.0e30;   // process CPU time of that run (all threads): robust on a shared machine
};

Timing best_seconds(const mock::GalaxyModel& model, int threads, int repeats) {
  omp_set_num_threads(threads);
  Timing best;
  for (int r = 0; r < repeats; ++r) {
    const std::clock_t c0 = std::clock();
    const auto t0 = std::chrono::steady_clock::now();
    const auto particles = model.sample();
    const auto t1 = std::chrono::steady_clock::now();
    const std::clock_t c1 = std::clock();
    if (particles.size() != static_cast<std::size_t>(model.params().n_particles)) return Timing{};
    const double wall = std::chrono::duration<double>(t1 - t0).count();
    if (wall < best.wall) best = {wall, static_cast<double>(c1 - c0) / CLOCKS_PER_SEC};
  }
  return best;
}

}  // namespace

int main() {
  mock::GalaxyModelParams bar;
  mock::GalaxyModelParams spiral;
  spiral.spiral.enabled = true;
  std::printf("bench_make_galaxy: GalaxyModel::sample(), %lld particles, best of 5\n", bar.n_particles);
  for (const auto& [name, params] : {std::pair{"bar", bar}, std::pair{"bar+spiral", spiral}}) {
    const mock::GalaxyModel model{params};
    for (const int threads : {1, 2}) {
      const Timing t = best_seconds(model, threads, 5);
      std::printf("  %-11s threads=%d  wall %.3f s (%.0f ns/particle)  cpu %.3f s\n", name, threads, t.wall,
                  t.wall * 1.0e9 / static_cast<double>(params.n_particles), t.cpu);
    }
  }
  // Analytic maps of the same model: the default 101 x 101 grid, 4 x 4 sub-pixels.
  const mock::GalaxyModel model{spiral};
  for (const int threads : {1, 2}) {
    omp_set_num_threads(threads);
    double best = 1.0e30;
    for (int r = 0; r < 5; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      const auto maps = model.analytic_maps(mock::ViewParams{}, mock::AnalyticGrid{});
      const auto t1 = std::chrono::steady_clock::now();
      if (maps.nx() != 101) return 1;
      best = std::min(best, std::chrono::duration<double>(t1 - t0).count());
    }
    std::printf("  analytic_maps 101x101 x16, bar+spiral, threads=%d  %.4f s\n", threads, best);
  }
  // The response galaxy (orbit integration, 2 Gyr): 1e5 particles, best of
  // 2; the cost is linear in the particle count (1e6: x10).
  mock::GalaxyModelParams response;
  response.kind = mock::ModelKind::response;
  response.n_particles = 100000;
  const mock::ResponseModel orbits{response};
  for (const int threads : {1, 2}) {
    omp_set_num_threads(threads);
    Timing best;
    for (int r = 0; r < 2; ++r) {
      const std::clock_t c0 = std::clock();
      const auto t0 = std::chrono::steady_clock::now();
      const auto particles = orbits.sample();
      const auto t1 = std::chrono::steady_clock::now();
      if (particles.size() != 100000) return 1;
      const double wall = std::chrono::duration<double>(t1 - t0).count();
      if (wall < best.wall) best = {wall, static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC};
    }
    std::printf("  response    threads=%d  1e5 particles: wall %.2f s (%.1f us/particle)  cpu %.2f s\n",
                threads, best.wall, best.wall * 1.0e6 / 1.0e5, best.cpu);
  }
  return 0;
}
