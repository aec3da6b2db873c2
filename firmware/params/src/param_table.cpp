#include "gimbal/firmware/params/param_table.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <span>
#include <type_traits>
#include <utility>

#include "gimbal/firmware/params/firmware_schema.hpp"
#include "gimbal/firmware/params/gimbal_schema.hpp"

namespace gimbal::fw::params {

namespace {

enum class Action : std::uint8_t {
  kCount,
  kDescribe,
  kGet,
  kSet,
  kFind,
  kHash,
  kReadAll,
  kAnyMode
};

/// One part of a key's path: a section or key name, and an element index (-1: none).
struct PathPart {
  std::string_view key;
  int index = -1;
};

/// A visitor of the schema that counts the numbers it walks and acts on the one asked for.
/// D is double or const double (and bool, integers alike): get and describe walk const
/// structs, set non-const ones.
class Cursor {
 public:
  Cursor(Action action, std::uint16_t target) : action_(action), target_(target) {}

  Action action_;
  std::uint16_t target_;
  std::uint16_t next_id = 0;
  bool found = false;
  double value = 0.0;  ///< kGet's result, kSet's argument (TOML unit)
  ParamError error = ParamError::kUnknownId;
  ParamInfo info;
  std::string_view wanted;  ///< kFind's name
  std::uint32_t hash = 2166136261U;
  std::span<double> all_values;  ///< kReadAll's
  std::span<bool> all_any_mode;  ///< kAnyMode's

  void leave(std::span<const std::string_view> /*keys*/) {}

  template <class F>
  void live(F&& fn) {
    ++live_depth_;
    fn();
    --live_depth_;
  }

  template <class F>
  void at_restart(F&& fn) {
    ++restart_depth_;
    fn();
    --restart_depth_;
  }

  template <class F>
  void section(std::string_view key, F&& fn) {
    push({key, -1});
    fn();
    pop();
  }

  template <class D>
  void number(std::string_view key, D& field, double unit, const config::Range& range) {
    leaf(key, -1, -1, ParamType::kReal, unit, range, field);
  }

  /// An integer count read and written in a coarser unit: a real in the table.
  template <class I>
  void integer_number(std::string_view key, I& field, double unit, const config::Range& range) {
    leaf(key, -1, -1, ParamType::kReal, unit, range, field);
  }

  /// The index of the choice (an integer in [0, choices - 1]).
  /// E is C or const C.
  template <class E, class C>
  void choice(std::string_view key, E& field, std::span<const config::Choice<C>> choices) {
    std::size_t index = 0;
    while (index < choices.size() && choices[index].value != field) {
      ++index;
    }
    const std::size_t before = index;
    leaf(key, -1, -1, ParamType::kInteger, 1.0,
         config::closed(0.0, static_cast<double>(choices.size()) - 1.0), index);
    if constexpr (!std::is_const_v<E>) {
      if (index != before && index < choices.size()) {  // this key's set
        field = choices[index].value;
      }
    }
  }

  template <class Vec>
  void vector(std::string_view key, Vec& field, double unit, const config::Range& range) {
    for (Eigen::Index i = 0; i < field.size(); ++i) {
      leaf(key, static_cast<int>(i), -1, ParamType::kReal, unit, range, field[i]);
    }
  }

  template <class M>
  void matrix3(std::string_view key, M& field, double unit) {
    for (Eigen::Index r = 0; r < 3; ++r) {
      for (Eigen::Index c = 0; c < 3; ++c) {
        leaf(key, static_cast<int>(r), static_cast<int>(c), ParamType::kReal, unit, config::kAny,
             field(r, c));
      }
    }
  }

  template <class B>
  void boolean(std::string_view key, B& field) {
    leaf(key, -1, -1, ParamType::kBool, 1.0, config::closed(0.0, 1.0), field);
  }

  template <class I>
  void integer(std::string_view key, I& field, std::int64_t lo, std::int64_t hi) {
    leaf(key, -1, -1, ParamType::kInteger, 1.0,
         config::closed(static_cast<double>(lo), static_cast<double>(hi)), field);
  }

  /// "key.count" (how many of the N slots are in use), then every slot's keys
  /// ("key[i].name"), in use or not, so that the ids do not depend on the count.
  template <class Arr, class C, class F>
  void fixed_table_array(std::string_view key, Arr& arr, C& count, F&& fn) {
    push({key, -1});
    leaf("count", -1, -1, ParamType::kInteger, 1.0,
         config::closed(0.0, static_cast<double>(arr.size())), count);
    pop();
    for (std::size_t i = 0; i < arr.size(); ++i) {
      push({key, static_cast<int>(i)});
      fn(*this, arr[i]);
      pop();
    }
  }

 private:
  template <class D>
  static double toml_value(const D& field, double unit) {
    if constexpr (std::is_same_v<D, bool>) {
      return field ? 1.0 : 0.0;
    } else {
      return static_cast<double>(field) / unit;  // an integer's unit is 1 unless a count's
    }
  }

  void push(PathPart p) {
    if (depth_ < path_.size()) {
      path_[depth_] = p;
    }
    ++depth_;
  }
  void pop() { --depth_; }

