// YAML -> CampaignConfig: walks the document against the schema, so every
// unknown key, wrong type and bad value is reported with its path and line.
#include "pipelines/config_loader.hpp"

#include <yaml-cpp/depthguard.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "pipelines/config_schema.hpp"
#include "pipelines/instrument_presets.hpp"
#include "twcore/csv_table.hpp"
#include "twcore/error.hpp"

namespace pipelines {
namespace {

using twcore::ConfigError;

// Largest sweep axis accepted: a typo such as step 1e-6 must not allocate
// millions of tasks.
constexpr double max_axis_points = 1.0e6;
// Largest campaign accepted (the product of the axes): every task's rows are
// held until the end (docs/OUTPUTS.md), ~60 slit rows each, so 1e5 tasks are
// already ~10 GB; the planner checks the estimated memory as well.
constexpr std::size_t max_tasks = 100000;
// Largest config file read: a config is a few kB; more is not a config.
constexpr std::uintmax_t max_config_bytes = 4u << 20;

// The product of the sweeps' sizes (path, points), refused beyond
// max_tasks. Checked at every step: four axes of 65536 once wrapped to 0
// tasks (an empty results.csv, exit 0).
std::size_t checked_task_count(const std::string& source,
                               const std::vector<std::pair<std::string, std::size_t>>& sizes) {
  std::size_t n = 1;
  std::string product;
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    const auto& [path, points] = sizes[k];
    product += (product.empty() ? "" : " x ") + path + ": " + std::to_string(points);
    if (points > max_tasks || n * points > max_tasks)
      throw ConfigError(source + ": the sweeps make more than " + std::to_string(max_tasks) + " tasks (" +
                        product + (k + 1 == sizes.size() ? "" : " x ...") +
                        "): split the campaign into several runs");
    n *= points;
  }
  return n;
}

// The line of a node for messages ("" when unknown).
std::string line_of(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? std::to_string(m.line + 1) : std::string();
}

// YAML allows a key twice in a mapping and yaml-cpp keeps both, so the later
// one would silently win (or the earlier, depending on the lookup): refused.
void check_unique_keys(const YAML::Node& map, const std::string& where_prefix,
                       const std::function<std::string(const std::string&, const YAML::Node&)>& where) {
  std::map<std::string, YAML::Node> seen;
  for (const auto& kv : map) {
    if (!kv.first.IsScalar()) continue;
    const std::string key = kv.first.Scalar();
    const auto [it, fresh] = seen.emplace(key, kv.first);
    if (!fresh) {
      const std::string first_line = line_of(it->second);
      throw ConfigError(where(where_prefix.empty() ? key : where_prefix + "." + key, kv.first) +
                        ": key given twice in one mapping" +
                        (first_line.empty() ? std::string() : " (first at line " + first_line + ")"));
    }
  }
}

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream ss(path);
  std::string part;
  while (std::getline(ss, part, '.')) parts.push_back(part);
  return parts;
}

class Loader {
 public:
  Loader(std::string source) : source_(std::move(source)) {}

  // "--set view.incl" for overridden keys, "file.yaml:12: view.incl" otherwise.
  std::string where(const std::string& path, const YAML::Node& node) const {
    for (const auto& [prefix, origin] : origins_) {
      if (path == prefix || path.compare(0, prefix.size() + 1, prefix + ".") == 0) return origin + " " + path;
    }
    const YAML::Mark m = node.Mark();
    if (m.line >= 0) return source_ + ":" + std::to_string(m.line + 1) + ": " + path;
    return source_ + ": " + path;
  }

  void add_origin(const std::string& path, const std::string& origin) { origins_[path] = origin; }

  // Where a key was given ("file.yaml:12: view.incl", "--set view.incl"),
  // or "file.yaml: path" for a key left at its default.
  std::string located(const std::string& path) const {
    const auto it = located_.find(path);
    return it != located_.end() ? it->second : source_ + ": " + path;
  }

