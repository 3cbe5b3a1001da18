// twmock make-galaxy [CONFIG] --out FILE: the built-in barred galaxy of the
// config's `model:` section (or the defaults; model.kind kinematic or
// response) as a Gadget-style HDF5 snapshot; with --times, one snapshot per
// time, so that `twmock intrinsic` can measure a series of it.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "mock/galaxy_model.hpp"
#include "mock/model_evolution.hpp"
#include "mock/response_model.hpp"
#include "mock/snapshot_io.hpp"
#include "pipelines/config_loader.hpp"
#include "pipelines/config_schema.hpp"
#include "twcore/error.hpp"
#include "twcore/units.hpp"

namespace pipelines::cli {
namespace {

struct MakeGalaxyArgs {
  std::string config;
  std::string out;
  std::vector<std::string> sets;
  std::vector<double> times;  // Gyr; empty: one snapshot at t = 0
  bool quiet = false;
};

// OUT with _NNN before its extension: r.hdf5 -> r_000.hdf5, r_001.hdf5, ...
// (names that sort in time order, for a glob in snapshot.series).
std::filesystem::path series_path(const std::filesystem::path& out, std::size_t k) {
  char index[16];
  std::snprintf(index, sizeof index, "_%03zu", k);
  return out.parent_path() / (out.stem().string() + index + out.extension().string());
}

void check_times(const std::vector<double>& times) {
  if (times.size() > 1000)  // three digits keep the names in time order
    throw twcore::ConfigError("make-galaxy: --times gives " + std::to_string(times.size()) +
                              " times; at most 1000 snapshots");
  for (std::size_t k = 0; k < times.size(); ++k) {
    const bool ok = std::isfinite(times[k]) && times[k] >= 0.0 && (k == 0 || times[k] > times[k - 1]);
    if (!ok)
      throw twcore::ConfigError("make-galaxy: --times " + fmt::format("{}", times[k]) + " (entry " +
                                std::to_string(k + 1) +
                                "): expected finite times >= 0 Gyr in strictly increasing order");
  }
}

// The galaxy at each time (docs/MODEL.md): the kinematic model's t = 0
// realisation carried along its mean flow ("The model at a time t"), or the
// response galaxy's orbits integrated on past the end of its settle time.
// Header Time in the written files' unit, kpc / (km/s), as `twmock intrinsic` reads it.
// `written` counts the files in place, for the caller to remove on failure.
std::size_t write_series(const mock::GalaxyModelParams& model, const MakeGalaxyArgs& args,
                         std::size_t& written) {
  mock::SnapshotWriteOptions opt;
  if (model.kind == mock::ModelKind::response) {
    const auto sets = mock::ResponseModel(model).sample_at(args.times);
    for (std::size_t k = 0; k < sets.size(); ++k) {
      opt.time = args.times[k] * twcore::units::per_gyr_per_kms_per_kpc;
      mock::write_snapshot_hdf5(sets[k], series_path(args.out, k), opt);
      ++written;
    }
    return sets.front().size();
  }
  const mock::GalaxyModel galaxy(model);
  const mock::ParticleSet start = galaxy.sample();
  for (std::size_t k = 0; k < args.times.size(); ++k) {
    opt.time = args.times[k] * twcore::units::per_gyr_per_kms_per_kpc;
    mock::write_snapshot_hdf5(mock::model_at_time(galaxy, start, args.times[k]), series_path(args.out, k),
                              opt);
    ++written;
  }
  return start.size();
}

void make_galaxy(const MakeGalaxyArgs& args) {
  ConfigOverrides overrides;
  // `--set seed=3` means model.seed: make-galaxy has only the model section.
  for (const auto& s : args.sets) {
    const std::string key = s.substr(0, s.find('='));
    overrides.sets.push_back(find_field(key) || is_section(key) ? s : "model." + s);
  }
  std::optional<std::filesystem::path> file;
  if (!args.config.empty()) file = args.config;
  const CampaignConfig config = load_campaign_config(file, overrides);
  for (const auto& axis : config.axes)
    if (axis.path.compare(0, 6, "model.") == 0)
      throw twcore::ConfigError(config.source + ": " + axis.path +
                                " is a sweep; make-galaxy makes one galaxy (give a single value)");
  if (!args.times.empty()) {
    check_times(args.times);
    const auto t0 = std::chrono::steady_clock::now();
    std::size_t n = 0, written = 0;
    try {
      n = write_series(config.base.model, args, written);
    } catch (...) {  // no partial series: remove the snapshots already written
      std::error_code ec;
      for (std::size_t k = 0; k < written; ++k) std::filesystem::remove(series_path(args.out, k), ec);
      throw;
    }
    if (!args.quiet)
      std::printf(
          "twmock make-galaxy: %zu snapshots of %zu particles (Omega_b = %.4g km/s/kpc, t = %.4g to %.4g "
          "Gyr) -> %s ... %s (%.2f s)\n",
          args.times.size(), n, config.base.model.omega_bar_kms_kpc, args.times.front(), args.times.back(),
          series_path(args.out, 0).c_str(), series_path(args.out, args.times.size() - 1).c_str(),
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    return;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const mock::ParticleSet particles = mock::sample_builtin_galaxy(config.base.model);
  const auto t1 = std::chrono::steady_clock::now();
  mock::write_snapshot_hdf5(particles, args.out);
  const auto t2 = std::chrono::steady_clock::now();
  if (!args.quiet)
    std::printf(
        "twmock make-galaxy: %zu particles (Omega_b = %.4g km/s/kpc) -> %s (sample %.2f s, write %.2f s)\n",
        particles.size(), config.base.model.omega_bar_kms_kpc, args.out.c_str(),
        std::chrono::duration<double>(t1 - t0).count(), std::chrono::duration<double>(t2 - t1).count());
}

}  // namespace

void add_make_galaxy_command(CLI::App& app) {
  auto args = std::make_shared<MakeGalaxyArgs>();
  auto* cmd =
      app.add_subcommand("make-galaxy",
                         "Write the built-in barred galaxy (the config's model: section, or the defaults, "
                         "with --set overrides) as an HDF5 snapshot.");
  cmd->add_option("config", args->config, "YAML config whose model: section is used (optional)");
  cmd->add_option("--out", args->out, "output HDF5 file")->required();
  cmd->add_option("--set", args->sets,
                  "override a model key: --set model.n_particles=1e5 (or n_particles=1e5)");
  cmd->add_option("--times", args->times,
                  "write one snapshot per time [Gyr, >= 0, increasing], OUT_000.hdf5, OUT_001.hdf5, ... "
                  "(header Time in kpc/(km/s)), for `twmock intrinsic`")
      ->delimiter(',');
  cmd->add_flag("--quiet", args->quiet, "print nothing on success");
  cmd->callback([args] { make_galaxy(*args); });
}

}  // namespace pipelines::cli
