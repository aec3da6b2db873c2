// [faults] <-> FaultSchedule: every key is checked against its kind's keys (fault_schema.hpp).
#include "fault_schedule_toml.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "fault_schema.hpp"
#include "gimbal/config/format.hpp"
#include "gimbal/config/toml_reader.hpp"

namespace gimbal::sim::detail {

namespace {

std::string quoted_list(std::span<const std::string_view> names) {
  std::string out;
  for (const std::string_view n : names) {
    out += (out.empty() ? "\"" : ", \"") + std::string(n) + "\"";
  }
  return out;
}

std::string kind_names() {
  std::string out;
  for (const FaultKindSpec& k : kFaultKinds) {
    out += (out.empty() ? "\"" : ", \"") + std::string(k.name) + "\"";
  }
  return out;
}

/// "time_s, kind, count, ..." : the keys a kind takes.
std::string keys_of(const FaultKindSpec& k) {
  std::string out = "time_s, kind";
  if ((k.keys & kKeyJoint) != 0) {
    out += ", joint";
  }
  if ((k.keys & kKeyLine) != 0) {
    out += ", line";
  }
  for (const FaultIntegerKey& key : kFaultIntegers) {
    out += (k.keys & key.bit) != 0 ? ", " + std::string(key.name) : "";
  }
  for (const FaultNumberKey& key : kFaultNumbers) {
    out += (k.keys & key.bit) != 0 ? ", " + std::string(key.name) : "";
  }
  return out;
}

/// One [[faults.event]] table.
class EventReader {
 public:
  EventReader(const toml::table& t, std::string path, std::vector<std::string>& errors)
      : t_(t), path_(std::move(path)), errors_(errors) {}

  /// false when the element has a problem (reported).
  bool read(FaultEvent& e) {
    const std::size_t before = errors_.size();
    const toml::node* kind = t_.get("kind");
    const toml::node* time = t_.get("time_s");
    if (kind == nullptr) {
      error(t_, "kind", "missing key");
    }
    if (time == nullptr) {
      error(t_, "time_s", "missing key");
    } else if (auto v = number(*time)) {
      e.time_s = *v;
    } else {
      error(*time, "time_s", "expected a number, got " + type_of(*time));
    }
    if (kind == nullptr) {
      return false;
    }
    const auto* name = kind->as_string();
    const std::optional<FaultKind> k =
        name != nullptr ? fault_kind_from_string(name->get()) : std::optional<FaultKind>{};
    if (!k) {
      error(*kind, "kind",
            "must be one of " + kind_names() + " (got " +
                (name != nullptr ? "\"" + name->get() + "\"" : type_of(*kind)) + ")");
      return false;
    }
    e.kind = *k;
    const FaultKindSpec& spec = spec_of(*k);
    check_keys(spec);
    read_choice(spec, kKeyJoint, "joint", kJointNames, e.joint);
    read_choice(spec, kKeyLine, "line", kLineNames, e.line);
    for (const FaultIntegerKey& key : kFaultIntegers) {
      if (const toml::node* n = present(spec, key.bit, key.name)) {
        read_integer(*n, key, e);
      }
    }
    for (const FaultNumberKey& key : kFaultNumbers) {
      if (const toml::node* n = present(spec, key.bit, key.name)) {
        if (auto v = number(*n)) {
          e.*key.field = *v * key.unit;
        } else {
          error(*n, key.name, "expected a number, got " + type_of(*n));
        }
      }
    }
    return errors_.size() == before;
  }

 private:
  static std::optional<double> number(const toml::node& n) { return config::toml_number(n); }

  static std::string type_of(const toml::node& n) { return std::string(config::toml_type_name(n)); }

  /// Every key of the element is one the kind takes.
  void check_keys(const FaultKindSpec& spec) {
    for (auto&& [key, value] : t_) {
      const std::string_view k = key.str();
      if (k == "time_s" || k == "kind" || bit_of(k) != 0) {
        if (k != "time_s" && k != "kind" && (spec.keys & bit_of(k)) == 0) {
          error(value, k,
                "not a key of kind \"" + std::string(spec.name) + "\" (its keys: " + keys_of(spec) +
                    ")");
        }
        continue;
      }
      error(value, k, "unknown key");
    }
  }

