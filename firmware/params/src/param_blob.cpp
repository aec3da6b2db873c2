#include "gimbal/firmware/params/param_blob.hpp"

#include <algorithm>
#include <bit>
#include <string_view>

#include "gimbal/hal/little_endian.hpp"

namespace gimbal::fw::params {

namespace {

BlobProblem problem(BlobError e, std::string_view key = {}) {
  BlobProblem p;
  p.error = e;
  const std::size_t n = std::min(key.size(), p.key.size() - 1);
  std::copy_n(key.data(), n, p.key.data());
  p.key[n] = '\0';
  return p;
}

using hal::get_le;
using hal::put_le;

}  // namespace

Result<std::size_t, BlobProblem> encode_changes(const FirmwareConfig& s,
                                                const FirmwareConfig& defaults,
                                                std::span<std::uint8_t> out) {
  std::array<double, kMaxParams> values{};
  std::array<double, kMaxParams> base{};
  read_all(s, values);
  read_all(defaults, base);
  if (out.size() < kBlobHeaderBytes) {
    return std::unexpected(problem(BlobError::kOverflow));
  }
  std::size_t at = kBlobHeaderBytes;
  std::uint16_t entries = 0;
  const std::uint16_t n = std::min<std::uint16_t>(param_count(), kMaxParams);
  for (std::uint16_t id = 0; id < n; ++id) {
    if (values[id] == base[id]) {
      continue;
    }
    const auto info = describe(s, id);
    if (!info) {
      continue;
    }
    const std::string_view name = info->name_view();
    if (at + 1 + name.size() + 8 > out.size()) {
      return std::unexpected(problem(BlobError::kOverflow, name));
    }
    out[at] = static_cast<std::uint8_t>(name.size());
    std::copy(name.begin(), name.end(), out.begin() + static_cast<std::ptrdiff_t>(at + 1));
    put_le(out, at + 1 + name.size(), std::bit_cast<std::uint64_t>(values[id]), 8);
    at += 1 + name.size() + 8;
    ++entries;
  }
  out[0] = kBlobFormat;
  put_le(out, 1, schema_hash(), 4);
  put_le(out, 5, entries, 2);
  return at;
}

Result<std::uint16_t, BlobProblem> apply_blob(std::span<const std::uint8_t> blob,
                                              FirmwareConfig& s) {
  if (blob.size() < kBlobHeaderBytes || blob[0] != kBlobFormat) {
    return std::unexpected(problem(BlobError::kMalformed));
  }
  const auto entries = static_cast<std::uint16_t>(get_le(blob, 5, 2));
  std::array<bool, kMaxParams> seen{};
  std::size_t at = kBlobHeaderBytes;
  for (std::uint16_t e = 0; e < entries; ++e) {
    if (at >= blob.size()) {
      return std::unexpected(problem(BlobError::kMalformed));
    }
    const std::size_t len = blob[at];
    if (len == 0 || len >= kNameCapacity || at + 1 + len + 8 > blob.size()) {
      return std::unexpected(problem(BlobError::kMalformed));
    }
    const std::string_view name(reinterpret_cast<const char*>(blob.data() + at + 1), len);
    const double value = std::bit_cast<double>(get_le(blob, at + 1 + len, 8));
    at += 1 + len + 8;
    const auto id = find(name);
    if (!id || *id >= seen.size()) {
      return std::unexpected(problem(BlobError::kUnknownKey, name));
    }
    if (seen[*id]) {
      return std::unexpected(problem(BlobError::kDuplicate, name));
    }
    seen[*id] = true;
    if (!set(s, *id, value)) {
      return std::unexpected(problem(BlobError::kBadValue, name));
    }
  }
  if (at != blob.size()) {
    return std::unexpected(problem(BlobError::kMalformed));
  }
  return entries;
}

}  // namespace gimbal::fw::params
