// TOML -> SimConfig: overlay a document on the defaults, refusing unknown keys, wrong types,
// wrong array lengths and out-of-range integers with the full key path and line; then the
// validator (config_validate.cpp) checks ranges and consistency.
#include <array>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <fstream>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "config_format.hpp"
#include "config_schema.hpp"
#include "fault_schedule_toml.hpp"
#include "gimbal/scenario/config.hpp"
#include "toml_types.hpp"

namespace gimbal::sim {

namespace {

using detail::Choice;
using detail::Range;

std::string_view type_name(const toml::node& n) { return detail::toml_type_name(n); }

class Loader {
 public:
  explicit Loader(const toml::table& root) { frames_.push_back(Frame{&root, "", false, {}}); }

  [[nodiscard]] std::vector<std::string>& errors() { return errors_; }
  /// Problems found beyond the kMaxReportedConfigProblems kept in errors().
  [[nodiscard]] std::size_t dropped() const { return dropped_; }

  /// Reports the unknown keys of the root table. The sections of the gimbal-fw process
  /// (kHostSections) are left to its own loader (tools/fw_config).
  void finish() {
    for (const std::string_view s : kHostSections) {
      frames_.back().used.push_back(s);
    }
    frames_.back().used.push_back("faults");  // fault_schedule_toml.cpp reads it
    check_unknown(frames_.back());
  }

  template <class F>
  void section(std::string_view key, F&& fn) {
    const toml::node* n = take(key);
    if (n == nullptr) {
      return;
    }
    const toml::table* t = n->as_table();
    if (t == nullptr) {
      expected(*n, key, "a table");
      return;
    }
    enter(t, path_of(key), false, std::forward<F>(fn));
  }

  void number(std::string_view key, double& field, double unit, const Range& /*range*/) {
    const toml::node* n = take(key);
    if (n == nullptr) {
      return;
    }
    if (auto v = as_number(*n)) {
      field = *v * unit;
    } else {
      expected(*n, key, "a number");
    }
  }

  template <class Vec>
  void vector(std::string_view key, Vec& field, double unit, const Range& /*range*/) {
    constexpr int kN = Vec::RowsAtCompileTime;
    const toml::node* n = take(key);
    if (n == nullptr) {
      return;
    }
    Vec out = field;
    if (read_row<kN>(*n, path_of(key), unit, out.data())) {
      field = out;
    }
  }

  void matrix3(std::string_view key, Eigen::Matrix3d& field, double unit) {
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
      ok = read_row<3>((*rows)[r], path + "[" + std::to_string(r) + "]", unit, row) && ok;
      for (Eigen::Index c = 0; c < 3; ++c) {
        out(static_cast<Eigen::Index>(r), c) = row[c];
      }
    }
    if (ok) {
      field = out;
    }
  }

  void boolean(std::string_view key, bool& field) {
    const toml::node* n = take(key);
    if (n == nullptr) {
      return;
    }
    if (const auto* b = n->as_boolean()) {
      field = b->get();
    } else {
      expected(*n, key, "a boolean (true or false)");
    }
  }

  template <class I>
  void integer(std::string_view key, I& field, std::int64_t lo, std::int64_t hi) {
    const toml::node* n = take(key);
    if (n == nullptr) {
      return;
    }
    std::int64_t v = 0;
    if (read_integer(*n, path_of(key), lo, hi, v)) {
      field = static_cast<I>(v);
    }
  }

  template <class I, std::size_t N>
  void integer_array(std::string_view key, std::array<I, N>& field, std::int64_t lo,
                     std::int64_t hi) {
    const toml::node* n = take(key);
    if (n == nullptr) {
      return;
    }
    const std::string path = path_of(key);
    const toml::array* a = n->as_array();
    if (a == nullptr || a->size() != N) {
      error(*n, path, wrong_shape(*n, "an array of " + std::to_string(N) + " integers"));
      return;
    }
    std::array<I, N> out = field;
    bool ok = true;
    for (std::size_t i = 0; i < N; ++i) {
      std::int64_t v = 0;
      if (read_integer((*a)[i], path + "[" + std::to_string(i) + "]", lo, hi, v)) {
        out[i] = static_cast<I>(v);
      } else {
        ok = false;
      }
    }
    if (ok) {
      field = out;
    }
  }

  template <class E>
  void choice(std::string_view key, E& field, std::span<const Choice<E>> choices) {
    const toml::node* n = take(key);
    if (n == nullptr) {
      return;
    }
    std::string names;
    for (const Choice<E>& c : choices) {
      names += (names.empty() ? "\"" : ", \"") + std::string(c.name) + "\"";
    }
    const auto* s = n->as_string();
    if (s == nullptr) {
      expected(*n, key, "a string, one of " + names);
      return;
    }
    for (const Choice<E>& c : choices) {
      if (c.name == s->get()) {
        field = c.value;
        return;
      }
    }
    error(*n, path_of(key), "must be one of " + names + " (got \"" + s->get() + "\")");
  }

  void preset(std::string_view key, std::string& name, MotionProfile& motion) {
    const toml::node* n = take(key);
    if (n == nullptr) {
      return;
    }
    const auto* s = n->as_string();
    if (s == nullptr) {
      expected(*n, key, "a string");
      return;
    }
    auto profile = motion_preset(s->get());
    if (!profile) {
      error(*n, path_of(key), profile.error());
      return;
    }
    name = s->get();
    motion = std::move(*profile);
  }

