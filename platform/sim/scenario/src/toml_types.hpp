// TOML values as the config loaders read them (internal; toml++): a number, a type's name in
// the error messages.
#pragma once

#include <optional>
#include <string_view>

#include <toml++/toml.h>

namespace gimbal::sim::detail {

[[nodiscard]] inline std::string_view toml_type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

/// A float, or an integer taken as a float (a float key accepts both).
[[nodiscard]] inline std::optional<double> toml_number(const toml::node& n) {
  if (const auto* f = n.as_floating_point()) {
    return f->get();
  }
  if (const auto* i = n.as_integer()) {
    return static_cast<double>(i->get());
  }
  return std::nullopt;
}

}  // namespace gimbal::sim::detail
