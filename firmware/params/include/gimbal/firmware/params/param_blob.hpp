// The saved parameter set (docs/firmware/parameters.md, "Saved"): the parameters that differ
// from the defaults, keyed by name, so that a set saved by another schema (keys added,
// removed or moved) loads by name, and a name this schema does not have is refused with the
// key named. Little-endian:
//    0  u8   blob format (kBlobFormat)
//    1  u32  schema_hash() of the writer (informative: the names decide)
//    5  u16  entries
//    7  per entry: u8 name length (1 .. kNameCapacity - 1), the name, f64 value (TOML unit)
// Portable: spans, no heap.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "gimbal/firmware/params/param_table.hpp"
#include "gimbal/hal/result.hpp"

namespace gimbal::fw::params {

inline constexpr std::uint8_t kBlobFormat = 1;
inline constexpr std::size_t kBlobHeaderBytes = 7;

enum class BlobError : std::uint8_t {
  kOverflow = 1,  ///< encode: the buffer is too small
  kMalformed,     ///< decode: truncated, a bad length, another format, bytes after the end
  kUnknownKey,    ///< decode: a name this schema does not have (key: the name)
  kBadValue,      ///< decode: the value is refused by the key's type or range (key: the name)
  kDuplicate,     ///< decode: a name twice (key: the name)
};

struct BlobProblem {
  BlobError error = BlobError::kMalformed;
  std::array<char, kNameCapacity> key{};  ///< NUL-terminated; empty for kOverflow/kMalformed
  [[nodiscard]] std::string_view key_view() const { return std::string_view(key.data()); }
};

/// The parameters of s that differ from defaults, into out; the bytes written.
[[nodiscard]] Result<std::size_t, BlobProblem> encode_changes(const FirmwareConfig& s,
                                                              const FirmwareConfig& defaults,
                                                              std::span<std::uint8_t> out);

/// Sets every entry of blob on s (as set() does: type and range); the entries applied. On a
/// problem the entries before it are already written: give a copy, and keep it only on
/// success.
[[nodiscard]] Result<std::uint16_t, BlobProblem> apply_blob(std::span<const std::uint8_t> blob,
                                                            FirmwareConfig& s);

}  // namespace gimbal::fw::params