  template <class T, class F>
  void table_array(std::string_view key, std::vector<T>& list, F&& fn) {
    const toml::node* n = take(key);
    if (n == nullptr) {
      return;
    }
    const std::string path = path_of(key);
    const toml::array* a = n->as_array();
    if (a == nullptr) {
      expected(*n, key, "an array of tables");
      return;
    }
    if (a->size() > kMaxTerms) {
      error(*n, path,
            "at most " + std::to_string(kMaxTerms) + " elements (got " + std::to_string(a->size()) +
                ")");
      return;
    }
    const std::size_t errors_before = errors_.size() + dropped_;
    std::vector<T> out(a->size());
    for (std::size_t i = 0; i < a->size(); ++i) {
      const std::string element_path = path + "[" + std::to_string(i) + "]";
      const toml::table* t = (*a)[i].as_table();
      if (t == nullptr) {
        error((*a)[i], element_path, "expected a table, got " + std::string(type_name((*a)[i])));
        continue;
      }
      enter(t, element_path, true, [&] { fn(*this, out[i]); });
    }
    if (errors_.size() + dropped_ == errors_before) {
      list = std::move(out);
    }
  }

 private:
  struct Frame {
    const toml::table* table;
    std::string path;
    bool require_all;  ///< elements of a table array: every key must be there
    std::vector<std::string_view> used;
  };

  template <class F>
  void enter(const toml::table* t, std::string path, bool require_all, F&& fn) {
    frames_.push_back(Frame{t, std::move(path), require_all, {}});
    fn();
    check_unknown(frames_.back());
    frames_.pop_back();
  }

  [[nodiscard]] std::string path_of(std::string_view key) const {
    const std::string& parent = frames_.back().path;
    return parent.empty() ? std::string(key) : parent + "." + std::string(key);
  }

  const toml::node* take(std::string_view key) {
    Frame& f = frames_.back();
    f.used.push_back(key);
    const toml::node* n = f.table->get(key);
    if (n == nullptr && f.require_all) {
      error(f.table->source().begin.line, path_of(key), "missing key");
    }
    return n;
  }

  void check_unknown(const Frame& f) {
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

  static std::optional<double> as_number(const toml::node& n) { return detail::toml_number(n); }

  template <int N>
  bool read_row(const toml::node& n, const std::string& path, double unit, double* out) {
    const toml::array* a = n.as_array();
    if (a == nullptr || a->size() != static_cast<std::size_t>(N)) {
      error(n, path, wrong_shape(n, "an array of " + std::to_string(N) + " numbers"));
      return false;
    }
    bool ok = true;
    for (std::size_t i = 0; i < a->size(); ++i) {
      if (auto v = as_number((*a)[i])) {
        out[i] = *v * unit;
      } else {
        error((*a)[i], path + "[" + std::to_string(i) + "]",
              "expected a number, got " + std::string(type_name((*a)[i])));
        ok = false;
      }
    }
    return ok;
  }

  bool read_integer(const toml::node& n, const std::string& path, std::int64_t lo, std::int64_t hi,
                    std::int64_t& out) {
    const auto* i = n.as_integer();
    if (i == nullptr) {
      error(n, path, "expected an integer, got " + std::string(type_name(n)));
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

  static std::string wrong_shape(const toml::node& n, const std::string& want) {
    if (const toml::array* a = n.as_array()) {
      return "expected " + want + ", got " + std::to_string(a->size()) + " elements";
    }
    return "expected " + want + ", got " + std::string(type_name(n));
  }

  void expected(const toml::node& n, std::string_view key, const std::string& want) {
    error(n, path_of(key), "expected " + want + ", got " + std::string(type_name(n)));
  }

  void error(const toml::node& n, const std::string& path, const std::string& reason) {
    error(n.source().begin.line, path, reason);
  }

  void error(std::uint32_t line, const std::string& path, const std::string& reason) {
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

  std::vector<Frame> frames_;
  std::vector<std::string> errors_;
  std::size_t dropped_ = 0;
};

}  // namespace

std::expected<SimConfig, std::string> load_config_string(std::string_view toml_text,
                                                         std::string_view source_name) {
  if (toml_text.size() > kMaxConfigBytes) {
    return std::unexpected(std::string(source_name) + ": larger than " +
                           std::to_string(kMaxConfigBytes) + " bytes, more than any config");
  }
  toml::table root;
  try {
    root = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    return std::unexpected(std::string(source_name) + ": TOML syntax error at line " +
                           std::to_string(where.line) + ", column " + std::to_string(where.column) +
                           ": " + std::string(e.description()));
  }
  SimConfig config = default_config();
  Loader loader(root);
  detail::visit_config(loader, config);
  loader.finish();
  detail::read_faults(root, config.faults, loader.errors());
  if (!loader.errors().empty() || loader.dropped() > 0) {
    return std::unexpected(detail::join_problems(loader.errors(), loader.dropped()));
  }
  apply_derived(config);
  if (auto ok = validate_config(config); !ok) {
    return std::unexpected(ok.error());
  }
  return config;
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

std::expected<SimConfig, std::string> load_config_file(const std::filesystem::path& path) {
  auto text = read_config_text(path);
  if (!text) {
    return std::unexpected(text.error());
  }
  return load_config_string(*text, path.string());
}

}  // namespace gimbal::sim
