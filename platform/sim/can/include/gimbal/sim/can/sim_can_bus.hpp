// A simulated classic CAN bus: several nodes on one wire, each node a hal::CanBus.
//
// - SimCanWire is the bus: it timestamps frames with the injected clock (the simulation's
//   clock, advanced only by the simulation loop), holds frames in flight (capacity
//   kMaxInFlight) and hands them to every other attached node when they are due. Delivery is
//   lazy: a node's receive() first moves every due frame to the rx queues, so no separate
//   step is needed (deliver_due() exists for a loop that wants it explicitly).
// - SimCanNode implements hal::CanBus: send() puts a frame on the wire (kWouldBlock and
//   tx_dropped when the wire is full, kBusOff while bus-off), receive() pops its rx queue
//   (capacity set at construction, at most kMaxRxQueue; overflow counted in rx_dropped),
//   set_filters() as the hal contract says. A node does not receive its own frames.
// - Faults (tests, fault schedules): a FaultRule applies to the next `count` frames whose
//   identifier matches (any sender): drop, delay by delay_ns (late), corrupt (XOR one byte),
//   duplicate. A spent rule frees its place: kMaxFaultRules bounds the rules pending at once,
//   not the rules ever added. Bus-off: force_bus_off() on a node; recover() restarts it after
//   recovery_ns (0: at once) counted from the call, and not before the hold given to
//   force_bus_off() has passed (the node restarts on its first send() or receive() after that
//   time; state() reports, it does not restart); while bus-off the node neither sends nor
//   receives.
// - Flood (a babbling node): start_flood() puts a frame of the flood's identifier on the wire
//   every period_ns from start_ns (now, if earlier) until until_ns, from no attached node, so
//   every node receives
//   them through its filters (in time order with the other frames). The wire models neither
//   arbitration nor bandwidth: a flood the gimbal's filters refuse does not delay its frames.
// No heap: fixed-capacity arrays.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <expected>
#include <span>

#include "gimbal/hal/can_bus.hpp"
#include "gimbal/hal/clock.hpp"
#include "gimbal/hal/status.hpp"

namespace gimbal::sim::can {

enum class FaultKind : std::uint8_t { kDrop, kDelay, kCorrupt, kDuplicate };

struct FaultRule {
  FaultKind kind = FaultKind::kDrop;
  std::uint32_t id = 0;
  std::uint32_t id_mask = 0;     ///< 0: every identifier
  std::uint32_t count = 1;       ///< frames this rule applies to
  std::uint64_t delay_ns = 0;    ///< kDelay
  std::uint8_t byte_index = 0;   ///< kCorrupt
  std::uint8_t xor_mask = 0x01;  ///< kCorrupt
};

struct WireCounters {
  std::uint64_t frames = 0;  ///< frames put on the wire
  std::uint64_t dropped = 0;
  std::uint64_t delayed = 0;
  std::uint64_t corrupted = 0;
  std::uint64_t duplicated = 0;
  std::uint64_t in_flight_full = 0;
  std::uint64_t flood_frames = 0;  ///< delivered by floods
};

struct Flood {
  std::uint32_t id = 0;
  bool extended = false;
  std::uint64_t period_ns = 1'000'000;  ///< > 0
  std::uint64_t start_ns = 0;           ///< the first frame's time (now, if earlier)
  std::uint64_t until_ns = 0;           ///< no frame at or after this clock time
  std::uint8_t dlc = 8;
  std::array<std::uint8_t, 8> data{};
  /// Each frame E2E-protected (profile 11, Data ID = id) with a rolling counter: a babbling
  /// node that passes the receiver's checks (data's bytes 2..7 are the payload).
  bool e2e = false;
};

class SimCanNode;

class SimCanWire {
 public:
  static constexpr std::size_t kMaxNodes = 8;
  static constexpr std::size_t kMaxInFlight = 256;
  /// Rules pending at once (at least sim::kMaxFaultEvents: a fault schedule cannot fill it).
  static constexpr std::size_t kMaxFaultRules = 1024;
  static constexpr std::size_t kMaxFloods = 8;

  explicit SimCanWire(hal::MonotonicClock& clock) : clock_(clock) {}
  SimCanWire(const SimCanWire&) = delete;
  SimCanWire& operator=(const SimCanWire&) = delete;

