#pragma once
// Long calls (twmock.run, twmock.intrinsic) that Ctrl-C stops and a
// callback follows. The work runs on a thread of its own, without the GIL
// and with the asynchronous signals blocked, so they reach the calling
// thread, where Python's handlers run. That thread wakes at every step the
// work reports and every 0.1 s, takes the GIL, calls the callback with
// (done, total) and checks the signals (PyErr_CheckSignals). A
// KeyboardInterrupt, or an exception from the callback, asks the work to
// stop: the step hook throws at the work's next safe point (after a journaled
// group, after a snapshot), the library ends the work as on any error
// (temporaries removed, the journal kept for --resume, nothing half-written),
// and the exception is raised once the work has ended.
#include <pybind11/pybind11.h>

#include <cstddef>
#include <functional>
#include <string>

namespace twmock_python {

namespace py = pybind11;

// What the work calls at its safe points: (steps done, steps in all).
using StepHook = std::function<void(std::size_t done, std::size_t total)>;

// Runs work(hook) as above and returns when it has ended. `callback`: None
// or a callable taking (done, total). `what` names the call in the message
// of a KeyboardInterrupt ("twmock.run"). Rethrows the work's own exception.
void run_interruptible(const std::function<void(const StepHook&)>& work, const py::object& callback,
                       const std::string& what);

}  // namespace twmock_python
