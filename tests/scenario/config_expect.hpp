// What the config tests ask of a refused document (internal to tests/scenario): its error
// text, whether one of its lines is about a key, and a table of (document, key, reason) cases.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "gimbal/scenario/config.hpp"

namespace gimbal::sim::testing {

// The error of loading `doc`, which must fail.
inline std::string error_of(const std::string& doc) {
  const auto r = load_config_string(doc);
  EXPECT_FALSE(r.has_value()) << doc;
  return r.has_value() ? std::string() : r.error();
}

// Whether one line of `errors` is about `key` (it starts with the key, then ':' or a line
// number) and gives `reason`.
inline bool reports(const std::string& errors, const std::string& key, const std::string& reason) {
  std::size_t start = 0;
  while (start <= errors.size()) {
    std::size_t end = errors.find('\n', start);
    end = end == std::string::npos ? errors.size() : end;
    const std::string line = errors.substr(start, end - start);
    if (line.starts_with(key + ":") || line.starts_with(key + " (line ")) {
      if (line.find(reason) != std::string::npos) {
        return true;
      }
    }
    start = end + 1;
  }
  return false;
}

struct RangeCase {
  const char* doc;
  const char* key;
  const char* reason;
};

}  // namespace gimbal::sim::testing

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)
