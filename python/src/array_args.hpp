#pragma once
// Arrays and numbers given by Python, checked before a value is read: each
// refusal names the argument ("Maps.from_arrays: vel: ..."). A dtype that is
// not real numbers (object, complex, str, bytes, datetime, structured; bool
// unless `allow_bool`) is a TypeError, as numpy's own casting errors are; a
// shape, a size or a value is a ValueError. What passes is read through
// numpy's own casts (byte order, strides, float widths), so a big-endian,
// read-only, strided or memory-mapped array gives the numbers its values are.
#include <pybind11/numpy.h>

#include <cstddef>
#include <string>

namespace twmock_python {

namespace py = pybind11;

// How an argument's values may be typed.
enum class Values {
  real,          // integers or floats
  real_or_bool,  // ... or bool (a mask)
  integers,      // integers only (particle types, bin ids)
};

// `obj` as a numpy array whose dtype is allowed by `values`, else TypeError
// naming `name`. No copy: the array itself (its strides and byte order).
py::array checked_array(const py::handle& obj, const std::string& name, Values values);

// `a`'s values as native float64 (a copy only when the dtype or byte order
// differs); the array's reference keeps them alive while it is held.
py::array_t<double> as_float64(const py::array& a, const std::string& name);

// "(3, 2)", "(5,)": the shape as numpy prints it.
std::string shape_text(const py::array& a);

// ValueError naming `name` unless `bytes` (what storing the argument takes)
// fits in this machine's available memory: an array that claims a size it
// does not hold (a broadcast view of one value) is refused before any
// allocation, not met with a MemoryError or the OOM killer.
void check_fits_in_memory(double bytes, const std::string& name, const std::string& what);

}  // namespace twmock_python
