// The MPI runner: a dynamic work queue. Rank 0 journals, hands out task-group
// ids and writes the outputs, and runs groups itself on a second thread; every
// other rank asks for a group, runs it, and sends back its rows (the
// journal's text form). Rows are placed by group id,
// so the outputs are those of a serial run.
#ifdef TWMOCK_WITH_MPI
// The C API only: OpenMPI's deprecated C++ bindings need a library we do not link.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <chrono>
#include <deque>
#include <mutex>
#include <string>
#include <thread>

#include "mpi_session.hpp"
#include "progress.hpp"
#include "run_directory.hpp"
#include "runner_detail.hpp"
#include "twcore/error.hpp"

namespace pipelines::detail {
namespace {

enum Tag : int { tag_ready = 1, tag_result = 2, tag_error = 3, tag_work = 4 };

void mpi_check(int status, const char* call) {
  if (status == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int len = 0;
  MPI_Error_string(status, text, &len);
  throw twcore::Error(std::string(call) + " failed: " + std::string(text, static_cast<std::size_t>(len)));
}

void send_text(const std::string& text, int dest, int tag) {
  mpi_check(MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, dest, tag, MPI_COMM_WORLD),
            "MPI_Send");
}

std::string recv_text(int& source, int& tag) {
  MPI_Status status;
  mpi_check(MPI_Probe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &status), "MPI_Probe");
  int count = 0;
  mpi_check(MPI_Get_count(&status, MPI_CHAR, &count), "MPI_Get_count");
  std::string text(static_cast<std::size_t>(count), '\0');
  mpi_check(
      MPI_Recv(text.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, &status),
      "MPI_Recv");
  source = status.MPI_SOURCE;
  tag = status.MPI_TAG;
  return text;
}

void send_work(long long group, int dest) {
  mpi_check(MPI_Send(&group, 1, MPI_LONG_LONG, dest, tag_work, MPI_COMM_WORLD), "MPI_Send");
}

// Rank 0's text to every rank (collective: every rank calls it).
std::string broadcast_text(const std::string& text, int rank) {
  long long size = static_cast<long long>(text.size());
  mpi_check(MPI_Bcast(&size, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD), "MPI_Bcast");
  std::string out = rank == 0 ? text : std::string(static_cast<std::size_t>(size), '\0');
  if (size > 0)
    mpi_check(MPI_Bcast(out.data(), static_cast<int>(size), MPI_CHAR, 0, MPI_COMM_WORLD), "MPI_Bcast");
  return out;
}

void worker(const CampaignPlan& plan, const ExecutorFactory& factory, const std::string& state) {
  std::unique_ptr<TaskExecutor> executor;
  std::string failure;
  try {
    executor = factory();
    // Rank 0's FFT plans (its wisdom), so every rank computes the same bits.
    executor->prepare(plan, state);
  } catch (const std::exception& e) {
    failure = e.what();
  }
  if (failure.empty()) {
    send_text("", 0, tag_ready);
  } else {
    send_text(failure, 0, tag_error);
  }
  for (;;) {
    long long group = -1;
    MPI_Status status;
    mpi_check(MPI_Recv(&group, 1, MPI_LONG_LONG, 0, tag_work, MPI_COMM_WORLD, &status), "MPI_Recv");
    if (group < 0) return;
    try {
      send_text(serialize_group(run_group_named(plan, *executor, static_cast<std::size_t>(group))), 0,
                tag_result);
    } catch (const std::exception& e) {
      send_text(e.what(), 0, tag_error);
    }
  }
}

}  // namespace