  /// The name of the key in the current path, with its element indices, into info.name
  /// (cut at kNameCapacity - 1: ParamTable's tests find every name in the file).
  void write_name(std::string_view key, int i, int j) {
    std::size_t n = 0;
    auto put = [&](std::string_view s) {
      for (char ch : s) {
        if (n + 1 < info.name.size()) {
          info.name[n++] = ch;
        }
      }
    };
    auto put_index = [&](int index) {
      if (index < 0) {
        return;
      }
      std::array<char, 8> digits{};
      std::size_t d = 0;
      auto u = static_cast<unsigned>(index);
      do {
        digits[d++] = static_cast<char>('0' + u % 10U);
        u /= 10U;
      } while (u != 0U && d < digits.size());
      put("[");
      while (d > 0) {
        put(std::string_view(&digits[--d], 1));
      }
      put("]");
    };
    for (std::size_t p = 0; p < std::min(depth_, path_.size()); ++p) {
      put(path_[p].key);
      put_index(path_[p].index);
      put(".");
    }
    put(key);
    put_index(i);
    put_index(j);
    info.name[n] = '\0';
  }

  template <class D>
  void leaf(std::string_view key, int i, int j, ParamType type, double unit,
            const config::Range& range, D& field) {
    const std::uint16_t id = next_id++;
    switch (action_) {
      case Action::kCount:
        return;
      case Action::kHash:
        write_name(key, i, j);
        for (char ch : info.name_view()) {
          hash = (hash ^ static_cast<unsigned char>(ch)) * 16777619U;
        }
        hash = (hash ^ static_cast<std::uint8_t>(type)) * 16777619U;
        return;
      case Action::kFind:
        if (!found) {
          write_name(key, i, j);
          if (info.name_view() == wanted) {
            found = true;
            info.id = id;
          }
        }
        return;
      case Action::kReadAll:
        if (id < all_values.size()) {
          all_values[id] = toml_value(field, unit);
        }
        return;
      case Action::kAnyMode:
        if (id < all_any_mode.size()) {
          all_any_mode[id] = live_depth_ > 0 || restart_depth_ > 0;
        }
        return;
      case Action::kDescribe:
      case Action::kGet:
      case Action::kSet:
        break;
    }
    if (id != target_ || found) {
      return;
    }
    found = true;
    if (action_ == Action::kDescribe) {
      info.id = id;
      write_name(key, i, j);
      info.type = type;
      info.unit = unit;
      info.range = range;
      info.live = live_depth_ > 0;
      info.restart = restart_depth_ > 0;
      return;
    }
    using T = std::remove_cv_t<D>;
    if (action_ == Action::kGet) {
      value = toml_value(field, unit);
      return;
    }
    if constexpr (!std::is_const_v<D>) {
      if (!std::isfinite(value) && type != ParamType::kReal) {
        error = ParamError::kOutOfRange;
        return;
      }
      if (type != ParamType::kReal && value != std::floor(value)) {
        error = ParamError::kWrongType;
        return;
      }
      if (!config::in_range(value, range)) {
        error = ParamError::kOutOfRange;
        return;
      }
      if constexpr (std::is_same_v<T, bool>) {
        field = value != 0.0;
      } else if constexpr (std::is_integral_v<T>) {
        // The range (in the TOML unit) bounds value * unit inside T. A count in ns or us that
        // is not 0 but rounds to 0 would be the keys' "off": refused.
        const long long count = std::llround(value * unit);
        if (value != 0.0 && count == 0) {
          error = ParamError::kOutOfRange;
          return;
        }
        field = static_cast<T>(count);
      } else {
        const double si = value * unit;
        if (!std::isfinite(si) && std::isfinite(value)) {
          error = ParamError::kOutOfRange;
          return;
        }
        field = si;
      }
      error = ParamError{};
    }
  }

  std::array<PathPart, 4> path_{};
  std::size_t depth_ = 0;
  int live_depth_ = 0;
  int restart_depth_ = 0;
};

/// Both schemas over f (const: a walk that cannot write).
template <class Config>
void walk(Cursor& c, Config& f) {
  config::visit_gimbal_sections(c, f.model, f.estimator, f.fusion, f.controller);
  config::visit_firmware(c, f);
}

/// A walk over a default config, for what does not depend on the values.
void walk_defaults(Cursor& c) {
  static const FirmwareConfig defaults{};
  walk(c, defaults);
}

}  // namespace

std::uint16_t param_count() {
  Cursor c(Action::kCount, 0);
  walk_defaults(c);
  return c.next_id;
}

std::uint32_t schema_hash() {
  Cursor c(Action::kHash, 0);
  walk_defaults(c);
  return c.hash;
}

Result<ParamInfo, ParamError> describe(const FirmwareConfig& s, std::uint16_t id) {
  Cursor c(Action::kDescribe, id);
  walk(c, s);
  if (!c.found) {
    return std::unexpected(ParamError::kUnknownId);
  }
  return c.info;
}

Result<double, ParamError> get(const FirmwareConfig& s, std::uint16_t id) {
  Cursor c(Action::kGet, id);
  walk(c, s);
  if (!c.found) {
    return std::unexpected(ParamError::kUnknownId);
  }
  return c.value;
}

void read_all(const FirmwareConfig& s, std::span<double> values) {
  Cursor c(Action::kReadAll, 0);
  c.all_values = values;
  walk(c, s);
}

void any_mode_marks(std::span<bool> marks) {
  Cursor c(Action::kAnyMode, 0);
  c.all_any_mode = marks;
  walk_defaults(c);
}

Result<void, ParamError> set(FirmwareConfig& s, std::uint16_t id, double value) {
  Cursor c(Action::kSet, id);
  c.value = value;
  walk(c, s);
  if (!c.found) {
    return std::unexpected(ParamError::kUnknownId);
  }
  if (c.error != ParamError{}) {
    return std::unexpected(c.error);
  }
  return {};
}

Result<std::uint16_t, ParamError> find(std::string_view name) {
  Cursor c(Action::kFind, 0);
  c.wanted = name;
  walk_defaults(c);
  if (!c.found) {
    return std::unexpected(ParamError::kUnknownId);
  }
  return c.info.id;
}

}  // namespace gimbal::fw::params
