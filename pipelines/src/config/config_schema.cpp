// The key list of a twmock config (docs/CONFIG.md): one entry per key with
// its type, unit, bounds and the RunConfig member it sets. The bounds of a
// key that a library option struct holds are that struct's validate() bounds
// (the authority; tests/pipelines/test_config_keys.cpp probes every key), so
// a value the loader accepts is never rejected later; validate() adds the
// cross-checks between keys when the campaign is planned.
#include "pipelines/config_schema.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <set>

#include "mock/intrinsic.hpp"
#include "mock/snapshot_io.hpp"
#include "pipelines/instrument_presets.hpp"
#include "twcore/error.hpp"
#include "twcore/option_check.hpp"

namespace pipelines {
namespace {

using twcore::ConfigError;
constexpr double inf = std::numeric_limits<double>::infinity();

std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "null";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  return "a mapping";
}

// The bounds of a key that an option struct holds are that struct's own
// (twcore/option_check.hpp), read here: one number in one place.
using twcore::Bounds;
const Bounds any{};
const Bounds positive = twcore::positive_bounds;
const Bounds non_negative = twcore::non_negative_bounds;

// A number beyond a double ("1e400"), which yaml-cpp reports as no number.
bool out_of_double_range(const YAML::Node& n) {
  if (!n.IsScalar() || n.Scalar().empty()) return false;
  errno = 0;
  char* end = nullptr;
  std::strtod(n.Scalar().c_str(), &end);
  return errno == ERANGE && *end == '\0';
}

double parse_number(const YAML::Node& n, const std::string& where) {
  double d = 0.0;
  if (out_of_double_range(n))
    throw ConfigError(where + " = " + n.Scalar() + ": outside the range of a double (about 1.8e308)");
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, d))
    throw ConfigError(where + ": expected a number, got " + describe(n));
  if (!std::isfinite(d)) throw ConfigError(where + " = " + n.Scalar() + ": expected a finite number");
  return d;
}

double checked_number(const YAML::Node& n, const std::string& where, const Bounds& b) {
  const double d = parse_number(n, where);
  if (!b.contains(d)) throw ConfigError(where + " = " + n.Scalar() + ": must be " + b.text());
  return d;
}

long long checked_integer(const YAML::Node& n, const std::string& where, const Bounds& b) {
  long long i = 0;
  if (n.IsScalar() && YAML::convert<long long>::decode(n, i)) {
    // an integer literal
  } else {
    // Accept integral floating literals such as 1e6 (n_particles).
    double d = 0.0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, d) || !std::isfinite(d) || d != std::floor(d) ||
        std::fabs(d) > 9.0e18)
      throw ConfigError(where + ": expected an integer, got " + describe(n));
    i = static_cast<long long>(d);
  }
  if (!b.contains(static_cast<double>(i)))
    throw ConfigError(where + " = " + n.Scalar() + ": must be " + b.text());
  return i;
}

bool parse_bool(const YAML::Node& n, const std::string& where) {
  bool b = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, b))
    throw ConfigError(where + ": expected true or false, got " + describe(n));
  return b;
}

std::string parse_string(const YAML::Node& n, const std::string& where) {
  if (!n.IsScalar()) throw ConfigError(where + ": expected a string, got " + describe(n));
  return n.Scalar();
}

template <class E>
using Choices = std::vector<std::pair<std::string, E>>;

template <class E>
std::string choice_list(const Choices<E>& choices) {
  std::string s;
  for (const auto& [name, value] : choices) s += (s.empty() ? "" : " | ") + name;
  return s;
}

template <class E>
E parse_choice(const YAML::Node& n, const std::string& where, const Choices<E>& choices) {
  const std::string s = parse_string(n, where);
  std::vector<std::string> names;
  for (const auto& [name, value] : choices) {
    if (name == s) return value;
    names.push_back(name);
  }
  throw ConfigError(where + " = " + s + ": expected one of " + choice_list(choices) + did_you_mean(s, names));
}

template <class E>
std::string choice_name(E value, const Choices<E>& choices) {
  for (const auto& [name, v] : choices)
    if (v == value) return name;
  return "?";
}

// The typed value of a key as `read` made it: its kind is fixed by the key,
// so a mismatch is a bug here, never bad input.
const ConfigValue& of_kind(const ConfigValue& v, ConfigValue::Kind kind) {
  twcore::require(v.kind == kind, "internal: a config value of the wrong kind");
  return v;
}
double number_of(const ConfigValue& v) { return of_kind(v, ConfigValue::Kind::number).number; }
const std::string& text_of(const ConfigValue& v) { return of_kind(v, ConfigValue::Kind::string).text; }
const std::vector<ConfigValue>& items_of(const ConfigValue& v) {
  return of_kind(v, ConfigValue::Kind::list).items;
}

// The value of a name `read` accepted.
template <class E>
E choice_value(const std::string& name, const Choices<E>& choices) {
  for (const auto& [n, value] : choices)
    if (n == name) return value;
  throw twcore::Error("internal: '" + name + "' is not a choice of this key");
}

bool scalar_sweep(const YAML::Node& n) { return n.IsSequence(); }
// A list-typed key: a sequence is one value unless every element is a list.
bool list_sweep(const YAML::Node& n) {
  if (!n.IsSequence() || n.size() == 0) return false;
  for (const auto& e : n)
    if (!e.IsSequence()) return false;
  return true;
}

// The names of an enum key: its table (twcore/enum_names.hpp) without the
// aliases, or the values `only` of it.
template <twcore::NamedEnum E>
Choices<E> table_choices(std::span<const E> only = {}) {
  Choices<E> out;
  for (const std::string& name : twcore::canonical_names<E>(only)) {
    E value{};
    twcore::lookup_enum(name, value);
    out.emplace_back(name, value);
  }
  return out;
}

const Choices<mock::DepositScheme> deposit_choices = table_choices<mock::DepositScheme>();
const Choices<mock::PsfType> psf_choices = table_choices<mock::PsfType>();
const Choices<twcore::TwMethod> method_choices = table_choices<twcore::TwMethod>();
const Choices<twcore::SlitFootprint> footprint_choices = table_choices<twcore::SlitFootprint>();
const Choices<twcore::XcVsysMode> xc_vsys_choices = table_choices<twcore::XcVsysMode>();
const Choices<twcore::RadialRegularisation> radial_reg_choices =
    table_choices<twcore::RadialRegularisation>();
const Choices<twcore::ParticleResampling> resampling_choices = table_choices<twcore::ParticleResampling>();
const Choices<twcore::ErrorMethod> error_choices =
    table_choices<twcore::ErrorMethod>(twcore::omega_err_choices);
const Choices<mock::BinAverage> bin_average_choices = table_choices<mock::BinAverage>();
const Choices<mock::PoissonCounts> poisson_counts_choices = table_choices<mock::PoissonCounts>();
const Choices<mock::ModelKind> model_kind_choices = table_choices<mock::ModelKind>();
const Choices<mock::SnapshotFormat> format_choices = table_choices<mock::SnapshotFormat>();
const Choices<twcore::WriteLayout> write_layout_choices = table_choices<twcore::WriteLayout>();
const Choices<twcore::TableFormat> table_format_choices = table_choices<twcore::TableFormat>();

class SchemaBuilder {
 public:
  std::vector<Field> fields;

  template <class Access>
  void number(const std::string& path, Access acc, const Bounds& b, const std::string& unit,
              const std::string& help, Stage stage) {
    Field f = base(path, "number", unit, help, stage);
    f.range_sweep = true;
    f.type = b.lo == -inf && b.hi == inf ? "number" : "number " + b.text();
    f.read = [b](const YAML::Node& n, const std::string& w) {
      return ConfigValue::make_number(checked_number(n, w, b));
    };
    f.set = [acc](RunConfig& c, const ConfigValue& v) { acc(c) = number_of(v); };
    f.emit = [acc](const RunConfig& c) { return ConfigValue::make_number(acc(c)); };
    fields.push_back(std::move(f));
  }

