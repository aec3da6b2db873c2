// The checks the hal interfaces make themselves, before any platform sees a call.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "gimbal/hal/can_bus.hpp"
#include "gimbal/hal/spi_device.hpp"
#include "gimbal/hal/torque_output.hpp"

namespace gimbal::hal {
namespace {

class FakeTorque final : public TorqueOutput {
 public:
  bool fail_next = false;
  TorqueCommand last{};

 private:
  Status DoEnable(bool /*on*/) override { return {}; }
  Status DoCommand(const TorqueCommand& c) override {
    last = c;
    if (fail_next) {
      return std::unexpected(Error::kIo);
    }
    return {};
  }
};

TEST(TorqueOutputContract, CommandsAreRefusedUntilEnabledAndClampedToTheLimits) {
  FakeTorque t;
  ASSERT_TRUE(t.set_limits(2.0, 1.0));
  EXPECT_EQ(t.command({0.5, 0.5}).error(), Error::kNotConfigured);
  ASSERT_TRUE(t.enable(true));
  ASSERT_TRUE(t.command({5.0, -3.0}));
  EXPECT_EQ(t.last.tau_a_N_m, 2.0);
  EXPECT_EQ(t.last.tau_e_N_m, -1.0);
  EXPECT_EQ(t.counters().clamped, 1U);
}

TEST(TorqueOutputContract, NonFiniteTorqueZeroesTheOutputs) {
  FakeTorque t;
  ASSERT_TRUE(t.set_limits(2.0, 1.0));
  ASSERT_TRUE(t.enable(true));
  ASSERT_TRUE(t.command({1.0, 0.5}));
  EXPECT_EQ(t.command({std::nan(""), 0.5}).error(), Error::kInvalidArgument);
  EXPECT_EQ(t.last.tau_a_N_m, 0.0);
  EXPECT_EQ(t.last.tau_e_N_m, 0.0);
  EXPECT_EQ(t.counters().rejected, 1U);
}

TEST(TorqueOutputContract, AFailedWriteDisablesTheOutputs) {
  FakeTorque t;
  ASSERT_TRUE(t.set_limits(2.0, 1.0));
  ASSERT_TRUE(t.enable(true));
  t.fail_next = true;
  EXPECT_EQ(t.command({1.0, 0.5}).error(), Error::kIo);
  EXPECT_FALSE(t.enabled());
  t.fail_next = false;
  EXPECT_EQ(t.command({1.0, 0.5}).error(), Error::kNotConfigured);
}

TEST(TorqueOutputContract, CommandedIsTheClampedTorqueWrittenAndZeroOtherwise) {
  FakeTorque t;
  ASSERT_TRUE(t.set_limits(2.0, 1.0));
  EXPECT_EQ(t.commanded().tau_a_N_m, 0.0);
  ASSERT_TRUE(t.enable(true));
  ASSERT_TRUE(t.command({5.0, -0.5}));
  EXPECT_EQ(t.commanded().tau_a_N_m, 2.0);
  EXPECT_EQ(t.commanded().tau_e_N_m, -0.5);
  EXPECT_FALSE(t.command({std::nan(""), 0.5}));  // rejected: zero
  EXPECT_EQ(t.commanded().tau_a_N_m, 0.0);
  ASSERT_TRUE(t.command({1.0, 0.25}));
  t.fail_next = true;
  EXPECT_FALSE(t.command({1.5, 0.5}));  // failed write: disabled, zero
  EXPECT_EQ(t.commanded().tau_a_N_m, 0.0);
  t.fail_next = false;
  ASSERT_TRUE(t.enable(true));
  ASSERT_TRUE(t.command({1.0, 0.25}));
  ASSERT_TRUE(t.enable(false));  // disabled: zero
  EXPECT_EQ(t.commanded().tau_a_N_m, 0.0);
  EXPECT_EQ(t.commanded().tau_e_N_m, 0.0);
}

TEST(TorqueOutputContract, LimitsMustBeFiniteAndPositive) {
  FakeTorque t;
  EXPECT_FALSE(t.set_limits(0.0, 1.0));
  EXPECT_FALSE(t.set_limits(1.0, INFINITY));
}

class FakeSpi final : public SpiDevice {
  Status DoConfigure(const SpiConfig& /*c*/) override { return {}; }
  Status DoTransfer(std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx) override {
    std::copy(tx.begin(), tx.end(), rx.begin());
    return {};
  }
};

TEST(SpiDeviceContract, BadConfigAndBadFramesAreRefused) {
  FakeSpi spi;
  std::array<std::uint8_t, 4> tx{1, 2, 3, 4};
  std::array<std::uint8_t, 4> rx{};
  EXPECT_EQ(spi.transfer(tx, rx).error(), Error::kNotConfigured);
  EXPECT_EQ(spi.configure({4, 1'000'000, 8}).error(), Error::kInvalidArgument);
  EXPECT_EQ(spi.configure({0, 0, 8}).error(), Error::kInvalidArgument);
  ASSERT_TRUE(spi.configure({3, 4'000'000, 8}));
  std::array<std::uint8_t, 3> short_rx{};
  EXPECT_EQ(spi.transfer(tx, short_rx).error(), Error::kInvalidArgument);
  ASSERT_TRUE(spi.transfer(tx, rx));
  EXPECT_EQ(rx, tx);
  EXPECT_EQ(spi.counters().transfers, 1U);
}

class NullCan final : public CanBus {
 public:
  int sent = 0;

 private:
  Status DoSend(const CanFrame& /*f*/) override {
    ++sent;
    return {};
  }
  gimbal::Result<CanFrame, Error> DoReceive() override {
    return std::unexpected(Error::kWouldBlock);
  }
  Status DoSetFilters(std::span<const CanFilter> /*f*/) override { return {}; }
  [[nodiscard]] BusState DoState() const override { return BusState::kErrorActive; }
  [[nodiscard]] CanCounters DoCounters() const override { return {}; }
  Status DoRecover() override { return {}; }
};

TEST(CanBusContract, OversizedFramesAndTooManyFiltersNeverReachThePlatform) {
  NullCan can;
  CanFrame f;
  f.dlc = 9;
  EXPECT_EQ(can.send(f).error(), Error::kInvalidArgument);
  f.dlc = 8;
  f.id = 0x800;  // 12 bits in an 11-bit frame
  EXPECT_EQ(can.send(f).error(), Error::kInvalidArgument);
  f.extended = true;
  EXPECT_TRUE(can.send(f));
  EXPECT_EQ(can.sent, 1);
  std::array<CanFilter, CanBus::kMaxFilters + 1> filters{};
  EXPECT_EQ(can.set_filters(filters).error(), Error::kInvalidArgument);
}

}  // namespace
}  // namespace gimbal::hal
