#pragma once
// A task's steps once its maps are observed (docs/ARCHITECTURE.md, "The
// per-task runner"): the simulation's own truth where keys ask for it
// (docs/INTRINSIC.md), the TW options of a mock (its bar angle is known),
// the particle resamplings of the error bars, the TW measurement, and the
// convergence verdict at the field's edge. The campaign executor and the
// Python module's measure() call this one function, so that both give the
// same numbers, statuses and reasons.
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "mock/particles.hpp"
#include "pipelines/campaign.hpp"
#include "pipelines/observe_task.hpp"
#include "pipelines/particle_resampling.hpp"
#include "pipelines/run_config.hpp"
#include "twcore/tw_method.hpp"

namespace pipelines {

// The truth of one source (its particles, with snapshot.series its series).
struct IntrinsicTruth {
  std::optional<double> omega_kms_kpc;
  std::string omega_source;                                      // intrinsic:series | intrinsic:single
  std::string omega_error;                                       // why there is no omega
  std::map<std::string, std::optional<double>> bar_lengths_kpc;  // criterion -> value (paper included)
  std::string bar_error;
  std::optional<double> re_kpc;
  std::optional<double> bar_ellipticity;  // at the first ellipticity maximum
  std::string vertical_structure;         // what it found, when significant (buckling, a bent bar)
  std::string dir;                        // where its files went, relative to the output directory
};

// The source's truth on demand: computed on the first call (by whoever holds
// the particles: the executor's cache, a Python Snapshot), then kept.
using TruthSource = std::function<std::shared_ptr<const IntrinsicTruth>()>;

// A truth source for `particles` read with `config`'s snapshot keys that
// computes once, writing no files (the Python module's).
TruthSource memoized_truth(const RunConfig& config, std::shared_ptr<const mock::ParticleSet> particles);

// The Re a task's field of view is sized with (observation.fov.size_re):
// snapshot.re_kpc, or the truth's with re_kpc: intrinsic (its seconds added
// to (*times)["intrinsic"] if given).
std::optional<double> task_re_kpc(const RunConfig& config, const TruthSource& truth,
                                  StageTimes* times = nullptr);

// What the measurement needs of the source besides its maps.
struct TaskSource {
  std::shared_ptr<const mock::ParticleSet> particles;  // none: maps without particles (no resampling)
  TaskObservation observation;                         // how the maps were made
  TruthSource truth;                                   // needed when config.uses_intrinsic()
};

struct TaskMeasurement {
  std::optional<twcore::TwResult> tw;  // none when the view could not be measured
  std::string why_not;                 // then why (the rows' reason)
  twcore::TwOptions options;           // as measured: the truth's bar length, the bar angle
  TaskTruth truth;                     // results.csv's truth columns
};

// Measures `maps` with `tw` (config.tw, or Python's keys and map-
// dependent defaults). re_kpc is the Re the field of view was sized with.
// Adds the seconds of the stages to *times if given ("intrinsic", "tw",
// "particle_resampling").
// `no_field` (ObservedTask::no_field) makes the view unmeasurable.
TaskMeasurement measure_task(const twcore::MapSet& maps, const std::string& no_field, const RunConfig& config,
                             twcore::TwOptions tw, std::optional<double> re_kpc, const TaskSource& source,
                             ParticleResampler& resampler, StageTimes* times = nullptr);

}  // namespace pipelines
