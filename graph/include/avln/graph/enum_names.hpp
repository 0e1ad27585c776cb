// One convention for enum <-> string across avln: each enum that is read from or written to text
// specialises EnumNames with its table of (value, name) pairs; enum_name, parse_enum and
// enum_choices then work for it, and CLI options list the same names.
// Usage: template <> struct avln::EnumNames<Color> {
//          static constexpr std::array<std::pair<Color, std::string_view>, 2> table{
//              {{Color::red, "red"}, {Color::blue, "blue"}}};
//        };
//        avln::enum_name(Color::red);          // "red"
//        avln::parse_enum<Color>("blue");      // std::optional<Color>{Color::blue}
//        avln::enum_choices<Color>();          // "red, blue"
#pragma once

#include <array>  // for the specialisations' tables
#include <optional>
#include <string>
#include <string_view>
#include <utility>  // std::pair, for the tables

namespace avln {

// Specialise for each enum: `static constexpr std::array<std::pair<E, std::string_view>, N> table`.
template <class E>
struct EnumNames;

// The name of `value`; an empty view for a value missing from the table.
template <class E>
constexpr std::string_view enum_name(E value) {
  for (const auto& [v, name] : EnumNames<E>::table) {
    if (v == value) return name;
  }
  return {};
}

// The value named `name`, or nothing for an unknown name (the caller raises its own error).
template <class E>
constexpr std::optional<E> parse_enum(std::string_view name) {
  for (const auto& [v, n] : EnumNames<E>::table) {
    if (n == name) return v;
  }
  return std::nullopt;
}

// Every name in table order, comma-separated, for error messages and --help ("mp, envdrop").
template <class E>
std::string enum_choices() {
  std::string out;
  for (const auto& [v, name] : EnumNames<E>::table) {
    if (!out.empty()) out += ", ";
    out += name;
  }
  return out;
}

}  // namespace avln