  template <class Access>
  void optional_number(const std::string& path, Access acc, const Bounds& b, const std::string& unit,
                       const std::string& help, Stage stage) {
    const bool bounded = b.lo != -inf || b.hi != inf;
    Field f = base(path, bounded ? "number " + b.text() + " or null" : "number or null", unit, help, stage);
    f.range_sweep = true;
    f.read = [b](const YAML::Node& n, const std::string& w) {
      return n.IsNull() ? ConfigValue::make_null() : ConfigValue::make_number(checked_number(n, w, b));
    };
    f.set = [acc](RunConfig& c, const ConfigValue& v) {
      if (v.kind == ConfigValue::Kind::null) {
        acc(c).reset();
      } else {
        acc(c) = number_of(v);
      }
    };
    f.emit = [acc](const RunConfig& c) {
      return acc(c) ? ConfigValue::make_number(*acc(c)) : ConfigValue::make_null();
    };
    fields.push_back(std::move(f));
  }

  template <class T, class Access>
  void integer(const std::string& path, Access acc, const Bounds& b, const std::string& help, Stage stage) {
    Field f = base(path, "integer " + b.text(), "", help, stage);
    f.range_sweep = true;
    f.read = [b](const YAML::Node& n, const std::string& w) {
      return ConfigValue::make_int(checked_integer(n, w, b));
    };
    f.set = [acc](RunConfig& c, const ConfigValue& v) {
      acc(c) = static_cast<T>(of_kind(v, ConfigValue::Kind::integer).integer);
    };
    f.emit = [acc](const RunConfig& c) { return ConfigValue::make_int(static_cast<long long>(acc(c))); };
    fields.push_back(std::move(f));
  }

  template <class Access>
  void boolean(const std::string& path, Access acc, const std::string& help, Stage stage) {
    Field f = base(path, "boolean", "", help, stage);
    f.read = [](const YAML::Node& n, const std::string& w) {
      return ConfigValue::make_bool(parse_bool(n, w));
    };
    f.set = [acc](RunConfig& c, const ConfigValue& v) {
      acc(c) = of_kind(v, ConfigValue::Kind::boolean).boolean;
    };
    f.emit = [acc](const RunConfig& c) { return ConfigValue::make_bool(acc(c)); };
    fields.push_back(std::move(f));
  }

  template <class Access>
  void string(const std::string& path, Access acc, const std::string& help, Stage stage) {
    Field f = base(path, "string", "", help, stage);
    f.read = [](const YAML::Node& n, const std::string& w) {
      return ConfigValue::make_string(n.IsNull() ? std::string() : parse_string(n, w));
    };
    f.set = [acc](RunConfig& c, const ConfigValue& v) { acc(c) = text_of(v); };
    f.emit = [acc](const RunConfig& c) { return ConfigValue::make_string(acc(c)); };
    fields.push_back(std::move(f));
  }

  template <class E, class Access>
  void choice(const std::string& path, Access acc, const Choices<E>& choices, const std::string& help,
              Stage stage) {
    Field f = base(path, "one of " + choice_list(choices), "", help, stage);
    f.read = [choices](const YAML::Node& n, const std::string& w) {
      return ConfigValue::make_string(choice_name(parse_choice(n, w, choices), choices));
    };
    f.set = [acc, choices](RunConfig& c, const ConfigValue& v) {
      acc(c) = choice_value(text_of(v), choices);
    };
    f.emit = [acc, choices](const RunConfig& c) {
      return ConfigValue::make_string(choice_name(acc(c), choices));
    };
    fields.push_back(std::move(f));
  }

  void add(Field f) { fields.push_back(std::move(f)); }

  static Field base(const std::string& path, const std::string& type, const std::string& unit,
                    const std::string& help, Stage stage) {
    Field f;
    f.path = path;
    f.type = type;
    f.unit = unit;
    f.help = help;
    f.stage = stage;
    f.is_sweep_sequence = scalar_sweep;
    return f;
  }
};

// A [min, max] pair of two members (tw.xc_vsys.xc_range_pc, ...).
template <class Access>
Field range_pair(const std::string& path, Access acc, const std::string& unit, const std::string& help) {
  Field f = SchemaBuilder::base(path, "list [min, max] of numbers", unit, help, Stage::analysis);
  f.is_sweep_sequence = list_sweep;
  f.read = [](const YAML::Node& n, const std::string& w) {
    if (!n.IsSequence() || n.size() != 2)
      throw ConfigError(w + ": expected a list [min, max] of two numbers, got " + describe(n));
    const double lo = parse_number(n[0], w + "[0]");
    const double hi = parse_number(n[1], w + "[1]");
    if (lo > hi)
      throw ConfigError(w + " = [" + config_text(lo) + ", " + config_text(hi) + "]: min must be <= max");
    return ConfigValue::make_list({ConfigValue::make_number(lo), ConfigValue::make_number(hi)});
  };
  f.set = [acc](RunConfig& c, const ConfigValue& v) {
    const auto& p = items_of(v);
    twcore::require(p.size() == 2, "internal: a [min, max] value of " + std::to_string(p.size()) + " items");
    acc(c) = {number_of(p[0]), number_of(p[1])};
  };
  f.emit = [acc](const RunConfig& c) {
    RunConfig copy = c;
    const std::pair<double, double> p = acc(copy);
    return ConfigValue::make_list({ConfigValue::make_number(p.first), ConfigValue::make_number(p.second)});
  };
  return f;
}

// Reads/writes a [min, max] pair stored as two doubles.
struct PairRef {
  double& lo;
  double& hi;
  PairRef& operator=(std::pair<double, double> p) {
    lo = p.first;
    hi = p.second;
    return *this;
  }
  operator std::pair<double, double>() const { return {lo, hi}; }
};

// The keys that take the simulation's own truth (docs/INTRINSIC.md):
// snapshot.omega_true and snapshot.re_kpc accept `intrinsic` besides a
// number, snapshot.series lists the series (or one glob pattern).
bool is_intrinsic(const YAML::Node& n) { return n.IsScalar() && n.Scalar() == "intrinsic"; }
bool is_auto(const YAML::Node& n) { return n.IsScalar() && n.Scalar() == "auto"; }

