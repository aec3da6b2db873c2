// The one TOML reader of the config file: gimbal-sim's sections, gimbal-fw's and the gimbal's
// own are all read through it (docs/config.md).
//
// A reader walks a parsed document table by table. Each read names a key, checks its type and
// shape, converts it from its TOML unit (struct value = TOML value * unit) and remembers the
// key, so that finish() and each section's end can refuse the keys nobody read ("unknown
// key"). leave() marks a key that another reader of the same document reads. Problems are
// collected, not thrown: each is "path (line N): reason", the first kMaxReportedConfigProblems
// kept and the rest counted. A key that is absent keeps the field's value (the default).
//
// number(), vector() and matrix3() check the type only: the ranges of a schema's keys are the
// validator's (range_validator.hpp), which also checks a config built in code. number_in() and
// the other *_in() reads check the range as they read, for keys no validator walks, and so
// does number() while set_check_ranges(true).
// Host/board code (toml++, exceptions caught at parse()).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <expected>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "gimbal/config/format.hpp"
#include "gimbal/config/range.hpp"

namespace gimbal::config {

/// The largest config document the loaders read (bytes): a full one is about 10 kB, one with
/// the largest [faults] schedule about 200 kB. Larger input is refused before it is parsed, so
/// that what a document can cost in memory is bounded.
inline constexpr std::size_t kMaxConfigBytes = 4U << 20U;

/// The document parsed, or why not ("<source>: TOML syntax error at line L, column C: ...",
/// or larger than kMaxConfigBytes).
[[nodiscard]] std::expected<toml::table, std::string> parse_document(std::string_view toml_text,
                                                                     std::string_view source_name);
/// A config file's text, read without ever holding more than kMaxConfigBytes + 1 bytes of it;
/// refused (naming the file) when it cannot be read or is larger than kMaxConfigBytes.
[[nodiscard]] std::expected<std::string, std::string> read_config_text(
    const std::filesystem::path& path);

/// "a table", "an integer", ...: a node's type as the messages name it.
[[nodiscard]] std::string_view toml_type_name(const toml::node& n);
/// A float, or an integer taken as a float (a float key accepts both).
[[nodiscard]] std::optional<double> toml_number(const toml::node& n);

class TomlReader {
 public:
  explicit TomlReader(const toml::table& root) { frames_.push_back(Frame{&root, "", false, {}}); }

  [[nodiscard]] std::vector<std::string>& errors() { return errors_; }
  /// Problems found beyond the kMaxReportedConfigProblems kept in errors().
  [[nodiscard]] std::size_t dropped() const { return dropped_; }
  [[nodiscard]] bool ok() const { return errors_.empty() && dropped_ == 0; }
  /// Every problem, as join_problems() reports them.
  [[nodiscard]] std::string report() const { return join_problems(errors_, dropped_); }

  /// Marks keys of the current table as read elsewhere (another reader of the document).
  void leave(std::span<const std::string_view> keys) {
    for (const std::string_view k : keys) {
      frames_.back().used.push_back(k);
    }
  }
  /// Reports the unknown keys of the root table (call once, after every read).
  void finish() { check_unknown(frames_.back()); }

  /// The schema's live and restart keys (gimbal_schema.hpp, firmware_schema.hpp): visited as
  /// any other.
  template <class F>
  void live(F&& fn) {
    fn();
  }
  template <class F>
  void at_restart(F&& fn) {
    fn();
  }

  /// A nested table: fn() reads its keys, then its unknown keys are reported. Absent: fn() is
  /// not called.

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

  /// While on, number() checks the range as number_in() does (a schema no validator walks:
  /// gimbal-fw's [firmware], whose messages then name the line).
  void set_check_ranges(bool on) { check_ranges_ = on; }

