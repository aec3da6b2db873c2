#include "gimbal/firmware/store/param_store.hpp"

#include <algorithm>

#include "gimbal/firmware/store/crc32.hpp"
#include "gimbal/hal/little_endian.hpp"

namespace gimbal::fw {

namespace {

std::uint32_t get_u32(std::span<const std::uint8_t> b, std::size_t at) {
  return static_cast<std::uint32_t>(hal::get_le(b, at, 4));
}

std::uint16_t get_u16(std::span<const std::uint8_t> b, std::size_t at) {
  return static_cast<std::uint16_t>(hal::get_le(b, at, 2));
}

void put_u32(std::span<std::uint8_t> b, std::size_t at, std::uint32_t v) {
  hal::put_le(b, at, v, 4);
}

void put_u16(std::span<std::uint8_t> b, std::size_t at, std::uint16_t v) {
  hal::put_le(b, at, v, 2);
}

}  // namespace

std::optional<std::size_t> ParamStore::newest(const Records& rec) {
  const bool a = rec[0].state == SlotState::kValid;
  const bool b = rec[1].state == SlotState::kValid;
  if (!a && !b) {
    return std::nullopt;
  }
  return !a ? 1 : (!b ? 0 : (sequence_newer(rec[1].sequence, rec[0].sequence) ? 1 : 0));
}

const char* to_string(SlotState s) {
  switch (s) {
    case SlotState::kEmpty:
      return "empty";
    case SlotState::kValid:
      return "valid";
    case SlotState::kCorrupt:
      return "corrupt";
    case SlotState::kOtherFormat:
      return "another format";
    case SlotState::kTooLarge:
      return "too large";
    case SlotState::kUnreadable:
      return "unreadable";
  }
  return "?";
}

ParamStore::SlotRecord ParamStore::inspect(std::size_t slot, std::span<std::uint8_t> scratch,
                                           std::size_t max_payload) {
  SlotRecord r;
  const auto n = slots_.read(slot, scratch);
  if (!n) {
    r.state = SlotState::kUnreadable;
    return r;
  }
  const std::span<const std::uint8_t> b = scratch.first(*n);
  if (b.empty() || std::all_of(b.begin(), b.end(), [](std::uint8_t x) { return x == 0xFF; })) {
    return r;  // never written, or erased flash
  }
  if (b.size() < kStoreHeaderBytes || get_u32(b, 0) != kStoreMagic ||
      get_u32(b, 20) != crc32(b.first(20))) {
    r.state = SlotState::kCorrupt;
    return r;
  }
  if (get_u16(b, 4) != kStoreFormat) {
    r.state = SlotState::kOtherFormat;
    return r;
  }
  const std::uint32_t length = get_u32(b, 12);
  if (length > b.size() - kStoreHeaderBytes ||
      get_u32(b, 16) != crc32(b.subspan(kStoreHeaderBytes, length))) {
    r.state = SlotState::kCorrupt;
    return r;
  }
  if (length > max_payload) {
    r.state = SlotState::kTooLarge;
    return r;
  }
  r.state = SlotState::kValid;
  r.sequence = get_u32(b, 8);
  r.schema_version = get_u16(b, 6);
  r.length = length;
  return r;
}

Result<StoreLoad, hal::Error> ParamStore::load(std::span<std::uint8_t> scratch,
                                               std::span<std::uint8_t> payload_out) {
  if (scratch.size() < slots_.capacity()) {
    return std::unexpected(hal::Error::kInvalidArgument);
  }
  StoreLoad out;
  Records rec{};
  for (std::size_t s = 0; s < rec.size(); ++s) {
    rec[s] = inspect(s, scratch, payload_out.size());
    out.slots[s] = rec[s].state;
  }
  const std::optional<std::size_t> found = newest(rec);
  if (!found) {
    return out;
  }
  const std::size_t pick = *found;
  // Read the chosen slot again (scratch holds the last one read) and copy its payload.
  const SlotRecord again = inspect(pick, scratch, payload_out.size());
  if (again.state != SlotState::kValid || again.sequence != rec[pick].sequence) {
    out.slots[pick] = again.state;  // it changed under us: report it, load nothing
    return out;
  }
  std::copy_n(scratch.begin() + kStoreHeaderBytes, again.length, payload_out.begin());
  out.loaded = true;
  out.slot = pick;
  out.sequence = again.sequence;
  out.schema_version = again.schema_version;
  out.length = again.length;
  return out;
}

Result<std::uint32_t, hal::Error> ParamStore::save(std::uint16_t schema_version,
                                                   std::span<const std::uint8_t> payload,
                                                   std::span<std::uint8_t> scratch) {
  const std::size_t bytes = kStoreHeaderBytes + payload.size();
  if (scratch.size() < slots_.capacity() || bytes > slots_.capacity()) {
    return std::unexpected(hal::Error::kInvalidArgument);
  }
  Records rec{};
  for (std::size_t s = 0; s < rec.size(); ++s) {
    rec[s] = inspect(s, scratch, slots_.capacity());
  }
  const std::optional<std::size_t> found = newest(rec);
  const std::size_t target = found ? 1 - *found : 0;
  const std::uint32_t sequence = found ? rec[*found].sequence + 1U : 1U;
  const std::span<std::uint8_t> r = scratch.first(bytes);
  put_u32(r, 0, kStoreMagic);
  put_u16(r, 4, kStoreFormat);
  put_u16(r, 6, schema_version);
  put_u32(r, 8, sequence);
  put_u32(r, 12, static_cast<std::uint32_t>(payload.size()));
  put_u32(r, 16, crc32(payload));
  put_u32(r, 20, crc32(r.first(20)));
  std::copy(payload.begin(), payload.end(), r.begin() + kStoreHeaderBytes);
  if (auto w = slots_.write(target, r); !w) {
    return std::unexpected(w.error());
  }
  return sequence;
}

}  // namespace gimbal::fw
