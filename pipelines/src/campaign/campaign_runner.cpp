// The local runner: OpenMP threads over task groups (or, when there are
// fewer groups than threads, one group at a time with threaded stages), a
// journal entry per completed group, outputs in task order.
#include <omp.h>

#include <algorithm>
#include <exception>
#include <mutex>
#include <thread>

#include "mock/threads.hpp"
#include "mpi_session.hpp"
#include "progress.hpp"
#include "run_directory.hpp"
#include "runner_detail.hpp"
#include "twcore/error.hpp"

namespace pipelines {

int max_thread_count() {
  const auto hw = static_cast<int>(std::thread::hardware_concurrency());
  return std::clamp(4 * hw, 4, 1024);
}

RunSummary run_campaign(const CampaignPlan& plan, const ExecutorFactory& factory, const RunOptions& options) {
#ifdef TWMOCK_WITH_MPI
  if (mpi_world().size > 1) {
    if (options.shard)
      throw twcore::ConfigError("--shard " + options.shard->text() +
                                ": a shard runs in one process (its threads); under mpirun run the whole campaign");
    return detail::run_campaign_mpi(plan, factory, options);
  }
#endif
  RunSummary summary;
  summary.n_tasks = plan.tasks.size();
  detail::OutputContext context;
  context.start_time = detail::utc_now_iso8601();
  context.start = std::chrono::steady_clock::now();

  std::unique_ptr<TaskExecutor> probe = factory();  // columns, and the executor of the serial path
  context.slit_columns = probe->slit_columns();
  context.profile_columns = probe->profile_columns();
  detail::check_inputs(plan, *probe);  // a bad input is refused before the output directory is touched
  detail::OpenRun run = detail::open_run(plan, options, *probe);
  Journal& journal = *run.journal;
  detail::CompletedGroups& done = run.done;
  summary.n_recovered = detail::tasks_in(plan, done);

  const std::size_t first = options.shard ? options.shard->first(done.size()) : 0,
                    last = options.shard ? options.shard->last(done.size()) : done.size();
  std::vector<std::size_t> pending;
  for (std::size_t g = first; g < last; ++g)
    if (!done.has(g)) pending.push_back(g);
  const std::size_t n_tasks = detail::tasks_of(plan, first, last);
  summary.n_tasks = n_tasks;

  // OMP_NUM_THREADS is bounded as --threads is.
  const int max_threads = std::min(mock::resolve_threads(options.threads), max_thread_count());
  context.n_threads = max_threads;
  // Threads over groups when there are enough of them; otherwise one group
  // at a time, each stage using the threads itself.
  const bool across_groups = max_threads > 1 && pending.size() >= static_cast<std::size_t>(max_threads);
  const int outer = across_groups ? max_threads : 1;

  Progress progress(n_tasks, options.quiet, stderr, options.progress_interval_s);
  progress.set_hook(options.on_progress);
  progress.set_initial(summary.n_recovered);
  std::size_t n_done = summary.n_recovered;
  std::size_t n_journaled = 0;
  bool stop = false;
  std::exception_ptr error;
  std::mutex mutex;

  auto finish_group = [&](GroupRows&& rows) {
    std::lock_guard<std::mutex> lock(mutex);
    if (stop) return;
    detail::complete_group(rows, journal, done);
    n_done += plan.groups[rows.group].size();
    progress.update(n_done);
    if (options.stop_after_groups && ++n_journaled >= *options.stop_after_groups) stop = true;
  };

  try {
    if (options.on_progress) options.on_progress(n_done, n_tasks);  // may stop the run before any group
    // Plans every FFT before any group runs (and before a thread starts),
    // from the run's stored wisdom on resume, and stores it for a later --resume.
    if (!pending.empty())
      detail::store_run_state(options, detail::prepare_run_state(plan, *probe, options));
    if (outer == 1) {
      const mock::ScopedThreads threads(max_threads);  // each stage's regions; the caller's default after
      for (const std::size_t g : pending) {
        if (stop) break;
        finish_group(detail::run_group_named(plan, *probe, g));
      }
    } else {
      const int saved_levels = omp_get_max_active_levels();
      omp_set_max_active_levels(1);  // stages run serially inside each thread
#pragma omp parallel num_threads(outer)
      {
        std::unique_ptr<TaskExecutor> executor;
        try {
          executor = factory();
        } catch (...) {
          std::lock_guard<std::mutex> lock(mutex);
          if (!error) error = std::current_exception();
        }
#pragma omp for schedule(dynamic, 1)
        for (std::size_t k = 0; k < pending.size(); ++k) {
          bool skip = false;
          {
            std::lock_guard<std::mutex> lock(mutex);
            skip = error != nullptr || stop || !executor;
          }
          if (skip) continue;
          try {
            finish_group(detail::run_group_named(plan, *executor, pending[k]));
          } catch (...) {
            std::lock_guard<std::mutex> lock(mutex);
            if (!error) error = std::current_exception();
          }
        }
      }
      omp_set_max_active_levels(saved_levels);
    }
    if (error) std::rethrow_exception(error);
    if (stop && detail::tasks_in(plan, done) < n_tasks) {
      summary.stopped = true;
      return summary;
    }
    progress.finish();
    run.dir->commit(options.shard ? detail::write_shard(plan, *options.shard, options)
                                  : detail::write_outputs(plan, done, options, context, summary));
  } catch (...) {
    // Nothing half-made is left: the journal is kept only when it holds
    // groups a --resume can use, and the message says so.
    const std::string note = run.dir->abandon(detail::tasks_in(plan, done), n_tasks);
    if (note.empty()) throw;
    detail::rethrow_annotated("", "; " + note);
  }
  return summary;
}

}  // namespace pipelines
