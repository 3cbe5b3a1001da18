#include "pipelines/tasks.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>

#include "mock/fine_grid.hpp"
#include "pipelines/config_schema.hpp"
#include "pipelines/observe_task.hpp"
#include "twcore/error.hpp"
#include "twcore/slits.hpp"

namespace pipelines {

std::uint64_t fnv1a64(const std::string& text, std::uint64_t h) {
  for (const unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t task_seed(std::uint64_t base_seed, const std::vector<std::string>& parameters) {
  std::uint64_t h = fnv1a64(std::to_string(base_seed));
  for (const auto& p : parameters) h = fnv1a64(p + "\n", h);
  // Keep seeds within 63 bits: they are written to YAML/JSON as signed integers.
  return mix64(h) >> 1;
}

bool shapes_noise(const std::string& path) {
  const Field* f = find_field(path);
  if (!f) return true;
  return f->stage == Stage::source || f->stage == Stage::view || f->stage == Stage::projection ||
         f->stage == Stage::psf || path.rfind("observation.noise.", 0) == 0;
}

namespace {

// The survey layouts (twcore/survey_write.hpp) carry a celestial WCS and
// inverse variances: a sky position and the noise that gives the errors.
void check_output_layout(const RunConfig& c) {
  if (c.output.layout == twcore::WriteLayout::twmock) return;
  const std::string key = std::string("observation.output_layout = ") + twcore::to_string(c.output.layout);
  if (!c.output.maps) throw twcore::ConfigError(key + ": writes maps only with output.maps: true");
  if (!c.output.ra_deg || !c.output.dec_deg)
    throw twcore::ConfigError(key + ": its WCS is celestial: give output.ra_deg and output.dec_deg");
  if (!c.observation.noise.enabled || !(c.observation.noise.velocity_noise_kms > 0.0))
    throw twcore::ConfigError(key +
                              ": its maps hold inverse variances 1/sigma^2, which a noise-free map has not: set "
                              "observation.noise.enabled: true and observation.noise.velocity_noise_kms > 0");
  if (c.output.layout == twcore::WriteLayout::gist && c.observation.binning.target_sn > 0.0 &&
      c.observation.binning.average == mock::BinAverage::flux)
    throw twcore::ConfigError(key + ": holds one velocity per Voronoi bin, but observation.binning.average = "
                                    "flux keeps each spaxel's: use both or velocity");
}

// The values of the keys that decide a task's fine-grid projection (the
// source, view and projection stages, in schema order): consecutive tasks
// with equal keys share one projection. Compared as values, not as text.
struct ProjectionKey {
  std::vector<ConfigValue> values;
  bool operator==(const ProjectionKey&) const = default;
};

ProjectionKey projection_key(const RunConfig& config) {
  ProjectionKey key;
  for (const auto& f : config_schema()) {
    if (f.stage == Stage::source || f.stage == Stage::view || f.stage == Stage::projection)
      key.values.push_back(f.emit(config));
  }
  return key;
}

// Memory the output rows of one task take until the outputs are written
// (they are all held: docs/OUTPUTS.md). Rows counted from the options that
// decide them: methods, the slits that fit on the field of view, the
// convergence profile of each slit, the PA trials. A cell is a std::string
// (32 bytes, plus a heap block for text longer than 15 characters, as most
// numbers are) in a vector: ~64 bytes; writing copies one table and its text
// at a time, so the peak is about twice the rows.
double task_row_bytes(const Task& t, std::size_t n_param_cells) {
  const RunConfig& c = t.config;
  const double kpc_per_arcsec = c.observation.distance_mpc * 1.0e3 * std::numbers::pi / 648000.0;
  const double fov_arcsec = c.observation.fov_kpc / kpc_per_arcsec;
  // As many as fit across the field of view, at most the layout's 1e5 pairs
  // (twcore slit_layout), or the pairs or offsets asked for.
  double n_slits = std::min(std::ceil(fov_arcsec / c.tw.slit_width_arcsec) + 2.0, 2.0e5);
  if (c.tw.n_slit_pairs > 0) n_slits = 2.0 * c.tw.n_slit_pairs;
  if (c.tw.slits == twcore::SlitSelection::list) n_slits = 2.0 * static_cast<double>(c.tw.slit_offsets_arcsec.size());
  const double p = static_cast<double>(n_param_cells);
  double cells = static_cast<double>(c.tw.methods.size()) * (p + 14.0) + n_slits * (p + 26.0);
  if (c.output.profiles) cells += n_slits * c.tw.convergence.n_lengths * (p + 7.0);
  if (c.pa_scan.enabled) {
    const auto& r = c.pa_scan.range;
    cells += (std::floor((r.dpa_max_deg - r.dpa_min_deg) / r.step_deg) + 1.0) * (p + 16.0);
  }
  return 2.0 * 64.0 * cells;
}

}  // namespace

double available_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kb = 0.0;
  std::string unit;
  while (in >> key >> kb >> unit)
    if (key == "MemAvailable:") return kb * 1024.0;
  return static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * static_cast<double>(::sysconf(_SC_PAGE_SIZE));
}

std::string gigabytes(double bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g GB", bytes / 1.0e9);
  return buf;
}

void check_campaign_memory(const CampaignPlan& plan, double available_bytes) {
  const std::size_t n_params = 8 + plan.config.axes.size();
  double rows = 0.0;
  for (const Task& t : plan.tasks) rows += task_row_bytes(t, n_params);
  // The plan itself: each task holds a whole RunConfig.
  const double total = rows + static_cast<double>(plan.tasks.size()) * (sizeof(Task) + 512.0);
  if (total > available_bytes)
    throw twcore::ConfigError(plan.config.source + ": the campaign of " + std::to_string(plan.tasks.size()) +
                              " tasks needs about " + gigabytes(total) +
                              " of memory for its output rows, more than the " + gigabytes(available_bytes) +
                              " available: fewer tasks, output.profiles: false or a smaller "
                              "tw.convergence.n_lengths (the rows are held until the outputs are written)");
}

CampaignPlan plan_campaign(const CampaignConfig& config) {
  CampaignPlan plan;
  plan.config = config;
  {
    // run.* says how the campaign runs, not what it computes: a --resume or
    // a merge may change it.
    CampaignConfig hashed = config;
    hashed.base.run = {};
    plan.config_hash = fnv1a64(hashed.resolved_yaml());
  }
  const std::size_t n = config.task_count();
  const std::size_t n_axes = config.axes.size();
  plan.tasks.reserve(n);
  std::vector<std::size_t> point(n_axes, 0);
  ProjectionKey previous_key;
  for (std::size_t id = 0; id < n; ++id) {
    Task t;
    t.id = id;
    t.point = point;
    t.config = config.base;
    std::vector<std::string> params, noise_params;
    std::string label;
    for (std::size_t a = 0; a < n_axes; ++a) {
      config.apply_axis_value(t.config, a, point[a]);
      params.push_back(config.axes[a].path + "=" + config.axes[a].label(point[a]));
      if (shapes_noise(config.axes[a].path)) noise_params.push_back(params.back());
      label += (label.empty() ? "" : ", ") + params.back();
    }
    t.config.observation.noise.seed = task_seed(config.base.observation.noise.seed, noise_params);
    t.config.tw.uncertainty.seed = task_seed(config.base.tw.uncertainty.seed, params);
    if (t.config.uses_model()) {
      t.omega_true = t.config.model.omega_bar_kms_kpc;
    } else {
      t.omega_true = t.config.snapshot.omega_true;
    }
    // The libraries' own checks (cross-key constraints), named by the task.
    try {
      if (t.config.uses_model()) t.config.model.validate("model");
      t.config.observation.validate("observation");
      const mock::FineGrid grid = mock::make_fine_grid(t.config.observation);  // its size, before any output
      t.config.tw.validate("tw");
      // The slits' footprint on the grid the maps will have (a recast grid of
      // the square mock keeps its size, with the major axis on X).
      twcore::SkyGeometry geometry;
      geometry.spaxel_arcsec = grid.spaxel_arcsec;
      geometry.centre_x_pix = geometry.centre_y_pix = grid.centre_spaxel();
      geometry.pa_disk_deg = t.config.observation.recast ? 90.0 : t.config.view.pa_disk_deg;
      twcore::check_slit_footprint(geometry, t.config.tw);
      if (t.config.pa_scan.enabled) {
        t.config.pa_scan.range.validate("tw.pa_scan");
        // The trial major axes are turned off the grid's X axis.
        if (t.config.tw.footprint == twcore::SlitFootprint::aligned)
          throw twcore::ConfigError(
              "tw.pa_scan.enabled needs tw.footprint irregular or exact: aligned slits cannot follow the "
              "trial major axes");
      }
      if (!t.config.snapshot.series.empty() &&
          (t.config.uses_model() || !t.config.snapshot.omega_true_intrinsic))
        throw twcore::ConfigError(
            "snapshot.series is the series of the intrinsic pattern speed: it needs snapshot.path and "
            "snapshot.omega_true: intrinsic");
      const auto& m = t.config.tw.methods;
      if (std::find(m.begin(), m.end(), twcore::TwMethod::mk) != m.end() &&
          !t.config.observation.cube.enabled)
        throw twcore::ConfigError(
            "tw.methods includes mk, which needs the LOSVD cube: set observation.cube.enabled");
      if (m.size() == 1 && m.front() == twcore::TwMethod::twr)
        throw twcore::ConfigError(
            "tw.methods = [twr]: the radial TW writes radial_tw.csv, and results.csv needs a single-speed "
            "method per task beside it: e.g. [tw_average, tw_fit, twr]");
      check_field_of_view(t.config);
      if (t.config.output.ra_deg.has_value() != t.config.output.dec_deg.has_value())
        throw twcore::ConfigError("output.ra_deg and output.dec_deg: give both (the sky centre), or neither");
      check_output_layout(t.config);
    } catch (const twcore::Error& e) {
      throw twcore::ConfigError(config.source + (label.empty() ? "" : " (task " + label + ")") + ": " +
                                e.what());
    }
    ProjectionKey key = projection_key(t.config);
    if (id == 0 || key != previous_key) plan.groups.push_back({id, id});
    plan.groups.back().last = id + 1;
    previous_key = std::move(key);
    plan.tasks.push_back(std::move(t));
    // Odometer: the last axis turns fastest.
    for (std::size_t a = n_axes; a-- > 0;) {
      if (++point[a] < config.axes[a].values.size()) break;
      point[a] = 0;
    }
  }
  check_campaign_memory(plan, available_memory_bytes());
  return plan;
}

}  // namespace pipelines
