// SimInsNode: the host vehicle's INS on the CAN bus of a simulation. It takes sim::InsModel
// samples (platform/sim/models) and sends each as the DBC's four INS frames, back to back in
// identifier order (INS_Attitude1, INS_Attitude2, INS_Rates1, INS_Rates2; docs/protocols/
// can.md), through the drivers/can encoder side: its own rolling counter per message, E2E
// profile-11 CRC, and the sample's validity time as the 20-bit InsTimeTag.
//
// Time base: the validity time is put on the simulation's clock. InsSample::validity_time_s is
// scenario time; scenario t = 0 is the clock time scenario_epoch_ns, so the tag is
// (scenario_epoch_ns + validity_time_s * 1e9) / 1000 us, modulo 2^20. The INS is time-synced
// (TimeSynced set), as the protocol requires for fusion.
//
// Faults: on the bus (SimCanWire fault rules: drop, delay, corrupt, duplicate), and in the
// node itself: set_time_tag_lag_us() tags every frame older than its sample by the lag (stale
// time tags: the INS clock lags); freeze_counters() makes every message repeat the rolling
// counter it had when frozen, until unfrozen (then each goes on with the next value).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "gimbal/drivers/can/codec.hpp"
#include "gimbal/drivers/can/messages.hpp"
#include "gimbal/hal/can_bus.hpp"
#include "gimbal/hal/status.hpp"
#include "gimbal/scenario/sensors/ins_model.hpp"

namespace gimbal::sim {

struct SimInsNodeConfig {
  std::uint64_t scenario_epoch_ns = 0;  ///< clock time of scenario t = 0
  bool send_rates2 = true;              ///< INS_Rates2 (r) too
  // Status bits sent in INS_Attitude2.
  bool attitude_valid = true;
  bool heading_valid = true;
  bool rates_valid = true;
  bool time_synced = true;
  bool aligned = true;
  bool degraded = false;
};

struct SimInsNodeCounters {
  std::uint64_t samples = 0;        ///< samples given to send()
  std::uint64_t frames_sent = 0;    ///< frames the bus accepted
  std::uint64_t send_failures = 0;  ///< frames the bus refused (queue full, bus-off)
  std::uint64_t saturated = 0;      ///< signals the encoder saturated (Transmitter count)
};

using InsMessages =
    drivers::can::MessageList<drivers::can::InsAttitude1, drivers::can::InsAttitude2,
                              drivers::can::InsRates1, drivers::can::InsRates2>;

class SimInsNode {
 public:
  /// The bus must outlive the node.
  SimInsNode(hal::CanBus& bus, const SimInsNodeConfig& config);

  /// Sends the sample's frames. The first bus error is returned (the remaining frames of the
  /// sample are still tried); every refusal is counted.
  hal::Status send(const gimbal::sim::InsSample& sample);

  /// Validity time of a sample on the clock, in us (unwrapped).
  [[nodiscard]] std::uint64_t validity_time_us(const gimbal::sim::InsSample& sample) const;
  [[nodiscard]] const SimInsNodeCounters& counters() const { return counters_; }
  /// Stale time tags: each frame's tag is lag_us older than its sample's validity time.
  void set_time_tag_lag_us(std::uint64_t lag_us) { lag_us_ = lag_us; }
  /// A frozen rolling counter: every frame of a message carries the same counter.
  void freeze_counters(bool frozen) { frozen_ = frozen; }
  [[nodiscard]] const SimInsNodeConfig& config() const { return config_; }

 private:
  hal::Status put(const drivers::can::RawFrame& f);
  /// Encodes with message i's rolling counter (advanced unless frozen).
  template <class Msg>
  [[nodiscard]] drivers::can::RawFrame encode_next(const Msg& m, std::size_t i);

  hal::CanBus& bus_;
  SimInsNodeConfig config_;
  std::array<std::uint8_t, InsMessages::kSize> counters_of_{};  ///< next rolling counter
  std::array<bool, InsMessages::kSize> repeated_{};             ///< counter held by a freeze
  std::uint64_t lag_us_ = 0;
  bool frozen_ = false;
  SimInsNodeCounters counters_{};
};

}  // namespace gimbal::sim
