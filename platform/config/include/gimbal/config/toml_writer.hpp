// A config as TOML: a visitor of a schema that writes every key it walks, in the key's TOML
// unit, with the shortest decimal that reads back to the same struct value, each table's own
// keys before its sub-tables.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gimbal/config/format.hpp"
#include "gimbal/config/range.hpp"

namespace gimbal::config {

class TomlWriter {
 public:
  TomlWriter() { frames_.push_back(Frame{}); }

  [[nodiscard]] std::string text() const { return frames_.front().children; }

  /// Keys another reader owns: nothing to write.
  void leave(std::span<const std::string_view> /*keys*/) {}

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

  template <class F>
  void section(std::string_view key, F&& fn) {
    Frame f;
    f.path = frames_.back().path.empty() ? std::string(key)
                                         : frames_.back().path + "." + std::string(key);
    frames_.push_back(std::move(f));
    fn();
    Frame done = std::move(frames_.back());
    frames_.pop_back();
    // A header, its own keys, then its sub-tables (a key written after a sub-table header
    // would belong to the sub-table).
    std::string out;
    if (!done.keys.empty() || done.children.empty()) {
      out += "\n[" + done.path + "]\n" + done.keys;
    }
    out += done.children;
    frames_.back().children += out;
  }

  void number(std::string_view key, double field, double unit, const Range& /*range*/) {
    put(key, num(field, unit));
  }

  template <class I>
  void integer_number(std::string_view key, const I& field, double unit, const Range& range) {
    number(key, static_cast<double>(field), unit, range);
  }

  template <class Vec>
  void vector(std::string_view key, const Vec& field, double unit, const Range& /*range*/) {
    put(key, row(field.data(), static_cast<std::size_t>(field.size()), unit));
  }

  void matrix3(std::string_view key, const Eigen::Matrix3d& field, double unit) {
    std::string out = "[";
    for (Eigen::Index r = 0; r < 3; ++r) {
      const Eigen::Vector3d rv = field.row(r).transpose();
      out += (r > 0 ? ", " : "") + row(rv.data(), 3, unit);
    }
    put(key, out + "]");
  }

  void boolean(std::string_view key, bool field) { put(key, field ? "true" : "false"); }

  template <class I>
  void integer(std::string_view key, const I& field, std::int64_t /*lo*/, std::int64_t /*hi*/) {
    put(key, std::to_string(field));
  }

  template <class I, std::size_t N>
  void integer_array(std::string_view key, const std::array<I, N>& field, std::int64_t /*lo*/,
                     std::int64_t /*hi*/) {
    std::string out = "[";
    for (std::size_t i = 0; i < N; ++i) {
      out += (i > 0 ? ", " : "") + std::to_string(field[i]);
    }
    put(key, out + "]");
  }

  template <class E>
  void choice(std::string_view key, const E& field, std::span<const Choice<E>> choices) {
    for (const Choice<E>& c : choices) {
      if (c.value == field) {
        put(key, toml_string(c.name));
        return;
      }
    }
  }

  template <class T, class F>
  void table_array(std::string_view key, const std::vector<T>& list, F&& fn) {
    if (list.empty()) {
      put(key, "[]");
      return;
    }
    std::string out = "[\n";
    for (const T& element : list) {
      inline_ = std::string();
      in_inline_ = true;
      fn(*this, element);
      in_inline_ = false;
      out += "  { " + inline_ + " },\n";
    }
    put(key, out + "]");
  }

  template <class T, std::size_t N, class C, class F>
  void fixed_table_array(std::string_view key, const std::array<T, N>& arr, const C& count,
                         F&& fn) {
    const std::vector<T> list(
        arr.begin(), arr.begin() + static_cast<std::ptrdiff_t>(
                                       std::min<std::size_t>(static_cast<std::size_t>(count), N)));
    table_array(key, list, std::forward<F>(fn));
  }

 protected:
  void put(std::string_view key, const std::string& value) {
    if (in_inline_) {
      inline_ += (inline_.empty() ? "" : ", ") + std::string(key) + " = " + value;
    } else {
      frames_.back().keys += std::string(key) + " = " + value + "\n";
    }
  }

 private:
  struct Frame {
    std::string path;
    std::string keys;      ///< "key = value" lines of this table
    std::string children;  ///< its sub-tables, already formatted
  };

  static std::string num(double si, double unit) { return format_double(to_toml_unit(si, unit)); }

  static std::string row(const double* v, std::size_t n, double unit) {
    std::string out = "[";
    for (std::size_t i = 0; i < n; ++i) {
      out += (i > 0 ? ", " : "") + num(v[i], unit);
    }
    return out + "]";
  }

  std::vector<Frame> frames_;
  std::string inline_;
  bool in_inline_ = false;
};

}  // namespace gimbal::config
