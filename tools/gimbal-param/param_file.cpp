#include "param_file.hpp"

#include <cmath>
#include <cstdio>
#include <fmt/format.h>

#include "gimbal/config/toml_reader.hpp"

namespace gimbal::tools::param {

std::string format_value(std::uint8_t type, double value) {
  if (type == 1) {
    return value != 0.0 ? "true" : "false";
  }
  if (type == 2 && std::abs(value) < 9.0e18) {  // a long long holds it (else as a real)
    return fmt::format("{}", static_cast<long long>(value));
  }
  if (std::isnan(value)) {
    return "nan";
  }
  if (std::isinf(value)) {
    return value > 0 ? "inf" : "-inf";
  }
  std::string s = fmt::format("{}", value);  // the shortest text that reads back the same
  if (s.find_first_of(".e") == std::string::npos) {
    s += ".0";  // a TOML float, not an integer
  }
  return s;
}

std::string dump_params(std::uint32_t schema_hash, const std::vector<ParamValue>& values) {
  std::string out = fmt::format("# gimbal-param dump: {} parameters, schema {:08x}\n",
                                values.size(), schema_hash);
  out += fmt::format("schema = \"{:08x}\"\n\n[params]\n", schema_hash);
  for (const ParamValue& v : values) {
    out += fmt::format("\"{}\" = {}\n", v.name, format_value(v.type, v.value));
  }
  return out;
}

std::expected<ParamFile, std::string> parse_params(std::string_view text, std::string_view source) {
  auto parsed = config::parse_document(text, source);  // size limit and syntax errors
  if (!parsed) {
    return std::unexpected(parsed.error());
  }
  const toml::table& root = *parsed;
  ParamFile f;
  for (const auto& [key, node] : root) {
    if (key.str() == "params") {
      continue;
    }
    if (key.str() != "schema") {
      return std::unexpected(
          fmt::format("{}:{}: unknown key \"{}\" (a dump has schema and "
                      "[params])",
                      source, node.source().begin.line, key.str()));
    }
    const auto* s = node.as_string();
    unsigned hash = 0;
    if (s == nullptr || s->get().size() != 8 || std::sscanf(s->get().c_str(), "%8x", &hash) != 1) {
      return std::unexpected(
          fmt::format("{}:{}: schema must be 8 hex digits", source, node.source().begin.line));
    }
    f.schema_hash = hash;
    f.has_schema = true;
  }
  const toml::table* params = root["params"].as_table();
  if (params == nullptr) {
    return std::unexpected(fmt::format("{}: no [params] table", source));
  }
  for (const auto& [key, node] : *params) {
    const auto line = node.source().begin.line;
    ParamValue v;
    v.name = std::string(key.str());
    if (const auto* b = node.as_boolean()) {
      v.value = b->get() ? 1.0 : 0.0;
    } else if (const auto* i = node.as_integer()) {
      v.value = static_cast<double>(i->get());
    } else if (const auto* d = node.as_floating_point()) {
      v.value = d->get();
    } else {
      return std::unexpected(
          fmt::format("{}:{}: \"{}\" must be a number or a bool", source, line, v.name));
    }
    if (std::isnan(v.value)) {
      return std::unexpected(fmt::format("{}:{}: \"{}\" is nan", source, line, v.name));
    }
    f.values.push_back(std::move(v));
  }
  return f;
}

}  // namespace gimbal::tools::param