  /// kInvalidArgument when kMaxFaultRules rules are pending, or the rule's count is 0.
  [[nodiscard]] hal::Status add_fault(const FaultRule& rule);
  void clear_faults() { rule_count_ = 0; }
  /// Rules not yet spent.
  [[nodiscard]] std::size_t pending_rules() const { return rule_count_; }
  /// kInvalidArgument when kMaxFloods floods run, the period is 0 or the DLC above 8 (floods
  /// whose end has passed free their places).
  [[nodiscard]] hal::Status start_flood(const Flood& flood);
  /// Floods that still have frames to send (at now_ns()).
  [[nodiscard]] std::size_t floods_active();
  /// Moves every frame due by now to the attached nodes' rx queues.
  void deliver_due();
  [[nodiscard]] const WireCounters& counters() const { return counters_; }
  [[nodiscard]] std::size_t in_flight() const { return in_flight_count_; }
  [[nodiscard]] std::uint64_t now_ns() { return clock_.now_ns(); }

 private:
  friend class SimCanNode;
  struct InFlight {
    hal::CanFrame frame;
    std::uint64_t due_ns = 0;
    const SimCanNode* sender = nullptr;
  };

  bool attach(SimCanNode* node);
  void detach(SimCanNode* node);
  /// false when the wire is full.
  bool transmit(const SimCanNode* sender, const hal::CanFrame& frame);
  bool push_in_flight(const InFlight& f);
  /// The due frame to deliver next, in time order (in-flight before flood at equal times);
  /// false when none is due by now.
  bool next_due(std::uint64_t now, InFlight& out);

  hal::MonotonicClock& clock_;
  std::array<SimCanNode*, kMaxNodes> nodes_{};
  std::array<InFlight, kMaxInFlight> in_flight_{};
  std::size_t in_flight_count_ = 0;
  std::array<FaultRule, kMaxFaultRules> rules_{};
  std::size_t rule_count_ = 0;
  struct FloodState {
    Flood flood;
    std::uint64_t next_ns = 0;
    std::uint8_t counter = 0;  ///< the next E2E counter (e2e floods)
  };
  std::array<FloodState, kMaxFloods> floods_{};
  std::size_t flood_count_ = 0;
  WireCounters counters_{};
};

class SimCanNode final : public hal::CanBus {
 public:
  static constexpr std::size_t kMaxRxQueue = 128;

  /// rx_capacity is clamped to 1..kMaxRxQueue. The node attaches itself to the wire (at most
  /// SimCanWire::kMaxNodes; attached() reports whether it got a place).
  SimCanNode(SimCanWire& wire, std::size_t rx_capacity, std::uint64_t recovery_ns = 0);
  ~SimCanNode() override;
  SimCanNode(const SimCanNode&) = delete;
  SimCanNode& operator=(const SimCanNode&) = delete;

  [[nodiscard]] bool attached() const { return attached_; }
  /// Test hook: the controller goes bus-off now (counted in bus_off_events); recover() brings
  /// it back no earlier than hold_ns from now.
  void force_bus_off(std::uint64_t hold_ns = 0);
  [[nodiscard]] std::size_t rx_pending() const { return rx_count_; }

 private:
  friend class SimCanWire;
  hal::Status DoSend(const hal::CanFrame& frame) override;
  gimbal::Result<hal::CanFrame, hal::Error> DoReceive() override;
  hal::Status DoSetFilters(std::span<const hal::CanFilter> filters) override;
  [[nodiscard]] hal::BusState DoState() const override;
  [[nodiscard]] hal::CanCounters DoCounters() const override;
  hal::Status DoRecover() override;

  /// Called by the wire: applies the filters and queues (or counts the overflow).
  void deliver(const hal::CanFrame& frame);
  [[nodiscard]] bool passes_filters(const hal::CanFrame& frame) const;
  void update_recovery();

  SimCanWire& wire_;
  bool attached_ = false;
  std::size_t rx_capacity_;
  std::array<hal::CanFrame, kMaxRxQueue> rx_{};
  std::size_t rx_head_ = 0;
  std::size_t rx_count_ = 0;
  std::array<hal::CanFilter, hal::CanBus::kMaxFilters> filters_{};
  std::size_t filter_count_ = 0;
  hal::BusState state_ = hal::BusState::kErrorActive;
  std::uint64_t recovery_ns_;
  bool recovering_ = false;
  std::uint64_t recover_at_ns_ = 0;
  std::uint64_t hold_until_ns_ = 0;
  hal::CanCounters counters_{};
};

/// A clock for tests and lock-step simulations: advanced only by its owner.
class ManualClock final : public hal::MonotonicClock {
 public:
  void advance_ns(std::uint64_t dt_ns) { now_ns_ += dt_ns; }
  void set_ns(std::uint64_t t_ns) { now_ns_ = t_ns > now_ns_ ? t_ns : now_ns_; }

 private:
  std::uint64_t DoNowNs() override { return now_ns_; }
  std::uint64_t now_ns_ = 0;
};

}  // namespace gimbal::sim::can
