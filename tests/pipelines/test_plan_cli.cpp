// End-to-end tests of `twmock plan` and `twmock run --dry-run` /
// `--max-memory`: the estimate against a measured run of the same campaign
// (its bytes on disk, its peak RSS, its wall time), so that the estimator
// cannot drift from what a run does without a test failing.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <fstream>

#include "run_outputs.hpp"
#include "test_support.hpp"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;
using twmock_test::shell;
using twmock_test::slurp;
using twmock_test::twmock;

namespace {

// The number after "key": in a JSON text (NaN when absent).
double json_number(const std::string& json, const std::string& key) {
  const std::size_t at = json.find("\"" + key + "\": ");
  if (at == std::string::npos) return std::nan("");
  return std::strtod(json.c_str() + at + key.size() + 4, nullptr);
}

double bytes_under(const fs::path& dir) {
  double n = 0.0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) n += static_cast<double>(e.file_size());
  return n;
}

struct Measured {
  int status = -1;
  double peak_rss_bytes = 0.0, wall_seconds = 0.0;
};

// Runs twmock with `args` in a child process: its exit status, peak RSS
// (getrusage of the child) and wall time.
Measured run_measured(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  const std::string exe = twmock();
  argv.push_back(const_cast<char*>(exe.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  Measured m;
  struct rusage usage {};
  int status = 0;
  ::wait4(pid, &status, 0, &usage);
  m.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  m.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  m.peak_rss_bytes = 1024.0 * static_cast<double>(usage.ru_maxrss);
  return m;
}

}  // namespace

TEST_CASE("twmock plan's estimate of disk, memory and time agrees with a run of the same campaign",
          "[cli][plan]") {
  twmock_test::ScratchDir dir("run-plan");
  // 18 views, of which the plan times 3 (and a warm-up): the rows, the maps
  // and the journal scaled from them; the default jackknife.
  std::ofstream(dir / "c.yaml") << "model: {n_particles: 200000, seed: 3}\n"
                                   "view: {phi_bar: {from: 0, to: 170, step: 10}, incl: 50}\n"
                                   "observation: {fov_kpc: 16, psf: {fwhm_arcsec: 2}}\n"
                                   "tw: {methods: [tw_average, tw_fit]}\n"
                                   "output: {maps: true, profiles: true}\n";
  const std::string cfg = (dir / "c.yaml").string();
  REQUIRE(shell(twmock() + " plan " + cfg + " --threads 1 --json", dir) == 0);
  const std::string plan = slurp(dir / "stdout.txt");
  INFO(plan);
  CHECK(json_number(plan, "tasks") == 18);
  CHECK(json_number(plan, "groups") == 18);
  // --dry-run prints the same keys and writes nothing.
  REQUIRE(shell(twmock() + " run " + cfg + " --dry-run --json --threads 1 --out " + (dir / "dry").string(),
                dir) == 0);
  CHECK(json_number(slurp(dir / "stdout.txt"), "output_bytes") > 0.0);
  CHECK_FALSE(fs::exists(dir / "dry"));

  const Measured m = run_measured({"run", cfg, "--quiet", "--threads", "1", "--out", (dir / "out").string()});
  REQUIRE(m.status == 0);
  // Disk: the rows are sampled, so the bytes are an estimate; 10% is the
  // issue's bound (measured here within 1-2%).
  const double disk = bytes_under(dir / "out");
  CHECK_THAT(json_number(plan, "output_bytes"), Catch::Matchers::WithinRel(disk, 0.10));
  // Memory: the sample's own peak plus what the whole run adds (rows,
  // writers); 25% is the bound on the large benchmarks, where the
  // particles dominate; this small run has a larger share of fixed costs
  // that differ between the processes, so 40%.
  CHECK_THAT(json_number(plan, "peak_memory_bytes"), Catch::Matchers::WithinRel(m.peak_rss_bytes, 0.40));
  // Time: the tests share the machine with others, so only a factor 3
  // (docs/PERFORMANCE.md measures the 1.5 on an idle machine).
  const double wall = json_number(plan, "wall_seconds");
  CHECK(wall > m.wall_seconds / 3.0);
  CHECK(wall < m.wall_seconds * 3.0);
}

TEST_CASE("--max-memory and run.max_memory refuse a campaign before any work, naming the estimate",
          "[cli][plan][input]") {
  twmock_test::ScratchDir dir("run-max-memory");
  std::ofstream(dir / "c.yaml") << "model: {n_particles: 60000, seed: 3}\n"
                                   "view: {phi_bar: [30, 60], incl: 50}\n"
                                   "observation: {fov_kpc: 12, spaxel_arcsec: 1.0, psf: {fwhm_arcsec: 2}}\n"
                                   "tw: {methods: [tw_average], slit_width_arcsec: 1.0}\n";
  const std::string run =
      twmock() + " run " + (dir / "c.yaml").string() + " --quiet --out " + (dir / "out").string();
  std::string err;
  CHECK(shell(run + " --max-memory 10M", dir, &err) == 1);
  CHECK_THAT(err, Contains("the estimated peak memory per rank is ") &&
                      Contains("more than --max-memory = 10.5 MB"));
  CHECK_FALSE(fs::exists(dir / "out"));
  CHECK(shell(run + " --set run.max_memory=1MB", dir, &err) == 1);
  CHECK_THAT(err, Contains("more than run.max_memory = 1 MB"));
  CHECK_FALSE(fs::exists(dir / "out"));
  CHECK(shell(run + " --max-memory lots", dir, &err) == 1);
  CHECK_THAT(err, Contains("--max-memory = 'lots': expected a size such as 16G"));
  CHECK(shell(run + " --set run.max_memory=-3G", dir, &err) == 1);
  CHECK_THAT(err, Contains("run.max_memory = '-3G': expected a size"));
  // A limit above the estimate runs, and gives the files of a run without one.
  REQUIRE(shell(run + " --max-memory 64G", dir) == 0);
  REQUIRE(shell(twmock() + " run " + (dir / "c.yaml").string() + " --quiet --out " + (dir / "plain").string(),
                dir) == 0);
  CHECK(slurp(dir / "out" / "results.csv") == slurp(dir / "plain" / "results.csv"));
}
