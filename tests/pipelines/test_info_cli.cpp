// End-to-end test of `twmock info`: the executable on an HDF5 snapshot
// written by mock::write_snapshot_hdf5 from a GalaxyModel sample, and its
// one-line errors for a missing file and a file that is not a snapshot.
#include <sys/wait.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "mock/galaxy_model.hpp"
#include "mock/snapshot_io.hpp"
#include "test_support.hpp"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

using twmock_test::slurp;

// Runs `twmock ARGS`; returns the exit code, stdout and stderr.
int twmock(const std::string& args, const twmock_test::ScratchDir& dir, std::string& out, std::string& err) {
  const int status = std::system((twmock_test::twmock_executable().string() + " " + args + " > " +
                                  (dir / "stdout.txt").string() + " 2> " + (dir / "stderr.txt").string())
                                     .c_str());
  out = slurp(dir / "stdout.txt");
  err = slurp(dir / "stderr.txt");
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The numbers after `label` on the lines of one summary block.
std::vector<double> numbers_after(const std::string& block, const std::string& label) {
  const std::size_t at = block.find(label);
  if (at == std::string::npos) return {};
  const std::string line = block.substr(at + label.size(), block.find('\n', at) - at - label.size());
  std::vector<double> v;
  const std::regex number(R"([-+]?[0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)");
  for (auto it = std::sregex_iterator(line.begin(), line.end(), number); it != std::sregex_iterator(); ++it)
    v.push_back(std::stod(it->str()));
  return v;
}

}  // namespace

TEST_CASE("twmock info reports N, mass, A2 and the bar phase of a written snapshot", "[cli][info]") {
  twmock_test::ScratchDir dir("info");
  mock::GalaxyModelParams params;
  params.n_particles = 200000;
  params.seed = 11;
  mock::ParticleSet p = mock::GalaxyModel(params).sample();
  // Turn the galaxy by 30 deg about z: the model's bar lies along +x, so
  // the m = 2 phase `info` finds must be 30 deg.
  const double c = std::cos(30.0 * M_PI / 180.0), s = std::sin(30.0 * M_PI / 180.0);
  std::map<int, std::size_t> n_of_type;
  std::map<int, double> mass_of_type;
  double total_mass = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double x = p.x[i], y = p.y[i], vx = p.vx[i], vy = p.vy[i];
    p.x[i] = static_cast<float>(c * x - s * y);
    p.y[i] = static_cast<float>(s * x + c * y);
    p.vx[i] = static_cast<float>(c * vx - s * vy);
    p.vy[i] = static_cast<float>(s * vx + c * vy);
    ++n_of_type[p.type[i]];
    mass_of_type[p.type[i]] += p.mass[i];
    total_mass += p.mass[i];
  }
  const fs::path snap = dir / "galaxy.hdf5";
  mock::write_snapshot_hdf5(p, snap);

  std::string out, err;
  REQUIRE(twmock("info " + snap.string(), dir, out, err) == 0);
  INFO(out);
  CHECK(err.empty());
  CHECK_THAT(out, Contains(snap.string()) && Contains("hdf5"));
  // One block per type, then "all selected types" when there are several.
  for (const auto& [type, n] : n_of_type) {
    const std::size_t at = out.find("\ntype " + std::to_string(type) + " (");
    REQUIRE(at != std::string::npos);
    const std::string block = out.substr(at, out.find("\n\n", at) - at);
    CHECK(numbers_after(block, "  N ") == std::vector<double>{static_cast<double>(n)});
    // Printed with 4 decimals in %e: relative rounding below 5e-5.
    const auto m = numbers_after(block, "  total mass ");
    REQUIRE(m.size() == 1);
    CHECK_THAT(m[0], Catch::Matchers::WithinRel(mass_of_type[type], 1.0e-4));
  }
  const std::size_t all = out.find("all selected types");
  REQUIRE((n_of_type.size() == 1 || all != std::string::npos));
  const std::string block = out.substr(n_of_type.size() == 1 ? out.find("\ntype ") : all);
  CHECK(numbers_after(block, "  N ") == std::vector<double>{static_cast<double>(p.size())});
  const auto m = numbers_after(block, "  total mass ");
  REQUIRE(m.size() == 1);
  CHECK_THAT(m[0], Catch::Matchers::WithinRel(total_mass, 1.0e-4));
  // A2 max: a strong bar (the model's bar has A2 well above 0.2); phase: 30
  // deg to within the 2-deg scatter of the m = 2 phase with 2e5 particles.
  const auto a2 = numbers_after(block, "A2 max ");
  REQUIRE(a2.size() >= 1);
  CHECK(a2[0] > 0.2);
  CHECK(a2[0] < 1.0);
  const auto phase = numbers_after(block, "phase ");
  REQUIRE(phase.size() >= 2);
  CHECK_THAT(phase[0], Catch::Matchers::WithinAbs(30.0, 2.0));
  CHECK_THAT(phase[1], Catch::Matchers::WithinAbs(30.0, 2.0));
}

TEST_CASE("twmock info on a missing or non-snapshot file exits 1 with one line naming it",
          "[cli][info][input]") {
  twmock_test::ScratchDir dir("info-bad");
  const fs::path missing = dir / "no_such_snapshot.hdf5";
  const fs::path text = dir / "notes.txt";
  std::ofstream(text) << "these are not particles\n";
  for (const fs::path& path : {missing, text}) {
    INFO(path);
    std::string out, err;
    CHECK(twmock("info " + path.string(), dir, out, err) == 1);
    CHECK(out.empty());
    CHECK_THAT(err, Contains(path.string()) && Contains("twmock: error: "));
    CHECK(std::count(err.begin(), err.end(), '\n') == 1);
  }
}

TEST_CASE("twmock info lists every type in the file, selected or not, and uses a lone non-default type",
          "[cli][info][types]") {
  twmock_test::ScratchDir dir("info-types");
  mock::GalaxyModelParams params;
  params.n_particles = 20000;
  mock::ParticleSet p = mock::GalaxyModel(params).sample();
  SECTION("halo (type 1) and disk (type 2): the halo is listed, not selected") {
    mock::ParticleSet both = p;
    for (std::size_t i = 0; i < 5000; ++i)
      both.push_back(p.x[i] * 3.0f, p.y[i] * 3.0f, p.z[i] * 10.0f, 0.0f, 0.0f, 0.0f, 1.0e6f, 1);
    const fs::path snap = dir / "both.hdf5";
    mock::write_snapshot_hdf5(both, snap);
    std::string out, err;
    REQUIRE(twmock("info " + snap.string(), dir, out, err) == 0);
    INFO(out);
    CHECK_THAT(out, Contains("type 1 (dark matter): 5000  [not selected]") &&
                        Contains("type 2 (disk): 20000  [selected]"));
    CHECK_THAT(out, !Contains("note "));
  }
  SECTION("a disk stored as type 1 only is used, with a note") {
    for (auto& t : p.type) t = 1;
    const fs::path snap = dir / "disk1.hdf5";
    mock::write_snapshot_hdf5(p, snap);
    std::string out, err;
    REQUIRE(twmock("info " + snap.string(), dir, out, err) == 0);
    INFO(out);
    CHECK_THAT(out, Contains("type 1 (dark matter): 20000  [selected]") && Contains("selected types    1") &&
                        Contains("note ") && Contains("so that type is used"));
    CHECK(out.find("\ntype 1 (dark matter)") != std::string::npos);  // its summary block
  }
}