  void walk_section(const YAML::Node& node, const std::string& path, CampaignConfig& out) {
    if (node.IsNull()) return;
    if (!node.IsMap())
      throw ConfigError(where(path.empty() ? "(top level)" : path, node) +
                        ": expected a mapping of keys, got " +
                        (node.IsSequence() ? "a list" : "'" + node.Scalar() + "'"));
    const std::vector<std::string> children = section_children(path);
    check_unique_keys(node, path, [this](const std::string& p, const YAML::Node& n) { return where(p, n); });
    for (const auto& kv : node) {
      if (!kv.first.IsScalar()) throw ConfigError(where(path, kv.first) + ": keys must be plain names");
      const std::string key = kv.first.Scalar();
      const std::string child = path.empty() ? key : path + "." + key;
      if (const Field* f = find_field(child)) {
        walk_field(*f, kv.second, out);
      } else if (is_section(child)) {
        walk_section(kv.second, child, out);
      } else {
        throw ConfigError(where(child, kv.first) + ": unknown key '" + key + "'" +
                          (path.empty() ? "" : " in section '" + path + "'") + did_you_mean(key, children));
      }
    }
  }

 private:
  void walk_field(const Field& f, const YAML::Node& node, CampaignConfig& out) {
    const std::string w = where(f.path, node);
    located_[f.path] = w;
    std::vector<YAML::Node> values;
    if (node.IsMap()) {
      if (!f.range_sweep) throw ConfigError(w + ": expected " + f.type + ", got a mapping");
      values = range_values(f, node);
    } else if (f.is_sweep_sequence(node)) {
      if (node.size() == 0) throw ConfigError(w + ": empty sweep list");
      for (const auto& e : node) values.push_back(e);
    } else {
      f.apply(out.base, node, w);
      return;
    }
    if (f.stage == Stage::output) throw ConfigError(w + ": output keys cannot be swept");
    // The product of the sweeps is refused before this axis is built: each
    // value is applied and labelled, seconds for 65536 of them.
    std::vector<std::pair<std::string, std::size_t>> sizes;
    for (const auto& a : out.axes)
      if (a.path != f.path) sizes.emplace_back(a.path, a.values.size());
    sizes.emplace_back(f.path, values.size());
    (void)checked_task_count(out.source, sizes);
    SweepAxis axis;
    axis.path = f.path;
    RunConfig scratch = out.base;
    for (const auto& v : values) {
      f.apply(scratch, v, where(f.path, v));
      axis.values.push_back(f.emit(scratch));
    }
    // A key given twice (file, then --set) keeps the last.
    out.axes.erase(std::remove_if(out.axes.begin(), out.axes.end(),
                                  [&](const SweepAxis& a) { return a.path == f.path; }),
                   out.axes.end());
    out.axes.push_back(std::move(axis));
  }

  // The points of {from, to, step}, as the numbers they read back as.
  std::vector<YAML::Node> range_values(const Field& f, const YAML::Node& node) {
    const std::string w = where(f.path, node);
    const std::vector<std::string> keys = {"from", "to", "step"};
    check_unique_keys(node, f.path, [this](const std::string& p, const YAML::Node& n) { return where(p, n); });
    for (const auto& kv : node) {
      const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : "?";
      if (std::find(keys.begin(), keys.end(), k) == keys.end())
        throw ConfigError(w + ": unknown key '" + k + "' in a {from, to, step} sweep" +
                          did_you_mean(k, keys));
    }
    double v[3];
    for (int k = 0; k < 3; ++k) {
      const YAML::Node e = node[keys[k]];
      if (!e) throw ConfigError(w + ": a {from, to, step} sweep needs '" + keys[k] + "'");
      double d = 0.0;
      if (!e.IsScalar() || !YAML::convert<double>::decode(e, d) || !std::isfinite(d))
        throw ConfigError(w + "." + keys[k] + ": expected a number, got " +
                          (e.IsScalar() ? "'" + e.Scalar() + "'" : std::string("a list or mapping")));
      v[k] = d;
    }
    std::vector<YAML::Node> out;
    // As YAML scalars, so that each point is read and checked as a value in
    // the file would be: its shortest exact text reads back bit for bit.
    for (const double d : expand_range(v[0], v[1], v[2], w)) out.emplace_back(twcore::format_number(d));
    return out;
  }