  void number(std::string_view key, double& field, double unit, const Range& range) {
    if (check_ranges_) {
      number_in(key, field, unit, range);
      return;
    }
    if (const toml::node* n = take(key)) {
      if (auto v = toml_number(*n)) {
        field = *v * unit;
      } else {
        expected(*n, key, "a number");
      }
    }
  }
  /// number(), and the value (in the TOML unit) must be inside range.
  void number_in(std::string_view key, double& field, double unit, const Range& range) {
    if (const toml::node* n = take(key)) {
      if (auto v = toml_number(*n); !v) {
        expected(*n, key, "a number");
      } else if (std::string why = range_problem(*v, range); !why.empty()) {
        error(*n, path_of(key), why);
      } else {
        field = *v * unit;
      }
    }
  }

  /// An integer count (ns, us) given as a number in a coarser unit (ms): inside range (in the
  /// TOML unit) as it is read, so that the count cannot overflow, then rounded; a value that is
  /// not 0 but rounds to a count of 0 is refused (0 is the keys' "off").
  template <class I>
  void integer_number(std::string_view key, I& field, double unit, const Range& range) {
    const toml::node* n = take(key);
    if (n == nullptr) {
      return;
    }
    const auto v = toml_number(*n);
    if (!v) {
      expected(*n, key, "a number");
      return;
    }
    if (std::string why = range_problem(*v, range); !why.empty()) {
      error(*n, path_of(key), why);
      return;
    }
    const long long count = std::llround(*v * unit);
    if (*v != 0.0 && count == 0) {
      error(*n, path_of(key),
            "rounds to 0, which means off: give 0, or at least " + format_double(0.5 / unit));
      return;
    }
    field = static_cast<I>(count);
  }

  template <class Vec>
  void vector(std::string_view key, Vec& field, double unit, const Range& /*range*/) {
    constexpr int kN = Vec::RowsAtCompileTime;
    if (const toml::node* n = take(key)) {
      Vec out = field;
      if (read_row<kN>(*n, path_of(key), unit, out.data(), nullptr)) {
        field = out;
      }
    }
  }
  /// N numbers, each inside range (in the TOML unit).
  template <std::size_t N>
  void numbers_in(std::string_view key, std::array<double, N>& field, double unit,
                  const Range& range) {
    if (const toml::node* n = take(key)) {
      std::array<double, N> out = field;
      if (read_row<static_cast<int>(N)>(*n, path_of(key), unit, out.data(), &range)) {
        field = out;
      }
    }
  }

  void matrix3(std::string_view key, Eigen::Matrix3d& field, double unit);
  void boolean(std::string_view key, bool& field);
  /// A non-empty string.
  void string(std::string_view key, std::string& field);

  template <class I>
  void integer(std::string_view key, I& field, std::int64_t lo, std::int64_t hi) {
    if (const toml::node* n = take(key)) {
      std::int64_t v = 0;
      if (read_integer(*n, path_of(key), lo, hi, v)) {
        field = static_cast<I>(v);
      }
    }
  }

