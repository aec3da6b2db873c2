// DtgDriver against a bus that answers mostly right and often wrong, at random (seeded): the
// driver's invariants hold over many polls. This is the GCC-built counterpart of the fuzz
// target, which cannot build the driver under clang 14 (see fuzz/dtg/CMakeLists.txt).
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <random>

#include "gimbal/drivers/dtg/dtg_driver.hpp"
#include "gimbal/drivers/dtg/dtg_frame.hpp"

namespace gimbal::drivers::dtg {
namespace {

using Bytes = std::array<std::uint8_t, kFrameBytes>;

class RandomBus final : public hal::SpiDevice {
 public:
  explicit RandomBus(std::uint32_t seed) : rng_(seed) {}
  Bytes last_rx{};
  int transfers_this_poll = 0;

 private:
  hal::Status DoConfigure(const hal::SpiConfig&) override { return {}; }
  hal::Status DoTransfer(std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx) override {
    ++transfers_this_poll;
    std::uniform_int_distribution<int> pct(0, 99);
    if (pct(rng_) < 2) {
      return std::unexpected(hal::Error::kIo);
    }
    DataFrame f = reply_;
    const int roll = pct(rng_);
    f.status = static_cast<std::uint16_t>(status::kMarker | status::kRunning | status::kDataValid);
    if (roll < 5) {
      f.status = static_cast<std::uint16_t>(f.status ^ (1U << (rng_() % 16U)));
    }
    counter_ = static_cast<std::uint16_t>(counter_ + (roll < 8 ? rng_() % 3U : 1U));
    f.counter = counter_;
    f.dtheta_y_lsb = static_cast<std::int32_t>(rng_());
    f.dtheta_z_lsb = static_cast<std::int32_t>(rng_());
    Bytes out{};
    encode_data_frame(f, out);
    if (roll >= 90 && roll < 94) {
      out[rng_() % kFrameBytes] ^= static_cast<std::uint8_t>(1U << (rng_() % 8U));
    } else if (roll >= 94 && roll < 96) {
      out.fill(roll == 94 ? 0x00 : 0xFF);
    } else if (roll >= 96) {
      for (std::uint8_t& b : out) {
        b = static_cast<std::uint8_t>(rng_());
      }
    }
    std::copy(out.begin(), out.end(), rx.begin());
    last_rx = out;
    // Echo the command as a well-behaved device would, with the driver's default config.
    const DecodedCommand d = decode_command(tx.first<kFrameBytes>());
    reply_ = DataFrame{};
    reply_.reply_cmd = static_cast<std::uint8_t>(d.command.cmd);
    reply_.reply_reg = d.command.reg;
    reply_.reply_value = d.command.value;
    if (d.command.cmd == Cmd::kReadReg) {
      reply_.reply_value = d.command.reg == 0 ? kWhoAmIValue : std::uint16_t{2};
    }
    return {};
  }
  std::mt19937 rng_;
  DataFrame reply_{};
  std::uint16_t counter_ = 0;
};

TEST(DtgDriverRandomBus, InvariantsHoldOverManyPolls) {
  for (std::uint32_t seed : {1U, 2U, 3U}) {
    SCOPED_TRACE(seed);
    RandomBus bus(seed);
    DtgDriver driver(bus, DtgDriverConfig{});
    std::uint64_t t = 0;
    std::uint32_t valid = 0;
    DtgHealth prev{};
    for (int i = 0; i < 50'000; ++i) {
      bus.transfers_this_poll = 0;
      const DtgSample before = driver.last_good();
      t += 500'000;
      const DtgSample s = driver.poll(t);
      ASSERT_LE(bus.transfers_this_poll, 1);
      const DtgHealth& h = driver.health();
      ASSERT_GE(h.good_samples, prev.good_samples);
      ASSERT_GE(h.crc_errors, prev.crc_errors);
      ASSERT_GE(h.resets, prev.resets);
      prev = h;
      if (!s.valid) {
        ASSERT_EQ(driver.last_good().counter, before.counter);
        ASSERT_EQ(driver.last_good().time_ns, before.time_ns);
        continue;
      }
      ++valid;
      // A valid sample only ever comes from a frame that passes every check.
      ASSERT_EQ(check_data_frame(bus.last_rx), FrameCheck::kOk);
      const DataFrame f = decode_data_frame(bus.last_rx);
      ASSERT_NE(f.status & status::kDataValid, 0U);
      ASSERT_EQ(f.status & status::kSampleErrors, 0U);
      ASSERT_EQ(s.counter, f.counter);
      ASSERT_DOUBLE_EQ(s.dtheta_y_rad, dtheta_rad(f.dtheta_y_lsb));
      ASSERT_EQ(driver.last_good().time_ns, t);
    }
    EXPECT_GT(valid, 10'000U);  // the driver does get into run and stays there mostly
    EXPECT_GT(driver.health().resets, 0U);
  }
}

}  // namespace
}  // namespace gimbal::drivers::dtg