  std::string source_;
  std::map<std::string, std::string> origins_;
  std::map<std::string, std::string> located_;
};

// The libraries' validate() at load time, on the first task (every swept
// key at its first value; the planner checks every task, naming it): a
// cross-key rule the config breaks is reported at the line of the key that
// validate() names ("<path> = <value>: ..."). Single-key bounds were already
// checked value by value, from the same Bounds, when the keys were read.
void validate_first_task(const CampaignConfig& c, const Loader& loader) {
  RunConfig first = c.base;
  for (std::size_t a = 0; a < c.axes.size(); ++a) c.apply_axis_value(first, a, 0);
  try {
    if (first.uses_model()) first.model.validate("model");
    first.observation.validate("observation");
    first.tw.validate("tw");
    if (first.pa_scan.enabled) first.pa_scan.range.validate("tw.pa_scan");
  } catch (const ConfigError& e) {
    const std::string message = e.what();
    const std::string path = message.substr(0, message.find_first_of(" :,"));
    throw ConfigError(loader.located(path) + message.substr(path.size()));
  }
}

// doc[parts...] = value, creating mappings on the way.
void set_path(YAML::Node map, const std::vector<std::string>& parts, std::size_t k, const YAML::Node& value,
              const std::string& what) {
  if (k + 1 == parts.size()) {
    map[parts[k]] = value;
    return;
  }
  YAML::Node child = map[parts[k]];
  if (!child.IsMap()) {
    if (child.IsDefined() && !child.IsNull())
      throw ConfigError(what + ": '" + parts[k] + "' is not a section in the config file");
    map[parts[k]] = YAML::Node(YAML::NodeType::Map);
    child = map[parts[k]];
  }
  set_path(child, parts, k + 1, value, what);
}

void check_override_key(const std::string& key, const std::string& what) {
  if (find_field(key) || (is_section(key) && !key.empty())) return;
  // Name the first unknown component, with suggestions from its section.
  const auto parts = split_path(key);
  std::string prefix;
  for (const auto& p : parts) {
    const std::string next = prefix.empty() ? p : prefix + "." + p;
    if (!find_field(next) && !is_section(next))
      throw ConfigError(what + ": unknown key '" + next + "'" + did_you_mean(p, section_children(prefix)));
    prefix = next;
  }
  throw ConfigError(what + ": unknown key '" + key + "'");
}

// The keys a document gives (file and --set): an instrument preset keeps them.
void collect_keys(const YAML::Node& node, const std::string& path, std::set<std::string>& out) {
  if (!node.IsMap()) return;
  for (const auto& kv : node) {
    if (!kv.first.IsScalar()) continue;
    const std::string child = path.empty() ? kv.first.Scalar() : path + "." + kv.first.Scalar();
    if (find_field(child))
      out.insert(child);
    else
      collect_keys(kv.second, child, out);
  }
}

// Ordered tree of the resolved config, for YAML and JSON output.
struct Tree {
  std::string name;
  ConfigValue value;
  std::vector<Tree> children;
  bool leaf = false;
};

void insert(Tree& root, const std::vector<std::string>& parts, std::size_t k, const ConfigValue& v) {
  if (k + 1 == parts.size()) {
    Tree t;
    t.name = parts[k];
    t.value = v;
    t.leaf = true;
    root.children.push_back(t);
    return;
  }
  for (auto& c : root.children)
    if (!c.leaf && c.name == parts[k]) return insert(c, parts, k + 1, v);
  Tree t;
  t.name = parts[k];
  root.children.push_back(t);
  insert(root.children.back(), parts, k + 1, v);
}

