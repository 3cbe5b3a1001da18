#include "pipelines/tasks.hpp"

#include <algorithm>

#include "mock/fine_grid.hpp"
#include "pipelines/config_schema.hpp"
#include "twcore/error.hpp"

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

std::string projection_key(const RunConfig& config) {
  std::string key;
  for (const auto& f : config_schema()) {
    if (f.stage == Stage::source || f.stage == Stage::view || f.stage == Stage::projection)
      key += f.path + "=" + f.emit(config).to_text() + ";";
  }
  return key;
}

CampaignPlan plan_campaign(const CampaignConfig& config) {
  CampaignPlan plan;
  plan.config = config;
  plan.config_hash = fnv1a64(config.resolved_yaml());
  const std::size_t n = config.task_count();
  const std::size_t n_axes = config.axes.size();
  plan.tasks.reserve(n);
  std::vector<std::size_t> point(n_axes, 0);
  std::string previous_key;
  for (std::size_t id = 0; id < n; ++id) {
    Task t;
    t.id = id;
    t.point = point;
    t.config = config.base;
    std::vector<std::string> params, noise_params;
    std::string label;
    for (std::size_t a = 0; a < n_axes; ++a) {
      config.apply_axis_value(t.config, a, point[a]);
      params.push_back(config.axes[a].path + "=" + config.axes[a].labels[point[a]]);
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
      (void)mock::make_fine_grid(t.config.observation);  // the grid's size, before any output exists
      t.config.tw.validate("tw");
      if (t.config.pa_scan.enabled) {
        t.config.pa_scan.range.validate("tw.pa_scan");
        // The trial major axes are turned off the grid's X axis.
        if (t.config.tw.footprint == twcore::SlitFootprint::aligned)
          throw twcore::ConfigError(
              "tw.pa_scan.enabled needs tw.footprint irregular or exact: aligned slits cannot follow the "
              "trial major axes");
      }
      const auto& m = t.config.tw.methods;
      if (std::find(m.begin(), m.end(), twcore::TwMethod::mk) != m.end() &&
          !t.config.observation.cube.enabled)
        throw twcore::ConfigError(
            "tw.methods includes mk, which needs the LOSVD cube: set observation.cube.enabled");
      if (t.config.output.ra_deg.has_value() != t.config.output.dec_deg.has_value())
        throw twcore::ConfigError("output.ra_deg and output.dec_deg: give both (the sky centre), or neither");
    } catch (const twcore::Error& e) {
      throw twcore::ConfigError(config.source + (label.empty() ? "" : " (task " + label + ")") + ": " +
                                e.what());
    }
    const std::string key = projection_key(t.config);
    if (id == 0 || key != previous_key) plan.groups.push_back({id, id});
    plan.groups.back().last = id + 1;
    previous_key = key;
    plan.tasks.push_back(std::move(t));
    // Odometer: the last axis turns fastest.
    for (std::size_t a = n_axes; a-- > 0;) {
      if (++point[a] < config.axes[a].values.size()) break;
      point[a] = 0;
    }
  }
  return plan;
}

}  // namespace pipelines
