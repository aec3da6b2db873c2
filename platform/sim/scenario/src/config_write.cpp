// SimConfig -> TOML: every key of config_schema.hpp, in its TOML unit, with the shortest
// decimal that reads back to the same struct value.
#include <array>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "config_format.hpp"
#include "config_schema.hpp"
#include "fault_schedule_toml.hpp"
#include "gimbal/scenario/config.hpp"

namespace gimbal::sim {

namespace {

using detail::Choice;
using detail::format_double;
using detail::Range;
using detail::to_toml_unit;

std::string toml_string(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
    }
    out += c;
  }
  out += '"';
  return out;
}

class Writer {
 public:
  Writer() { frames_.push_back(Frame{}); }

  [[nodiscard]] std::string text() const { return frames_.front().children; }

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

  void preset(std::string_view key, const std::string& name, const MotionProfile& /*motion*/) {
    put(key, toml_string(name));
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

  void put(std::string_view key, const std::string& value) {
    if (in_inline_) {
      inline_ += (inline_.empty() ? "" : ", ") + std::string(key) + " = " + value;
    } else {
      frames_.back().keys += std::string(key) + " = " + value + "\n";
    }
  }

  std::vector<Frame> frames_;
  std::string inline_;
  bool in_inline_ = false;
};

}  // namespace

std::string to_toml(const SimConfig& config) {
  Writer w;
  detail::visit_config(w, config);
  return "# gimbal-sim configuration: every key, as the run used it (docs/config.md).\n"
         "# Units are in the key names. [scenario.motion] preset is the base profile the\n"
         "# tables below it override.\n" +
         w.text() + detail::write_faults(config.faults);
}

}  // namespace gimbal::sim
