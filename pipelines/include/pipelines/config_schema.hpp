#pragma once
// The schema of a twmock config: every key, its type, unit, bounds, help text,
// and how it maps onto RunConfig. It is the single list docs/CONFIG.md is
// checked against; the loader uses it to reject unknown keys, wrong types and
// out-of-range values with the key path and line.
#include <yaml-cpp/yaml.h>

#include <functional>
#include <string>
#include <vector>

#include "pipelines/config_value.hpp"
#include "pipelines/run_config.hpp"

namespace pipelines {

// Which stage of the pipeline a key affects; tasks are ordered and grouped
// by the keys of the first three stages, so that one fine-grid projection
// serves every task of its group.
enum class Stage { source, view, projection, psf, analysis, output };

struct Field {
  std::string path;  // "observation.psf.fwhm_arcsec"
  std::string type;  // for messages and docs: "number", "integer", "one of ngp|cic", ...
  std::string unit;  // "arcsec", "" when dimensionless
  std::string help;
  Stage stage = Stage::analysis;
  bool range_sweep = false;  // accepts {from, to, step}
  // True when a YAML sequence given for this key is a sweep (a list of
  // values) rather than one list-typed value.
  std::function<bool(const YAML::Node&)> is_sweep_sequence;
  // Parses and range-checks a YAML value (config file, --set) into the typed
  // value `emit` gives back, throwing ConfigError prefixed by `where`. YAML
  // is read here only, when a config is loaded.
  std::function<ConfigValue(const YAML::Node&, const std::string& where)> read;
  // Writes a value that `read` or `emit` made into a RunConfig: no text and no
  // check (it was checked when read). Every task's swept values go this way.
  std::function<void(RunConfig&, const ConfigValue&)> set;
  std::function<ConfigValue(const RunConfig&)> emit;

  void apply(RunConfig& c, const YAML::Node& n, const std::string& where) const { set(c, read(n, where)); }
};

// Every key, in the order of docs/CONFIG.md.
const std::vector<Field>& config_schema();
// The field at `path`, or nullptr.
const Field* find_field(const std::string& path);
// True if `path` names a section ("observation", "observation.psf", ...).
bool is_section(const std::string& path);
// Names of the keys and subsections directly under section `path` ("" = top level).
std::vector<std::string> section_children(const std::string& path);

// Levenshtein distance, for "did you mean".
int edit_distance(const std::string& a, const std::string& b);
// " (did you mean 'x'?)" for the closest of `candidates`, or "" if none is close.
std::string did_you_mean(const std::string& key, const std::vector<std::string>& candidates);

}  // namespace pipelines
