#pragma once
// A typed configuration value, as the resolved config is written out:
// canonical text (CSV cells, hashes), YAML (resolved_config.yaml) and JSON
// (manifest.json) are all made from it, so the three always agree.
#include <string>
#include <vector>

namespace pipelines {

struct ConfigValue {
  enum class Kind { null, boolean, integer, number, string, list };
  Kind kind = Kind::null;
  bool boolean = false;
  long long integer = 0;
  double number = 0.0;
  std::string text;
  std::vector<ConfigValue> items;

  static ConfigValue make_null() { return {}; }
  static ConfigValue make_bool(bool b);
  static ConfigValue make_int(long long i);
  static ConfigValue make_number(double d);
  static ConfigValue make_string(std::string s);
  static ConfigValue make_list(std::vector<ConfigValue> items);

  // Canonical text: numbers with 12 significant digits (config_text), booleans
  // true/false, null empty, lists "[a, b]". Used for CSV cells and task hashes.
  std::string to_text() const;
  std::string to_json() const;

  // Equal values of the same kind (numbers exactly, not by their text).
  bool operator==(const ConfigValue&) const = default;
};

// A config number's canonical text (12 significant digits): the one
// formatter, twcore::format_number, in its config style; a non-finite value
// (an unbounded side of a range, an unset number) is empty, never "nan".
std::string config_text(double value);
// The number config_text(value) reads back as (a swept {from, to, step}
// point, a preset's value): rounded to 12 significant digits.
double config_rounded(double value);
// Quotes a string for JSON.
std::string json_quote(const std::string& s);

// "16G", "512MiB", "2.5GB", "1000000": bytes (K, M, G, T and KiB, ... are
// powers of 1024, as in SLURM's --mem; kB, MB, GB, TB powers of 1000).
// ConfigError naming `where` and the text otherwise.
double parse_size(const std::string& text, const std::string& where);

}  // namespace pipelines
