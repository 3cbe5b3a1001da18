// Hostile configs and command lines for `twmock run`: each is one line
// naming the file, key or option and what was expected, a non-zero exit
// (1 for a bad config or input, 2 for a bad command line), and no output
// directory.
#include <catch2/catch.hpp>
#include <fstream>

#include "hostile_support.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using hostile::check_rejected;

namespace {

// A quick campaign of the built-in galaxy (two views, ~0.5 s).
const char* const tiny =
    "model: {n_particles: 20000, seed: 1}\n"
    "view: {phi_bar: [30, 60], incl: 45}\n"
    "observation: {fov_kpc: 10, spaxel_arcsec: 1.0}\n"
    "tw: {methods: [tw_average], slit_width_arcsec: 1.0}\n";

struct Case {
  const char* what;
  std::string config;              // written to c.yaml (empty: tiny)
  std::vector<std::string> extra;  // after "run c.yaml --out out --quiet"
  std::vector<std::string> message;
  int code = 1;
};

}  // namespace

TEST_CASE("hostile configs and command lines are refused with one line and write nothing",
          "[hostile][config][cli]") {
  std::string big(5u << 20, '#');
  big += "\n";
  std::string deep = "view: {incl: ";
  for (int i = 0; i < 5000; ++i) deep += "[";
  for (int i = 0; i < 5000; ++i) deep += "]";
  deep += "}\n";
  const std::vector<Case> cases = {
      {"a key given twice in a block mapping (once the later silently won)",
       "view:\n  incl: 30\n  phi_bar: 20\n  incl: 60\n",
       {},
       {"c.yaml:4: view.incl: key given twice", "line 2"}},
      {"a key given twice in a flow mapping",
       "view: {incl: 30, incl: 40}\n",
       {},
       {"c.yaml:1: view.incl: key given twice"}},
      {"a section given twice",
       "view: {incl: 30}\nview: {phi_bar: 10}\n",
       {},
       {"c.yaml:2: view: key given twice"}},
      {"a key twice in a {from, to, step} sweep",
       "view: {incl: {from: 10, to: 20, step: 5, step: 1}}\n",
       {},
       {"view.incl.step: key given twice"}},
      {"a 5 MB config", big, {}, {"c.yaml: 5242881 bytes: expected a YAML config of at most 4194304 bytes"}},
      {"YAML nested 5000 levels deep", deep, {}, {"c.yaml:1: YAML nested more than"}},
      {"a number beyond a double (once \"expected a number\")",
       "view: {incl: 1e400}\n",
       {},
       {"view.incl = 1e400: outside the range of a double"}},
      {"--set with a number beyond a double",
       "",
       {"--set", "view.pa_disk=-1e999"},
       {"--set view.pa_disk = -1e999: outside the range of a double"}},
      {"a NaN value", "view: {incl: .nan}\n", {}, {"view.incl = .nan: expected a finite number"}},
      {"four sweeps of 65536 points (once wrapped to 0 tasks: exit 0, empty results.csv)",
       "observation:\n  noise: {seed: {from: 0, to: 65535, step: 1}, exposure_s: {from: 1, to: 65536, step: "
       "1}}\n"
       "model: {seed: {from: 0, to: 65535, step: 1}}\n"
       "tw: {uncertainty: {seed: {from: 0, to: 65535, step: 1}}}\n",
       {},
       {"c.yaml: the sweeps make more than 100000 tasks", "split the campaign"}},
      {"one anchor of 10 values on 7 keys (1e7 tasks once reserved 9 GB)",
       "view: {phi_bar: &a [1, 2, 3, 4, 5, 6, 7, 8, 9, 10], incl: *a, pa_disk: *a, dpa: *a}\n"
       "observation: {psf: {fwhm_arcsec: *a}, noise: {seed: *a}}\n"
       "model: {seed: *a}\n",
       {},
       {"the sweeps make more than 100000 tasks"}},
      {"tw.convergence.n_lengths at the old maximum (once 6 GB for one task)",
       "tw: {convergence: {n_lengths: 100000}}\n",
       {},
       {"tw.convergence.n_lengths = 100000: must be in [2, 10000]"}},
      {"1000 tasks of profiles at n_lengths 1e4: the output rows would not fit",
       "",
       {"--set", "tw.convergence.n_lengths=10000", "--set", "output.profiles=true", "--set",
        "observation.noise.seed={from: 1, to: 1000, step: 1}"},
       {"c.yaml: the campaign of 2000 tasks needs about", "of memory for its output rows"}},
      {"1e10 particles of the built-in galaxy",
       "",
       {"--set", "model.n_particles=1e10"},
       {"c.yaml: the run needs at least 640 GB of memory (1e+10 particles"}},
      {"an unknown key",
       "view: {inclination: 30}\n",
       {},
       {"c.yaml:1: view.inclination: unknown key", "did you mean"}},
      {"a YAML syntax error", "view: {incl: [30, 45}\n", {}, {"c.yaml:1: YAML syntax error"}},
      {"binary bytes as a config", std::string("\x89PNG\r\n\x1a\n\x00\x00\x00\x0dIHDR", 16), {}, {"c.yaml"}},
      {"a list at the top level",
       "- 1\n- 2\n",
       {},
       {"c.yaml: expected a mapping of sections at the top level"}},
      {"a sweep step of 1e-9",
       "view: {incl: {from: 0, to: 90, step: 1e-9}}\n",
       {},
       {"view.incl: sweep of", "check the step"}},
      {"a snapshot that does not exist", "snapshot: {path: nope.hdf5}\n", {}, {"nope.hdf5: no such file"}},
      {"--set without '='", "", {"--set", "view.incl"}, {"--set view.incl: expected key.path=value"}},
      {"--threads 100000 (once a stack overflow in libgomp)",
       "",
       {"--threads", "100000"},
       {"--threads: '100000': expected 0 (all cores) to"},
       2},
      {"--threads -1 (once a 300-digit bound and exit 105)",
       "",
       {"--threads", "-1"},
       {"--threads: '-1': expected 0 (all cores) to"},
       2},
      {"--threads abc", "", {"--threads", "abc"}, {"--threads: 'abc'"}, 2},
      {"--progress-interval nan (once accepted)",
       "",
       {"--progress-interval", "nan"},
       {"--progress-interval: 'nan': expected seconds in [0, 86400]"},
       2},
      {"--progress-interval inf", "", {"--progress-interval", "inf"}, {"--progress-interval: 'inf'"}, 2},
      {"an unknown option", "", {"--thread", "2"}, {"--thread"}, 2},
  };
  twmock_test::ScratchDir dir("hostile-config");
  for (const Case& c : cases) {
    INFO(c.what);
    hostile::write_file(dir / "c.yaml", c.config.empty() ? std::string(tiny) : c.config);
    std::vector<std::string> args = {"run", "c.yaml", "--out", "out", "--quiet", "--fft-estimate"};
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    check_rejected(hostile::run(args, dir.path()), c.message, c.code);
    CHECK_FALSE(fs::exists(dir / "out"));
    fs::remove_all(dir / "out");
  }
  // A config path that is a directory (once "internal error: basic_filebuf::underflow").
  check_rejected(hostile::run({"run", dir.path().string(), "--out", "out"}, dir.path()),
                 {"not a regular file: expected a YAML config"});
  check_rejected(hostile::run({"run", "missing.yaml", "--out", "out"}, dir.path()),
                 {"missing.yaml: no such config file"});
  // --out naming a file (once "internal error: filesystem error").
  hostile::write_file(dir / "c.yaml", tiny);
  hostile::write_file(dir / "afile", "x");
  check_rejected(hostile::run({"run", "c.yaml", "--out", "afile", "--quiet"}, dir.path()),
                 {"afile: exists and is not a directory"});
  check_rejected(hostile::run({"run", "c.yaml", "--out", "afile/sub", "--quiet"}, dir.path()),
                 {"afile/sub: cannot create the output directory"});
  CHECK(twmock_test::slurp(dir / "afile") == "x");
  // Damaged FFTW wisdom (once an error naming no file).
  hostile::write_file(dir / "w.txt", "(fftw-3.3.10 fftw_wisdom garbage\n");
  check_rejected(hostile::run({"run", "c.yaml", "--out", "out", "--quiet", "--fft-wisdom", "w.txt"}, dir.path()),
                 {"FFTW rejected the wisdom text", "w.txt"});
  CHECK_FALSE(fs::exists(dir / "out"));
}
