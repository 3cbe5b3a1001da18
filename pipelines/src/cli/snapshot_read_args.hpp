#pragma once
// The snapshot-reading options of the commands that read snapshots
// (`info`, `intrinsic`): one declaration of the flags and their mapping onto
// mock::SnapshotReadOptions (docs/SNAPSHOTS.md).
#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mock/snapshot_io.hpp"

namespace pipelines::cli {

struct SnapshotReadArgs {
  std::string format = "auto";
  std::vector<int> types;
  bool no_h = false;
  bool comoving = false;
  std::optional<double> hubble, length_kpc, velocity_kms, mass_msun;

  void add_to(CLI::App* cmd) {
    cmd->add_option("--format", format, "auto (by content), hdf5, gadget2 or ascii")->capture_default_str();
    cmd->add_option("--types", types, "Particle types, comma separated (default: those of 2,3,4 present)")
        ->delimiter(',');
    cmd->add_flag("--no-h", no_h, "Do not divide lengths and masses by h (HubbleParam)");
    cmd->add_option("--hubble", hubble, "Use this h instead of the file's HubbleParam");
    cmd->add_flag("--comoving", comoving, "Convert comoving to physical (multiply by a^a_scaling)");
    cmd->add_option("--length-unit-kpc", length_kpc, "One code length unit in kpc (before h)");
    cmd->add_option("--velocity-unit-kms", velocity_kms, "One code velocity unit in km/s");
    cmd->add_option("--mass-unit-msun", mass_msun, "One code mass unit in Msun (before h)");
  }

  mock::SnapshotReadOptions options() const {
    mock::SnapshotReadOptions o;
    o.format = mock::parse_snapshot_format(format);
    o.types = types;
    o.divide_by_h = !no_h;
    o.comoving_to_physical = comoving;
    o.hubble_param = hubble;
    o.units.length_kpc = length_kpc;
    o.units.velocity_kms = velocity_kms;
    o.units.mass_msun = mass_msun;
    return o;
  }
};

}  // namespace pipelines::cli