Tree resolved_tree(const CampaignConfig& c) {
  Tree root;
  for (const auto& f : config_schema()) {
    ConfigValue v = f.emit(c.base);
    for (std::size_t a = 0; a < c.axes.size(); ++a) {
      // A swept instrument: the keys its presets set list their value per preset.
      const bool preset = c.axes[a].path == "observation.instrument" && preset_sets_key(f.path) &&
                          !c.base.explicit_keys.count(f.path);
      if (c.axes[a].path != f.path && !preset) continue;
      std::vector<ConfigValue> items;
      for (std::size_t k = 0; k < c.axes[a].values.size(); ++k) {
        RunConfig scratch = c.base;
        c.apply_axis_value(scratch, a, k);
        items.push_back(f.emit(scratch));
      }
      v = ConfigValue::make_list(items);
    }
    insert(root, split_path(f.path), 0, v);
  }
  return root;
}

void emit_value(YAML::Emitter& e, const ConfigValue& v) {
  switch (v.kind) {
    case ConfigValue::Kind::null:
      e << YAML::Null;
      break;
    case ConfigValue::Kind::boolean:
      e << (v.boolean ? "true" : "false");
      break;
    case ConfigValue::Kind::integer:
      e << v.integer;
      break;
    case ConfigValue::Kind::number:
      e << v.to_text();
      break;
    case ConfigValue::Kind::string:
      e << YAML::DoubleQuoted << v.text;
      break;
    case ConfigValue::Kind::list:
      e << YAML::Flow << YAML::BeginSeq;
      for (const auto& i : v.items) emit_value(e, i);
      e << YAML::EndSeq;
      break;
  }
}

void emit_tree(YAML::Emitter& e, const Tree& t) {
  e << YAML::BeginMap;
  for (const auto& c : t.children) {
    e << YAML::Key << c.name << YAML::Value;
    if (c.leaf) {
      emit_value(e, c.value);
    } else {
      emit_tree(e, c);
    }
  }
  e << YAML::EndMap;
}

std::string json_tree(const Tree& t, int indent) {
  const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
  std::string s = "{\n";
  for (std::size_t k = 0; k < t.children.size(); ++k) {
    const auto& c = t.children[k];
    s += pad + json_quote(c.name) + ": " + (c.leaf ? c.value.to_json() : json_tree(c, indent + 2));
    s += k + 1 < t.children.size() ? ",\n" : "\n";
  }
  return s + std::string(static_cast<std::size_t>(indent), ' ') + "}";
}

}  // namespace

std::vector<double> expand_range(double from, double to, double step, const std::string& where) {
  if (step == 0.0) throw ConfigError(where + ": step = 0: a {from, to, step} sweep needs a non-zero step");
  const double span = (to - from) / step;
  if (span < -1.0e-9)
    throw ConfigError(where + ": inverted range from " + config_text(from) + " to " + config_text(to) +
                      " with step " + config_text(step) + ": from must be " + (step > 0.0 ? "<=" : ">=") + " to");
  const double count = std::floor(span + 1.0e-9) + 1.0;
  if (count > max_axis_points)
    throw ConfigError(where + ": sweep of " + config_text(count) + " points (more than " +
                      config_text(max_axis_points) + "); check the step");
  std::vector<double> out;
  const auto n = static_cast<std::size_t>(std::max(count, 1.0));
  for (std::size_t k = 0; k < n; ++k) {
    // value_k = from + k*step (no accumulated drift), rounded to 12 digits.
    const double v = from + static_cast<double>(k) * step;
    out.push_back(config_rounded(v));
  }
  return out;
}

std::size_t CampaignConfig::task_count() const {
  std::vector<std::pair<std::string, std::size_t>> sizes;
  for (const auto& a : axes) sizes.emplace_back(a.path, a.values.size());
  return checked_task_count(source, sizes);
}