void add_intrinsic_fields(SchemaBuilder& s, Stage src) {
  {
    Field f =
        SchemaBuilder::base("snapshot.omega_true", "number, null or intrinsic", "km/s/kpc",
                            "true pattern speed for rel_error; the model's is known; intrinsic = measured "
                            "from the particles (docs/INTRINSIC.md)",
                            src);
    f.range_sweep = true;
    f.read = [](const YAML::Node& n, const std::string& w) {
      if (is_intrinsic(n)) return ConfigValue::make_string("intrinsic");
      return n.IsNull() ? ConfigValue::make_null() : ConfigValue::make_number(checked_number(n, w, any));
    };
    f.set = [](RunConfig& c, const ConfigValue& v) {
      c.snapshot.omega_true_intrinsic = v.kind == ConfigValue::Kind::string;
      c.snapshot.omega_true.reset();
      if (v.kind == ConfigValue::Kind::number) c.snapshot.omega_true = v.number;
    };
    f.emit = [](const RunConfig& c) {
      if (c.snapshot.omega_true_intrinsic) return ConfigValue::make_string("intrinsic");
      return c.snapshot.omega_true ? ConfigValue::make_number(*c.snapshot.omega_true)
                                   : ConfigValue::make_null();
    };
    s.add(f);
  }
  {
    Field f = SchemaBuilder::base("snapshot.series", "list of strings, or a glob pattern", "",
                                  "snapshots (in increasing time) for the intrinsic pattern speed of "
                                  "snapshot.omega_true: intrinsic; [] = the snapshot alone",
                                  src);
    f.is_sweep_sequence = list_sweep;
    f.read = [](const YAML::Node& n, const std::string& w) {
      std::vector<ConfigValue> series;
      if (!n.IsNull() && !n.IsSequence()) series.push_back(ConfigValue::make_string(parse_string(n, w)));
      if (n.IsSequence())
        for (std::size_t k = 0; k < n.size(); ++k)
          series.push_back(ConfigValue::make_string(parse_string(n[k], w + "[" + std::to_string(k) + "]")));
      return ConfigValue::make_list(series);
    };
    f.set = [](RunConfig& c, const ConfigValue& v) {
      c.snapshot.series.clear();
      for (const auto& p : items_of(v)) c.snapshot.series.push_back(text_of(p));
    };
    f.emit = [](const RunConfig& c) {
      std::vector<ConfigValue> v;
      for (const auto& p : c.snapshot.series) v.push_back(ConfigValue::make_string(p));
      return ConfigValue::make_list(v);
    };
    s.add(f);
  }
  {
    Field f = SchemaBuilder::base(
        "snapshot.time_unit", "string: header, code or a time unit", "",
        "unit of the header Time of snapshot.series: header = what the files record (else code length / "
        "code velocity), code, Gyr, Myr, kyr, yr, s or kpc/(km/s) (docs/INTRINSIC.md)",
        src);
    f.read = [](const YAML::Node& n, const std::string& w) {
      const std::string u = parse_string(n, w);
      if (u != "header" && u != "code" && !mock::time_unit_in_gyr(u))
        throw ConfigError(w + " = '" + u + "': not a time unit: expected header, code or one of " +
                          mock::time_unit_names());
      return ConfigValue::make_string(u);
    };
    f.set = [](RunConfig& c, const ConfigValue& v) { c.snapshot.time_unit = text_of(v); };
    f.emit = [](const RunConfig& c) { return ConfigValue::make_string(c.snapshot.time_unit); };
    s.add(f);
  }
  {
    Field f = SchemaBuilder::base(
        "intrinsic.external_potential", "string: none or a potential", "",
        "a rigid potential the snapshot does not hold (a halo), added to the particles' own gravity for "
        "the intrinsic truth's corotation (implies intrinsic.gravity): logarithmic:v0_kms=V,rc_kpc=R, "
        "nfw:mass_msun=M,rs_kpc=R, hernquist:mass_msun=M,a_kpc=A, miyamoto_nagai:mass_msun=M,a_kpc=A,b_kpc=B "
        "or table:FILE (docs/INTRINSIC.md)",
        src);
    f.read = [](const YAML::Node& n, const std::string& w) {
      const std::string spec = n.IsNull() ? std::string("none") : parse_string(n, w);
      if (spec != "none") (void)mock::parse_external_potential(spec, w);  // one message naming the key
      return ConfigValue::make_string(spec);
    };
    f.set = [](RunConfig& c, const ConfigValue& v) {
      const std::string spec = text_of(v);
      c.intrinsic.external_potential = spec == "none" ? std::string() : spec;
    };
    f.emit = [](const RunConfig& c) {
      return ConfigValue::make_string(c.intrinsic.external_potential.empty() ? std::string("none")
                                                                             : c.intrinsic.external_potential);
    };
    s.add(f);
  }
  s.boolean(
      "intrinsic.gravity", [](auto& c) -> auto& { return c.intrinsic.gravity; },
      "the intrinsic truth's corotation from the particles' own gravity (their azimuthally averaged midplane "
      "force) instead of the asymmetric-drift-corrected circular speed (docs/INTRINSIC.md)",
      src);
  s.number(
      "intrinsic.gravity_softening_kpc", [](auto& c) -> auto& { return c.intrinsic.gravity_softening_kpc; },
      positive, "kpc", "Plummer softening of the particles' gravity (intrinsic.gravity)", src);
  {
    Field f =
        SchemaBuilder::base("snapshot.re_kpc", "number > 0, null or intrinsic", "kpc",
                            "effective radius for converge_dist_re; intrinsic = the projected half-mass "
                            "radius of the particles",
                            Stage::analysis);
    f.range_sweep = true;
    f.read = [](const YAML::Node& n, const std::string& w) {
      if (is_intrinsic(n)) return ConfigValue::make_string("intrinsic");
      return n.IsNull() ? ConfigValue::make_null() : ConfigValue::make_number(checked_number(n, w, positive));
    };
    f.set = [](RunConfig& c, const ConfigValue& v) {
      c.snapshot.re_intrinsic = v.kind == ConfigValue::Kind::string;
      c.snapshot.re_kpc.reset();
      if (v.kind == ConfigValue::Kind::number) c.snapshot.re_kpc = v.number;
    };
    f.emit = [](const RunConfig& c) {
      if (c.snapshot.re_intrinsic) return ConfigValue::make_string("intrinsic");
      return c.snapshot.re_kpc ? ConfigValue::make_number(*c.snapshot.re_kpc) : ConfigValue::make_null();
    };
    s.add(f);
  }
}

// tw.bar_half_length_kpc: a number, or intrinsic[:criterion].
Field bar_length_field(Stage ana) {
  Field f =
      SchemaBuilder::base("tw.bar_half_length_kpc", "number >= 0, auto or intrinsic[:criterion]", "kpc",
                          "bar half-length for selecting inner slits; 0 = data-driven only; intrinsic = "
                          "measured (the consensus of the criteria unless one is given, docs/INTRINSIC.md); "
                          "auto = the built-in model's model.bar_half_length_kpc, a snapshot's measured "
                          "consensus (data-driven inner slits where none is found), 4.6 for maps alone",
                          ana);
  f.range_sweep = true;
  static const std::string prefix = "intrinsic";
  f.read = [](const YAML::Node& n, const std::string& w) {
    if (is_auto(n)) return ConfigValue::make_string("auto");
    if (n.IsScalar() && n.Scalar().rfind(prefix, 0) == 0) {
      std::string criterion = n.Scalar().substr(prefix.size());
      if (criterion.empty()) criterion = ":consensus";
      const auto& names = mock::bar_length_criteria();
      if (criterion[0] != ':' || std::find(names.begin(), names.end(), criterion.substr(1)) == names.end())
        throw ConfigError(w + " = " + n.Scalar() +
                          ": expected a number or intrinsic[:criterion] with one of " +
                          twcore::join_names(names, ", ", ", ") + did_you_mean(criterion.substr(1), names));
      return ConfigValue::make_string(prefix + criterion);
    }
    return ConfigValue::make_number(checked_number(n, w, non_negative));
  };
  f.set = [](RunConfig& c, const ConfigValue& v) {
    c.bar_length_intrinsic.clear();
    c.bar_length_auto = v.kind == ConfigValue::Kind::string && text_of(v) == "auto";
    if (c.bar_length_auto) {
      c.tw.bar_half_length_kpc = twcore::TwOptions{}.bar_half_length_kpc;  // maps alone
      return;
    }
    if (v.kind == ConfigValue::Kind::string) {
      c.bar_length_intrinsic = text_of(v).substr(prefix.size() + 1);  // after "intrinsic:"
      return;
    }
    c.tw.bar_half_length_kpc = number_of(v);
  };
  f.emit = [](const RunConfig& c) {
    if (c.bar_length_auto) return ConfigValue::make_string("auto");
    if (!c.bar_length_intrinsic.empty())
      return ConfigValue::make_string("intrinsic:" + c.bar_length_intrinsic);
    return ConfigValue::make_number(c.tw.bar_half_length_kpc);
  };
  return f;
}

