// The persistent parameter store (issue 16, deliverable 3; docs/firmware/store.md): a payload
// (the caller's parameter set) kept in two slots of a hal::NvSlots, so that a power cut during
// a save leaves the old set or the new one, never a mix.
//
// A record in a slot, little-endian:
//    0  u32  magic "GMBS" (0x53424D47)
//    4  u16  format version (kStoreFormat)
//    6  u16  schema version (the caller's: which parameter schema the payload follows)
//    8  u32  sequence number
//   12  u32  payload length
//   16  u32  CRC-32 of the payload
//   20  u32  CRC-32 of bytes 0..19
//   24  the payload
//
// load() reads both slots and takes the newest whole record: magic, format, both CRCs and the
// length must hold; of two, the newer sequence in serial-number order ((a - b) mod 2^32 below
// 2^31). Each slot's state is reported (empty, valid, corrupt, another format, too large for
// the caller's buffer, unreadable); no valid record is `loaded = false`, and the caller runs
// on its defaults with a health flag. save() writes the next sequence into the slot that does
// not hold the newest valid record (A when neither does), so the newest is never the one being
// rewritten. Nothing here allocates; the caller gives the scratch buffer (one slot's capacity).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "gimbal/hal/nv_slots.hpp"
#include "gimbal/hal/result.hpp"
#include "gimbal/hal/status.hpp"

namespace gimbal::fw {

inline constexpr std::uint32_t kStoreMagic = 0x53424D47U;  // "GMBS" little-endian
inline constexpr std::uint16_t kStoreFormat = 1;
inline constexpr std::size_t kStoreHeaderBytes = 24;

enum class SlotState : std::uint8_t {
  kEmpty,        ///< never written, or erased
  kValid,        ///< a whole record
  kCorrupt,      ///< bytes that are not a whole record (a cut write, a flipped bit)
  kOtherFormat,  ///< a whole header of another format version
  kTooLarge,     ///< a whole header whose payload does not fit the caller's buffer
  kUnreadable,   ///< the medium failed the read
};

[[nodiscard]] const char* to_string(SlotState s);

struct StoreLoad {
  bool loaded = false;  ///< a valid record was found (else: run on the defaults)
  std::size_t slot = 0;
  std::uint32_t sequence = 0;
  std::uint16_t schema_version = 0;
  std::size_t length = 0;  ///< payload bytes copied to the caller
  std::array<SlotState, hal::NvSlots::kSlots> slots{};
};

/// a is newer than b in serial-number order.
[[nodiscard]] constexpr bool sequence_newer(std::uint32_t a, std::uint32_t b) {
  return a != b && static_cast<std::uint32_t>(a - b) < 0x80000000U;
}

class ParamStore {
 public:
  explicit ParamStore(hal::NvSlots& slots) : slots_(slots) {}

  /// The newest valid payload into payload_out. kInvalidArgument: scratch smaller than a slot.
  [[nodiscard]] Result<StoreLoad, hal::Error> load(std::span<std::uint8_t> scratch,
                                                   std::span<std::uint8_t> payload_out);
  /// Saves payload as the next record; its sequence number. kInvalidArgument: scratch smaller
  /// than a slot, or a record longer than a slot; the medium's error otherwise (kIo: the write
  /// was cut, and load() then gives the old record).
  [[nodiscard]] Result<std::uint32_t, hal::Error> save(std::uint16_t schema_version,
                                                       std::span<const std::uint8_t> payload,
                                                       std::span<std::uint8_t> scratch);

 private:
  struct SlotRecord {
    SlotState state = SlotState::kEmpty;
    std::uint32_t sequence = 0;
    std::uint16_t schema_version = 0;
    std::size_t length = 0;
  };
  using Records = std::array<SlotRecord, hal::NvSlots::kSlots>;
  /// The slot of the newest valid record, if any.
  [[nodiscard]] static std::optional<std::size_t> newest(const Records& rec);
  /// Reads and checks one slot (its payload left at scratch[kStoreHeaderBytes...]).
  [[nodiscard]] SlotRecord inspect(std::size_t slot, std::span<std::uint8_t> scratch,
                                   std::size_t max_payload);

  hal::NvSlots& slots_;
};

}  // namespace gimbal::fw
