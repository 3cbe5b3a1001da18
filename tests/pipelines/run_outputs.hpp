#pragma once
// What the end-to-end tests of `twmock run` share: a shell, a campaign that
// writes every kind of output, and the comparison of two runs' output
// directories (docs/OUTPUTS.md, "Same inputs, same bytes").
#include <sys/wait.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace twmock_test {

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

// Runs a shell command line; returns its exit code, stderr in `err`.
inline int shell(const std::string& command, const twmock_test::ScratchDir& dir, std::string* err = nullptr) {
  const fs::path err_file = dir / "stderr.txt";
  const int status =
      std::system((command + " > " + (dir / "stdout.txt").string() + " 2> " + err_file.string()).c_str());
  if (err) *err = slurp(err_file);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

inline std::string twmock() { return twmock_test::twmock_executable().string(); }

// A tiny campaign writing every kind of output: 2 views x 2 binning levels,
// noise, the LOSVD cube (MK), the PA scan, profiles, FITS maps and the
// intrinsic analysis (omega_true: intrinsic).
inline const char* const every_output_campaign =
    "model: {n_particles: 60000, seed: 7}\n"
    "snapshot: {omega_true: intrinsic}\n"
    "view: {phi_bar: [30, 60], incl: 45}\n"
    "observation:\n"
    "  fov_kpc: 12\n"
    "  spaxel_arcsec: 1.0\n"
    "  psf: {fwhm_arcsec: 2}\n"
    "  noise: {enabled: true, seed: 99}\n"
    "  binning: {target_sn: [0, 80]}\n"
    "  cube: {enabled: true, channel_kms: 40, v_max_kms: 400}\n"
    "tw:\n"
    "  methods: [tw_average, tw_fit, mk, twr]\n"
    "  slit_width_arcsec: 1.0\n"
    "  footprint: exact\n"
    "  pa_scan: {enabled: true, dpa_min_deg: -2, dpa_max_deg: 2, step_deg: 2}\n"
    "output: {maps: true, profiles: true}\n";

// Every regular file under `dir`, as paths relative to it (sorted).
inline std::vector<std::string> files_under(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out.push_back(fs::relative(e.path(), dir).string());
  std::sort(out.begin(), out.end());
  return out;
}

// manifest.json without the fields that describe the execution, not the
// results (docs/OUTPUTS.md, "Same inputs, same bytes"): command, start_time,
// end_time, wall_seconds, tasks_resumed, mpi_ranks, threads, stage_seconds.
inline std::string manifest_without_execution(const std::string& manifest) {
  static const std::vector<std::string> execution = {
      "command", "start_time", "end_time", "wall_seconds", "tasks_resumed", "mpi_ranks", "threads"};
  std::istringstream in(manifest);
  std::string line, out;
  bool in_stages = false;
  while (std::getline(in, line)) {
    if (in_stages) {
      in_stages = line != "  },";
      continue;
    }
    if (line == "  \"stage_seconds\": {") {
      in_stages = true;
      continue;
    }
    bool skip = false;
    for (const auto& key : execution) skip = skip || line.rfind("  \"" + key + "\": ", 0) == 0;
    if (!skip) out += line + "\n";
  }
  return out;
}

// Checks that two runs' output directories hold the same files, each
// byte-identical, except: manifest.json (compared without its execution
// fields), .twmock-complete (compared without manifest.json's size),
// .twmock-fft-wisdom (its lines in any order) and .twmock-journal (it keeps
// each group's stage timings), as docs/OUTPUTS.md says.
inline void check_same_outputs(const fs::path& a, const fs::path& b) {
  INFO(a.string() + " vs " + b.string());
  const std::vector<std::string> names = files_under(a);
  REQUIRE(files_under(b) == names);
  for (const std::string& name : names) {
    INFO(name);
    if (name == ".twmock-journal") continue;
    if (name == "manifest.json") {
      const std::string m = manifest_without_execution(slurp(a / name));
      CHECK_THAT(m, Contains("\"task_count\": ") && !Contains("\"stage_seconds\""));
      CHECK(manifest_without_execution(slurp(b / name)) == m);
    } else if (name == ".twmock-complete") {
      auto others = [](const std::string& text) {
        std::istringstream in(text);
        std::string line, out;
        while (std::getline(in, line))
          if (line.rfind("manifest.json\t", 0) != 0) out += line + "\n";
        return out;
      };
      CHECK(others(slurp(b / name)) == others(slurp(a / name)));
    } else if (name == ".twmock-fft-wisdom") {
      // (--fft-measure only) FFTW exports its wisdom in the order of its
      // hash table, which an import changes: the same entries, in any order.
      auto entries = [](const std::string& text) {
        std::istringstream in(text);
        std::vector<std::string> lines;
        for (std::string line; std::getline(in, line);) lines.push_back(line);
        std::sort(lines.begin(), lines.end());
        return lines;
      };
      CHECK(entries(slurp(b / name)) == entries(slurp(a / name)));
    } else {
      CHECK(slurp(b / name) == slurp(a / name));
    }
  }
}

}  // namespace twmock_test
