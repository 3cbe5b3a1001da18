#pragma once
// Pieces shared by the OpenMP and MPI runners.
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "completed_groups.hpp"
#include "journal.hpp"
#include "pipelines/campaign.hpp"

namespace pipelines::detail {

// Runs one group with `executor` and formats its rows.
GroupRows run_group_rows(const CampaignPlan& plan, TaskExecutor& executor, std::size_t group);

// Everything rank 0 needs to write the final outputs.
struct OutputContext {
  std::vector<std::string> slit_columns;
  std::vector<std::string> profile_columns;
  std::string start_time;  // ISO 8601 UTC
  std::chrono::steady_clock::time_point start;
  int n_ranks = 1;
  int n_threads = 1;
};

// A CSV table of the outputs: its file name, its columns, and the rows of a
// group that go in it. The ones this plan writes, in order.
struct OutputTable {
  std::string name;  // the file: stem + ".csv" or ".ecsv" (output.table_format)
  std::string stem;  // "results": its columns' specs in pipelines/output_columns.hpp
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> GroupRows::*rows;
};
std::vector<OutputTable> output_tables(const CampaignPlan& plan, const std::vector<std::string>& slit_columns,
                                       const std::vector<std::string>& profile_columns);
// The text of resolved_config.yaml.
std::string resolved_config_text(const CampaignPlan& plan, const std::string& version, const std::string& git_hash);

// Writes results.csv, slits.csv, profiles.csv (if asked), resolved_config.yaml
// and manifest.json, each atomically; `done` must hold every group. Returns
// the names written (for the completion marker).
std::vector<std::string> write_outputs(const CampaignPlan& plan, const CompletedGroups& done,
                                       const RunOptions& options, const OutputContext& context,
                                       RunSummary& summary);

// The per-process state (FFTW wisdom) a run starts from: on resume the one
// stored in the output directory, else options.fft_wisdom_file if it exists,
// else none.
std::string stored_run_state(const RunOptions& options);
// The file stored_run_state reads (empty when none).
std::filesystem::path stored_run_state_file(const RunOptions& options);
// probe.prepare(plan, stored_run_state(options)), a failure naming the
// wisdom file it was given.
std::string prepare_run_state(const CampaignPlan& plan, TaskExecutor& probe, const RunOptions& options);
// Stores `state` in the output directory (and options.fft_wisdom_file),
// atomically; if it is empty, removes an earlier run's from a fresh run's
// directory (its presence tells a --resume the run measured its plans).
void store_run_state(const RunOptions& options, const std::string& state);
std::filesystem::path run_state_path(const std::filesystem::path& out_dir);

// The identity of every snapshot the plan reads (for the journal's header).
std::vector<JournalInput> input_identities(const CampaignPlan& plan);

// Checks a recovered journal entry against the plan (Journal::Validator).
std::string check_recovered(const CampaignPlan& plan, const GroupRows& rows, std::size_t n_slit_columns,
                            std::size_t n_profile_columns);

// Inside a catch block: rethrows the twcore::Error being handled as the same
// kind, its message between `before` and `after`.
[[noreturn]] void rethrow_annotated(const std::string& before, const std::string& after);

// executor.check(plan), its failure named by the config.
void check_inputs(const CampaignPlan& plan, TaskExecutor& executor);

// run_group_rows, with a failure named by the task group's first task.
GroupRows run_group_named(const CampaignPlan& plan, TaskExecutor& executor, std::size_t group);

// The output directory and journal of a run, open, and the groups the
// journal gives back (resume), checked against the plan.
class RunDirectory;
struct OpenRun {
  std::unique_ptr<RunDirectory> dir;
  std::unique_ptr<Journal> journal;
  CompletedGroups done;
  OpenRun();
  OpenRun(OpenRun&&) noexcept;
  OpenRun& operator=(OpenRun&&) noexcept;
  ~OpenRun();
};
OpenRun open_run(const CampaignPlan& plan, const RunOptions& options, const TaskExecutor& probe);

std::string utc_now_iso8601();
// manifest.json "machine": host, kernel, architecture and hardware threads of
// this process (rank 0 for a campaign), for the report's provenance.
std::string machine_text();
std::size_t tasks_in(const CampaignPlan& plan, const CompletedGroups& done);
// The tasks of groups [first, last).
std::size_t tasks_of(const CampaignPlan& plan, std::size_t first, std::size_t last);

// The hash in the journal's header: the config's, and for a shard its K/N
// too, so that a --resume with another --shard is refused.
std::uint64_t journal_hash(const CampaignPlan& plan, const std::optional<Shard>& shard);
// A finished shard's files: resolved_config.yaml and .twmock-shard (its
// config hash, K/N, plan kind and groups; the rows are in its journal).
// Returns the names written (for the completion marker).
std::vector<std::string> write_shard(const CampaignPlan& plan, const Shard& shard, const RunOptions& options);
std::filesystem::path shard_path(const std::filesystem::path& dir);

// Journals a completed group and keeps its rows in `done` (one serialization).
void complete_group(const GroupRows& rows, Journal& journal, CompletedGroups& done);

#ifdef TWMOCK_WITH_MPI
RunSummary run_campaign_mpi(const CampaignPlan& plan, const ExecutorFactory& factory,
                            const RunOptions& options);
#endif

}  // namespace pipelines::detail
