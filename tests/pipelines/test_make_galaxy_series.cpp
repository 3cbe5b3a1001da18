// End to end: `twmock make-galaxy --times` writes the built-in galaxies at
// several times, and `twmock intrinsic` measures their pattern speed from
// the files alone. For the response galaxy (test particles in a bar
// potential turning at Omega_b, docs/MODEL.md) this is the issue-12 check
// that the galaxy made of orbits turns at the potential's pattern speed.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <regex>

#include "test_support.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
namespace fs = std::filesystem;

namespace {

int twmock(const std::string& args, const twmock_test::ScratchDir& dir, std::string* err = nullptr) {
  const int status = std::system((twmock_test::twmock_executable().string() + " " + args + " > " +
                                  (dir / "stdout.txt").string() + " 2> " + (dir / "stderr.txt").string())
                                     .c_str());
  if (err) *err = twmock_test::slurp(dir / "stderr.txt");
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The first number after "key": in a JSON text (NaN for null or absent).
double json_number(const std::string& text, const std::string& key) {
  const std::regex re("\"" + key + "\": ([-+0-9.eE]+)");
  std::smatch m;
  return std::regex_search(text, m, re) ? std::stod(m[1].str()) : std::nan("");
}

// "0,0.02,...": n + 1 times dt apart.
std::string times(int n, double dt) {
  std::string s;
  for (int k = 0; k <= n; ++k) {
    if (k > 0) s += ',';
    s += std::to_string(k * dt);
  }
  return s;
}

}  // namespace

TEST_CASE("make-galaxy --times: the kinematic galaxy's series has the header times and Omega_b",
          "[cli][intrinsic][series]") {
  twmock_test::ScratchDir dir("make-galaxy-series");
  REQUIRE(twmock("make-galaxy --set n_particles=1e5 --set seed=3 --times " + times(5, 0.02) + " --out " +
                     (dir / "g.hdf5").string(),
                 dir) == 0);
  for (int k = 0; k <= 5; ++k) REQUIRE(fs::exists(dir / ("g_00" + std::to_string(k) + ".hdf5")));
  REQUIRE(twmock("intrinsic " + (dir / "g_00*.hdf5").string() + " --out " + (dir / "in").string(), dir) == 0);
  const std::string json = twmock_test::slurp(dir / "in" / "intrinsic.json");
  // The times come from the header alone (Time in kpc/(km/s), no --times).
  const auto rows = twmock_test::read_csv(dir / "in" / "snapshots.csv");
  REQUIRE(rows.size() == 6);
  for (int k = 0; k <= 5; ++k) CHECK_THAT(std::stod(rows[k].at("time_gyr")), WithinAbs(0.02 * k, 1e-12));
  // docs/INTRINSIC.md: six snapshots over 0.1 Gyr of this model give Omega_b
  // to 0.2% with 2e5 particles, pull rms 0.91 over 16 realisations; here
  // 1e5, so a 4-sigma bound on the pull (the error the series quotes).
  const double omega = json_number(json, "omega_p_series"), err = json_number(json, "omega_p_series_err");
  REQUIRE(err > 0.0);
  CHECK(std::abs(omega - 36.3) < 4.0 * err);
  CHECK(err < 0.01 * 36.3);
}

TEST_CASE("make-galaxy --times: bad times are one line, exit 1, nothing written", "[cli][input]") {
  twmock_test::ScratchDir dir("make-galaxy-series-input");
  std::string err;
  for (const char* bad : {"0.1,0.05", "0,0", "-0.1,0", "0,nan"}) {
    CAPTURE(bad);
    CHECK(twmock(std::string("make-galaxy --set n_particles=1000 --times ") + bad + " --out " +
                     (dir / "g.hdf5").string(),
                 dir, &err) == 1);
    CHECK_THAT(err, Contains("--times") && Contains("strictly increasing"));
  }
  for (const auto& e : fs::directory_iterator(dir.path())) CHECK(e.path().extension() != ".hdf5");
  // A snapshot that cannot be written (its name is taken by a directory):
  // exit 1 naming it, and the ones written before it are removed.
  fs::create_directory(dir / "g_002.hdf5");
  CHECK(twmock("make-galaxy --set n_particles=1000 --times 0,0.01,0.02 --out " + (dir / "g.hdf5").string(),
               dir, &err) == 1);
  CHECK_THAT(err, Contains("g_002.hdf5"));
  CHECK_FALSE(fs::exists(dir / "g_000.hdf5"));
  CHECK_FALSE(fs::exists(dir / "g_001.hdf5"));
  CHECK(fs::is_directory(dir / "g_002.hdf5"));
}

TEST_CASE("the response galaxy's pattern speed from twmock intrinsic is the potential's Omega_b",
          "[cli][intrinsic][response]") {
  // 3e4 tracers of the default response galaxy (Omega_b = 36.3 km/s/kpc, 1
  // Gyr growth + 3 Gyr settling), written every 0.02 Gyr over 0.4 Gyr (the
  // bar turns 42 deg per step; the spectrogram's Nyquist limit is 77
  // km/s/kpc): ~5 s to integrate, ~3 s to analyse.
  twmock_test::ScratchDir dir("response-intrinsic");
  REQUIRE(twmock("make-galaxy --set kind=response --set n_particles=3e4 --times " + times(20, 0.02) +
                     " --out " + (dir / "r.hdf5").string(),
                 dir) == 0);
  REQUIRE(twmock("intrinsic " + (dir / "r_0*.hdf5").string() + " --out " + (dir / "in").string(), dir) == 0);
  const std::string json = twmock_test::slurp(dir / "in" / "intrinsic.json");
  const double omega_b = 36.3;

  // (1) The bar angle against time. Measured over seeds 1-8 (this test's
  // command with --set seed=S): 36.298-36.405, mean 36.341 +- 0.011
  // (+0.11%, an offset not isolated; the disk is not fully phase-mixed,
  // docs/MODEL.md), rms 0.032 (0.09%) over the seeds; quoted errors
  // 0.022-0.034. 0.5% is the offset plus more than 4 rms of the particle
  // noise, and still catches a wrong time unit (2.2%) or a wrong frame.
  CHECK_THAT(json_number(json, "omega_p_series"), WithinRel(omega_b, 0.005));
  // (3) The spectrogram's bar ridge (seeds 1-8: 36.21-36.30 over 0.8-5.2
  // kpc, rms 0.03; its quoted error 0.8 is the resolution floor): within 1%,
  // and it spans the bar (A2 peaks at 3.5 kpc, the bar region 2.6-4.6).
  const auto ridge = json.find("\"ridges\": [{");
  REQUIRE(ridge != std::string::npos);
  const std::string first = json.substr(ridge);
  CHECK_THAT(json_number(first, "omega_p"), WithinRel(omega_b, 0.01));
  CHECK(json_number(first, "r_inner_kpc") < 2.6);
  CHECK(json_number(first, "r_outer_kpc") > 4.6);
  // (2) One snapshot with velocities (Dehnen et al. 2023), the last one.
  // Seeds 1-8: 36.20-37.35, quoted errors 0.64-0.76 (pulls within 1.5); the
  // same seeds at six times over the series average 36.19 with rms 0.6.
  // Bound: 3 quoted errors (about 6%), the particle noise of 3e4 tracers.
  const double single = json_number(json, "omega_p_single"), err = json_number(json, "omega_p_single_err");
  REQUIRE(err > 0.0);
  CHECK(std::abs(single - omega_b) < 3.0 * err);
}
