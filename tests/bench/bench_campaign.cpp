// The 703-view orientation grid (paper Sect. 4.6: phi_bar 0-180 step 5 x
// i 0-90 step 5, 2" seeing, 1.2" slits, TW averaging and fitting) on a
// 1e6-particle HDF5 snapshot of the built-in galaxy, through the campaign
// runner: wall time, and per-stage CPU seconds. Peak memory: run it under
// /usr/bin/time -v. Arguments: [n_particles] [threads] [measure] (FFTW_MEASURE
// plans instead of the default FFTW_ESTIMATE).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "mock/galaxy_model.hpp"
#include "mock/snapshot_io.hpp"
#include "pipelines/campaign.hpp"
#include "pipelines/config_loader.hpp"
#include "pipelines/executor.hpp"
#include "pipelines/tasks.hpp"

int main(int argc, char** argv) {
  const long long n = argc > 1 ? std::atoll(argv[1]) : 1000000;
  const int threads = argc > 2 ? std::atoi(argv[2]) : 0;
  const bool measure = argc > 3 && std::string(argv[3]) == "measure";
  const auto dir = std::filesystem::temp_directory_path() / "twmock-bench-campaign";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  mock::GalaxyModelParams params;
  params.n_particles = n;
  mock::write_snapshot_hdf5(mock::GalaxyModel(params).sample(), dir / "galaxy.hdf5");

  pipelines::ConfigOverrides o;
  o.snapshots = {(dir / "galaxy.hdf5").string()};
  o.sets = {"snapshot.omega_true=36.3"};
  const auto config = pipelines::load_campaign_config(
      std::filesystem::path(TWMOCK_SOURCE_DIR) / "configs/paper/orientation_grid.yaml", o);
  const auto t0 = std::chrono::steady_clock::now();
  const auto plan = pipelines::plan_campaign(config);
  pipelines::RunOptions run;
  run.out_dir = dir / "out";
  run.quiet = true;
  run.threads = threads;
  pipelines::ExecutorSettings settings;
  settings.out_dir = run.out_dir;
  settings.measure_fft = measure;
  const auto summary =
      pipelines::run_campaign(plan, pipelines::make_pipeline_executor_factory(settings), run);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("orientation grid (%s): %zu tasks, %lld particles, %.2f s wall (%.1f ms/task)\n",
              measure ? "FFTW_MEASURE" : "FFTW_ESTIMATE", summary.n_tasks, n, wall,
              1e3 * wall / static_cast<double>(summary.n_tasks));
  for (const auto& [stage, s] : summary.stage_seconds) std::printf("  %-8s %7.2f CPU s\n", stage.c_str(), s);
  std::filesystem::remove_all(dir);
  return 0;
}