// observation.instrument and observation.fov.* (docs/INSTRUMENTS.md): a
// preset sets ordinary keys (instrument_presets.hpp); the field is a mask.
void add_instrument_fields(SchemaBuilder& s, Stage proj, Stage ana) {
  {
    Field f = SchemaBuilder::base("observation.instrument", "string: a preset name or none", "",
                                  "instrument or survey preset of the paper's Tables 1-2 (docs/INSTRUMENTS.md); "
                                  "keys given in the config override it",
                                  proj);
    f.read = [](const YAML::Node& n, const std::string& w) {
      const std::string name = n.IsNull() ? std::string("none") : parse_string(n, w);
      if (name == "none" || name.empty()) return ConfigValue::make_string("none");
      if (!find_instrument_preset(name))
        throw ConfigError(w + " = " + name + ": expected none or a preset of docs/INSTRUMENTS.md (" +
                          std::to_string(instrument_presets().size()) + " presets)" +
                          did_you_mean(name, instrument_preset_names()));
      return ConfigValue::make_string(name);
    };
    f.set = [](RunConfig& c, const ConfigValue& v) {
      c.instrument.clear();
      if (text_of(v) == "none") return;
      const InstrumentPreset* p = find_instrument_preset(text_of(v));
      twcore::require(p != nullptr, "internal: no instrument preset " + text_of(v));
      c.instrument = text_of(v);
      apply_instrument_preset(c, *p);
    };
    f.emit = [](const RunConfig& c) {
      return ConfigValue::make_string(c.instrument.empty() ? "none" : c.instrument);
    };
    s.add(f);
  }
  const Choices<twcore::FovShape> shapes = table_choices<twcore::FovShape>();
  s.choice(
      "observation.fov.shape", [](auto& c) -> auto& { return c.fov.field.shape; }, shapes,
      "field-of-view mask centred on the galaxy; slits end at its edge; none = the whole grid", ana);
  s.number(
      "observation.fov.width_arcsec", [](auto& c) -> auto& { return c.fov.field.width_arcsec; }, non_negative,
      "arcsec", "circle: diameter; hexagon: vertex-to-vertex diameter; rectangle: side along angle_deg", ana);
  s.number(
      "observation.fov.height_arcsec", [](auto& c) -> auto& { return c.fov.field.height_arcsec; },
      non_negative, "arcsec", "rectangle: the other side", ana);
  s.number(
      "observation.fov.angle_deg", [](auto& c) -> auto& { return c.fov.field.angle_deg; },
      Bounds{-360.0, 360.0}, "deg", "counterclockwise from X_grid: a hexagon's vertex, a rectangle's width", ana);
  s.optional_number(
      "observation.fov.size_re", [](auto& c) -> auto& { return c.fov.size_re; }, positive, "Re",
      "scale the field so that its half-width (circle, hexagon: radius) is size_re Re (snapshot.re_kpc)", ana);
  s.number(
      "observation.fov.edge_tolerance", [](auto& c) -> auto& { return c.fov.edge_tolerance; },
      Bounds{0.0, 1.0, true, true}, "",
      "converged at the field's edge: Omega_p changes by less than this over the slits' outer quarter", ana);
}