  static std::uint32_t bit_of(std::string_view k) {
    if (k == "joint") {
      return kKeyJoint;
    }
    if (k == "line") {
      return kKeyLine;
    }
    for (const FaultIntegerKey& key : kFaultIntegers) {
      if (key.name == k) {
        return key.bit;
      }
    }
    for (const FaultNumberKey& key : kFaultNumbers) {
      if (key.name == k) {
        return key.bit;
      }
    }
    return 0;
  }

  /// The node of a key the kind takes, or null; a missing required key is reported.
  const toml::node* present(const FaultKindSpec& spec, std::uint32_t bit, std::string_view key) {
    if ((spec.keys & bit) == 0) {
      return nullptr;
    }
    const toml::node* n = t_.get(key);
    if (n == nullptr && (spec.required & bit) != 0) {
      error(t_, key, "missing key (kind \"" + std::string(spec.name) + "\" needs it)");
    }
    return n;
  }

  template <class E, std::size_t N>
  void read_choice(const FaultKindSpec& spec, std::uint32_t bit, std::string_view key,
                   const std::array<std::string_view, N>& names, E& field) {
    const toml::node* n = present(spec, bit, key);
    if (n == nullptr) {
      return;
    }
    const auto* s = n->as_string();
    for (std::size_t i = 0; s != nullptr && i < N; ++i) {
      if (names[i] == s->get()) {
        field = static_cast<E>(i);
        return;
      }
    }
    error(*n, key,
          "must be one of " + quoted_list(names) + " (got " +
              (s != nullptr ? "\"" + s->get() + "\"" : type_of(*n)) + ")");
  }

  void read_integer(const toml::node& n, const FaultIntegerKey& key, FaultEvent& e) {
    const auto* i = n.as_integer();
    if (i == nullptr) {
      error(n, key.name, "expected an integer, got " + type_of(n));
    } else if (i->get() < key.lo || i->get() > key.hi) {
      error(n, key.name,
            "must be in [" + std::to_string(key.lo) + ", " + std::to_string(key.hi) + "] (got " +
                std::to_string(i->get()) + ")");
    } else {
      key.set(e, i->get());
    }
  }

  void error(const toml::node& n, std::string_view key, const std::string& reason) {
    errors_.push_back(path_ + "." + std::string(key) + " (line " +
                      std::to_string(n.source().begin.line) + "): " + reason);
  }

  const toml::table& t_;
  std::string path_;
  std::vector<std::string>& errors_;
};

std::string line_of(const toml::node& n) {
  return " (line " + std::to_string(n.source().begin.line) + ")";
}

}  // namespace

void read_faults(const toml::table& root, FaultSchedule& schedule,
                 std::vector<std::string>& errors) {
  const toml::node* f = root.get("faults");
  if (f == nullptr) {
    return;
  }
  const toml::table* t = f->as_table();
  if (t == nullptr) {
    errors.push_back("faults" + line_of(*f) + ": expected a table");
    return;
  }
  for (auto&& [key, value] : *t) {
    if (key.str() != "event") {
      errors.push_back("faults." + std::string(key.str()) + line_of(value) + ": unknown key");
    }
  }
  const toml::node* ev = t->get("event");
  if (ev == nullptr) {
    return;
  }
  const toml::array* a = ev->as_array();
  if (a == nullptr) {
    errors.push_back("faults.event" + line_of(*ev) + ": expected an array of tables");
    return;
  }
  if (a->size() > kMaxFaultEvents) {
    errors.push_back("faults.event" + line_of(*ev) + ": at most " +
                     std::to_string(kMaxFaultEvents) + " events (got " + std::to_string(a->size()) +
                     ")");
    return;
  }
  FaultSchedule out;
  out.events.resize(a->size());
  bool ok = true;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const std::string path = "faults.event[" + std::to_string(i) + "]";
    const toml::table* e = (*a)[i].as_table();
    if (e == nullptr) {
      errors.push_back(path + line_of((*a)[i]) + ": expected a table");
      ok = false;
      continue;
    }
    ok = EventReader(*e, path, errors).read(out.events[i]) && ok;
  }
  if (ok) {
    schedule = std::move(out);
  }
}

std::string write_faults(const FaultSchedule& schedule) {
  std::string out;
  for (const FaultEvent& e : schedule.events) {
    out += "\n[[faults.event]]\ntime_s = " + config::format_double(e.time_s) + "\nkind = \"" +
           std::string(to_string(e.kind)) + "\"\n";
    for_each_value(e, [&out](std::string_view key, const std::string& value) {
      out.append(key).append(" = ").append(value).append("\n");
    });
  }
  return out;
}

}  // namespace gimbal::sim::detail
