// twmock make-galaxy [CONFIG] --out FILE: the built-in barred galaxy of the
// config's `model:` section (or the defaults; model.kind kinematic or
// response) as a Gadget-style HDF5 snapshot.
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "mock/response_model.hpp"
#include "mock/snapshot_io.hpp"
#include "pipelines/config_loader.hpp"
#include "pipelines/config_schema.hpp"
#include "twcore/error.hpp"

namespace pipelines::cli {
namespace {

struct MakeGalaxyArgs {
  std::string config;
  std::string out;
  std::vector<std::string> sets;
  bool quiet = false;
};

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
  cmd->add_flag("--quiet", args->quiet, "print nothing on success");
  cmd->callback([args] { make_galaxy(*args); });
}

}  // namespace pipelines::cli
