// End-to-end tests of `twmock run` and `twmock make-galaxy`: the quickstart
// accuracy, bad configs, determinism across threads and MPI ranks, and
// resuming after SIGKILL.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include "run_outputs.hpp"
#include "test_support.hpp"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

using twmock_test::check_same_outputs;
using twmock_test::every_output_campaign;
using twmock_test::files_under;
using twmock_test::shell;
using twmock_test::slurp;
using twmock_test::twmock;

// Cells of column `name` in a results.csv (no quoted commas in these columns).
std::vector<std::string> column(const std::string& csv, const std::string& name) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::istringstream h(line);
    std::string c;
    while (std::getline(h, c, ',')) header.push_back(c);
  }
  std::size_t k = 0;
  while (k < header.size() && header[k] != name) ++k;
  std::vector<std::string> out;
  while (std::getline(in, line)) {
    std::istringstream r(line);
    std::string c;
    for (std::size_t j = 0; std::getline(r, c, ','); ++j)
      if (j == k) out.push_back(c);
  }
  return out;
}

}  // namespace

TEST_CASE("quickstart recovers Omega_b within 2% at phi_bar = 45, i = 45, 2 arcsec seeing",
          "[cli][science-lite]") {
  twmock_test::ScratchDir dir("run-quickstart");
  const fs::path out = dir / "out";
  std::string err;
  REQUIRE(shell(twmock() + " run " + twmock_test::source_path("configs/quickstart.yaml").string() +
                    " --out " + out.string(),
                dir, &err) == 0);
  // A plain run must not initialise MPI, nor print anything about it.
  CHECK_THAT(err, !Contains("MPI") && !Contains("mpi"));
  const std::string csv = slurp(out / "results.csv");
  const auto phi = column(csv, "phi_bar"), incl = column(csv, "incl"), method = column(csv, "method");
  const auto omega = column(csv, "omega_p"), truth = column(csv, "omega_true");
  bool found = false;
  for (std::size_t k = 0; k < phi.size(); ++k) {
    if (phi[k] == "45" && incl[k] == "45" && method[k] == "tw_average") {
      found = true;
      // The paper's fiducial case: TW averaging within a few per cent; the
      // built-in model obeys continuity exactly, so 2% is ample for 1e6 particles.
      CHECK_THAT(std::stod(omega[k]), Catch::Matchers::WithinRel(std::stod(truth[k]), 0.02));
    }
  }
  CHECK(found);
  CHECK(fs::exists(out / "manifest.json"));
  CHECK(fs::exists(out / "resolved_config.yaml"));
  CHECK(fs::exists(out / "slits.csv"));
  CHECK_THAT(slurp(out / "manifest.json"), Contains("\"task_count\": 9") && Contains("\"mpi_ranks\": 1"));
  CHECK_THAT(csv, !Contains("nan") && !Contains("inf"));
}

TEST_CASE("bad configs exit non-zero with their message and write no output directory", "[cli][input]") {
  twmock_test::ScratchDir dir("run-bad");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"view:\n  incl: 45\n  phi_bsr: 30\n",
       "bad.yaml:3: view.phi_bsr: unknown key 'phi_bsr' in section 'view' (did you mean 'phi_bar'?)"},
      {"view:\n  incl: forty\n", "bad.yaml:2: view.incl: expected a number, got 'forty'"},
      {"view:\n  incl: {from: 0, to: 90, step: 0}\n", "step = 0"},
      {"view:\n  incl: {from: 90, to: 0, step: 15}\n", "inverted range"},
      {"observation:\n  psf: {fwhm_arcsec: -2}\n", "observation.psf.fwhm_arcsec = -2: must be in [0, 30]"},
      {"observation:\n  distance_mpc: 0\n", "observation.distance_mpc = 0: must be > 0"},
  };
  for (const auto& [yaml, message] : cases) {
    INFO(yaml);
    std::ofstream(dir / "bad.yaml") << yaml;
    const fs::path out = dir / "out";
    std::string err;
    CHECK(shell(twmock() + " run " + (dir / "bad.yaml").string() + " --out " + out.string(), dir, &err) == 1);
    CHECK_THAT(err, Contains(message));
    CHECK_FALSE(fs::exists(out));
  }
  std::string err;
  CHECK(shell(twmock() + " run " + (dir / "bad.yaml").string() + " --set view.inclination=3 --out " +
                  (dir / "out").string(),
              dir, &err) == 1);
  CHECK_THAT(err, Contains("--set view.inclination") && Contains("did you mean 'incl'?"));
  CHECK_FALSE(fs::exists(dir / "out"));
}

