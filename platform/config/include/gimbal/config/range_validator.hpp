// The range check of a config: a visitor of a schema (firmware/params gimbal_schema.hpp, the
// scenario's) that checks each field, in its TOML unit, against the key's Range and names the key
// path in each message ("plant.m_a_kg: must be > 0 (got 0.0)"). It checks configs built in code as
// well as loaded ones; cross-field rules are the schema owner's, added through add().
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

class RangeValidator {
 public:
  [[nodiscard]] std::vector<std::string>& errors() { return errors_; }

  /// Keys another reader owns: nothing to check.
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
    path_.emplace_back(key);
    fn();
    path_.pop_back();
  }

  void number(std::string_view key, double field, double unit, const Range& range) {
    check(path_of(key), to_toml_unit(field, unit), range);
  }

  template <class I>
  void integer_number(std::string_view key, const I& field, double unit, const Range& range) {
    number(key, static_cast<double>(field), unit, range);
  }

  template <class Vec>
  void vector(std::string_view key, const Vec& field, double unit, const Range& range) {
    for (Eigen::Index i = 0; i < field.size(); ++i) {
      check(path_of(key) + "[" + std::to_string(i) + "]", to_toml_unit(field[i], unit), range);
    }
  }

  void matrix3(std::string_view key, const Eigen::Matrix3d& field, double unit) {
    for (Eigen::Index r = 0; r < 3; ++r) {
      for (Eigen::Index c = 0; c < 3; ++c) {
        check(path_of(key) + "[" + std::to_string(r) + "][" + std::to_string(c) + "]",
              to_toml_unit(field(r, c), unit), kAny);
      }
    }
  }

  void boolean(std::string_view /*key*/, bool /*field*/) {}

  template <class I>
  void integer(std::string_view key, const I& field, std::int64_t lo, std::int64_t hi) {
    check_integer(path_of(key), field, lo, hi);
  }

  template <class I, std::size_t N>
  void integer_array(std::string_view key, const std::array<I, N>& field, std::int64_t lo,
                     std::int64_t hi) {
    for (std::size_t i = 0; i < N; ++i) {
      check_integer(path_of(key) + "[" + std::to_string(i) + "]", field[i], lo, hi);
    }
  }

  template <class E>
  void choice(std::string_view key, const E& field, std::span<const Choice<E>> choices) {
    for (const Choice<E>& c : choices) {
      if (c.value == field) {
        return;
      }
    }
    add(path_of(key), "not one of the known values");
  }

  template <class T, class F>
  void table_array(std::string_view key, const std::vector<T>& list, F&& fn) {
    for (std::size_t i = 0; i < list.size(); ++i) {
      path_.push_back(std::string(key) + "[" + std::to_string(i) + "]");
      fn(*this, list[i]);
      path_.pop_back();
    }
  }

  template <class T, std::size_t N, class C, class F>
  void fixed_table_array(std::string_view key, const std::array<T, N>& arr, const C& count,
                         F&& fn) {
    if (std::cmp_greater(count, N)) {
      add(path_of(key),
          "at most " + std::to_string(N) + " elements (got " + std::to_string(count) + ")");
      return;
    }
    for (std::size_t i = 0; std::cmp_less(i, count); ++i) {
      path_.push_back(std::string(key) + "[" + std::to_string(i) + "]");
      fn(*this, arr[i]);
      path_.pop_back();
    }
  }

  void add(const std::string& path, const std::string& reason) {
    errors_.push_back(path + ": " + reason);
  }

 protected:
  [[nodiscard]] std::string path_of(std::string_view key) const {
    std::string p;
    for (const std::string& part : path_) {
      p += part + ".";
    }
    return p + std::string(key);
  }

 private:
  void check(const std::string& path, double v, const Range& r) {
    if (std::string why = range_problem(v, r); !why.empty()) {
      add(path, why);
    }
  }

  template <class I>
  void check_integer(const std::string& path, I v, std::int64_t lo, std::int64_t hi) {
    // Compare in the widest types: v may be unsigned 64-bit.
    if (std::cmp_less(v, lo) || std::cmp_greater(v, hi)) {
      add(path, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got " +
                    std::to_string(v) + ")");
    }
  }

  std::vector<std::string> path_;
  std::vector<std::string> errors_;
};

}  // namespace gimbal::config
