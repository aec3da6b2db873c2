// PendingWrite (firmware/store/pending_write.hpp): a task's save handed to the platform's writer.
#include "gimbal/firmware/store/pending_write.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>

#include "gimbal/platform/sim/flash_slots.hpp"

namespace gimbal::fw {
namespace {

TEST(PendingWrite, ARequestIsWrittenOnlyByTheWriterAndItsResultTakenOnce) {
  sim::FlashSlots slots;
  ParamStore store(slots);
  std::array<std::uint8_t, 16> payload{};
  std::array<std::uint8_t, sim::FlashSlots::kDataBytes> scratch{};
  PendingWrite w(payload);
  EXPECT_TRUE(w.idle());
  EXPECT_FALSE(w.service(store, scratch));  // nothing asked: nothing written
  EXPECT_FALSE(w.take_result().has_value());
  w.buffer()[0] = 0xAB;
  ASSERT_TRUE(w.request(7, 1));
  EXPECT_FALSE(w.idle());
  EXPECT_FALSE(w.request(7, 1));              // busy: refused
  EXPECT_FALSE(w.take_result().has_value());  // not written yet
  {
    std::array<std::uint8_t, 16> out{};
    const auto loaded = store.load(scratch, out);
    ASSERT_TRUE(loaded.has_value());
    EXPECT_FALSE(loaded->loaded);
  }
  EXPECT_TRUE(w.service(store, scratch));
  EXPECT_FALSE(w.service(store, scratch));  // once
  const auto r = w.take_result();
  ASSERT_TRUE(r.has_value());
  ASSERT_TRUE(r->has_value());
  EXPECT_TRUE(w.idle());
  EXPECT_FALSE(w.take_result().has_value());
  std::array<std::uint8_t, 16> out{};
  const auto loaded = store.load(scratch, out);
  ASSERT_TRUE(loaded.has_value() && loaded->loaded);
  EXPECT_EQ(loaded->schema_version, 7U);
  EXPECT_EQ(loaded->length, 1U);
  EXPECT_EQ(out[0], 0xAB);
}

TEST(PendingWrite, RefusesAnEmptyOrOverlongPayloadAndReportsTheMediumsError) {
  sim::FlashSlots slots;
  ParamStore store(slots);
  std::array<std::uint8_t, 16> payload{};
  std::array<std::uint8_t, 8> small_scratch{};  // smaller than a slot: the store refuses
  PendingWrite w(payload);
  EXPECT_FALSE(w.request(1, 0));
  EXPECT_FALSE(w.request(1, payload.size() + 1));
  EXPECT_TRUE(w.idle());
  ASSERT_TRUE(w.request(1, payload.size()));
  EXPECT_TRUE(w.service(store, small_scratch));
  const auto r = w.take_result();
  ASSERT_TRUE(r.has_value());
  ASSERT_FALSE(r->has_value());
  EXPECT_EQ(r->error(), hal::Error::kInvalidArgument);
  EXPECT_TRUE(w.idle());
}

}  // namespace
}  // namespace gimbal::fw
