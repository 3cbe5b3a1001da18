// Reading the snapshots of an intrinsic analysis, one at a time.
#include <glob.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "pipelines/intrinsic.hpp"
#include "twcore/csv_table.hpp"
#include "twcore/error.hpp"
#include "twcore/units.hpp"

namespace pipelines {

void check_time_unit(const std::string& time_unit, const std::string& where) {
  if (time_unit == "header" || time_unit == "code" || mock::time_unit_in_gyr(time_unit)) return;
  throw twcore::ConfigError(where + " = '" + time_unit +
                            "': not a time unit: expected header (the file's), " +
                            "code (code length / code velocity) or one of " + mock::time_unit_names());
}

std::vector<std::string> expand_snapshot_glob(const std::string& pattern) {
  if (pattern.find_first_of("*?[") == std::string::npos) return {pattern};
  glob_t g{};
  const int rc = ::glob(pattern.c_str(), 0, nullptr, &g);
  std::unique_ptr<glob_t, void (*)(glob_t*)> guard(&g, ::globfree);
  if (rc == GLOB_NOMATCH) throw twcore::InputError(pattern + ": no snapshot file matches this pattern");
  if (rc != 0)
    throw twcore::InputError(pattern + ": cannot expand the pattern (glob error " + std::to_string(rc) + ")");
  std::vector<std::string> out(g.gl_pathv, g.gl_pathv + g.gl_pathc);
  std::sort(out.begin(), out.end());
  return out;
}

namespace {

// The unit of a header's Time, in Gyr, and where it came from: the
// caller's, else the file's, else Gadget's, the length unit over the
// velocity unit (1 kpc / (1 km/s) is 1 / 1.0227 Gyr).
double time_unit_of(const mock::SnapshotInfo& info, const IntrinsicInputs& in, std::string& source) {
  // A comoving run's header Time is the scale factor a: no unit makes it a
  // time (a -> t needs the run's cosmology, which SnapshotInfo does not
  // carry), so only given times serve.
  if (info.cosmological)
    throw twcore::InputError(
        info.path.string() + ": a cosmological snapshot (" + info.cosmology_reason +
        "): its header Time = " + twcore::format_number(info.time) +
        " is the scale factor a, not a time, whatever the time unit: give the snapshots' cosmic times "
        "(--times, Gyr)");
  const double code = info.length_to_kpc / info.velocity_to_kms / twcore::units::per_gyr_per_kms_per_kpc;
  if (in.time_unit_gyr) {
    source = "--time-unit-gyr " + twcore::format_number(*in.time_unit_gyr);
    return *in.time_unit_gyr;
  }
  if (in.time_unit == "code") {
    source = "code length / code velocity (time unit code)";
    return code;
  }
  if (in.time_unit != "header") {
    source = "time unit " + in.time_unit;
    return *mock::time_unit_in_gyr(in.time_unit);
  }
  if (!info.time_unit_error.empty()) throw twcore::InputError(info.time_unit_error);
  if (info.time_unit_gyr) {
    source = info.time_unit_source;
    return *info.time_unit_gyr;
  }
  source = "code length / code velocity (the file records no time unit)";
  return code;
}

double time_gyr(const mock::SnapshotInfo& info, const IntrinsicInputs& in, std::string& source) {
  return info.time * time_unit_of(info, in, source);
}

}  // namespace

mock::IntrinsicReport run_intrinsic(const IntrinsicInputs& in, std::vector<std::string>* notes) {
  const std::size_t n = in.snapshots.size();
  twcore::require<twcore::InputError>(n > 0, "intrinsic: no snapshot given");
  if (!in.times_gyr.empty() && in.times_gyr.size() != n)
    throw twcore::ConfigError("intrinsic: " + std::to_string(in.times_gyr.size()) + " times for " +
                              std::to_string(n) + " snapshots: give one time per snapshot");
  if (in.time_unit_gyr && !(std::isfinite(*in.time_unit_gyr) && *in.time_unit_gyr > 0.0))
    throw twcore::ConfigError("intrinsic: time unit " + twcore::format_number(*in.time_unit_gyr) +
                              " Gyr: must be finite and > 0");
  check_time_unit(in.time_unit, "intrinsic: time unit");
  in.options.validate();
  // Headers first: the times and their order, before reading any particle.
  std::vector<double> times = in.times_gyr;
  std::string source = times.empty() ? "" : "given (--times, Gyr)";
  if (times.empty() && n > 1) {
    for (const std::string& s : in.snapshots) {
      const mock::SnapshotInfo info = mock::read_snapshot_info(s, in.read);
      if (info.format == mock::SnapshotFormat::ascii && !in.time_unit_gyr)
        throw twcore::InputError(s +
                                 ": ASCII columns carry no time: give the snapshots' times (--times, Gyr)");
      std::string src;
      times.push_back(time_gyr(info, in, src));
      if (source.empty()) source = src;
      // Every file of a series in one unit: a mix is a mistake, not a choice.
      if (src != source)
        throw twcore::InputError(s + ": its time unit (" + src + ") differs from " + in.snapshots.front() +
                                 "'s (" + source + "): give the times (--times) or one unit (--time-unit)");
    }
  }
  if (n > 1) mock::check_series_times(times, in.snapshots, 2, "a series");
  mock::IntrinsicSeries series(in.options);
  if (in.progress) in.progress(0, n);
  for (std::size_t k = 0; k < n; ++k) {
    mock::SnapshotInfo info;
    mock::ParticleSet p = mock::read_snapshot(in.snapshots[k], in.read, &info);
    if (notes && !info.selection_note.empty()) notes->push_back(info.selection_note);
    std::string src;
    double t = 0.0;
    if (k < times.size()) {
      t = times[k];
    } else {
      // One snapshot: its time is only reported, so a unit the file gets
      // wrong is a note, not an error; a scale factor is no time at all
      // (NaN: reported as unknown, never as a number).
      try {
        t = time_gyr(info, in, src);
      } catch (const twcore::InputError& e) {
        if (info.cosmological) {
          t = std::nan("");
          src = "unknown: the header Time of a cosmological snapshot is the scale factor a = " +
                twcore::format_number(info.time) + " (give --times)";
        } else {
          t = info.time * info.length_to_kpc / info.velocity_to_kms / twcore::units::per_gyr_per_kms_per_kpc;
          src = std::string("code length / code velocity (") + e.what() + ")";
        }
        if (notes) notes->push_back(e.what());
      }
    }
    if (source.empty()) source = src;
    series.add(std::move(p), t, in.snapshots[k]);
    if (in.progress) in.progress(k + 1, n);
  }
  mock::IntrinsicReport r = series.finish(in.method);
  r.time_unit_source = source;
  return r;
}

}  // namespace pipelines