TEST_CASE("separate runs write byte-identical files serially, with 2 threads and under mpirun -np 2",
          "[cli][differential]") {
  twmock_test::ScratchDir dir("run-determinism");
  std::ofstream(dir / "c.yaml") << every_output_campaign;
  // The defaults (FFTW_ESTIMATE plans), no shared state: separate processes.
  const std::string run = twmock() + " run " + (dir / "c.yaml").string() + " --quiet";
  REQUIRE(shell(run + " --threads 1 --out " + (dir / "serial").string(), dir) == 0);
  REQUIRE(shell(run + " --threads 1 --out " + (dir / "again").string(), dir) == 0);
  REQUIRE(shell(run + " --threads 2 --out " + (dir / "threads").string(), dir) == 0);
  // Not vacuous: every kind of output is there, and no wisdom.
  const std::vector<std::string> names = files_under(dir / "serial");
  for (const char* f : {"results.csv", "slits.csv", "profiles.csv", "pa_scan.csv", "radial_tw.csv",
                        "resolved_config.yaml", "manifest.json", "maps/task_000003.fits", ".twmock-complete"})
    CHECK(std::find(names.begin(), names.end(), f) != names.end());
  CHECK(std::any_of(names.begin(), names.end(),
                    [](const std::string& n) { return n.rfind("intrinsic/", 0) == 0; }));
  CHECK_FALSE(fs::exists(dir / "serial" / ".twmock-fft-wisdom"));
  CHECK(column(slurp(dir / "serial" / "results.csv"), "task").size() == 2 * 2 * 3);
  CHECK_THAT(slurp(dir / "serial" / "manifest.json"), Contains("\"fft_plans\": \"FFTW_ESTIMATE\""));
  check_same_outputs(dir / "serial", dir / "again");
  // 2 groups on 2 threads: one group per thread, its stages serial.
  check_same_outputs(dir / "serial", dir / "threads");
  // 1 group on 2 threads: the stages themselves threaded (projection, PSF,
  // binning, cube, intrinsic analysis).
  const std::string one_view = run + " --set view.phi_bar=30";
  REQUIRE(shell(one_view + " --threads 1 --out " + (dir / "one-serial").string(), dir) == 0);
  REQUIRE(shell(one_view + " --threads 2 --out " + (dir / "one-threads").string(), dir) == 0);
  check_same_outputs(dir / "one-serial", dir / "one-threads");
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0) {
    WARN("mpirun not found: MPI comparison skipped");
    return;
  }
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  std::string err;
  REQUIRE(shell("OMP_NUM_THREADS=1 mpirun -np 2 --oversubscribe " + run + " --out " + (dir / "mpi").string(),
                dir, &err) == 0);
  CHECK_THAT(slurp(dir / "mpi" / "manifest.json"), Contains("\"mpi_ranks\": 2"));
  check_same_outputs(dir / "serial", dir / "mpi");
}

