#include "gimbal/config/toml_reader.hpp"

#include <fstream>
#include <ios>

namespace gimbal::config {

std::expected<toml::table, std::string> parse_document(std::string_view toml_text,
                                                       std::string_view source_name) {
  if (toml_text.size() > kMaxConfigBytes) {
    return std::unexpected(std::string(source_name) + ": larger than " +
                           std::to_string(kMaxConfigBytes) + " bytes, more than any config");
  }
  try {
    return toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    return std::unexpected(std::string(source_name) + ": TOML syntax error at line " +
                           std::to_string(where.line) + ", column " + std::to_string(where.column) +
                           ": " + std::string(e.description()));
  }
}

std::expected<std::string, std::string> read_config_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return std::unexpected(path.string() + ": cannot open the file");
  }
  // At most one byte more than a config may hold, whatever the file is (a device, a pipe).
  std::string text(kMaxConfigBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) {
    return std::unexpected(path.string() + ": read error");
  }
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxConfigBytes) {
    return std::unexpected(path.string() + ": larger than " + std::to_string(kMaxConfigBytes) +
                           " bytes, more than any config");
  }
  return text;
}

std::string_view toml_type_name(const toml::node& n) {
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

std::optional<double> toml_number(const toml::node& n) {
  if (const auto* f = n.as_floating_point()) {
    return f->get();
  }
  if (const auto* i = n.as_integer()) {
    return static_cast<double>(i->get());
  }
  return std::nullopt;
}

void TomlReader::matrix3(std::string_view key, Eigen::Matrix3d& field, double unit) {
  const toml::node* n = take(key);
  if (n == nullptr) {
    return;
  }
  const std::string path = path_of(key);
  const toml::array* rows = n->as_array();
  if (rows == nullptr || rows->size() != 3) {
    error(*n, path, wrong_shape(*n, "an array of 3 rows of 3 numbers"));
    return;
  }
  Eigen::Matrix3d out;
  bool ok = true;
  for (std::size_t r = 0; r < 3; ++r) {
    double row[3] = {};
    ok = read_row<3>((*rows)[r], path + "[" + std::to_string(r) + "]", unit, row, nullptr) && ok;
    for (Eigen::Index c = 0; c < 3; ++c) {
      out(static_cast<Eigen::Index>(r), c) = row[c];
    }
  }
  if (ok) {
    field = out;
  }
}

void TomlReader::boolean(std::string_view key, bool& field) {
  if (const toml::node* n = take(key)) {
    if (const auto* b = n->as_boolean()) {
      field = b->get();
    } else {
      expected(*n, key, "a boolean (true or false)");
    }
  }
}

void TomlReader::string(std::string_view key, std::string& field) {
  if (const toml::node* n = take(key)) {
    if (const auto* s = n->as_string(); s == nullptr) {
      expected(*n, key, "a string");
    } else if (s->get().empty()) {
      error(*n, path_of(key), "must not be empty");
    } else {
      field = s->get();
    }
  }
}

const toml::node* TomlReader::take(std::string_view key) {
  Frame& f = frames_.back();
  f.used.push_back(key);
  const toml::node* n = f.table->get(key);
  if (n == nullptr && f.require_all) {
    error(f.table->source().begin.line, path_of(key), "missing key");
  }
  return n;
}

std::string TomlReader::path_of(std::string_view key) const {
  const std::string& parent = frames_.back().path;
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

void TomlReader::check_unknown(const Frame& f) {
  for (auto&& [k, v] : *f.table) {
    bool known = false;
    for (const std::string_view u : f.used) {
      known = known || u == k.str();
    }
    if (!known) {
      const std::string p =
          f.path.empty() ? std::string(k.str()) : f.path + "." + std::string(k.str());
      error(v.source().begin.line, p, "unknown key");
    }
  }
}

bool TomlReader::read_numbers(const toml::array& a, const std::string& path, double unit,
                              double* out, const Range* range) {
  bool ok = true;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string element = path + "[" + std::to_string(i) + "]";
    if (auto v = toml_number(a[i]); !v) {
      error(a[i], element, "expected a number, got " + std::string(toml_type_name(a[i])));
      ok = false;
    } else if (std::string why = range != nullptr ? range_problem(*v, *range) : std::string();
               !why.empty()) {
      error(a[i], element, why);
      ok = false;
    } else {
      out[i] = *v * unit;
    }
  }
  return ok;
}

bool TomlReader::read_integer(const toml::node& n, const std::string& path, std::int64_t lo,
                              std::int64_t hi, std::int64_t& out) {
  const auto* i = n.as_integer();
  if (i == nullptr) {
    error(n, path, "expected an integer, got " + std::string(toml_type_name(n)));
    return false;
  }
  if (i->get() < lo || i->get() > hi) {
    error(n, path,
          "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got " +
              std::to_string(i->get()) + ")");
    return false;
  }
  out = i->get();
  return true;
}

std::string TomlReader::wrong_shape(const toml::node& n, const std::string& want) {
  if (const toml::array* a = n.as_array()) {
    return "expected " + want + ", got " + std::to_string(a->size()) + " elements";
  }
  return "expected " + want + ", got " + std::string(toml_type_name(n));
}

void TomlReader::expected(const toml::node& n, std::string_view key, const std::string& want) {
  error(n, path_of(key), "expected " + want + ", got " + std::string(toml_type_name(n)));
}

void TomlReader::error(const toml::node& n, const std::string& path, const std::string& reason) {
  error(n.source().begin.line, path, reason);
}

void TomlReader::error(std::uint32_t line, const std::string& path, const std::string& reason) {
  if (errors_.size() >= kMaxReportedConfigProblems) {
    ++dropped_;  // counted, not kept: a document of a million bad keys costs no more
    return;
  }
  std::string msg = path;
  if (line > 0) {
    msg += " (line " + std::to_string(line) + ")";
  }
  msg += ": " + reason;
  errors_.push_back(std::move(msg));
}

}  // namespace gimbal::config
