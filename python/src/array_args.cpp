#include "array_args.hpp"

#include "pipelines/tasks.hpp"

namespace twmock_python {

namespace {

// numpy's dtype kinds (numpy.dtype.kind): b bool, i/u integers, f floats,
// c complex, O object, S/U strings, M/m datetimes, V structured or void.
std::string kind_text(char kind) {
  switch (kind) {
    case 'b':
      return "bool";
    case 'c':
      return "complex numbers (give the real part, np.real, if that is what is meant)";
    case 'O':
      return "Python objects (dtype object: convert with np.asarray(x, dtype=float))";
    case 'S':
    case 'U':
      return "strings";
    case 'M':
    case 'm':
      return "dates or time spans";
    case 'V':
      return "structured records (give one field)";
    default:
      return std::string("values of kind '") + kind + "'";
  }
}

}  // namespace

py::array checked_array(const py::handle& obj, const std::string& name, Values values) {
  py::array a = py::array::ensure(obj);
  if (!a)
    throw py::type_error(name + ": expected an array of numbers, got " +
                         std::string(py::str(py::type::handle_of(obj).attr("__name__"))));
  const char kind = a.dtype().kind();
  const bool ok = kind == 'i' || kind == 'u' || (kind == 'f' && values != Values::integers) ||
                  (kind == 'b' && values == Values::real_or_bool);
  if (!ok) {
    const std::string expected = values == Values::integers       ? "integers"
                                 : values == Values::real_or_bool ? "numbers or bool"
                                                                  : "real numbers";
    throw py::type_error(name + ": dtype " + std::string(py::str(a.dtype())) + " holds " + kind_text(kind) +
                         ": expected " + expected);
  }
  return a;
}

py::array_t<double> as_float64(const py::array& a, const std::string& name) {
  // forcecast: integers and float16/float32/longdouble to float64; the dtype
  // was checked (checked_array), so no complex or string cast happens here.
  py::array_t<double> d = py::array_t<double, py::array::forcecast>::ensure(a);
  if (!d) {
    PyErr_Clear();
    throw py::type_error(name + ": cannot convert dtype " + std::string(py::str(a.dtype())) + " to float64");
  }
  return d;
}

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) s += (k ? ", " : "") + std::to_string(a.shape(k));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

void check_fits_in_memory(double bytes, const std::string& name, const std::string& what) {
  const double available = pipelines::available_memory_bytes();
  if (bytes > available)
    throw py::value_error(name + ": " + what + " take " + pipelines::gigabytes(bytes) + ", more than the " +
                          pipelines::gigabytes(available) + " of memory available");
}

}  // namespace twmock_python
