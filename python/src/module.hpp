#pragma once
// Shared pieces of the compiled module _twmock (docs/PYTHON.md): the
// resolved configuration a Python call works on, and the binders of each
// file. Keyword arguments reach C++ as "key.path=value" overrides, resolved by
// the config loader and planner the CLI uses (pipelines/config_loader.hpp,
// plan_campaign), so every default, bound and message is the CLI's.
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "mock/psf_convolver.hpp"
#include "mock/threads.hpp"
#include "pipelines/run_config.hpp"

namespace twmock_python {

namespace py = pybind11;

// The one configuration of a call: the defaults, the overrides applied
// ("view.incl=60", values as YAML text), checked by the schema and by every
// option struct's validate(). `context` names the call in messages
// ("twmock.observe"). Sweeps are refused: one call, one value.
pipelines::RunConfig resolve_config(const std::vector<std::string>& sets, const std::string& context);

// Threads of the OpenMP regions a call starts (0 = OpenMP's default): set on
// the calling thread only, restored when the guard ends.
class ThreadsGuard {
 public:
  explicit ThreadsGuard(int threads);

 private:
  mock::ScopedThreads scoped_;
};

// The process's PSF convolver (FFTW_ESTIMATE plans; bind_maps.cpp).
mock::PsfConvolver& shared_convolver();

void bind_config(py::module_& m);
void bind_snapshot(py::module_& m);
void bind_maps(py::module_& m);
void bind_measure(py::module_& m);
void bind_run(py::module_& m);

}  // namespace twmock_python
