#pragma once
// The campaign runner: runs every task group of a plan (OpenMP threads over
// groups, or an MPI work queue over ranks), journals each completed group,
// and writes results.csv, slits.csv, profiles.csv, manifest.json and
// resolved_config.yaml (and pa_scan.csv with tw.pa_scan) in task order (docs/OUTPUTS.md). Every number in
// them is independent of the thread and rank count.
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pipelines/tasks.hpp"
#include "twcore/tw_method.hpp"

namespace pipelines {

// One TW method's result on one task (a row of results.csv): twcore's typed
// result, and what the row takes from the whole measurement. Text only when
// the row is written (campaign_outputs.cpp).
struct MethodResult {
  twcore::MethodResult tw;  // tw.name is the method's (TwMethod) name
  std::optional<double> xc_kpc;
  std::optional<double> vsys_kms;
  std::optional<twcore::XcVsysMode> xc_vsys_mode;  // none when the task was not measured
  std::optional<double> converge_dist_kpc;
};

// One point of a slit's convergence profile (output.profiles): a row of
// profiles.csv, formatted at output next to its columns
// (convergence_profile_columns(), campaign_outputs.cpp).
struct ProfileRow {
  twcore::SlitSpec slit;
  twcore::ProfilePoint point;
};

// The simulation's own truth, when the executor measured it (keys set to
// intrinsic, docs/INTRINSIC.md); otherwise the rows use the task's.
struct TaskTruth {
  std::optional<double> omega_true;
  std::string omega_true_source;              // intrinsic:series | intrinsic:single | intrinsic (failed)
  std::optional<double> bar_half_length_kpc;  // the one the inner slits used
  std::string bar_half_length_source;         // config | model | intrinsic:<criterion> | data-driven
  std::optional<double> re_kpc;
  std::string note;  // why a truth is missing (in every row's reason, measure_task)
  std::string vertical_note;  // the bar's vertical structure at this inclination (in every row's notes)
};

struct TaskResult {
  std::optional<int> n_bins;
  std::vector<MethodResult> methods;
  // The cells of twcore's own tables (twcore::CsvTable::rows(), the rows
  // `twmock measure` writes): for TaskExecutor::slit_columns() and
  // pa_scan_columns() (tw.pa_scan).
  std::vector<std::vector<std::string>> slit_rows;
  std::vector<ProfileRow> profile_rows;
  std::vector<std::vector<std::string>> pa_rows;
  // twr in tw.methods: twcore::radial_tw_table's cells (radial_tw.csv).
  std::vector<std::vector<std::string>> radial_rows;
  TaskTruth truth;
};

// Seconds spent per stage ("load", "project", "psf", "observe", "tw", ...).
using StageTimes = std::map<std::string, double>;

// Runs the tasks of one group. One executor per thread (it owns the
// projection buffers and the PSF plan cache of that thread).
class TaskExecutor {
 public:
  virtual ~TaskExecutor() = default;
  virtual std::vector<TaskResult> run_group(const CampaignPlan& plan, const TaskGroup& group,
                                            StageTimes& times) = 0;
  // Called once per process before it runs any group. `stored` is the run's
  // per-process state (FFTW wisdom; empty for a fresh run): with it, every
  // choice a process could make differently (FFTW_MEASURE plans, chosen by
  // timing) is the stored one. Returns the state to store with the run and
  // hand to the MPI ranks. The default keeps no state.
  virtual std::string prepare(const CampaignPlan& /*plan*/, const std::string& stored) { return stored; }
  // Called before the output directory is touched: checks what the plan's
  // groups will read and build (snapshot headers, grids), so that a bad
  // input is refused before anything is written. The default checks nothing.
  virtual void check(const CampaignPlan& /*plan*/) {}
  virtual std::vector<std::string> slit_columns() const = 0;
  virtual std::vector<std::string> profile_columns() const = 0;
};
using ExecutorFactory = std::function<std::unique_ptr<TaskExecutor>()>;

// The most threads a run uses: 4 per hardware thread (at least 4, at most
// 1024). More only divide the same cores, each with its own projection
// buffers, and 1e5 overflowed libgomp's stack.
int max_thread_count();

// `twmock run --shard K/N`: the K-th (from 1) of N slices of a plan's
// groups, each a contiguous run of groups, the same for every run of the plan.
struct Shard {
  std::size_t k = 1, n = 1;
  // The groups [first, last) of this shard in a plan of n_groups.
  std::size_t first(std::size_t n_groups) const { return (k - 1) * n_groups / n; }
  std::size_t last(std::size_t n_groups) const { return k * n_groups / n; }
  std::string text() const { return std::to_string(k) + "/" + std::to_string(n); }
};

struct RunOptions {
  std::filesystem::path out_dir;
  bool resume = false;
  bool quiet = false;
  double progress_interval_s = 5.0;  // between plain progress lines in a log (not a terminal)
  // Called with (tasks done, tasks of the run) after each journaled group
  // (and once before the first, in one process), under the runner's lock,
  // on whichever thread finished the group (rank 0 under MPI), quiet or not.
  // It may throw to stop the run: the run ends as on any error (the groups
  // journaled so far kept for --resume, nothing half-written). The Python
  // module's progress callback and KeyboardInterrupt (python/src/interruptible.hpp).
  std::function<void(std::size_t done, std::size_t total)> on_progress;
  int threads = 0;                   // 0 = OpenMP's default, n = at most n (mock/threads.hpp)
  // FFTW wisdom shared between runs (--fft-wisdom): read before planning if
  // it exists, written after. Runs sharing it give byte-identical outputs.
  // A resume prefers the wisdom stored in out_dir (.twmock-fft-wisdom).
  std::filesystem::path fft_wisdom_file;
  // Run only this slice of the groups into out_dir: its journal and
  // .twmock-shard, for `twmock merge` (docs/OUTPUTS.md, "Shards").
  std::optional<Shard> shard;
  // For tests of --resume: stop (as if killed) after this many groups are journaled.
  std::optional<std::size_t> stop_after_groups;
  // For manifest.json.
  std::string version = "unknown";
  std::string git_hash = "unknown";
  std::string command_line;
  std::string fft_plans;  // "FFTW_ESTIMATE" or "FFTW_MEASURE" (empty: not written)
};

struct RunSummary {
  std::size_t n_tasks = 0;
  std::size_t n_recovered = 0;  // tasks taken from the journal
  double wall_seconds = 0.0;
  StageTimes stage_seconds;
  int n_ranks = 1;
  bool stopped = false;  // stop_after_groups reached
};

// The columns of results.csv for this plan: task, the swept keys not among
// the standard columns, then the standard columns.
std::vector<std::string> result_columns(const CampaignPlan& plan);
std::vector<std::string> task_parameter_columns(const CampaignPlan& plan);
// The columns of profiles.csv after the task parameters (ProfileRow).
const std::vector<std::string>& convergence_profile_columns();
// The columns of pa_scan.csv after the task parameters: one row per trial dPA
// of the PA diagnostic (docs/OUTPUTS.md).
const std::vector<std::string>& pa_scan_columns();

// Runs the plan; on rank 0 writes the outputs. Under MPI (an initialised
// MpiSession with more than one rank) rank 0 hands out groups and runs
// groups on a second thread between hand-outs; the other ranks run groups.
RunSummary run_campaign(const CampaignPlan& plan, const ExecutorFactory& factory, const RunOptions& options);

// `twmock merge OUT DIR...`: checks that `shards` are the finished shards
// 1/N ... N/N of one campaign (one config hash, one plan kind, the same
// snapshots, the same FFT plans), each once, then writes in out_dir the
// files a single run writes (their rows from the shards' journals, their
// maps and intrinsic analyses copied). ConfigError naming the shard, or the
// shard missing, otherwise.
struct MergeOptions {
  std::filesystem::path out_dir;
  std::vector<std::filesystem::path> shards;
  std::string version = "unknown", git_hash = "unknown", command_line;
};
RunSummary merge_shards(const MergeOptions& options);

}  // namespace pipelines
