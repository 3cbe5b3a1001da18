// Cost of the particle-noise error bars of one campaign task
// (pipelines/particle_resampling.hpp) on the built-in galaxy, 1e6 particles,
// paper defaults (100 Mpc, 0.4" spaxels, 2" seeing, 1.2" slits), view phi_bar
// = i = 45 deg: the task's own observation + TW, the particle jackknife (K
// groups, replicas on the spaxel grid) and the particle bootstrap (per draw,
// on the fine grid). Process CPU time (std::clock) and wall time, best of 3.
#include <chrono>
#include <cstdio>
#include <ctime>
#include <memory>

#include "mock/galaxy_model.hpp"
#include "mock/observe.hpp"
#include "pipelines/particle_resampling.hpp"
#include "twcore/tw_method.hpp"

namespace {

struct Cost {
  double cpu = 1e300, wall = 1e300;
};

template <class F>
Cost best_of(F&& f, int runs) {
  Cost c;
  for (int r = 0; r < runs; ++r) {
    const std::clock_t c0 = std::clock();
    const auto w0 = std::chrono::steady_clock::now();
    f();
    c.cpu = std::min(c.cpu, double(std::clock() - c0) / CLOCKS_PER_SEC);
    c.wall = std::min(c.wall, std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count());
  }
  return c;
}

}  // namespace

int main() {
  const mock::ParticleSet particles = mock::GalaxyModel(mock::GalaxyModelParams{}).sample();
  mock::ViewParams view;
  view.phi_bar_deg = 45.0;
  view.incl_deg = 45.0;
  mock::ObservationOptions obs;
  obs.noise.enabled = false;
  mock::PsfConvolver convolver({true, 1});
  mock::Projector projector;
  const mock::FineGrid grid = mock::make_fine_grid(obs);
  twcore::TwOptions tw;
  tw.phi_bar_deg = view.phi_bar_deg;
  twcore::MapSet maps;
  const Cost task = best_of(
      [&] {
        maps = mock::observe(particles, view, obs, convolver, projector);
        (void)twcore::measure_tw(maps, tw);
      },
      3);
  std::printf("task: observe + measure_tw          cpu %7.1f ms  wall %7.1f ms\n", 1e3 * task.cpu,
              1e3 * task.wall);
  const Cost core = best_of([&] { (void)twcore::measure_tw_core(maps, tw); }, 20);
  std::printf("measure_tw_core (one replica's TW)  cpu %7.2f ms  wall %7.2f ms\n", 1e3 * core.cpu,
              1e3 * core.wall);
  const pipelines::TaskObservation t{&view, &grid, &obs, &convolver, nullptr};
  pipelines::ParticleResampler resampler;
  const auto shared = std::make_shared<const mock::ParticleSet>(particles);
  for (const int k : {10, 16}) {
    // A campaign's tasks each have their own seed (tasks.cpp): the groups
    // are assigned again for every task.
    unsigned long long seed = 1;
    const Cost jk = best_of(
        [&] {
          twcore::TwOptions t_seed = tw;
          t_seed.uncertainty.seed = ++seed;
          (void)resampler.jackknife(shared, t, k, t_seed);
        },
        4);
    const Cost kept = best_of([&] { (void)resampler.jackknife(shared, t, k, tw); }, 4);  // the groups kept
    std::printf("particle jackknife K = %2d, per task  cpu %7.1f ms  wall %7.1f ms  (same seed, groups kept: "
                "cpu %.1f ms)\n",
                k, 1e3 * jk.cpu, 1e3 * jk.wall, 1e3 * kept.cpu);
  }
  const int draws = 10;
  const Cost pb = best_of([&] { (void)resampler.bootstrap(particles, t, draws, tw); }, 2);
  std::printf("particle bootstrap, per draw        cpu %7.1f ms  wall %7.1f ms\n", 1e3 * pb.cpu / draws,
              1e3 * pb.wall / draws);
  return 0;
}