std::vector<Field> build_schema() {
  SchemaBuilder s;
  const Stage src = Stage::source, view = Stage::view, proj = Stage::projection, psf = Stage::psf,
              ana = Stage::analysis, out = Stage::output;

  // snapshot:
  s.string(
      "snapshot.path", [](auto& c) -> auto& { return c.snapshot.path; },
      "snapshot file; empty or absent = the built-in galaxy of `model:`", src);
  s.choice(
      "snapshot.format", [](auto& c) -> auto& { return c.snapshot.read.format; }, format_choices,
      "file format; auto = from the file's contents", src);
  s.integer<int>(
      "snapshot.index", [](auto& c) -> auto& { return c.snapshot.read.index; }, Bounds{-1.0, 100000.0},
      "which snapshot of a file holding several (NEMO): 0 = the first, -1 = the last", src);
  s.string(
      "snapshot.param_file", [](auto& c) -> auto& { return c.snapshot.read.param_file; },
      "tipsy: the ChaNGa/Gasoline .param file with dKpcUnit and dMsolUnit; empty = <base>.param or the one "
      ".param file beside the snapshot",
      src);
  {
    Field f = SchemaBuilder::base(
        "snapshot.types", "list of integers in [0, 5]", "",
        "Gadget particle types to use; [] = those of 2 (disk), 3 (bulge), 4 (stars) in the file", src);
    f.is_sweep_sequence = list_sweep;
    f.read = [](const YAML::Node& n, const std::string& w) {
      YAML::Node list = n;
      if (!n.IsSequence()) {
        list = YAML::Node(YAML::NodeType::Sequence);
        list.push_back(n);
      }
      std::vector<ConfigValue> types;
      for (std::size_t k = 0; k < list.size(); ++k)
        types.push_back(ConfigValue::make_int(checked_integer(list[k], w, Bounds{0.0, 5.0})));
      return ConfigValue::make_list(types);
    };
    f.set = [](RunConfig& c, const ConfigValue& v) {
      std::vector<int> types;
      for (const auto& t : items_of(v))
        types.push_back(static_cast<int>(of_kind(t, ConfigValue::Kind::integer).integer));
      c.snapshot.read.types = types;
    };
    f.emit = [](const RunConfig& c) {
      std::vector<ConfigValue> v;
      for (const int t : c.snapshot.read.types) v.push_back(ConfigValue::make_int(t));
      return ConfigValue::make_list(v);
    };
    s.add(f);
  }
  s.optional_number(
      "snapshot.units.length_kpc", [](auto& c) -> auto& { return c.snapshot.read.units.length_kpc; },
      positive, "kpc", "one code length unit; null = from the file (Gadget: 1 kpc/h)", src);
  s.optional_number(
      "snapshot.units.velocity_kms", [](auto& c) -> auto& { return c.snapshot.read.units.velocity_kms; },
      positive, "km/s", "one code velocity unit; null = from the file (Gadget: 1 km/s)", src);
  s.optional_number(
      "snapshot.units.mass_msun", [](auto& c) -> auto& { return c.snapshot.read.units.mass_msun; },
      positive, "Msun", "one code mass unit; null = from the file (Gadget: 1e10 Msun/h)", src);
  s.boolean(
      "snapshot.units.divide_by_h", [](auto& c) -> auto& { return c.snapshot.read.divide_by_h; },
      "divide lengths and masses by the file's HubbleParam h", src);
  s.boolean(
      "snapshot.centre", [](auto& c) -> auto& { return c.snapshot.frame.recentre; },
      "re-centre on the particles, remove the systemic velocity, make the disk prograde", src);
  s.boolean(
      "snapshot.align_bar", [](auto& c) -> auto& { return c.snapshot.frame.align_bar; },
      "rotate the disk so that the bar lies along +x (without centre: about the file's origin)", src);
  {
    // One galaxy out of a box (docs/SNAPSHOTS.md, "Selecting a galaxy").
    Field f =
        SchemaBuilder::base("snapshot.centre_kpc", "list [x, y, z] of numbers, auto or null", "kpc",
                            "centre of the snapshot.aperture_kpc sphere; auto/null = the shrinking-sphere "
                            "centre of the particles read",
                            src);
    f.is_sweep_sequence = list_sweep;
    f.read = [](const YAML::Node& n, const std::string& w) {
      if (n.IsNull() || (n.IsScalar() && n.Scalar() == "auto")) return ConfigValue::make_null();
      if (!n.IsSequence() || n.size() != 3)
        throw ConfigError(w + ": expected auto or a list [x, y, z] of three numbers (kpc), got " +
                          describe(n));
      std::vector<ConfigValue> v;
      for (std::size_t k = 0; k < 3; ++k)
        v.push_back(ConfigValue::make_number(parse_number(n[k], w + "[" + std::to_string(k) + "]")));
      return ConfigValue::make_list(v);
    };
    f.set = [](RunConfig& c, const ConfigValue& v) {
      if (v.kind == ConfigValue::Kind::null) {
        c.snapshot.frame.select.centre_kpc.reset();
        return;
      }
      const auto& p = items_of(v);
      twcore::require(p.size() == 3, "internal: a centre of " + std::to_string(p.size()) + " items");
      c.snapshot.frame.select.centre_kpc = mock::Vec3{number_of(p[0]), number_of(p[1]), number_of(p[2])};
    };
    f.emit = [](const RunConfig& c) {
      const auto& ct = c.snapshot.frame.select.centre_kpc;
      if (!ct) return ConfigValue::make_null();
      return ConfigValue::make_list({ConfigValue::make_number(ct->x), ConfigValue::make_number(ct->y),
                                     ConfigValue::make_number(ct->z)});
    };
    s.add(f);
  }
  s.optional_number(
      "snapshot.aperture_kpc", [](auto& c) -> auto& { return c.snapshot.frame.select.aperture_kpc; },
      positive, "kpc",
      "keep the particles within this radius of snapshot.centre_kpc (periodic box unwrapped); null = all",
      src);
  add_intrinsic_fields(s, src);

  // model: (mock::GalaxyModelParams; member names are the keys)
  s.choice(
      "model.kind", [](auto& c) -> auto& { return c.model.kind; }, model_kind_choices,
      "kinematic (continuity-exact fields) or response (test-particle orbits in a rotating bar potential)",
      src);
  s.integer<long long>(
      "model.n_particles", [](auto& c) -> auto& { return c.model.n_particles; },
      mock::GalaxyModelParams::n_particles_bounds, "number of particles", src);
  s.integer<unsigned long long>(
      "model.seed", [](auto& c) -> auto& { return c.model.seed; }, Bounds{0.0, 9.0e18},
      "random seed of the realisation", src);
  s.number(
      "model.disk_mass_msun", [](auto& c) -> auto& { return c.model.disk_mass_msun; }, positive, "Msun",
      "disk mass", src);
  s.number(
      "model.scale_length_kpc", [](auto& c) -> auto& { return c.model.scale_length_kpc; }, positive, "kpc",
      "exponential scale length", src);
  s.number(
      "model.scale_height_kpc", [](auto& c) -> auto& { return c.model.scale_height_kpc; }, non_negative,
      "kpc", "sech^2 scale height z0; 0 = razor-thin", src);
  s.number(
      "model.r_max_kpc", [](auto& c) -> auto& { return c.model.r_max_kpc; }, positive, "kpc",
      "disk truncation radius", src);
  s.number(
      "model.bar_half_length_kpc", [](auto& c) -> auto& { return c.model.bar_half_length_kpc; }, positive,
      "kpc", "bar half-length", src);
  s.number(
      "model.bar_amplitude", [](auto& c) -> auto& { return c.model.bar_amplitude; },
      mock::GalaxyModelParams::bar_amplitude_bounds, "", "peak A(R) of Sigma0 (1 + A cos 2 theta)", src);
  s.number(
      "model.omega_bar_kms_kpc", [](auto& c) -> auto& { return c.model.omega_bar_kms_kpc; }, any, "km/s/kpc",
      "bar pattern speed Omega_b", src);
  s.number(
      "model.v_flat_kms", [](auto& c) -> auto& { return c.model.v_flat_kms; }, positive, "km/s",
      "flat rotation speed", src);
  s.number(
      "model.r_turn_kpc", [](auto& c) -> auto& { return c.model.r_turn_kpc; }, positive, "kpc",
      "turnover radius of the rotation curve", src);
  s.number(
      "model.dispersion_kms", [](auto& c) -> auto& { return c.model.dispersion_kms; }, non_negative, "km/s",
      "isotropic velocity dispersion", src);
  s.number(
      "model.bar_streaming", [](auto& c) -> auto& { return c.model.bar_streaming; }, any, "",
      "radial streaming eps along the bar; 0 = circular streamlines (docs/MODEL.md)", src);
  s.boolean(
      "model.spiral.enabled", [](auto& c) -> auto& { return c.model.spiral.enabled; },
      "add the spiral population", src);
  s.number(
      "model.spiral.omega_kms_kpc", [](auto& c) -> auto& { return c.model.spiral.omega_kms_kpc; }, any,
      "km/s/kpc", "spiral pattern speed", src);
  s.number(
      "model.spiral.mass_fraction", [](auto& c) -> auto& { return c.model.spiral.mass_fraction; },
      mock::SpiralParams::mass_fraction_bounds, "", "fraction of the disk mass in the spiral population",
      src);
  s.number(
      "model.spiral.amplitude", [](auto& c) -> auto& { return c.model.spiral.amplitude; },
      mock::SpiralParams::amplitude_bounds, "", "peak relative density contrast of the arms", src);
  s.number(
      "model.spiral.pitch_deg", [](auto& c) -> auto& { return c.model.spiral.pitch_deg; },
      mock::SpiralParams::pitch_deg_bounds, "deg", "pitch angle; > 0 trailing, < 0 leading", src);
  s.number(
      "model.spiral.r0_kpc", [](auto& c) -> auto& { return c.model.spiral.r0_kpc; }, positive, "kpc",
      "reference radius of the arm phase", src);
  s.number(
      "model.spiral.r_inner_kpc", [](auto& c) -> auto& { return c.model.spiral.r_inner_kpc; }, non_negative,
      "kpc", "inner radius of the arms", src);
  s.number(
      "model.spiral.r_outer_kpc", [](auto& c) -> auto& { return c.model.spiral.r_outer_kpc; }, positive,
      "kpc", "outer radius of the arms", src);
  s.number(
      "model.spiral.streaming", [](auto& c) -> auto& { return c.model.spiral.streaming; }, any, "",
      "radial streaming eps along the arms, as model.bar_streaming", src);
  s.number(
      "model.outer_m2.amplitude", [](auto& c) -> auto& { return c.model.outer_m2.amplitude; },
      mock::OuterM2Params::amplitude_bounds, "", "peak A(R) of a co-rotating m = 2 beyond the bar; 0 = off",
      src);
  s.number(
      "model.outer_m2.r_inner_kpc", [](auto& c) -> auto& { return c.model.outer_m2.r_inner_kpc; },
      non_negative, "kpc", "inner end of the outer m = 2", src);
  s.number(
      "model.outer_m2.r_outer_kpc", [](auto& c) -> auto& { return c.model.outer_m2.r_outer_kpc; }, positive,
      "kpc", "outer end of the outer m = 2", src);
  s.number(
      "model.response.bar_strength", [](auto& c) -> auto& { return c.model.response.bar_strength; },
      mock::ResponseParams::bar_strength_bounds, "",
      "bar potential amplitude A, in units of v_flat^2 (model.kind response)", src);
  s.number(
      "model.response.bar_radius_kpc", [](auto& c) -> auto& { return c.model.response.bar_radius_kpc; },
      positive, "kpc", "scale r_b of the bar potential (its m = 2 peaks at R = r_b)", src);
  s.number(
      "model.response.grow_gyr", [](auto& c) -> auto& { return c.model.response.grow_gyr; },
      mock::ResponseParams::time_gyr_bounds, "Gyr", "time over which the bar grows from zero", src);
  s.number(
      "model.response.settle_gyr", [](auto& c) -> auto& { return c.model.response.settle_gyr; },
      mock::ResponseParams::time_gyr_bounds, "Gyr", "integration in the steady bar after it has grown", src);
  s.integer<int>(
      "model.response.steps_per_orbit", [](auto& c) -> auto& { return c.model.response.steps_per_orbit; },
      mock::ResponseParams::steps_per_orbit_bounds, "leapfrog steps per circular period", src);

  // view:
  s.number(
      "view.phi_bar", [](auto& c) -> auto& { return c.view.phi_bar_deg; }, Bounds{-360.0, 360.0}, "deg",
      "bar angle in the disk plane from the major axis", view);
  s.number(
      "view.incl", [](auto& c) -> auto& { return c.view.incl_deg; }, Bounds{0.0, 180.0}, "deg",
      "inclination, 0 = face-on; > 90 = seen from below (paper Sect. 4.5.1 uses 15-165)", view);
  s.number(
      "view.pa_disk", [](auto& c) -> auto& { return c.view.pa_disk_deg; }, Bounds{-360.0, 360.0}, "deg",
      "disk position angle from Y_grid; 90 = major axis on X_grid", view);
  s.number(
      "view.dpa", [](auto& c) -> auto& { return c.view.dpa_deg; }, Bounds{-90.0, 90.0}, "deg",
      "true PA minus assumed PA", view);

  // observation: (mock::ObservationOptions)
  s.number(
      "observation.distance_mpc", [](auto& c) -> auto& { return c.observation.distance_mpc; }, positive,
      "Mpc", "distance", proj);
  s.number(
      "observation.fov_kpc", [](auto& c) -> auto& { return c.observation.fov_kpc; }, positive, "kpc",
      "side of the square field of view", proj);
  s.number(
      "observation.fine_pixel_pc", [](auto& c) -> auto& { return c.observation.fine_pixel_pc; }, positive,
      "pc", "fine pixel (approximate: the spaxel divided by an integer)", proj);
  s.number(
      "observation.spaxel_arcsec", [](auto& c) -> auto& { return c.observation.spaxel_arcsec; }, positive,
      "arcsec", "spaxel side", proj);
  s.choice(
      "observation.deposit", [](auto& c) -> auto& { return c.observation.deposit; }, deposit_choices,
      "mass assignment onto the fine grid", proj);
  s.choice(
      "observation.psf.type", [](auto& c) -> auto& { return c.observation.psf.type; }, psf_choices,
      "PSF shape", psf);
  s.number(
      "observation.psf.fwhm_arcsec", [](auto& c) -> auto& { return c.observation.psf.fwhm_arcsec; },
      mock::PsfOptions::fwhm_arcsec_bounds, "arcsec", "seeing FWHM; 0 = no convolution", psf);
  s.number(
      "observation.psf.beta", [](auto& c) -> auto& { return c.observation.psf.beta; },
      mock::PsfOptions::beta_bounds, "", "Moffat index", psf);
  s.boolean(
      "observation.noise.enabled", [](auto& c) -> auto& { return c.observation.noise.enabled; },
      "add sky and photon noise", ana);
  s.integer<unsigned long long>(
      "observation.noise.seed", [](auto& c) -> auto& { return c.observation.noise.seed; },
      Bounds{0.0, 9.0e18}, "base seed; each task's seed is a hash of it and the task's map-making parameters",
      ana);
  s.number(
      "observation.noise.mass_to_light", [](auto& c) -> auto& { return c.observation.noise.mass_to_light; },
      positive, "Msun/Lsun", "r-band mass-to-light ratio", ana);
  s.number(
      "observation.noise.sky_mag_arcsec2",
      [](auto& c) -> auto& { return c.observation.noise.sky_mag_arcsec2; }, any, "mag/arcsec^2",
      "sky surface brightness", ana);
  s.number(
      "observation.noise.zero_point_mag", [](auto& c) -> auto& { return c.observation.noise.zero_point_mag; },
      any, "mag", "magnitude giving 1 count/s", ana);
  s.number(
      "observation.noise.exposure_s", [](auto& c) -> auto& { return c.observation.noise.exposure_s; },
      positive, "s", "exposure time", ana);
  s.number(
      "observation.noise.gain_e_per_adu", [](auto& c) -> auto& { return c.observation.noise.gain_e_per_adu; },
      positive, "e-/ADU", "detector gain", ana);
  s.number(
      "observation.noise.velocity_noise_kms",
      [](auto& c) -> auto& { return c.observation.noise.velocity_noise_kms; }, non_negative, "km/s",
      "Gaussian noise added to V per spaxel", ana);
  s.boolean(
      "observation.recast", [](auto& c) -> auto& { return c.observation.recast; },
      "recast the grid so the major axis lies on X_grid (paper 4.4)", ana);
  add_instrument_fields(s, proj, ana);
  s.number(
      "observation.binning.target_sn", [](auto& c) -> auto& { return c.observation.binning.target_sn; },
      non_negative, "", "Voronoi target S/N; 0 = no binning", ana);
  s.boolean(
      "observation.binning.weighted", [](auto& c) -> auto& { return c.observation.binning.weighted; },
      "weighted Voronoi tessellation (Diehl & Statler 2006)", ana);
  s.boolean(
      "observation.binning.sn_from_noise_map",
      [](auto& c) -> auto& { return c.observation.binning.sn_from_noise_map; },
      "S/N from FLUX_ERR instead of Poisson counts", ana);
  s.choice(
      "observation.binning.average", [](auto& c) -> auto& { return c.observation.binning.average; },
      bin_average_choices, "what a bin averages: flux and velocity, only the flux, or only the velocity",
      ana);
  s.choice(
      "observation.binning.counts", [](auto& c) -> auto& { return c.observation.binning.counts; },
      poisson_counts_choices, "Poisson counts of the S/N: electrons, or ADU (the paper's bin-count scale)",
      ana);
  s.boolean(
      "observation.cube.enabled", [](auto& c) -> auto& { return c.observation.cube.enabled; },
      "build a LOSVD cube", proj);
  s.number(
      "observation.cube.channel_kms", [](auto& c) -> auto& { return c.observation.cube.channel_kms; },
      positive, "km/s", "velocity channel width", proj);
  s.number(
      "observation.cube.v_max_kms", [](auto& c) -> auto& { return c.observation.cube.v_max_kms; }, positive,
      "km/s", "channels cover [-v_max, v_max]", proj);
  s.choice(
      "observation.output_layout", [](auto& c) -> auto& { return c.output.layout; }, write_layout_choices,
      "layout of maps/*.fits: twmock's own, a MaNGA DAP MAPS file or nGIST's _table.fits + _KIN_maps.fits "
      "(docs/OUTPUTS.md, \"Maps in survey layouts\"; the survey layouts need output.ra_deg, output.dec_deg and "
      "noise with observation.noise.velocity_noise_kms > 0)",
      out);  // an output key: it changes no number

  // tw: (twcore::TwOptions)
  {
    Field f = SchemaBuilder::base("tw.methods", "list of " + choice_list(method_choices), "",
                                  "TW variants measured on every mock (one results row each)", ana);
    f.is_sweep_sequence = list_sweep;
    f.read = [](const YAML::Node& n, const std::string& w) {
      YAML::Node list = n;
      if (n.IsScalar()) {
        list = YAML::Node(YAML::NodeType::Sequence);
        list.push_back(n);
      }
      if (!list.IsSequence() || list.size() == 0)
        throw ConfigError(w + ": expected a non-empty list of " + choice_list(method_choices) + ", got " +
                          describe(n));
      std::vector<twcore::TwMethod> methods;
      std::vector<ConfigValue> names;
      for (std::size_t k = 0; k < list.size(); ++k) {
        const auto m = parse_choice(list[k], w + "[" + std::to_string(k) + "]", method_choices);
        if (std::find(methods.begin(), methods.end(), m) != methods.end())
          throw ConfigError(w + ": method '" + list[k].Scalar() + "' listed twice");
        methods.push_back(m);
        names.push_back(ConfigValue::make_string(choice_name(m, method_choices)));
      }
      return ConfigValue::make_list(names);
    };
    f.set = [](RunConfig& c, const ConfigValue& v) {
      std::vector<twcore::TwMethod> methods;
      for (const auto& m : items_of(v)) methods.push_back(choice_value(text_of(m), method_choices));
      c.tw.methods = methods;
    };
    f.emit = [](const RunConfig& c) {
      std::vector<ConfigValue> v;
      for (const auto m : c.tw.methods) v.push_back(ConfigValue::make_string(choice_name(m, method_choices)));
      return ConfigValue::make_list(v);
    };
    s.add(f);
  }
  s.number(
      "tw.slit_width_arcsec", [](auto& c) -> auto& { return c.tw.slit_width_arcsec; }, positive, "arcsec",
      "pseudo-slit width", ana);
  s.number(
      "tw.half_length_kpc", [](auto& c) -> auto& { return c.tw.half_length_kpc; }, positive, "kpc",
      "slit half-length (integration limit)", ana);
  {
    Field f = SchemaBuilder::base("tw.slits", "inner | all | list of offsets (arcsec)", "arcsec",
                                  "which slits: those crossing the bar, all, or explicit offsets", ana);
    // [0.4, 1.2] is one list of offsets; [inner, all] or [[0.4], [1.2]] is a sweep.
    f.is_sweep_sequence = [](const YAML::Node& n) {
      if (!n.IsSequence()) return false;
      for (const auto& e : n) {
        double d = 0.0;
        if (!e.IsScalar() || !YAML::convert<double>::decode(e, d)) return true;
      }
      return false;
    };
    // By name: inner or all (a list is given as its offsets).
    static constexpr twcore::SlitSelection by_name[] = {twcore::SlitSelection::inner,
                                                        twcore::SlitSelection::all};
    static const Choices<twcore::SlitSelection> named = table_choices<twcore::SlitSelection>(by_name);
    f.read = [](const YAML::Node& n, const std::string& w) {
      if (!n.IsSequence()) return ConfigValue::make_string(choice_name(parse_choice(n, w, named), named));
      if (n.size() == 0) throw ConfigError(w + ": expected inner, all or a non-empty list of offsets");
      std::vector<ConfigValue> offsets;
      for (std::size_t k = 0; k < n.size(); ++k)
        offsets.push_back(ConfigValue::make_number(
            checked_number(n[k], w + "[" + std::to_string(k) + "]", twcore::TwOptions::slit_offset_bounds)));
      return ConfigValue::make_list(offsets);
    };
    f.set = [](RunConfig& c, const ConfigValue& v) {
      c.tw.slit_offsets_arcsec.clear();
      if (v.kind == ConfigValue::Kind::string) {
        c.tw.slits = choice_value(text_of(v), named);
        return;
      }
      c.tw.slits = twcore::SlitSelection::list;
      for (const auto& o : items_of(v)) c.tw.slit_offsets_arcsec.push_back(number_of(o));
    };
    f.emit = [](const RunConfig& c) {
      if (c.tw.slits == twcore::SlitSelection::list) {
        std::vector<ConfigValue> v;
        for (const double o : c.tw.slit_offsets_arcsec) v.push_back(ConfigValue::make_number(o));
        return ConfigValue::make_list(v);
      }
      return ConfigValue::make_string(twcore::to_string(c.tw.slits));
    };
    s.add(f);
  }
  s.integer<int>(
      "tw.n_slit_pairs", [](auto& c) -> auto& { return c.tw.n_slit_pairs; },
      twcore::TwOptions::n_slit_pairs_bounds, "slit pairs; 0 = as many as fit in the field of view", ana);
  s.add(bar_length_field(ana));
  {
    Field f = SchemaBuilder::base("tw.bar_ellipticity", "number in [0, 1], auto or intrinsic", "",
                                  "1 - b/a of the bar for the inner-slit extent; 1 = a thin bar; intrinsic = "
                                  "the isophotes' first ellipticity maximum (docs/INTRINSIC.md); auto = that "
                                  "of a snapshot where it is found, else the paper's epsilon 0.47 (Sect. 4.2)",
                                  ana);
    f.range_sweep = true;
    f.read = [](const YAML::Node& n, const std::string& w) {
      if (is_auto(n)) return ConfigValue::make_string("auto");
      return is_intrinsic(n)
                 ? ConfigValue::make_string("intrinsic")
                 : ConfigValue::make_number(checked_number(n, w, twcore::TwOptions::bar_ellipticity_bounds));
    };
    f.set = [](RunConfig& c, const ConfigValue& v) {
      const bool text = v.kind == ConfigValue::Kind::string;
      c.bar_ellipticity_auto = text && text_of(v) == "auto";
      c.bar_ellipticity_intrinsic = text && !c.bar_ellipticity_auto;
      c.tw.bar_ellipticity = text ? twcore::TwOptions{}.bar_ellipticity : number_of(v);
    };
    f.emit = [](const RunConfig& c) {
      if (c.bar_ellipticity_auto) return ConfigValue::make_string("auto");
      return c.bar_ellipticity_intrinsic ? ConfigValue::make_string("intrinsic")
                                         : ConfigValue::make_number(c.tw.bar_ellipticity);
    };
    s.add(f);
  }
  s.choice(
      "tw.footprint", [](auto& c) -> auto& { return c.tw.footprint; }, footprint_choices,
      "slit footprint on the spaxel grid (paper 4.4)", ana);
  // tw.twr: the radial TW (twcore::RadialTwOptions, docs/TW_METHOD.md "Radial TW").
  {
    Field f = SchemaBuilder::base(
        "tw.twr.bins_kpc", "list of numbers (bin edges, strictly increasing, >= 0)", "kpc",
        "radial TW bin edges in the disk plane; [] = tw.twr.n_bins equal bins out to "
        "the slits' half-length",
        ana);
    f.is_sweep_sequence = list_sweep;
    f.read = [](const YAML::Node& n, const std::string& w) {
      if (!n.IsSequence())
        throw ConfigError(w + ": expected a list of bin edges in kpc (or []), got " + describe(n));
      std::vector<ConfigValue> edges;
      double last = 0.0;
      for (std::size_t k = 0; k < n.size(); ++k) {
        const std::string wk = w + "[" + std::to_string(k) + "]";
        const double e = checked_number(n[k], wk, twcore::RadialTwOptions::bin_edge_bounds);
        if (k > 0 && !(e > last))
          throw ConfigError(wk + " = " + config_text(e) + ": edges must be strictly increasing (after " +
                            config_text(last) + ")");
        last = e;
        edges.push_back(ConfigValue::make_number(e));
      }
      if (edges.size() == 1)
        throw ConfigError(w + ": one edge is no bin: give at least two edges, or [] for tw.twr.n_bins bins");
      return ConfigValue::make_list(edges);
    };
    f.set = [](RunConfig& c, const ConfigValue& v) {
      c.tw.twr.bins_kpc.clear();
      for (const auto& e : items_of(v)) c.tw.twr.bins_kpc.push_back(number_of(e));
    };
    f.emit = [](const RunConfig& c) {
      std::vector<ConfigValue> v;
      for (const double e : c.tw.twr.bins_kpc) v.push_back(ConfigValue::make_number(e));
      return ConfigValue::make_list(v);
    };
    s.add(f);
  }
  s.integer<int>(
      "tw.twr.n_bins", [](auto& c) -> auto& { return c.tw.twr.n_bins; },
      twcore::RadialTwOptions::n_bins_bounds,
      "radial TW: equal bins out to the slits' half-length when tw.twr.bins_kpc is []", ana);
  s.choice(
      "tw.twr.regularisation", [](auto& c) -> auto& { return c.tw.twr.regularisation; }, radial_reg_choices,
      "radial TW penalty: none, tikhonov (toward 0), constant / linear / quadratic (smoothness)", ana);
  s.optional_number(
      "tw.twr.lambda", [](auto& c) -> auto& { return c.tw.twr.lambda; },
      twcore::RadialTwOptions::lambda_bounds, "",
      "radial TW regularisation strength; null = generalised cross-validation", ana);
  s.number(
      "tw.twr.min_resolution", [](auto& c) -> auto& { return c.tw.twr.min_resolution; },
      twcore::RadialTwOptions::min_resolution_bounds, "",
      "radial TW: a bin whose resolution (share set by the data) is below this is regularisation-dominated",
      ana);
  s.choice(
      "tw.xc_vsys.mode", [](auto& c) -> auto& { return c.tw.xc_vsys.mode; }, xc_vsys_choices,
      "Xc from the light and Vsys by least squares (light), the paper's box fit (paper_box), or fixed", ana);
  s.add(range_pair(
      "tw.xc_vsys.xc_range_pc",
      [](RunConfig& c) {
        return PairRef{c.tw.xc_vsys.xc_min_pc, c.tw.xc_vsys.xc_max_pc};
      },
      "pc", "paper_box: search range of Xc; light: plausible range (outside: flagged)"));
  s.number(
      "tw.xc_vsys.xc_pc", [](auto& c) -> auto& { return c.tw.xc_vsys.xc_pc; }, any, "pc",
      "Xc when mode is fixed", ana);
  s.number(
      "tw.xc_vsys.vsys_kms", [](auto& c) -> auto& { return c.tw.xc_vsys.vsys_kms; }, any, "km/s",
      "Vsys when mode is fixed", ana);
  s.add(range_pair(
      "tw.xc_vsys.vsys_range_kms",
      [](RunConfig& c) {
        return PairRef{c.tw.xc_vsys.vsys_min_kms, c.tw.xc_vsys.vsys_max_kms};
      },
      "km/s", "paper_box: search range of Vsys; light: plausible range (outside: flagged)"));
  s.number(
      "tw.convergence.tolerance", [](auto& c) -> auto& { return c.tw.convergence.tolerance; },
      twcore::ConvergenceOptions::tolerance_bounds, "", "relative band about the value at the longest slit",
      ana);
  s.integer<int>(
      "tw.convergence.n_lengths", [](auto& c) -> auto& { return c.tw.convergence.n_lengths; },
      twcore::ConvergenceOptions::n_lengths_bounds, "half-lengths sampled for the convergence profile", ana);
  s.choice(
      "tw.uncertainty.omega_err", [](auto& c) -> auto& { return c.tw.uncertainty.omega_err; }, error_choices,
      "which estimate becomes omega_err (auto: the default per input type, docs/TW_METHOD.md)", ana);
  s.integer<int>(
      "tw.uncertainty.min_pairs", [](auto& c) -> auto& { return c.tw.uncertainty.min_pairs; },
      twcore::UncertaintyOptions::min_pairs_bounds, "fewer independent opposite slit pairs: flagged", ana);
  s.number(
      "tw.uncertainty.flag_tolerance", [](auto& c) -> auto& { return c.tw.uncertainty.flag_tolerance; },
      twcore::UncertaintyOptions::flag_tolerance_bounds, "",
      "a measured systematic shift of Omega_p (profile drift, thin-disk check) beyond this fraction flags the "
      "row; a smaller one widens omega_err and is a note",
      ana);
  s.integer<int>(
      "tw.uncertainty.particle_groups", [](auto& c) -> auto& { return c.tw.uncertainty.particle_groups; },
      twcore::UncertaintyOptions::particle_groups_bounds,
      "particle jackknife groups re-observed per task; 0 = off", ana);
  s.choice(
      "tw.uncertainty.resampling", [](auto& c) -> auto& { return c.tw.uncertainty.resampling; },
      resampling_choices,
      "particle jackknife replicas: linear (their slit sums, nonlinear steps held, map noise to first order) "
      "or reobserve (each replica re-observed and re-measured, map noise by draws)",
      ana);
  s.integer<int>(
      "tw.uncertainty.n_particle_bootstrap",
      [](auto& c) -> auto& { return c.tw.uncertainty.n_particle_bootstrap; },
      twcore::UncertaintyOptions::n_particle_bootstrap_bounds,
      "particle re-draws (with replacement) re-observed per task; 0 = off", ana);
  s.boolean(
      "tw.uncertainty.thin_disk_check", [](auto& c) -> auto& { return c.tw.uncertainty.thin_disk_check; },
      "also observe each view of a razor-thin copy of the particles (z = v_z = 0) and flag rows whose "
      "Omega_p it moves beyond omega_err (simulations; docs/TW_METHOD.md, Thin-disk check)",
      ana);
  s.integer<int>(
      "tw.uncertainty.n_bootstrap", [](auto& c) -> auto& { return c.tw.uncertainty.n_bootstrap; },
      twcore::UncertaintyOptions::n_bootstrap_bounds, "bootstrap resamples of the slits; 0 = off", ana);
  s.integer<int>(
      "tw.uncertainty.n_monte_carlo", [](auto& c) -> auto& { return c.tw.uncertainty.n_monte_carlo; },
      twcore::UncertaintyOptions::n_monte_carlo_bounds,
      "map-noise / geometry realisations (with error maps or sigma_*); 0 = off", ana);
  s.number(
      "tw.uncertainty.sigma_pa_deg", [](auto& c) -> auto& { return c.tw.uncertainty.sigma_pa_deg; },
      non_negative, "deg", "PA uncertainty", ana);
  s.number(
      "tw.uncertainty.sigma_centre_arcsec",
      [](auto& c) -> auto& { return c.tw.uncertainty.sigma_centre_arcsec; }, non_negative, "arcsec",
      "centre uncertainty", ana);
  s.number(
      "tw.uncertainty.sigma_incl_deg", [](auto& c) -> auto& { return c.tw.uncertainty.sigma_incl_deg; },
      non_negative, "deg", "inclination uncertainty", ana);
  s.integer<unsigned long long>(
      "tw.uncertainty.seed", [](auto& c) -> auto& { return c.tw.uncertainty.seed; }, Bounds{0.0, 9.0e18},
      "base seed of the resamples", ana);

  s.boolean(
      "tw.pa_scan.enabled", [](auto& c) -> auto& { return c.pa_scan.enabled; },
      "also run the disk-PA diagnostic (paper Sect. 4.5.2) on every task: pa_scan.csv", ana);
  s.number(
      "tw.pa_scan.dpa_min_deg", [](auto& c) -> auto& { return c.pa_scan.range.dpa_min_deg; }, any, "deg",
      "first trial dPA of the PA diagnostic", ana);
  s.number(
      "tw.pa_scan.dpa_max_deg", [](auto& c) -> auto& { return c.pa_scan.range.dpa_max_deg; }, any, "deg",
      "last trial dPA of the PA diagnostic", ana);
  s.number(
      "tw.pa_scan.step_deg", [](auto& c) -> auto& { return c.pa_scan.range.step_deg; }, positive, "deg",
      "trial dPA step of the PA diagnostic", ana);

  // output:
  s.string(
      "output.dir", [](auto& c) -> auto& { return c.output.dir; }, "output directory (--out overrides)", out);
  s.boolean(
      "output.maps", [](auto& c) -> auto& { return c.output.maps; }, "write maps/<task>.fits", out);
  s.boolean(
      "output.profiles", [](auto& c) -> auto& { return c.output.profiles; },
      "write profiles.csv (convergence profiles)", out);
  s.choice(
      "output.table_format", [](auto& c) -> auto& { return c.output.table_format; }, table_format_choices,
      "the tables (results, slits, profiles, pa_scan, radial_tw) as CSV (results.csv, ...) or as ECSV 1.0 "
      "(results.ecsv, ...: the same rows under a header giving each column's datatype, unit and description, "
      "which astropy.table.Table.read reads; docs/OUTPUTS.md)",
      out);
  s.optional_number(
      "output.ra_deg", [](auto& c) -> auto& { return c.output.ra_deg; }, Bounds{0.0, 360.0}, "deg",
      "RA of the galaxy centre: maps/*.fits get a celestial WCS (with output.dec_deg); null = none", out);
  s.optional_number(
      "output.dec_deg", [](auto& c) -> auto& { return c.output.dec_deg; }, Bounds{-90.0, 90.0}, "deg",
      "Dec of the galaxy centre (with output.ra_deg); null = none", out);

  // run:
  {
    Field f = SchemaBuilder::base("run.max_memory", "size (16G, 512MiB, 2.5GB, bytes) or null", "",
                                  "twmock run refuses, before any work, a campaign whose estimated peak memory per "
                                  "rank (twmock plan) exceeds it; --max-memory overrides; null = no limit",
                                  out);
    f.is_sweep_sequence = [](const YAML::Node&) { return false; };  // one limit per run, never swept
    f.read = [](const YAML::Node& n, const std::string& w) {
      if (n.IsNull()) return ConfigValue::make_null();
      if (!n.IsScalar()) throw ConfigError(w + ": expected a size such as 16G, got " + describe(n));
      return ConfigValue::make_number(parse_size(n.Scalar(), w));
    };
    f.set = [](RunConfig& c, const ConfigValue& v) {
      if (v.kind == ConfigValue::Kind::null) {
        c.run.max_memory_bytes.reset();
      } else {
        c.run.max_memory_bytes = number_of(v);
      }
    };
    f.emit = [](const RunConfig& c) {
      return c.run.max_memory_bytes ? ConfigValue::make_number(*c.run.max_memory_bytes) : ConfigValue::make_null();
    };
    s.add(std::move(f));
  }
  return s.fields;
}

}  // namespace