void CampaignConfig::apply_axis_value(RunConfig& config, std::size_t a, std::size_t index) const {
  const SweepAxis& axis = axes.at(a);
  find_field(axis.path)->set(config, axis.values.at(index));
}

std::string CampaignConfig::resolved_yaml() const {
  YAML::Emitter e;
  emit_tree(e, resolved_tree(*this));
  return std::string(e.c_str()) + "\n";
}

std::string CampaignConfig::resolved_json() const { return json_tree(resolved_tree(*this), 0); }

CampaignConfig load_campaign_config(const std::optional<std::filesystem::path>& file,
                                    const ConfigOverrides& overrides) {
  CampaignConfig out;
  out.source = file ? file->string() : "(defaults)";
  YAML::Node doc(YAML::NodeType::Map);
  if (file) {
    std::error_code ec;
    const auto status = std::filesystem::status(*file, ec);
    if (!std::filesystem::exists(status)) throw ConfigError(out.source + ": no such config file");
    if (!std::filesystem::is_regular_file(status))
      throw ConfigError(out.source + ": not a regular file: expected a YAML config");
    const std::uintmax_t size = std::filesystem::file_size(*file, ec);
    if (!ec && size > max_config_bytes)
      throw ConfigError(out.source + ": " + std::to_string(size) + " bytes: expected a YAML config of at most " +
                        std::to_string(max_config_bytes) + " bytes");
    std::ifstream in(*file);
    if (!in) throw ConfigError(out.source + ": cannot open the config file");
    try {
      doc = YAML::Load(in);
    } catch (const YAML::DeepRecursion& e) {
      throw ConfigError(out.source + ":" + std::to_string(e.mark.line + 1) + ": YAML nested more than " +
                        std::to_string(e.depth()) + " levels deep");
    } catch (const YAML::ParserException& e) {
      throw ConfigError(out.source + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
    }
    if (doc.IsNull()) doc = YAML::Node(YAML::NodeType::Map);
  }
  Loader loader(out.source);
  if (!doc.IsMap()) throw ConfigError(out.source + ": expected a mapping of sections at the top level");

  for (const auto& s : overrides.sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ConfigError("--set " + s + ": expected key.path=value (e.g. view.incl=60)");
    const std::string key = s.substr(0, eq);
    const std::string what = "--set " + key;
    check_override_key(key, what);
    YAML::Node value;
    try {
      value = YAML::Load(s.substr(eq + 1));
    } catch (const YAML::ParserException& e) {
      throw ConfigError(what + ": cannot parse the value '" + s.substr(eq + 1) + "' as YAML: " + e.msg);
    }
    set_path(doc, split_path(key), 0, value, what);
    loader.add_origin(key, "--set");
  }
  if (!overrides.snapshots.empty()) {
    YAML::Node paths(YAML::NodeType::Sequence);
    for (const auto& p : overrides.snapshots) paths.push_back(p);
    set_path(doc, {"snapshot", "path"}, 0,
             overrides.snapshots.size() == 1 ? YAML::Node(overrides.snapshots[0]) : paths, "--snapshot");
    loader.add_origin("snapshot.path", "--snapshot");
  }

  collect_keys(doc, "", out.base.explicit_keys);
  loader.walk_section(doc, "", out);
  out.task_count();  // refuses a product of sweeps beyond max_tasks here, before any task is built
  validate_first_task(out, loader);

  // Outermost first: snapshot and model, then the view, projection, PSF and
  // analysis keys, so that consecutive tasks share their projection.
  std::stable_sort(out.axes.begin(), out.axes.end(), [](const SweepAxis& a, const SweepAxis& b) {
    const auto& s = config_schema();
    auto rank = [&](const std::string& p) {
      const Field* f = find_field(p);
      return std::make_pair(static_cast<int>(f->stage), f - s.data());
    };
    return rank(a.path) < rank(b.path);
  });
  return out;
}

}  // namespace pipelines
