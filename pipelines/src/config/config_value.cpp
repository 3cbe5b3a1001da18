#include "pipelines/config_value.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "twcore/error.hpp"

#include "twcore/csv_table.hpp"

namespace pipelines {

ConfigValue ConfigValue::make_bool(bool b) {
  ConfigValue v;
  v.kind = Kind::boolean;
  v.boolean = b;
  return v;
}
ConfigValue ConfigValue::make_int(long long i) {
  ConfigValue v;
  v.kind = Kind::integer;
  v.integer = i;
  return v;
}
ConfigValue ConfigValue::make_number(double d) {
  ConfigValue v;
  v.kind = Kind::number;
  v.number = d;
  return v;
}
ConfigValue ConfigValue::make_string(std::string s) {
  ConfigValue v;
  v.kind = Kind::string;
  v.text = std::move(s);
  return v;
}
ConfigValue ConfigValue::make_list(std::vector<ConfigValue> list) {
  ConfigValue v;
  v.kind = Kind::list;
  v.items = std::move(list);
  return v;
}

std::string config_text(double value) {
  return std::isfinite(value) ? twcore::format_number(value, twcore::Digits::config) : std::string();
}

double config_rounded(double value) { return std::strtod(config_text(value).c_str(), nullptr); }

std::string json_quote(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string ConfigValue::to_text() const {
  switch (kind) {
    case Kind::null:
      return "";
    case Kind::boolean:
      return boolean ? "true" : "false";
    case Kind::integer:
      return std::to_string(integer);
    case Kind::number:
      return config_text(number);
    case Kind::string:
      return text;
    case Kind::list: {
      std::string s = "[";
      for (std::size_t k = 0; k < items.size(); ++k) s += (k ? ", " : "") + items[k].to_text();
      return s + "]";
    }
  }
  return "";
}

std::string ConfigValue::to_json() const {
  switch (kind) {
    case Kind::null:
      return "null";
    case Kind::boolean:
      return boolean ? "true" : "false";
    case Kind::integer:
      return std::to_string(integer);
    case Kind::number:
      return std::isfinite(number) ? config_text(number) : "null";
    case Kind::string:
      return json_quote(text);
    case Kind::list: {
      std::string s = "[";
      for (std::size_t k = 0; k < items.size(); ++k) s += (k ? ", " : "") + items[k].to_json();
      return s + "]";
    }
  }
  return "null";
}

double parse_size(const std::string& text, const std::string& where) {
  const std::string expected = where + " = '" + text +
                               "': expected a size such as 16G, 512MiB, 2.5GB or a number of bytes (K, M, G, T: "
                               "powers of 1024; kB, MB, GB, TB: of 1000)";
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || !std::isfinite(v) || v <= 0.0) throw twcore::ConfigError(expected);
  std::string unit(end);
  unit.erase(0, unit.find_first_not_of(' '));
  static const std::vector<std::pair<std::string, double>> units = {
      {"", 1.0},       {"B", 1.0},      {"K", 0x1p10},   {"KiB", 0x1p10}, {"kB", 1e3},     {"KB", 1e3},
      {"M", 0x1p20},   {"MiB", 0x1p20}, {"MB", 1e6},     {"G", 0x1p30},   {"GiB", 0x1p30}, {"GB", 1e9},
      {"T", 0x1p40},   {"TiB", 0x1p40}, {"TB", 1e12}};
  for (const auto& [name, factor] : units)
    if (unit == name) {
      if (v * factor > 1e18) throw twcore::ConfigError(expected);
      return v * factor;
    }
  throw twcore::ConfigError(expected);
}

}  // namespace pipelines
