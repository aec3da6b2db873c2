// A firmware on a simulated board, ticked in lock-step by the tests (platform/sim/lockstep): the
// board's world is held until the firmware enables the amplifiers, then runs the scenario.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "gimbal/drivers/can/can_port.hpp"
#include "gimbal/drivers/can/codec.hpp"
#include "gimbal/drivers/can/receiver.hpp"
#include "gimbal/firmware/app/firmware.hpp"
#include "gimbal/lockstep/firmware_loop.hpp"
#include "gimbal/lockstep/sim_board.hpp"
#include "gimbal/platform/sim/sim_tick_waiter.hpp"

namespace gimbal::fw::testing {

/// The warm start's devices (FirmwareDevices::bias_store, wall_clock, store_writer).
struct WarmDevices {
  hal::NvSlots* bias_store = nullptr;
  hal::WallClock* wall_clock = nullptr;
  bool store_writer = false;
};

struct FirmwareOnBoard {
  std::unique_ptr<sim::lockstep::SimBoard> board;
  std::unique_ptr<sim::SimTickWaiter> waiter;
  std::unique_ptr<Firmware> firmware;
  drivers::can::HostTransmitter host_tx;
  drivers::can::HostReceiver host_rx;
  /// Every GMB_ParamRsp the host received, in order (a Get answers with two in one tick).
  std::vector<drivers::can::ParamRsp> param_responses;

  explicit FirmwareOnBoard(sim::SimConfig config = sim::default_config(),
                           void (*edit)(FirmwareConfig&) = nullptr, hal::NvSlots* store = nullptr,
                           WarmDevices warm = {}) {
    auto made = sim::lockstep::SimBoard::create(config);
    EXPECT_TRUE(made.has_value());
    board = std::move(*made);
    waiter = std::make_unique<sim::SimTickWaiter>(board->clock(), board.get());
    firmware = std::make_unique<Firmware>(FirmwareDevices{.dtg_spi = board->dtg_spi(),
                                                          .encoder_edges = board->encoder_edges(),
                                                          .can = board->gimbal_can(),
                                                          .torque = board->torque(),
                                                          .clock = board->clock(),
                                                          .store = store,
                                                          .bias_store = warm.bias_store,
                                                          .wall_clock = warm.wall_clock,
                                                          .store_writer = warm.store_writer});
    FirmwareConfig fc = sim::lockstep::firmware_config_for(config, *board);
    if (edit != nullptr) {
      edit(fc);
    }
    auto ok = firmware->start(fc, waiter->min_period_ns());
    EXPECT_TRUE(ok.has_value()) << firmware->problem().field << ": " << firmware->problem().message;
  }

  /// One scheduler tick (the world held until the amplifiers are enabled), then the host
  /// node's frames into host_rx.
  void tick() {
    auto r = firmware->scheduler().run_once(*waiter, board->clock());
    ASSERT_TRUE(r.has_value());
    if (!board->started() && board->torque().enabled()) {
      board->start_scenario(board->clock().time_ns());
    }
    (void)drivers::can::drain(
        board->host_can(), host_rx, 4096,
        [this](const hal::CanFrame& f, drivers::can::RxVerdict v) {
          if (f.id == drivers::can::ParamRsp::kId && drivers::can::is_accepted(v)) {
            param_responses.push_back(host_rx.latest<drivers::can::ParamRsp>().value);
          }
        });
  }
  void run_ticks(std::uint64_t n) {
    for (std::uint64_t i = 0; i < n; ++i) {
      tick();
    }
  }
  /// Ticks until the firmware is in `m` (at most max_ticks); true when it got there.
  bool run_until(Mode m, std::uint64_t max_ticks = 20000) {
    for (std::uint64_t i = 0; i < max_ticks; ++i) {
      if (firmware->mode() == m) {
        return true;
      }
      tick();
    }
    return firmware->mode() == m;
  }
  /// The CPU is away for ns before the next tick: the world (and the clock) move on while no
  /// task runs, so the next tick wakes that late.
  void stall(std::uint64_t ns) { board->advance_to(board->clock().time_ns() + ns); }
  template <class Msg>
  void send_from_host(const Msg& m) {
    ASSERT_TRUE(board->host_can().send(drivers::can::to_hal(host_tx.encode_next(m))).has_value());
  }
};

}  // namespace gimbal::fw::testing
