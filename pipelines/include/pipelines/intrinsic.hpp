#pragma once
// The intrinsic analysis of snapshot files (docs/INTRINSIC.md): reading a
// series, their times, the analysis (mock/intrinsic.hpp), and its files
// (intrinsic.json and CSVs). `twmock intrinsic` and the campaign executor
// (snapshot.omega_true: intrinsic) both call this.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "mock/intrinsic.hpp"
#include "mock/snapshot_io.hpp"

namespace pipelines {

struct IntrinsicInputs {
  std::vector<std::string> snapshots;  // in increasing time
  mock::SnapshotReadOptions read;
  // The snapshots' times in Gyr: given (one per snapshot), else the header
  // Time times time_unit_gyr, else times the unit `time_unit` names:
  // "header" (the default: the unit the file records, docs/SNAPSHOTS.md,
  // else Gadget's code length / code velocity), "code" (that convention,
  // whatever the file says), or a unit (mock::time_unit_in_gyr: Gyr, Myr, ...).
  std::vector<double> times_gyr;
  std::optional<double> time_unit_gyr;
  std::string time_unit = "header";
  mock::IntrinsicOptions options;
  mock::PatternSpeedMethod method = mock::PatternSpeedMethod::automatic;
  // Called with (snapshots analysed, snapshots) before the first is read and
  // after each; it may throw to stop the analysis (nothing is written: the
  // files come after). The Python module's progress callback and
  // KeyboardInterrupt (python/src/interruptible.hpp).
  std::function<void(std::size_t done, std::size_t total)> progress;
};

// ConfigError unless `time_unit` is header, code or a time unit; `where`
// names the option or key in the message ("--time-unit", "snapshot.time_unit").
void check_time_unit(const std::string& time_unit, const std::string& where);

// "snap_*.hdf5" -> the matching files, sorted by name; a name without
// wildcards (*, ?, [) is returned as it is. InputError when a pattern
// matches nothing.
std::vector<std::string> expand_snapshot_glob(const std::string& pattern);

// Reads the headers first (times, order: InputError before any particle is
// read), then each snapshot in turn (one in memory at a time). Selection
// notes of the readers (a file of one non-default type) go to `notes`.
mock::IntrinsicReport run_intrinsic(const IntrinsicInputs& inputs, std::vector<std::string>* notes = nullptr);

struct IntrinsicProvenance {
  std::string program_version;
  std::string git_hash;
  std::string command;
  std::vector<std::string> snapshots;
  bool all_modes = false;  // profiles.csv with A1, A3, A4 too
};

// intrinsic.json (the summary: docs/INTRINSIC.md lists every key; lengths
// kpc, angles deg, speeds km/s/kpc; null where undefined, with a note).
std::string intrinsic_json(const mock::IntrinsicReport& report, const mock::IntrinsicOptions& options,
                           const IntrinsicProvenance& provenance);

// Writes dir/intrinsic.json, profiles.csv, snapshots.csv, omega_r.csv,
// isophotes.csv, face_on.csv and (from three snapshots) spectrogram.csv,
// each through a temporary name; creates dir. Returns the file names.
std::vector<std::string> write_intrinsic_outputs(const mock::IntrinsicReport& report,
                                                 const mock::IntrinsicOptions& options,
                                                 const std::filesystem::path& dir,
                                                 const IntrinsicProvenance& provenance);

}  // namespace pipelines