TEST_CASE("--fft-measure runs sharing --fft-wisdom are byte-identical; --resume keeps the run's plans",
          "[cli][differential]") {
  twmock_test::ScratchDir dir("run-fft-measure");
  std::ofstream(dir / "c.yaml")
      << "model: {n_particles: 60000, seed: 7}\n"
         "view: {phi_bar: [30, 60], incl: 45}\n"
         "observation: {fov_kpc: 12, spaxel_arcsec: 1.0, psf: {fwhm_arcsec: [1, 2]}}\n"
         "tw: {methods: [tw_average], slit_width_arcsec: 1.0}\n";
  // FFTW_MEASURE plans are chosen by timing: separate runs are identical
  // when they share FFTW wisdom. The first run writes it (--fft-wisdom
  // implies --fft-measure).
  const fs::path wisdom = dir / "fftw-wisdom.txt";
  const std::string run = twmock() + " run " + (dir / "c.yaml").string() + " --quiet";
  REQUIRE(shell(run + " --fft-wisdom " + wisdom.string() + " --out " + (dir / "first").string(), dir) == 0);
  REQUIRE(fs::exists(wisdom));
  CHECK(slurp(dir / "first" / ".twmock-fft-wisdom") == slurp(wisdom));
  CHECK_THAT(slurp(dir / "first" / "manifest.json"), Contains("\"fft_plans\": \"FFTW_MEASURE\""));
  REQUIRE(shell(run + " --fft-measure --fft-wisdom " + wisdom.string() + " --threads 2 --out " +
                    (dir / "second").string(),
                dir) == 0);
  check_same_outputs(dir / "first", dir / "second");

  // A resume takes the interrupted run's kind of plans; asking for the other is refused.
  std::string err;
  CHECK(shell(run + " --resume --fft-estimate --out " + (dir / "first").string(), dir, &err) == 1);
  CHECK_THAT(err, Contains(".twmock-fft-wisdom: the interrupted run used FFTW_MEASURE plans"));
  REQUIRE(shell(run + " --resume --out " + (dir / "first").string(), dir) == 0);
  CHECK_THAT(slurp(dir / "first" / "manifest.json"), Contains("\"fft_plans\": \"FFTW_MEASURE\""));
  CHECK(slurp(dir / "first" / "results.csv") == slurp(dir / "second" / "results.csv"));
  // A default run into the same directory drops the old wisdom with the rest.
  REQUIRE(shell(run + " --out " + (dir / "first").string(), dir) == 0);
  CHECK_FALSE(fs::exists(dir / "first" / ".twmock-fft-wisdom"));
  CHECK(shell(run + " --resume --fft-measure --out " + (dir / "first").string(), dir, &err) == 1);
  CHECK_THAT(err, Contains("the interrupted run used FFTW_ESTIMATE plans"));
  CHECK(shell(run + " --fft-estimate --fft-measure --out " + (dir / "x").string(), dir, &err) != 0);
  CHECK_THAT(err, Contains("--fft-measure excludes --fft-estimate"));
}