  template <class I, std::size_t N>
  void integer_array(std::string_view key, std::array<I, N>& field, std::int64_t lo,
                     std::int64_t hi) {
    std::vector<I> v;
    if (read_integers(key, v, N, N, lo, hi)) {
      std::copy(v.begin(), v.end(), field.begin());
    }
  }
  /// min_n to max_n integers in [lo, hi].
  template <class I>
  void integer_list(std::string_view key, std::vector<I>& field, std::size_t min_n,
                    std::size_t max_n, std::int64_t lo, std::int64_t hi) {
    std::vector<I> v;
    if (read_integers(key, v, min_n, max_n, lo, hi)) {
      field = std::move(v);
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

  /// An array of at most max_elements tables, each with every key that element_fn reads
  /// (element_fn(reader, T&)). The list is replaced only when every element reads cleanly.
  template <class T, class F>
  void table_array(std::string_view key, std::vector<T>& list, std::size_t max_elements, F&& fn) {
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
    if (a->size() > max_elements) {
      error(*n, path,
            "at most " + std::to_string(max_elements) + " elements (got " +
                std::to_string(a->size()) + ")");
      return;
    }
    const std::size_t errors_before = errors_.size() + dropped_;
    std::vector<T> out(a->size());
    for (std::size_t i = 0; i < a->size(); ++i) {
      const std::string element_path = path + "[" + std::to_string(i) + "]";
      const toml::table* t = (*a)[i].as_table();
      if (t == nullptr) {
        error((*a)[i], element_path,
              "expected a table, got " + std::string(toml_type_name((*a)[i])));
        continue;
      }
      enter(t, element_path, true, [&] { fn(*this, out[i]); });
    }
    if (errors_.size() + dropped_ == errors_before) {
      list = std::move(out);
    }
  }

  /// At most N tables into the first elements of arr, their number into count (a fixed-size
  /// list, as the portable configs hold one). Replaced only when every element reads cleanly.
  template <class T, std::size_t N, class C, class F>
  void fixed_table_array(std::string_view key, std::array<T, N>& arr, C& count, F&& fn) {
    const bool present = frames_.back().table->get(key) != nullptr;
    const std::size_t errors_before = errors_.size() + dropped_;
    std::vector<T> list;
    table_array(key, list, N, std::forward<F>(fn));
    if (!present || errors_.size() + dropped_ != errors_before) {
      return;
    }
    arr = std::array<T, N>{};
    std::copy(list.begin(), list.end(), arr.begin());
    count = static_cast<C>(list.size());
  }

 protected:
  /// The node of key in the current table (nullptr when absent), remembered as read.
  const toml::node* take(std::string_view key);
  [[nodiscard]] std::string path_of(std::string_view key) const;
  /// "expected <want>, got <type>" at key.
  void expected(const toml::node& n, std::string_view key, const std::string& want);
  void error(const toml::node& n, const std::string& path, const std::string& reason);
  void error(std::uint32_t line, const std::string& path, const std::string& reason);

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

  void check_unknown(const Frame& f);
  /// n as N numbers times unit into out (each inside *range when range is not null).
  template <int N>
  bool read_row(const toml::node& n, const std::string& path, double unit, double* out,
                const Range* range) {
    const toml::array* a = n.as_array();
    if (a == nullptr || a->size() != static_cast<std::size_t>(N)) {
      error(n, path, wrong_shape(n, "an array of " + std::to_string(N) + " numbers"));
      return false;
    }
    return read_numbers(*a, path, unit, out, range);
  }
  bool read_numbers(const toml::array& a, const std::string& path, double unit, double* out,
                    const Range* range);
  bool read_integer(const toml::node& n, const std::string& path, std::int64_t lo, std::int64_t hi,
                    std::int64_t& out);
  template <class I>
  bool read_integers(std::string_view key, std::vector<I>& out, std::size_t min_n,
                     std::size_t max_n, std::int64_t lo, std::int64_t hi) {
    const toml::node* n = take(key);
    if (n == nullptr) {
      return false;
    }
    const std::string path = path_of(key);
    const toml::array* a = n->as_array();
    if (a == nullptr || a->size() < min_n || a->size() > max_n) {
      const std::string count = min_n == max_n
                                    ? std::to_string(min_n)
                                    : std::to_string(min_n) + " to " + std::to_string(max_n);
      error(*n, path, wrong_shape(*n, "an array of " + count + " integers"));
      return false;
    }
    bool ok = true;
    for (std::size_t i = 0; i < a->size(); ++i) {
      std::int64_t v = 0;
      ok = read_integer((*a)[i], path + "[" + std::to_string(i) + "]", lo, hi, v) && ok;
      out.push_back(static_cast<I>(v));
    }
    return ok;
  }
  static std::string wrong_shape(const toml::node& n, const std::string& want);

  std::vector<Frame> frames_;
  std::vector<std::string> errors_;
  std::size_t dropped_ = 0;
  bool check_ranges_ = false;
};

}  // namespace gimbal::config
