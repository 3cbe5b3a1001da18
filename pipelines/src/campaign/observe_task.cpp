// The observation stages of one task after PSF + rebin (observe_task.hpp).
#include "pipelines/observe_task.hpp"

#include <chrono>
#include <cmath>

#include "mock/photometry.hpp"
#include "mock/recast.hpp"

namespace pipelines {

ObservedTask observe_task(twcore::MapSet maps, const RunConfig& c, std::optional<double> re_kpc,
                          StageTimes* times) {
  using Clock = std::chrono::steady_clock;
  auto add_time = [&](const char* stage, Clock::time_point t0) {
    if (times) (*times)[stage] += std::chrono::duration<double>(Clock::now() - t0).count();
  };
  ObservedTask out;
  // The instrument's field of view as a mask (slits end at its edge).
  if (has_field_of_view(c)) {
    out.field = task_field_of_view(c, re_kpc, out.no_field);
    if (out.field) twcore::apply_field_of_view(maps, *out.field);
  }
  auto t0 = Clock::now();
  mock::apply_photometry(maps, c.observation.noise);
  if (c.observation.recast) maps = mock::recast_to_major_axis(maps);
  add_time("observe", t0);
  if (c.observation.binning.target_sn > 0.0) {
    t0 = Clock::now();
    out.bins = mock::voronoi_bin_maps(maps, c.observation.binning, c.observation.noise);
    add_time("binning", t0);
  }
  out.maps = std::move(maps);
  return out;
}

double task_phi_bar_deg(const RunConfig& c) {
  return c.view.phi_bar_deg - 180.0 * std::floor(c.view.phi_bar_deg / 180.0);
}

}  // namespace pipelines
