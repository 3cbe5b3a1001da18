#pragma once
// The typed configuration of one mock observation + TW measurement: every
// section of a twmock YAML config (docs/CONFIG.md). The other libraries own
// their option structs (mock::ObservationOptions, twcore::TwOptions, ...);
// this struct only gathers them with the two sections pipelines owns.
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "mock/galaxy_model_params.hpp"
#include "mock/observation_options.hpp"
#include "mock/snapshot_io.hpp"
#include "mock/snapshot_tools.hpp"
#include "mock/view.hpp"
#include "twcore/csv_table.hpp"
#include "twcore/field_of_view.hpp"
#include "twcore/pa_diagnostic.hpp"
#include "twcore/survey_write.hpp"
#include "twcore/tw_options.hpp"

namespace pipelines {

// `snapshot:` where the particles come from. An empty path means the
// built-in galaxy of the `model:` section.
struct SnapshotSection {
  std::string path;  // empty = built-in model
  // snapshot.format, snapshot.types, snapshot.units.* (length_kpc,
  // velocity_kms, mass_msun, divide_by_h); the other read options keep
  // mock's defaults.
  mock::SnapshotReadOptions read;
  // snapshot.centre (frame.recentre) and snapshot.align_bar
  // (frame.align_bar); the other frame options keep mock's defaults.
  mock::DiskFrameOptions frame;
  std::optional<double> omega_true;  // km/s/kpc, when known (always known for the model)
  // The simulation's own truth (docs/INTRINSIC.md): snapshot.omega_true:
  // intrinsic measures Omega_p from the particles, from the series when one
  // is given (paths, or one glob pattern); snapshot.re_kpc: a number or
  // intrinsic, the Re that converge_dist_re is expressed in.
  bool omega_true_intrinsic = false;
  std::vector<std::string> series;
  std::string time_unit = "header";  // of the series' header Time (pipelines::IntrinsicInputs)
  std::optional<double> re_kpc;
  bool re_intrinsic = false;
  bool operator==(const SnapshotSection&) const = default;
};

// `intrinsic:` how a campaign's intrinsic truth (the keys above set to
// intrinsic, or a snapshot's auto bar length) takes corotation: from the
// particles' own gravity, plus a rigid potential the snapshot does not hold
// (mock::IntrinsicOptions; `twmock intrinsic --gravity --external-potential`).
struct IntrinsicSection {
  bool gravity = false;
  std::string external_potential;  // mock::parse_external_potential's spec; "" = none
  double gravity_softening_kpc = 0.05;
};

// `output:` where and what to write.
struct OutputSection {
  std::string dir = "out/twmock";
  bool maps = false;      // write maps/<task>.fits
  bool profiles = false;  // write profiles.csv (convergence profiles)
  // Sky position of the galaxy centre: maps/*.fits get a celestial WCS.
  std::optional<double> ra_deg, dec_deg;
  // observation.output_layout: twmock's FITS, or a survey's (twcore/survey_write.hpp).
  twcore::WriteLayout layout = twcore::WriteLayout::twmock;
  // output.table_format: the tables as CSV, or as ECSV with each column's
  // unit and description (pipelines/output_columns.hpp).
  twcore::TableFormat table_format = twcore::TableFormat::csv;
};

// `run:` how a campaign runs (not what it computes: outside the config hash).
struct RunSection {
  // run.max_memory: twmock run refuses a campaign whose estimated peak
  // memory per rank (twmock plan) exceeds it; none: only the available memory.
  std::optional<double> max_memory_bytes;
};

// `tw.pa_scan:` the empirical disk-PA diagnostic (paper Sect. 4.5.2) run on
// every task over trial dPA, written to pa_scan.csv.
struct PaScanSection {
  bool enabled = false;
  twcore::PaScanOptions range;  // dpa_min_deg, dpa_max_deg, step_deg
};

// `observation.fov:` the instrument's field of view as a spaxel mask, and
// the verdict on it (docs/INSTRUMENTS.md). size_re, when set, scales the
// shape so that its half-width (circle, hexagon: the radius) is size_re Re.
struct FovSection {
  twcore::FieldOfView field;
  std::optional<double> size_re;
  double edge_tolerance = 0.02;  // largest drift of Omega_p over the outer quarter of the slits
};

struct RunConfig {
  SnapshotSection snapshot;
  IntrinsicSection intrinsic;
  mock::GalaxyModelParams model;
  mock::ViewParams view;
  mock::ObservationOptions observation;
  twcore::TwOptions tw;
  PaScanSection pa_scan;   // the tw.pa_scan.* keys
  FovSection fov;          // the observation.fov.* keys
  std::string instrument;  // observation.instrument: a preset name, "" = none
  // Keys the config file or --set gave: an instrument preset leaves them as given.
  std::set<std::string> explicit_keys;
  OutputSection output;
  RunSection run;
  // tw.bar_half_length_kpc: intrinsic[:criterion] -> the criterion
  // (mock::bar_length_criteria()); empty = the number in tw.
  std::string bar_length_intrinsic;
  bool bar_ellipticity_intrinsic = false;  // tw.bar_ellipticity: intrinsic
  // tw.bar_half_length_kpc / tw.bar_ellipticity: auto (the defaults): the
  // built-in model's own bar; a snapshot's measured one where the intrinsic
  // analysis finds it (measure_task.cpp, docs/CONFIG.md).
  bool bar_length_auto = true;
  bool bar_ellipticity_auto = true;

  bool uses_model() const { return snapshot.path.empty(); }
  // A snapshot whose bar the auto defaults measure.
  bool measures_bar_by_default() const { return !uses_model() && (bar_length_auto || bar_ellipticity_auto); }
  bool uses_intrinsic() const {
    return snapshot.omega_true_intrinsic || snapshot.re_intrinsic || !bar_length_intrinsic.empty() ||
           bar_ellipticity_intrinsic || measures_bar_by_default();
  }
};

}  // namespace pipelines
