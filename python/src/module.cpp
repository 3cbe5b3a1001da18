// _twmock: the compiled half of the twmock Python package (python/twmock/,
// docs/PYTHON.md). The library's errors become Python's: a config or
// argument error ValueError, a file's InputError OSError, an undefined
// measurement ArithmeticError; each with the CLI's one-line message.
#include "module.hpp"

#include "twcore/error.hpp"
#include "twmock_version.hpp"

PYBIND11_MODULE(_twmock, m) {
  namespace py = pybind11;
  using namespace twmock_python;
  m.doc() = "twmock's C++ libraries (twcore, mock, pipelines); use the twmock package.";
  m.attr("__version__") = TWMOCK_VERSION;
  m.attr("git_hash") = TWMOCK_GIT_HASH;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const twcore::ConfigError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const twcore::InputError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const twcore::NumericalError& e) {
      PyErr_SetString(PyExc_ArithmeticError, e.what());
    }
  });
  bind_config(m);
  bind_snapshot(m);
  bind_maps(m);
  bind_measure(m);
  bind_run(m);
}
