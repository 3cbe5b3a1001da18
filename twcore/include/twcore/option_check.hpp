#pragma once
// Checks shared by every validate() of an options struct: one line naming the
// key path, the value and what was expected, e.g.
//   observation.psf.fwhm_arcsec = -1: must be in [0, 30] (arcsec)
// Predicates test finiteness first: an ordered comparison with NaN raises
// FE_INVALID (the tests trap it).
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>

#include "twcore/csv_table.hpp"
#include "twcore/error.hpp"

namespace twcore {

template <class T>
std::string format_option_value(const T& value) {
  std::ostringstream os;
  os << std::setprecision(10) << value;
  return os.str();
}

template <class T>
void check_option(bool ok, const std::string& path, std::string_view key, const T& value,
                  const std::string& expected) {
  if (!ok) {
    throw ConfigError(path + "." + std::string(key) + " = " + format_option_value(value) + ": " + expected);
  }
}

inline bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }
inline bool finite_non_negative(double v) { return std::isfinite(v) && v >= 0.0; }

// The range a numeric option must lie in. The option struct owns it, as a
// static constexpr member next to the field; its validate() and the config
// schema (pipelines) both read it, so that the loader refuses exactly what
// validate() refuses, with the same words.
struct Bounds {
  static constexpr double inf = std::numeric_limits<double>::infinity();
  double lo = -inf;
  double hi = inf;
  bool lo_open = false;
  bool hi_open = false;
  bool nonzero = false;  // 0 excluded (model.spiral.pitch_deg)
  bool not_one = false;  // 1 excluded (tw.uncertainty.particle_groups: 0 = off, else >= 2)

  bool contains(double v) const {
    return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi) &&
           !(nonzero && v == 0.0) && !(not_one && v == 1.0);
  }
  // "> 0", ">= 0", "<= 5", "in [0, 30]", "in (-90, 90), not 0"
  std::string text() const {
    const auto num = [](double v) { return format_number(v, "bound", Digits::config); };
    const std::string nz = std::string(nonzero ? ", not 0" : "") + (not_one ? ", not 1" : "");
    if (hi == inf) return std::string(lo_open ? "> " : ">= ") + num(lo) + nz;
    if (lo == -inf) return std::string(hi_open ? "< " : "<= ") + num(hi) + nz;
    return std::string("in ") + (lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]") + nz;
  }
};
inline constexpr Bounds positive_bounds{0.0, Bounds::inf, true};
inline constexpr Bounds non_negative_bounds{0.0, Bounds::inf};

// "<path>.<key> = <value>: must be <bounds> <note>" unless `value` is in `b`.
template <class T>
void check_bounds(const Bounds& b, const std::string& path, std::string_view key, const T& value,
                  const std::string& note = "") {
  check_option(b.contains(static_cast<double>(value)), path, key, value,
               "must be " + b.text() + (note.empty() ? "" : " " + note));
}

}  // namespace twcore
