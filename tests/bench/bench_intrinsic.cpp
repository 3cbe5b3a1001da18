// Times `twmock intrinsic` on a 1e6-particle snapshot of the built-in galaxy
// on one core: the executable end to end (wall and CPU of the child), then
// its stages in process (read, centre, Fourier profile, isophotes, rotation
// curve and single-snapshot pattern speed, Re, files). Best of 3.
// Usage: bench_intrinsic [n_particles] [twmock executable] (default: the twmock of this build tree)
#include <omp.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string>

#include "mock/galaxy_model.hpp"
#include "mock/intrinsic.hpp"
#include "mock/snapshot_io.hpp"
#include "pipelines/intrinsic.hpp"

namespace fs = std::filesystem;

namespace {

struct Timing {
  double wall = 1e30, cpu = 0.0;
};

template <class F>
Timing best_of(F&& f, int repeat = 3) {
  Timing best;
  for (int r = 0; r < repeat; ++r) {
    const std::clock_t c0 = std::clock();
    const auto t0 = std::chrono::steady_clock::now();
    f();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (wall < best.wall) best = {wall, static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC};
  }
  return best;
}

double children_cpu() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

}  // namespace

int main(int argc, char** argv) {
  mock::GalaxyModelParams params;
  if (argc > 1) params.n_particles = std::atoll(argv[1]);
  const std::string exe =
      argc > 2 ? argv[2] : (fs::path(argv[0]).parent_path() / ".." / ".." / "pipelines" / "twmock").string();
  const fs::path dir = fs::temp_directory_path() / ("bench_intrinsic_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path snap = dir / "galaxy.hdf5";
  mock::write_snapshot_hdf5(mock::GalaxyModel(params).sample(), snap);
  std::printf("bench_intrinsic: %lld particles, one core (OMP_NUM_THREADS=1), best of 3\n",
              params.n_particles);

  // The command, end to end (process start, read, analysis, files, summary).
  Timing cmd;
  for (int r = 0; r < 3; ++r) {
    const double c0 = children_cpu();
    const auto t0 = std::chrono::steady_clock::now();
    const std::string line = "OMP_NUM_THREADS=1 " + exe + " intrinsic " + snap.string() + " --out " +
                             (dir / "out").string() + " > /dev/null";
    if (std::system(line.c_str()) != 0) {
      std::fprintf(stderr, "bench_intrinsic: %s failed\n", line.c_str());
      return 1;
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (wall < cmd.wall) cmd = {wall, children_cpu() - c0};
  }
  std::printf("  twmock intrinsic   wall %.3f s  cpu %.3f s\n", cmd.wall, cmd.cpu);

  // Its stages, in this process on one thread.
  omp_set_num_threads(1);
  mock::ParticleSet p;
  const Timing read = best_of([&] { p = mock::read_snapshot(snap); });
  std::printf("  read (HDF5)        wall %.3f s  cpu %.3f s\n", read.wall, read.cpu);
  const mock::IntrinsicOptions o;
  mock::ParticleSet centred;
  const Timing centre = best_of([&] {
    centred = p;
    mock::centre_for_intrinsic(centred, o);
  });
  std::printf("  centre             wall %.3f s  cpu %.3f s\n", centre.wall, centre.cpu);
  mock::IntrinsicReport report;
  const Timing analyse = best_of([&] { report = mock::analyse_snapshot(p, o); });
  std::printf("  analyse (+centre)  wall %.3f s  cpu %.3f s\n", analyse.wall, analyse.cpu);
  const Timing files = best_of([&] { pipelines::write_intrinsic_outputs(report, o, dir / "out2", {}); });
  std::printf("  files              wall %.3f s  cpu %.3f s\n", files.wall, files.cpu);
  std::printf("  (Omega_p %.3f +- %.3f km/s/kpc)\n", report.omega_p_kms_kpc, report.omega_p_err_kms_kpc);
  fs::remove_all(dir);
  return 0;
}
