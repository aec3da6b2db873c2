// The parameter store on emulated flash (firmware/store, platform/sim/flash;
// docs/firmware/store.md): records, the newest whole one, corrupt and missing slots, and a
// power cut at every byte of a save.
#include "gimbal/firmware/store/param_store.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <string_view>
#include <vector>

#include "gimbal/firmware/store/crc32.hpp"
#include "gimbal/platform/sim/flash_slots.hpp"

namespace gimbal::fw {
namespace {

using Payload = std::vector<std::uint8_t>;

Payload payload_of(std::uint8_t seed, std::size_t n) {
  Payload p(n);
  for (std::size_t i = 0; i < n; ++i) {
    p[i] = static_cast<std::uint8_t>(seed * 31U + i * 7U);
  }
  return p;
}

struct Loaded {
  StoreLoad info;
  Payload payload;
};

Loaded load_from(hal::NvSlots& slots) {
  std::vector<std::uint8_t> scratch(slots.capacity());
  Payload out(1024);
  ParamStore store(slots);
  auto r = store.load(scratch, out);
  EXPECT_TRUE(r.has_value());
  Loaded l{r ? *r : StoreLoad{}, {}};
  out.resize(l.info.length);
  l.payload = out;
  return l;
}

std::uint32_t save_to(hal::NvSlots& slots, const Payload& p, std::uint16_t schema = 3) {
  std::vector<std::uint8_t> scratch(slots.capacity());
  ParamStore store(slots);
  auto r = store.save(schema, p, scratch);
  EXPECT_TRUE(r.has_value());
  return r ? *r : 0U;
}

TEST(Crc32, IsTheIeeeCheckValue) {
  constexpr std::string_view kCheck = "123456789";
  const std::span<const std::uint8_t> b(reinterpret_cast<const std::uint8_t*>(kCheck.data()),
                                        kCheck.size());
  EXPECT_EQ(crc32(b), 0xCBF43926U);
  EXPECT_EQ(crc32(b.subspan(4), crc32(b.first(4))), 0xCBF43926U);  // in pieces
}

TEST(ParamStore, AnEmptyStoreLoadsNothingAndSaysSo) {
  sim::FlashSlots flash;
  const Loaded l = load_from(flash);
  EXPECT_FALSE(l.info.loaded);
  EXPECT_EQ(l.info.slots[0], SlotState::kEmpty);
  EXPECT_EQ(l.info.slots[1], SlotState::kEmpty);
}

TEST(ParamStore, SavesAlternateSlotsAndTheNewestLoads) {
  sim::FlashSlots flash;
  EXPECT_EQ(save_to(flash, payload_of(1, 100)), 1U);
  EXPECT_EQ(save_to(flash, payload_of(2, 120)), 2U);
  EXPECT_EQ(save_to(flash, payload_of(3, 80), 4), 3U);
  const Loaded l = load_from(flash);
  ASSERT_TRUE(l.info.loaded);
  EXPECT_EQ(l.info.sequence, 3U);
  EXPECT_EQ(l.info.slot, 0U);  // 1 -> A, 2 -> B, 3 -> A
  EXPECT_EQ(l.info.schema_version, 4U);
  EXPECT_EQ(l.payload, payload_of(3, 80));
  EXPECT_EQ(l.info.slots[1], SlotState::kValid);
}

TEST(ParamStore, ACorruptSlotIsReportedAndTheOtherLoads) {
  sim::FlashSlots flash;
  (void)save_to(flash, payload_of(1, 100));
  (void)save_to(flash, payload_of(2, 100));        // slot B, the newest
  flash.corrupt(1, kStoreHeaderBytes + 10, 0x04);  // one bit of B's payload
  Loaded l = load_from(flash);
  ASSERT_TRUE(l.info.loaded);
  EXPECT_EQ(l.info.slots[1], SlotState::kCorrupt);
  EXPECT_EQ(l.payload, payload_of(1, 100));
  // The next save goes over the corrupt slot, not over the one that loads.
  EXPECT_EQ(save_to(flash, payload_of(3, 100)), 2U);
  l = load_from(flash);
  EXPECT_EQ(l.info.slot, 1U);
  EXPECT_EQ(l.payload, payload_of(3, 100));
  // Both corrupt: nothing loads, both reported.
  flash.corrupt(0, 2, 0x80);
  flash.corrupt(1, 21, 0x01);
  l = load_from(flash);
  EXPECT_FALSE(l.info.loaded);
  EXPECT_EQ(l.info.slots[0], SlotState::kCorrupt);
  EXPECT_EQ(l.info.slots[1], SlotState::kCorrupt);
}

TEST(ParamStore, SequenceNumbersCompareAcrossTheirWrap) {
  EXPECT_TRUE(sequence_newer(1U, 0xFFFFFFFFU));
  EXPECT_FALSE(sequence_newer(0xFFFFFFFFU, 1U));
  EXPECT_TRUE(sequence_newer(5U, 4U));
  EXPECT_FALSE(sequence_newer(4U, 4U));
}

TEST(ParamStore, RecordsThatDoNotFitAreRefusedOrReported) {
  sim::FlashSlots flash;
  std::vector<std::uint8_t> scratch(flash.capacity());
  ParamStore store(flash);
  const Payload big(flash.capacity() - kStoreHeaderBytes + 1);
  EXPECT_EQ(store.save(1, big, scratch).error(), hal::Error::kInvalidArgument);
  std::vector<std::uint8_t> small_scratch(16);
  EXPECT_EQ(store.save(1, payload_of(1, 8), small_scratch).error(), hal::Error::kInvalidArgument);
  // A record larger than the caller's buffer: reported, not loaded, not overrun.
  (void)save_to(flash, payload_of(1, 600));
  Payload out(100);
  auto r = store.load(scratch, out);
  ASSERT_TRUE(r.has_value());
  EXPECT_FALSE(r->loaded);
  EXPECT_EQ(r->slots[0], SlotState::kTooLarge);
}

// A power cut at every byte a save changes (the sector's erase, then the record and its length
// word): after it, the store loads the old set or the new one, whole, never anything else, and
// the new one only once every byte of it is programmed. Over slot A holding an older record
// and B the newest, so the cut save rewrites A.
TEST(ParamStore, APowerCutAtEveryByteLeavesTheOldSetOrTheNew) {
  const Payload older = payload_of(1, 300);
  const Payload old_set = payload_of(2, 310);
  const Payload new_set = payload_of(3, 290);
  sim::FlashSlots before;
  (void)save_to(before, older);
  (void)save_to(before, old_set);
  sim::FlashSlots probe = before;
  (void)save_to(probe, new_set);
  const std::uint64_t bytes = probe.bytes_changed() - before.bytes_changed();
  ASSERT_EQ(bytes, sim::FlashSlots::kSectorBytes + kStoreHeaderBytes + new_set.size() + 4);
  std::uint64_t cuts = 0;
  std::uint64_t old_loaded = 0;
  std::uint64_t new_loaded = 0;
  for (std::uint64_t cut = 0; cut <= bytes; ++cut) {
    sim::FlashSlots flash = before;
    flash.cut_after(cut);
    std::vector<std::uint8_t> scratch(flash.capacity());
    ParamStore store(flash);
    const auto saved = store.save(3, new_set, scratch);
    EXPECT_EQ(saved.has_value(), cut == bytes) << cut;
    flash.no_cut();  // the reboot
    const Loaded l = load_from(flash);
    ++cuts;
    ASSERT_TRUE(l.info.loaded) << "cut after " << cut << " bytes";
    if (l.info.sequence == 3U) {
      ASSERT_EQ(l.payload, new_set) << cut;
      ++new_loaded;
    } else {
      ASSERT_EQ(l.info.sequence, 2U) << cut;
      ASSERT_EQ(l.payload, old_set) << cut;
      ++old_loaded;
    }
  }
  std::printf(
      "power cuts tried: %llu (every byte of the save), old set after %llu, new after %llu\n",
      static_cast<unsigned long long>(cuts), static_cast<unsigned long long>(old_loaded),
      static_cast<unsigned long long>(new_loaded));
  EXPECT_EQ(cuts, bytes + 1);
  // The new set loads once its record is whole: from the last payload byte on (the length
  // word is read as the data area until then), never before.
  EXPECT_EQ(new_loaded, 5U);
}

}  // namespace
}  // namespace gimbal::fw
