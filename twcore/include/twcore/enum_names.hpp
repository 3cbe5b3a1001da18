#pragma once
// The spelling of an enum in configs, flags and tables: one {name, value}
// table next to each enum, read by to_string, parse_enum and the config
// schema alike, so that a name is written once. A table lists every value;
// its first entry for a value is the canonical name (the one written out),
// later entries are aliases that parsing also accepts ("automatic" for
// "auto"). An enum opts in with a function found by argument-dependent
// lookup, declared in the enum's namespace:
//   inline constexpr twcore::EnumName<Shape> shape_names[] = {{"circle", Shape::circle}, ...};
//   constexpr std::span<const twcore::EnumName<Shape>> enum_names(Shape) { return shape_names; }
#include <concepts>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "twcore/error.hpp"

namespace twcore {

template <class E>
struct EnumName {
  const char* name;
  E value;
};

template <class E>
concept NamedEnum = std::is_enum_v<E> && requires(E e) {
  { enum_names(e) } -> std::convertible_to<std::span<const EnumName<E>>>;
};

template <NamedEnum E>
constexpr std::span<const EnumName<E>> names_of() {
  return enum_names(E{});
}

// The canonical name of `value` ("?" for a value outside the table).
template <NamedEnum E>
constexpr const char* to_string(E value) {
  for (const auto& n : names_of<E>())
    if (n.value == value) return n.name;
  return "?";
}

// Whether `value` is one of the table's (a cast from an integer may not be).
template <NamedEnum E>
constexpr bool in_table(E value) {
  for (const auto& n : names_of<E>())
    if (n.value == value) return true;
  return false;
}

// The canonical names, in table order, without the aliases; `only` keeps
// those values alone (a key that accepts a subset), in table order.
template <NamedEnum E>
std::vector<std::string> canonical_names(std::span<const E> only = {}) {
  std::vector<std::string> out;
  for (const auto& n : names_of<E>()) {
    if (to_string(n.value) != std::string_view(n.name)) continue;  // an alias
    bool kept = only.empty();
    for (const E v : only) kept = kept || v == n.value;
    if (kept) out.emplace_back(n.name);
  }
  return out;
}

// "a, b or c" (sep ", ", last " or ") or "a | b | c" (sep and last " | ").
inline std::string join_names(const std::vector<std::string>& names, std::string_view sep = ", ",
                              std::string_view last = " or ") {
  std::string s;
  for (std::size_t k = 0; k < names.size(); ++k)
    s += (k == 0 ? "" : std::string(k + 1 == names.size() ? last : sep)) + names[k];
  return s;
}

// The value named `name` (a canonical name or an alias), if any.
template <NamedEnum E>
constexpr bool lookup_enum(std::string_view name, E& out) {
  for (const auto& n : names_of<E>())
    if (name == n.name) {
      out = n.value;
      return true;
    }
  return false;
}

// The value named `name`; otherwise a ConfigError "<what> <name>: expected
// a, b or c" naming the flag or key in `what`.
template <NamedEnum E>
E parse_enum(std::string_view name, const std::string& what) {
  E value{};
  if (!lookup_enum(name, value))
    throw ConfigError(what + " " + std::string(name) + ": expected " + join_names(canonical_names<E>()));
  return value;
}

}  // namespace twcore
