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

// Gadget's time unit is the length unit over the velocity unit; 1 kpc / (1
// km/s) is 1 / 1.0227 Gyr.
double time_gyr(const mock::SnapshotInfo& info, const IntrinsicInputs& in) {
  const double unit =
      in.time_unit_gyr ? *in.time_unit_gyr
                       : info.length_to_kpc / info.velocity_to_kms / twcore::units::per_gyr_per_kms_per_kpc;
  return info.time * unit;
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
  in.options.validate();
  // Headers first: the times and their order, before reading any particle.
  std::vector<double> times = in.times_gyr;
  if (times.empty() && n > 1) {
    for (const std::string& s : in.snapshots) {
      const mock::SnapshotInfo info = mock::read_snapshot_info(s, in.read);
      if (info.format == mock::SnapshotFormat::ascii && !in.time_unit_gyr)
        throw twcore::InputError(s +
                                 ": ASCII columns carry no time: give the snapshots' times (--times, Gyr)");
      times.push_back(time_gyr(info, in));
    }
  }
  if (n > 1) mock::check_series_times(times, in.snapshots, 2, "a series");
  mock::IntrinsicSeries series(in.options);
  for (std::size_t k = 0; k < n; ++k) {
    mock::SnapshotInfo info;
    mock::ParticleSet p = mock::read_snapshot(in.snapshots[k], in.read, &info);
    if (notes && !info.selection_note.empty()) notes->push_back(info.selection_note);
    const double t = k < times.size() ? times[k] : time_gyr(info, in);
    series.add(std::move(p), t, in.snapshots[k]);
  }
  return series.finish(in.method);
}

}  // namespace pipelines
