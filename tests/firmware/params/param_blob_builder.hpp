// A saved parameter blob written by hand (param_blob.hpp's layout), for the tests that need a
// record this firmware did not write: another schema's keys, refused values, duplicates.
#pragma once

#include <bit>
#include <cstdint>
#include <string_view>
#include <utility>
#include <vector>

#include "gimbal/firmware/params/param_blob.hpp"

namespace gimbal::fw::params::testing {

inline std::vector<std::uint8_t> blob_of(
    const std::vector<std::pair<std::string_view, double>>& entries) {
  std::vector<std::uint8_t> b = {
      kBlobFormat, 0, 0, 0, 0, static_cast<std::uint8_t>(entries.size()), 0};
  for (const auto& [name, value] : entries) {
    b.push_back(static_cast<std::uint8_t>(name.size()));
    b.insert(b.end(), name.begin(), name.end());
    const auto bits = std::bit_cast<std::uint64_t>(value);
    for (int i = 0; i < 8; ++i) {
      b.push_back(static_cast<std::uint8_t>(bits >> (8 * i)));
    }
  }
  return b;
}

}  // namespace gimbal::fw::params::testing