RunSummary run_campaign_mpi(const CampaignPlan& plan, const ExecutorFactory& factory,
                            const RunOptions& options) {
  const MpiWorld world = mpi_world();
  RunSummary summary;
  summary.n_tasks = plan.tasks.size();
  summary.n_ranks = world.size;
  if (world.rank != 0) {
    worker(plan, factory, broadcast_text({}, world.rank));
    mpi_check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier");
    return summary;
  }

  OutputContext context;
  context.start_time = utc_now_iso8601();
  context.start = std::chrono::steady_clock::now();
  context.n_ranks = world.size;
  context.n_threads = 1;
  // Errors on rank 0 must still release the workers, or they wait forever.
  std::string error;
  OpenRun run;
  run.done = CompletedGroups(plan.groups.size());
  CompletedGroups& done = run.done;
  std::deque<std::size_t> pending;
  std::string state;  // FFTW wisdom, for the workers
  try {
    const auto probe = factory();
    context.slit_columns = probe->slit_columns();
    context.profile_columns = probe->profile_columns();
    check_inputs(plan, *probe);  // a bad input is refused before the output directory is touched
    run = open_run(plan, options, *probe);
    state = prepare_run_state(plan, *probe, options);
    store_run_state(options, state);
  } catch (const std::exception& e) {
    error = e.what();
  }
  broadcast_text(state, 0);
  summary.n_recovered = tasks_in(plan, done);
  for (std::size_t g = 0; g < done.size(); ++g)
    if (!done.has(g)) pending.push_back(g);

  Progress progress(plan.tasks.size(), options.quiet, stderr, options.progress_interval_s);
  progress.set_hook(options.on_progress);
  progress.set_initial(summary.n_recovered);
  std::size_t n_done = summary.n_recovered, n_journaled = 0;

  // Rank 0 works too: a local thread runs groups from the same queue between
  // the hand-outs (MPI calls stay on this thread: MPI_THREAD_FUNNELED). Its
  // executor shares the prepared FFT plans, so its rows are the workers'.
  std::mutex mutex;  // guards pending, local_rows, local_error, local_running
  std::deque<GroupRows> local_rows;
  std::string local_error;
  int thread_level = MPI_THREAD_SINGLE;
  mpi_check(MPI_Query_thread(&thread_level), "MPI_Query_thread");
  bool local_running = error.empty() && !pending.empty() && thread_level >= MPI_THREAD_FUNNELED;
  std::thread local;
  if (local_running) {
    local = std::thread([&] {
      try {
        const std::unique_ptr<TaskExecutor> executor = factory();
        for (;;) {
          std::size_t group = 0;
          {
            const std::lock_guard<std::mutex> lock(mutex);
            if (pending.empty() || !local_error.empty()) break;
            group = pending.front();
            pending.pop_front();
          }
          GroupRows rows = run_group_named(plan, *executor, group);
          const std::lock_guard<std::mutex> lock(mutex);
          local_rows.push_back(std::move(rows));
        }
      } catch (const std::exception& e) {
        const std::lock_guard<std::mutex> lock(mutex);
        local_error = std::string(e.what()) + " (on MPI rank 0)";
      }
      const std::lock_guard<std::mutex> lock(mutex);
      local_running = false;
    });
  }
  auto take_result = [&](GroupRows&& rows) {
    if (!error.empty()) return;
    try {
      complete_group(rows, *run.journal, done);
      n_done += plan.groups[rows.group].size();
      progress.update(n_done);
      if (options.stop_after_groups && ++n_journaled >= *options.stop_after_groups) {
        const std::lock_guard<std::mutex> lock(mutex);
        pending.clear();
      }
    } catch (const std::exception& e) {
      error = e.what();
    }
  };

  int active = world.size - 1;
  // An MPI failure below must not leave the local thread joinable.
  struct JoinLocal {
    std::thread& t;
    std::mutex& m;
    std::string& stop;
    ~JoinLocal() {
      if (!t.joinable()) return;
      {
        const std::lock_guard<std::mutex> lock(m);
        if (stop.empty()) stop = "stopped";
      }
      t.join();
    }
  } join_local{local, mutex, local_error};
  for (;;) {
    // Rows of the local thread first (journal and progress live on this thread).
    std::deque<GroupRows> rows_here;
    bool local_busy = false;
    {
      const std::lock_guard<std::mutex> lock(mutex);
      rows_here.swap(local_rows);
      if (error.empty() && !local_error.empty()) error = local_error;
      if (!error.empty()) {
        pending.clear();
        local_error = local_error.empty() ? error : local_error;  // stops the local thread
      }
      local_busy = local_running;
    }
    for (auto& r : rows_here) take_result(std::move(r));
    if (active == 0 && !local_busy) {
      const std::lock_guard<std::mutex> lock(mutex);
      if (local_rows.empty()) break;
      continue;
    }
    if (active == 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    int flag = 0;
    MPI_Status status;
    mpi_check(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status), "MPI_Iprobe");
    if (!flag) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    int source = status.MPI_SOURCE, tag = 0;
    const std::string text = recv_text(source, tag);
    if (tag == tag_result) {
      GroupRows rows;
      if (!deserialize_group(text, rows) || rows.group >= done.size()) {
        if (error.empty()) error = "internal: malformed result from MPI rank " + std::to_string(source);
      } else {
        take_result(std::move(rows));
      }
    } else if (tag == tag_error) {
      if (error.empty()) error = text + " (on MPI rank " + std::to_string(source) + ")";
    }
    long long next = -1;
    {
      const std::lock_guard<std::mutex> lock(mutex);
      if (error.empty() && !pending.empty()) {
        next = static_cast<long long>(pending.front());
        pending.pop_front();
      }
    }
    send_work(next, source);
    if (next < 0) --active;
  }
  if (local.joinable()) local.join();  // done: its queue is empty
  mpi_check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier");
  // As the serial runner: nothing half-made is left, the journal is kept
  // only when a --resume can use it.
  const auto abandon = [&] { return run.dir ? run.dir->abandon(tasks_in(plan, done), plan.tasks.size()) : ""; };
  if (!error.empty()) {
    const std::string note = abandon();
    throw twcore::Error(error + (note.empty() ? "" : "; " + note));
  }
  if (tasks_in(plan, done) < plan.tasks.size()) {
    summary.stopped = true;
    return summary;
  }
  progress.finish();
  try {
    run.dir->commit(write_outputs(plan, done, options, context, summary));
  } catch (...) {
    const std::string note = abandon();
    if (note.empty()) throw;
    rethrow_annotated("", "; " + note);
  }
  return summary;
}

}  // namespace pipelines::detail
#endif
