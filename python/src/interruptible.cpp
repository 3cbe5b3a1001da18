#include "interruptible.hpp"

#include <pthread.h>
#include <signal.h>

#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include "twcore/error.hpp"

namespace twmock_python {

namespace {

// Shared by the calling thread and the work's.
struct WorkState {
  std::mutex mutex;
  std::condition_variable changed_cv;
  bool finished = false;
  bool stop = false;     // asked by the calling thread
  bool changed = false;  // a step since the calling thread last looked
  std::size_t done = 0, total = 0;
  std::exception_ptr error;
};

// Thrown by the hook when a stop was asked: a twcore::Error, so that the
// campaign runner appends what it kept ("N of M tasks are journaled in ...").
struct Stopped : twcore::Error {
  Stopped() : twcore::Error("interrupted") {}
};

// Blocks, in the calling thread (and the threads it starts: OpenMP's),
// the signals Python handles or a terminal sends.
void block_async_signals() {
  sigset_t set;
  sigemptyset(&set);
  for (const int s : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGALRM, SIGUSR1, SIGUSR2, SIGCHLD, SIGWINCH})
    sigaddset(&set, s);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

}  // namespace

void run_interruptible(const std::function<void(const StepHook&)>& work, const py::object& callback,
                       const std::string& what) {
  auto state = std::make_shared<WorkState>();
  const StepHook hook = [state](std::size_t done, std::size_t total) {
    const std::lock_guard<std::mutex> lock(state->mutex);
    if (state->stop) throw Stopped();
    state->done = done;
    state->total = total;
    state->changed = true;
    state->changed_cv.notify_all();
  };
  std::thread worker([state, &work, &hook] {
    block_async_signals();
    try {
      work(hook);
    } catch (...) {
      state->error = std::current_exception();
    }
    const std::lock_guard<std::mutex> lock(state->mutex);
    state->finished = true;
    state->changed_cv.notify_all();
  });
  const bool has_callback = !callback.is_none();
  std::optional<py::error_already_set> raised;
  for (bool finished = false; !finished;) {
    bool changed = false;
    std::size_t done = 0, total = 0;
    {
      py::gil_scoped_release release;
      std::unique_lock<std::mutex> lock(state->mutex);
      state->changed_cv.wait_for(lock, std::chrono::milliseconds(100),
                                 [&] { return state->finished || state->changed; });
      finished = state->finished;
      changed = state->changed;
      state->changed = false;
      done = state->done;
      total = state->total;
    }
    if (raised) continue;  // stop asked: wait for the work to end
    try {
      if (changed && has_callback) callback(done, total);
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    } catch (py::error_already_set& e) {
      raised = std::move(e);
      const std::lock_guard<std::mutex> lock(state->mutex);
      state->stop = true;
    }
  }
  {
    py::gil_scoped_release release;
    worker.join();
  }
  if (raised) {
    // Ctrl-C: KeyboardInterrupt, saying what the work kept (the runner's
    // note) or that it had finished first; anything else as raised.
    if (raised->matches(PyExc_KeyboardInterrupt)) {
      std::string text = what + ": interrupted";
      if (state->error) {
        try {
          std::rethrow_exception(state->error);
        } catch (const std::exception& e) {
          text = what + ": " + e.what();
        }
      } else {
        text += " after the work had finished: its outputs are complete";
      }
      PyErr_SetString(PyExc_KeyboardInterrupt, text.c_str());
      throw py::error_already_set();
    }
    throw std::move(*raised);
  }
  if (state->error) std::rethrow_exception(state->error);
}

}  // namespace twmock_python
