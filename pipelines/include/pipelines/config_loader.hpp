#pragma once
// Loads a twmock config: YAML file + command-line overrides -> defaults,
// fixed values and sweep axes, every value type- and range-checked with its
// key path and line (docs/CONFIG.md).
//
// Any scalar may be a sweep: a list of values, or {from, to, step}
// (inclusive; value_k = from + k*step, count = floor((to-from)/step + 1e-9) + 1,
// each value rounded to 12 significant digits so that 0.4 * 3 prints as 1.2).
// List-typed keys (tw.methods, snapshot.types, xc ranges) sweep over a list
// of lists. A campaign is the Cartesian product of all sweep axes.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pipelines/config_value.hpp"
#include "pipelines/run_config.hpp"

namespace pipelines {

struct ConfigOverrides {
  std::vector<std::string> snapshots;  // --snapshot PATH (repeatable: a sweep axis)
  std::vector<std::string> sets;       // --set key.path=value (value parsed as YAML)
};

struct SweepAxis {
  std::string path;                 // key path, e.g. "view.incl"
  std::vector<ConfigValue> values;  // one typed value per point (as the key reads back), already checked
  // Canonical text of point k (CSV cells, hashes): formatted here, at output.
  std::string label(std::size_t k) const { return values.at(k).to_text(); }
};

struct CampaignConfig {
  std::string source;           // the config file, or "(defaults)"
  RunConfig base;               // defaults with every fixed value applied
  std::vector<SweepAxis> axes;  // task order: outermost first (snapshot, model, view, ...)

  std::size_t task_count() const;
  // Applies point `index` of axis `a` to `config`.
  void apply_axis_value(RunConfig& config, std::size_t a, std::size_t index) const;
  // The resolved config (defaults included; sweeps as lists of their values).
  std::string resolved_yaml() const;
  std::string resolved_json() const;
};

// Reads `file` (none: defaults only), applies the overrides, and checks every
// key and value. Throws twcore::ConfigError with "<file>:<line>: <key> ..." on
// an unknown key, a wrong type, a bad sweep or a value out of range.
CampaignConfig load_campaign_config(const std::optional<std::filesystem::path>& file,
                                    const ConfigOverrides& overrides);

// Expands {from, to, step} (exposed for tests). Throws ConfigError prefixed by
// `where` for step 0, an inverted range or too many points.
std::vector<double> expand_range(double from, double to, double step, const std::string& where);

}  // namespace pipelines
