// Hostile output directories and journals for `twmock run`: planted links,
// a user's files, damaged and foreign journals, replaced snapshots, stale
// temporaries. Nothing is written outside --out, no run mixes with another,
// a damaged journal entry is run again rather than trusted, and an error
// leaves no half-made directory behind. (Kills, full disks, read-only
// directories and concurrent runs are in tests/faults, label "fault".)
#include <sys/stat.h>

#include <catch2/catch.hpp>
#include <fstream>

#include "hostile_support.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using hostile::check_rejected;

namespace {

// Three views of the built-in galaxy (~0.5 s with FFTW_ESTIMATE plans).
const char* const tiny =
    "model: {n_particles: 20000, seed: 1}\n"
    "view: {phi_bar: [30, 45, 60], incl: 45}\n"
    "observation: {fov_kpc: 10, spaxel_arcsec: 1.0}\n"
    "tw: {methods: [tw_average], slit_width_arcsec: 1.0}\n";

std::vector<std::string> run_args(const std::string& out, std::vector<std::string> extra = {}) {
  std::vector<std::string> a = {"run", "c.yaml", "--out", out, "--quiet", "--fft-estimate", "--threads", "1"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

void check_ok(const hostile::Outcome& o) {
  hostile::check_clean(o);
  INFO(o.err);
  CHECK(o.exit_code == 0);
}

// An ASCII snapshot of a rotating disk (n particles of mass m).
void write_disk(const fs::path& path, int n, double mass) {
  std::ofstream f(path);
  for (int i = 0; i < n; ++i) {
    const double r = 0.3 + 6.0 * i / n, phi = 2.399963 * i;
    f << r * std::cos(phi) << " " << r * std::sin(phi) << " " << 0.01 * (i % 7 - 3) << " "
      << -180.0 * std::sin(phi) << " " << 180.0 * std::cos(phi) << " 0 " << mass << "\n";
  }
}

}  // namespace

TEST_CASE("a run writes nothing outside --out and nothing over files it did not write",
          "[hostile][campaign]") {
  twmock_test::ScratchDir dir("hostile-outdir");
  hostile::write_file(dir / "c.yaml", tiny);
  hostile::write_file(dir / "victim.txt", "precious");
  for (const char* name : {".twmock-journal", "results.csv", "maps", ".twmock-fft-wisdom"}) {
    INFO(name);
    // A link planted under a name the run writes (the journal once followed
    // one and truncated the file it named).
    fs::create_directories(dir / "planted");
    fs::create_symlink(dir / "victim.txt", dir / "planted" / name);
    check_rejected(
        hostile::run(run_args("planted", {"--set", "output.maps=true"}), dir.path()),
        {std::string("planted/") + name + ": is a symbolic link: twmock writes only inside --out"});
    CHECK(twmock_test::slurp(dir / "victim.txt") == "precious");
    fs::remove_all(dir / "planted");
  }
  // A directory of the user's own results: neither a fresh run nor --resume
  // overwrites them (--resume once did).
  fs::create_directories(dir / "mine");
  hostile::write_file(dir / "mine" / "results.csv", "my,own\n1,2\n");
  check_rejected(hostile::run(run_args("mine"), dir.path()),
                 {"mine: holds results.csv that no twmock run wrote here"});
  check_rejected(hostile::run(run_args("mine", {"--resume"}), dir.path()),
                 {"mine: --resume: no .twmock-journal here, so this is not an interrupted twmock run"});
  CHECK(twmock_test::slurp(dir / "mine" / "results.csv") == "my,own\n1,2\n");
  // --resume into nothing.
  check_rejected(hostile::run(run_args("nothing", {"--resume"}), dir.path()),
                 {"nothing: --resume: no such directory"});
  CHECK_FALSE(fs::exists(dir / "nothing"));
  // A FIFO as the journal or the wisdom file must not block the run.
  fs::create_directories(dir / "fifo");
  check_ok(hostile::run(run_args("fifo"), dir.path()));
  fs::remove(dir / "fifo" / ".twmock-journal");
  REQUIRE(::mkfifo((dir / "fifo" / ".twmock-journal").c_str(), 0644) == 0);
  check_rejected(hostile::run(run_args("fifo", {"--resume"}), dir.path(), 30.0),
                 {"fifo/.twmock-journal: not a regular file"});
  fs::remove(dir / "fifo" / ".twmock-journal");
  check_ok(hostile::run(run_args("fifo"), dir.path()));
  REQUIRE(::mkfifo((dir / "w.fifo").c_str(), 0644) == 0);
  check_rejected(hostile::run({"run", "c.yaml", "--out", "fifo2", "--quiet", "--fft-wisdom", "w.fifo"},
                              dir.path(), 30.0),
                 {"w.fifo: not an FFTW wisdom file"});
  CHECK_FALSE(fs::exists(dir / "fifo2"));
}

TEST_CASE("an input error found during the run leaves no directory and names the file",
          "[hostile][campaign]") {
  twmock_test::ScratchDir dir("hostile-lateerror");
  // Every mass zero: the reader accepts the file, the centring cannot
  // (once "find_centre: zero total mass" naming no file, and a .twmock-journal left).
  write_disk(dir / "zero.txt", 2000, 0.0);
  hostile::write_file(dir / "c.yaml",
                      "snapshot: {path: zero.txt}\n"
                      "observation: {fov_kpc: 10, spaxel_arcsec: 1.0}\n"
                      "tw: {methods: [tw_average], slit_width_arcsec: 1.0}\n");
  check_rejected(hostile::run(run_args("out"), dir.path()),
                 {"c.yaml (task 0): zero.txt: ", "zero total mass"});
  CHECK_FALSE(fs::exists(dir / "out"));
  // A damaged snapshot is refused before the directory is made; an old
  // run's journal in it is left as it was (once reset).
  write_disk(dir / "disk.txt", 2000, 1.0e5);
  hostile::write_file(dir / "c.yaml",
                      "snapshot: {path: disk.txt}\n"
                      "view: {phi_bar: [30, 60]}\n"
                      "observation: {fov_kpc: 10, spaxel_arcsec: 1.0}\n"
                      "tw: {methods: [tw_average], slit_width_arcsec: 1.0}\n");
  check_ok(hostile::run(run_args("old"), dir.path()));
  const std::string journal = twmock_test::slurp(dir / "old" / ".twmock-journal");
  hostile::write_file(dir / "disk.txt", "1 2 3 4 5 6 nan\n");
  check_rejected(hostile::run(run_args("old"), dir.path()),
                 {"disk.txt: line 1: column m: non-finite value nan"});
  CHECK(twmock_test::slurp(dir / "old" / ".twmock-journal") == journal);
}

TEST_CASE("a resume checks the journal and the inputs it recorded", "[hostile][campaign][resume]") {
  twmock_test::ScratchDir dir("hostile-journal");
  write_disk(dir / "disk.txt", 3000, 1.0e5);
  hostile::write_file(dir / "c.yaml",
                      "snapshot: {path: disk.txt}\n"
                      "view: {phi_bar: [20, 40, 60, 80]}\n"
                      "observation: {fov_kpc: 10, spaxel_arcsec: 1.0}\n"
                      "tw: {methods: [tw_average], slit_width_arcsec: 1.0}\n");
  check_ok(hostile::run(run_args("full"), dir.path()));
  const std::string results = twmock_test::slurp(dir / "full" / "results.csv");
  const std::string journal = twmock_test::slurp(dir / "full" / ".twmock-journal");
  CHECK_THAT(twmock_test::slurp(dir / "full" / ".twmock-complete"), Contains("results.csv\t"));

  const auto resume_from = [&](const std::string& name, const std::string& text) {
    fs::create_directories(dir / name);
    hostile::write_file(dir / name / ".twmock-journal", text);
    return hostile::run(run_args(name, {"--resume"}), dir.path());
  };
  // An entry with a result row removed (once accepted: results.csv 2 rows
  // short). Its checksum fails: it and the entries after it are run again.
  {
    std::string cut = journal;
    const std::size_t row = cut.find("\nR\t", cut.find("group 1\n"));
    REQUIRE(row != std::string::npos);
    cut.erase(row, cut.find('\n', row + 1) - row);
    const hostile::Outcome o = resume_from("cut", cut);
    hostile::check_clean(o);
    CHECK(o.exit_code == 0);
    CHECK_THAT(o.err, Contains("the entry 'group 1' is damaged"));
    CHECK(twmock_test::slurp(dir / "cut" / "results.csv") == results);
  }
  // A corrupted group line (once "internal error: stoull").
  {
    std::string bad = journal;
    bad.replace(bad.find("group 2\n"), 8, "group x2\n");
    const hostile::Outcome o = resume_from("badline", bad);
    hostile::check_clean(o);
    CHECK(o.exit_code == 0);
    CHECK(twmock_test::slurp(dir / "badline" / "results.csv") == results);
  }
  // A line of 8 MB without a newline, and a journal of an older version.
  {
    const hostile::Outcome o = resume_from("longline", journal.substr(0, journal.find("group 1\n")) +
                                                           "group 1\nR\t" + std::string(8u << 20, 'x'));
    hostile::check_clean(o);
    CHECK(o.exit_code == 0);
    CHECK(twmock_test::slurp(dir / "longline" / "results.csv") == results);
    check_rejected(resume_from("v1", "twmock-journal 1 123\ngroup 0\nend 0\n"),
                   {"written by a run with a different config (or twmock version)"});
  }
  // Stale temporaries of a killed run are removed; a resume of a complete
  // run rewrites the same files.
  hostile::write_file(dir / "full" / "results.csv.tmp-999999-0", "stale");
  fs::create_directories(dir / "full" / "maps");
  hostile::write_file(dir / "full" / "maps" / ".task_000001.fits.tmp-999999-0-123", "stale");
  check_ok(hostile::run(run_args("full", {"--resume"}), dir.path()));
  CHECK_FALSE(fs::exists(dir / "full" / "results.csv.tmp-999999-0"));
  CHECK_FALSE(fs::exists(dir / "full" / "maps" / ".task_000001.fits.tmp-999999-0-123"));
  CHECK(twmock_test::slurp(dir / "full" / "results.csv") == results);
  // The snapshot replaced before the resume (once resumed silently, mixing
  // the rows of two inputs).
  write_disk(dir / "disk.txt", 3001, 1.0e5);
  check_rejected(hostile::run(run_args("full", {"--resume"}), dir.path()),
                 {"--resume: snapshot disk.txt is not the file the interrupted run in full read", "size"});
  // A config changed before the resume.
  check_rejected(hostile::run(run_args("full", {"--resume", "--set", "view.incl=50"}), dir.path()),
                 {"different config"});
}