TEST_CASE("a campaign killed with SIGKILL resumes to the files of an uninterrupted run", "[cli][resume]") {
  twmock_test::ScratchDir dir("run-resume");
  std::ofstream(dir / "c.yaml") << "model: {n_particles: 200000, seed: 3}\n"
                                   "view: {phi_bar: {from: 0, to: 170, step: 10}, incl: 50}\n"
                                   "observation: {psf: {fwhm_arcsec: 2}}\n"
                                   "tw: {methods: [tw_average, twr]}\n"
                                   "output: {maps: true, profiles: true}\n";
  const fs::path full = dir / "full", killed = dir / "killed";

  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    const std::string exe = twmock(), cfg = (dir / "c.yaml").string(), out = killed.string();
    ::freopen("/dev/null", "w", stderr);
    ::execl(exe.c_str(), exe.c_str(), "run", cfg.c_str(), "--quiet", "--threads", "1", "--out", out.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Kill once a few groups are journaled, before the run can finish.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  bool killed_midway = false;
  while (std::chrono::steady_clock::now() < deadline) {
    const std::string journal = slurp(killed / ".twmock-journal");
    std::size_t ends = 0;
    for (std::size_t p = journal.find("\nend "); p != std::string::npos; p = journal.find("\nend ", p + 1))
      ++ends;
    if (ends >= 3) {
      ::kill(pid, SIGKILL);
      killed_midway = !fs::exists(killed / "results.csv");
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  REQUIRE(killed_midway);
  CHECK(WIFSIGNALED(status));
  // A separate uninterrupted run, sharing nothing with the killed one.
  REQUIRE(
      shell(twmock() + " run " + (dir / "c.yaml").string() + " --quiet --threads 1 --out " + full.string(),
            dir) == 0);

  std::string err;
  REQUIRE(
      shell(twmock() + " run " + (dir / "c.yaml").string() + " --resume --threads 2 --out " + killed.string(),
            dir, &err) == 0);
  check_same_outputs(full, killed);
  CHECK_THAT(slurp(killed / "manifest.json"), !Contains("\"tasks_resumed\": 0,"));

  // A resume with another config is refused.
  CHECK(shell(twmock() + " run " + (dir / "c.yaml").string() + " --set view.incl=60 --resume --out " +
                  killed.string(),
              dir, &err) == 1);
  CHECK_THAT(err, Contains("different config"));
}

TEST_CASE("make-galaxy writes a snapshot that twmock run reads", "[cli]") {
  twmock_test::ScratchDir dir("make-galaxy");
  const fs::path snap = dir / "galaxy.hdf5";
  REQUIRE(shell(twmock() + " make-galaxy --set n_particles=100000 --set model.seed=5 --out " + snap.string(),
                dir) == 0);
  REQUIRE(fs::exists(snap));
  std::string err;
  REQUIRE(
      shell(twmock() + " run " + twmock_test::source_path("configs/quickstart.yaml").string() +
                " --snapshot " + snap.string() +
                " --set view.phi_bar=45 --set view.incl=45 --set snapshot.omega_true=36.3 --quiet --out " +
                (dir / "out").string(),
            dir, &err) == 0);
  const auto snaps = column(slurp(dir / "out" / "results.csv"), "snapshot");
  REQUIRE(snaps.size() == 2);
  CHECK(snaps[0] == snap.string());
  // A swept model key is refused: make-galaxy makes one galaxy.
  CHECK(shell(twmock() + " make-galaxy --set 'seed=[1, 2]' --out " + snap.string(), dir, &err) == 1);
  CHECK_THAT(err, Contains("model.seed is a sweep"));
}

TEST_CASE("in a log, twmock run prints plain progress lines; --quiet prints nothing", "[cli][progress]") {
  twmock_test::ScratchDir dir("run-progress");
  // 3 projection groups, so at least 3 updates; --progress-interval 0 makes
  // each of them a line (a real log gets one every 5 s).
  std::ofstream(dir / "small.yaml") << "model: {n_particles: 100000, seed: 7}\n"
                                       "view: {phi_bar: [30, 45, 60], incl: 45}\n"
                                       "tw: {methods: [tw_average]}\n";
  const std::string run = twmock() + " run " + (dir / "small.yaml").string() + " --threads 1";
  std::string err;
  REQUIRE(shell(run + " --progress-interval 0 --out " + (dir / "log").string(), dir, &err) == 0);
  INFO(err);
  CHECK_THAT(err, Contains("twmock: 1/3 tasks, ") && Contains(" tasks/s, ETA "));
  CHECK_THAT(err, Contains("twmock: 3/3 tasks done in "));
  CHECK(err.find('\r') == std::string::npos);
  CHECK(err.find('\033') == std::string::npos);
  // Every line is a progress line.
  std::istringstream lines(err);
  std::string line;
  int n = 0;
  while (std::getline(lines, line)) {
    CHECK_THAT(line, Catch::Matchers::StartsWith("twmock: "));
    ++n;
  }
  CHECK(n == 4);
  REQUIRE(shell(run + " --progress-interval 0 --quiet --out " + (dir / "quiet").string(), dir, &err) == 0);
  CHECK(err.empty());
  CHECK(slurp(dir / "quiet" / "results.csv") == slurp(dir / "log" / "results.csv"));
}

TEST_CASE("on a terminal, the progress line is redrawn in place", "[cli][progress]") {
  if (std::system("command -v tmux > /dev/null 2>&1") != 0) {
    WARN("tmux not found: terminal progress check skipped");
    return;
  }
  twmock_test::ScratchDir dir("run-progress-tty");
  std::ofstream(dir / "small.yaml") << "model: {n_particles: 100000, seed: 7}\n"
                                       "view: {phi_bar: [30, 45, 60], incl: 45}\n"
                                       "tw: {methods: [tw_average]}\n";
  // A private tmux server (its own socket) whose pane is the terminal.
  const std::string tmux = "tmux -S " + (dir / "tmux.sock").string();
  // --progress-interval 0 would give a line per group in a log (see above):
  // on a terminal they must overwrite each other instead.
  const std::string command = twmock() + " run " + (dir / "small.yaml").string() +
                              " --threads 1 --progress-interval 0 --out " + (dir / "out").string() +
                              "; sleep 30";
  REQUIRE(shell(tmux + " new-session -d -x 160 -y 30 '" + command + "'", dir) == 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(dir / "out" / "manifest.json") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the summary reaches the pane
  REQUIRE(shell(tmux + " capture-pane -p", dir) == 0);
  const std::string pane = slurp(dir / "stdout.txt");
  shell(tmux + " kill-server", dir);
  INFO(pane);
  REQUIRE(fs::exists(dir / "out" / "manifest.json"));
  // One progress line, ending in the final one (earlier states were erased
  // by "\r\033[K"), then the summary.
  std::istringstream lines(pane);
  std::string line;
  int progress_lines = 0;
  while (std::getline(lines, line))
    if (line.rfind("twmock: ", 0) == 0) {
      ++progress_lines;
      CHECK_THAT(line, Contains("3/3 tasks done in "));
    }
  CHECK(progress_lines == 1);
  CHECK_THAT(pane, Contains("twmock run: 3 tasks"));
}