const std::vector<Field>& config_schema() {
  static const std::vector<Field> schema = build_schema();
  return schema;
}

const Field* find_field(const std::string& path) {
  for (const auto& f : config_schema())
    if (f.path == path) return &f;
  return nullptr;
}

bool is_section(const std::string& path) {
  if (path.empty()) return true;
  const std::string prefix = path + ".";
  for (const auto& f : config_schema())
    if (f.path.compare(0, prefix.size(), prefix) == 0) return true;
  return false;
}

std::vector<std::string> section_children(const std::string& path) {
  const std::string prefix = path.empty() ? "" : path + ".";
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (const auto& f : config_schema()) {
    if (f.path.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = f.path.substr(prefix.size());
    const std::string child = rest.substr(0, rest.find('.'));
    if (seen.insert(child).second) out.push_back(child);
  }
  return out;
}

int edit_distance(const std::string& a, const std::string& b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = static_cast<int>(i);
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const int sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string did_you_mean(const std::string& key, const std::vector<std::string>& candidates) {
  int best = 1 << 30;
  std::string best_name;
  for (const auto& c : candidates) {
    const int d = edit_distance(key, c);
    if (d < best) {
      best = d;
      best_name = c;
    }
  }
  // A truncated or extended name ("inclination" for "incl").
  for (const auto& c : candidates)
    if (std::min(c.size(), key.size()) >= 3 && (c.rfind(key, 0) == 0 || key.rfind(c, 0) == 0))
      return " (did you mean '" + c + "'?)";
  // Close enough to be a typo: at most a third of the longer name.
  const int limit = std::max<int>(2, static_cast<int>(std::max(key.size(), best_name.size()) / 3));
  if (best_name.empty() || best > limit) return "";
  return " (did you mean '" + best_name + "'?)";
}

}  // namespace pipelines
