// libFuzzer: arbitrary CAN frame sequences into the firmware's receive path, through the
// simulated board. Per input a Firmware (firmware/app, default config) starts on platform/sim
// devices (the byte-level DTG, the encoder edge source, the amplifiers, a CAN wire with the
// gimbal's node and a host node, the lock-step tick waiter; the world held at a pose, no
// plant: the target is the receive path, not the dynamics), boots through the DTG start-up to
// ALIGN and, unless the header says otherwise, aligns on a healthy INS sample into STABILIZE.
// Then the input's frames go on the wire from the host node between ticks, and the firmware
// runs tick by tick (inner loop at 1 kHz: 500 ticks at most, then 10 more), its invariants
// checked after every tick. Boot: about 30 ticks.
//
// Input: 3 header bytes, then 12-byte records.
//   header: [psi_m][theta_m][flags]: the held pose (psi_m = (b - 128) * 170/128 deg, theta_m =
//     -20 + b * 80/255 deg); flags bit 0 the background INS is off from the start, bit 1 the
//     boot stops in ALIGN (no aligning sample).
//   record: [gap][id][flags][id_low][8 data bytes]
//     gap: bits 0-3 ticks (ms) to run before the frame; bit 4 toggles the background INS (a
//       healthy sample every 10 ms, its counters shared with the fuzzed frames); bits 5-7: 6
//       forces the gimbal's node bus-off, 7 runs 110 ticks (an INS timeout) with no frame,
//       else a frame.
//     id: bit 7 clear: one of the DBC's 19 identifiers (id % 19); set: a raw 11-bit identifier
//       ((id & 7) << 8 | id_low), bit 6 as an extended 29-bit one.
//     flags (the usual trick so that valid E2E protection is reachable by decoding, not by
//       luck): bit 0 the CRC made right; bit 1 the counter set to the next in its message's
//       sequence; bit 2 an INS time tag set to now - age (age = the tag's low 16 bits - 2048
//       us: fresh, stale and future ones); bit 3 the tag of the last sample (so the four
//       frames of one sample agree); bit 4 DLC (flags >> 5) instead of 8.
//   Decoding with fix-up flags rather than a custom mutator: the input stays a plain byte
//   string libFuzzer's own mutators, crossover and -minimize_crash work on, each flag is one
//   bit the fuzzer finds at once, and a crash reproduces from the file alone.
// Dictionary (firmware_can_fuzz.dict): the DBC's raw boundary values, little-endian as the
// signals are laid out.
//
// Invariants after every tick (abort on failure):
// - the estimator state (C_n_m, bias, covariance) finite, the covariance's diagonal >= 0; the
//   rates the loop used and the torque commanded finite, the torque within its limits;
// - the mode one of the six;
// - no counter goes backwards: the firmware's, the health monitor's, the fusion's, the
//   scheduler's, the receiver's, the DTG driver's;
// - every frame the firmware sends decodes: the host's receiver (drivers/can, the same
//   checks) accepts it (a counter gap or repeat only after the firmware counted a refused
//   send: those step the 4-bit counter too); its GMB_TlmStatus says the mode and alignment
//   the firmware is in; its GMB_EstTime step times only move forward.
// GIMBAL_FUZZ_VERBOSE=1 prints what an input reached (ticks, mode, samples, commands).
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <numbers>
#include <type_traits>

#include "fuzz_input.hpp"
#include "gimbal/drivers/can/can_port.hpp"
#include "gimbal/drivers/can/codec.hpp"
#include "gimbal/drivers/can/crc8.hpp"
#include "gimbal/drivers/can/receiver.hpp"
#include "gimbal/firmware/app/firmware.hpp"
#include "gimbal/firmware/config/firmware_config.hpp"
#include "gimbal/platform/sim/sim_clock.hpp"
#include "gimbal/platform/sim/sim_dtg_device.hpp"
#include "gimbal/platform/sim/sim_encoder_source.hpp"
#include "gimbal/platform/sim/sim_tick_waiter.hpp"
#include "gimbal/platform/sim/sim_torque_output.hpp"
#include "gimbal/platform/sim/sim_world.hpp"
#include "gimbal/sim/can/sim_can_bus.hpp"

namespace can = gimbal::drivers::can;
namespace fw = gimbal::fw;
namespace psim = gimbal::sim;
using gimbal::fuzz::check;
using gimbal::fuzz::FuzzInput;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr std::uint32_t kEncoderLines = 10000;
constexpr std::uint64_t kMaxBootTicks = 2000;
// The inner loop at 1 kHz (a supported rate: the QEMU guest's tools/vcan/pair.toml), the other
// tasks at their defaults: the same time as the default 2 kHz in half the ticks, and an
// input's cost is its ticks (about 25 us each under the sanitizers).
constexpr std::uint32_t kInnerHz = 1000;
constexpr auto kOdr = gimbal::drivers::dtg::Odr::k1000Hz;
// After boot, per input: 0.5 s, past the INS timeout (0.1 s), the slew command timeout
// (0.25 s) and five health periods.
constexpr std::uint64_t kMaxTicks = 500;
constexpr unsigned kSilenceTicks = 110;       // event 7: past the INS timeout
constexpr std::uint64_t kInsEveryTicks = 10;  // 100 Hz
constexpr unsigned kTailTicks = 10;           // two estimator steps
constexpr std::uint64_t kInsLatencyUs = 2000;

template <class... M>
constexpr std::array<std::uint16_t, sizeof...(M)> ids_of(can::MessageList<M...>) {
  return {M::kId...};
}
constexpr auto kIds = ids_of(can::AllMessages{});

bool is_ins_id(std::uint32_t id) {
  return id >= can::InsAttitude1::kId && id <= can::InsRates2::kId;
}

/// The counters of a struct of one unsigned type, as an array (they must never decrease).
template <class T, class S>
auto as_array(const S& s) {
  static_assert(sizeof(S) % sizeof(T) == 0 && std::is_trivially_copyable_v<S>);
  std::array<T, sizeof(S) / sizeof(T)> a{};
  std::memcpy(a.data(), &s, sizeof(S));
  return a;
}

template <class A>
void check_monotone(const A& before, const A& after, std::size_t n, const char* what) {
  for (std::size_t i = 0; i < n; ++i) {
    check(after[i] >= before[i], what);
  }
}

/// FirmwareCounters::driver_restarts in the snapshot's array.
constexpr std::size_t kDriverRestarts =
    offsetof(fw::FirmwareCounters, driver_restarts) / sizeof(std::uint64_t);

struct Snapshot {
  std::array<std::uint64_t, sizeof(fw::FirmwareCounters) / 8> firmware{};
  std::array<std::uint32_t, sizeof(fw::HealthCounters) / 4> health{};
  std::array<std::uint64_t, sizeof(fw::FusionCounters) / 8> fusion{};
  std::array<std::uint32_t, sizeof(can::RxCounters) / 4> rx{};
  std::array<std::uint64_t, 5> scheduler{};  // the monotone ones (not the consecutive runs)
  std::array<std::uint32_t, 17> dtg{};       // all but consecutive_faults

  static Snapshot of(const fw::Firmware& f) {
    Snapshot s;
    s.firmware = as_array<std::uint64_t>(f.counters());
    s.health = as_array<std::uint32_t>(f.health().counters());
    s.fusion = as_array<std::uint64_t>(f.estimator().counters());
    s.rx = as_array<std::uint32_t>(f.receiver().counters());
    const fw::SchedulerCounters& sc = f.scheduler().counters();
    s.scheduler = {sc.ticks, sc.overruns, sc.skipped_ticks, sc.stalls, sc.late_task_runs};
    if (const auto* d = f.dtg()) {
      const auto& h = d->health();
      s.dtg = {h.good_samples,    h.bus_errors,         h.all_zero_frames,    h.all_one_frames,
               h.crc_errors,      h.marker_errors,      h.repeated_samples,   h.not_ready,
               h.over_range,      h.temperature_faults, h.self_test_failures, h.config_mismatches,
               h.skipped_samples, h.command_errors,     h.init_failures,      h.timeouts,
               h.resets};
    }
    return s;
  }
};

/// The simulated board, held at one pose: the DTG sees no rate, the encoders no motion.
class Bench final : public psim::SimWorld {
 public:
  Bench(double psi_m_rad, double theta_m_rad)
      : angles_{0.0, psi_m_rad, theta_m_rad},
        dtg_(psim::SimDtgConfig{.odr = kOdr}),
        encoders_(encoder_source(angles_)),
        gimbal_(wire_, 128),
        host_(wire_, 128),
        waiter_(clock_, this),
        firmware_(fw::FirmwareDevices{.dtg_spi = dtg_,
                                      .encoder_edges = encoders_,
                                      .can = gimbal_,
                                      .torque = torque_,
                                      .clock = clock_}) {
    encoders_.reset(clock_.time_ns(), angles_);
  }

  void advance_to(std::uint64_t t_ns) override {
    if (t_ns > world_ns_) {
      dtg_.advance(t_ns - world_ns_, Eigen::Vector3d::Zero());
      encoders_.advance(t_ns, angles_);
      world_ns_ = t_ns;
    }
  }

  [[nodiscard]] fw::FirmwareConfig config() const {
    fw::FirmwareConfig c;
    c.rates.inner_hz = kInnerHz;
    c.dtg.odr = kOdr;
    c.dtg.filter = gimbal::drivers::dtg::widest_filter_for(kOdr);
    for (std::size_t i = 0; i < 3; ++i) {
      auto& e = c.encoders.encoders[i];
      e.has_index = false;
      e.lines_per_rev = kEncoderLines;
      e.offset_rad = cell0(angles_[i]);
    }
    fw::apply_derived(c);
    return c;
  }

  bool start() { return firmware_.start(config(), waiter_.min_period_ns()).has_value(); }
  void tick() {
    auto r = firmware_.scheduler().run_once(waiter_, clock_);
    check(r.has_value(), "the scheduler runs every tick");
  }

  [[nodiscard]] std::uint64_t now_us() const { return clock_.time_ns() / 1000U; }
  [[nodiscard]] const fw::Firmware& firmware() const { return firmware_; }
  gimbal::sim::can::SimCanNode& host() { return host_; }
  gimbal::sim::can::SimCanNode& gimbal_node() { return gimbal_; }

 private:
  static double cell0(double angle_rad) {
    return angle_rad - 0.5 * 2.0 * std::numbers::pi / (4.0 * kEncoderLines);
  }
  static psim::SimEncoderConfig encoder_source(const std::array<double, 3>& angles) {
    psim::SimEncoderConfig s;
    for (std::size_t i = 0; i < s.channels.size(); ++i) {
      s.channels[i].has_index = false;
      s.channels[i].lines_per_rev = kEncoderLines;
      s.channels[i].index_angle_rad = cell0(angles[i]);
    }
    return s;
  }

  std::array<double, 3> angles_;
  std::uint64_t world_ns_ = 0;
  psim::SimClock clock_{0};
  psim::SimDtgDevice dtg_;
  psim::SimEncoderSource encoders_;
  psim::SimTorqueOutput torque_;
  gimbal::sim::can::SimCanWire wire_{clock_};
  gimbal::sim::can::SimCanNode gimbal_;
  gimbal::sim::can::SimCanNode host_;
  psim::SimTickWaiter waiter_;
  fw::Firmware firmware_;
};

/// The host side: sends the INS and the fuzzed frames, reads and checks what the gimbal sends.
class Host {
 public:
  explicit Host(Bench& bench) : bench_(bench) {}

  /// A healthy INS sample (the four frames), valid 2 ms before now.
  void send_ins_sample() {
    const std::uint64_t t = bench_.now_us() - kInsLatencyUs;
    last_tag_ = static_cast<std::uint32_t>(t & 0xFFFFFU);
    send(can::InsAttitude1{.time_tag_us = last_tag_, .roll_rad = 0.01, .pitch_rad = -0.02});
    send(can::InsAttitude2{.time_tag_us = last_tag_,
                           .heading_rad = 1.0,
                           .attitude_valid = true,
                           .heading_valid = true,
                           .rates_valid = true,
                           .time_synced = true,
                           .aligned = true});
    send(can::InsRates1{.time_tag_us = last_tag_});
    send(can::InsRates2{.time_tag_us = last_tag_});
  }

  /// One fuzzed frame from a record.
  void send_record(const std::array<std::uint8_t, 12>& r) {
    gimbal::hal::CanFrame f;
    if ((r[1] & 0x80U) != 0) {
      f.extended = (r[1] & 0x40U) != 0;
      f.id = (static_cast<std::uint32_t>(r[1] & 0x07U) << 8U) | r[3];
      if (f.extended) {
        f.id |= static_cast<std::uint32_t>(r[3]) << 16U;
      }
    } else {
      f.id = kIds[r[1] % kIds.size()];
    }
    const std::uint8_t flags = r[2];
    f.dlc = (flags & 0x10U) != 0 ? static_cast<std::uint8_t>(flags >> 5U) : 8;
    can::Payload p{};
    std::memcpy(p.data(), r.data() + 4, p.size());
    if (is_ins_id(f.id) && (flags & 0x0CU) != 0) {
      if ((flags & 0x04U) != 0) {
        const auto age = static_cast<std::int64_t>(can::read_bits(p, 12, 16)) - 2048;
        last_tag_ = static_cast<std::uint32_t>((static_cast<std::int64_t>(bench_.now_us()) - age) &
                                               0xFFFFF);
      }
      can::write_bits(p, 12, 20, last_tag_);
    }
    const std::size_t slot = f.id % next_counter_.size();
    if ((flags & 0x02U) != 0) {
      p[1] = static_cast<std::uint8_t>((p[1] & 0xF0U) | next_counter_[slot]);
    }
    if ((flags & 0x01U) != 0 && !f.extended) {
      can::e2e_p11_protect(static_cast<std::uint16_t>(f.id), can::e2e_p11_counter(p), p);
    }
    if (can::e2e_p11_counter(p) < can::kCounterModulo) {
      next_counter_[slot] =
          static_cast<std::uint8_t>((can::e2e_p11_counter(p) + 1U) % can::kCounterModulo);
    }
    f.data = p;
    (void)bench_.host().send(f);  // a full wire is the firmware's problem only as lost frames
  }

  /// Reads every frame the gimbal sent in the last tick and checks it.
  void check_sent(const fw::Firmware& f) {
    for (;;) {
      auto frame = bench_.host().receive();
      if (!frame) {
        break;
      }
      const can::RxVerdict v = rx_.receive(frame->id, frame->extended, frame->data.data(),
                                           frame->dlc, frame->rx_time_ns / 1000U);
      // Refused sends still step the 4-bit counter: 15 of them in a row read as a repeat.
      const bool gap = v == can::RxVerdict::kAcceptedAfterGap ||
                       v == can::RxVerdict::kCounterJump || v == can::RxVerdict::kRepeatedCounter;
      if (!can::is_accepted(v) && !(gap && f.counters().tx_failures > 0)) {
        std::fprintf(stderr, "firmware_can_fuzz: sent frame 0x%03x: %s\n",
                     static_cast<unsigned>(frame->id), can::to_string(v));
      }
      check(can::is_accepted(v) || gap, "every frame the firmware sends decodes");
      check(!gap || f.counters().tx_failures > 0, "a counter gap only after a refused send");
      if (frame->id == can::TlmStatus::kId && can::is_accepted(v)) {
        const can::TlmStatus& s = rx_.latest<can::TlmStatus>().value;
        check(s.mode == static_cast<std::uint32_t>(f.mode()), "GMB_TlmStatus carries the mode");
        check(s.aligned == f.aligned(), "GMB_TlmStatus carries the alignment");
      }
      if (frame->id == can::EstTime::kId && can::is_accepted(v)) {
        const std::uint32_t t = rx_.latest<can::EstTime>().value.step_time_us;
        check(!have_step_ || static_cast<std::int32_t>(t - last_step_us_) > 0,
              "GMB_EstTime step times move forward");
        last_step_us_ = t;
        have_step_ = true;
      }
    }
  }

 private:
  template <class M>
  void send(const M& m) {
    std::uint8_t& c = next_counter_[M::kId % next_counter_.size()];
    (void)bench_.host().send(can::to_hal(can::encode(m, c)));
    c = static_cast<std::uint8_t>((c + 1U) % can::kCounterModulo);
  }

  Bench& bench_;
  can::HostReceiver rx_;
  std::array<std::uint8_t, 0x800> next_counter_{};
  std::uint32_t last_tag_ = 0;
  std::uint32_t last_step_us_ = 0;
  bool have_step_ = false;
};

template <class M>
bool all_finite(const M& m) {  // a plain loop: Eigen's allFinite() is slow under the sanitizers
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    if (!std::isfinite(m.data()[i])) {
      return false;
    }
  }
  return true;
}

void check_state(const fw::Firmware& f, const Snapshot& before, const Snapshot& after) {
  const auto& ekf = f.estimator().ekf();
  check(all_finite(ekf.C_n_m()) && all_finite(ekf.bias_rad_s()), "estimator state finite");
  const auto& p = ekf.covariance();
  check(all_finite(p), "covariance finite");
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    check(p(i, i) >= 0.0, "covariance diagonal >= 0");
  }
  const fw::InnerState& in = f.inner();
  check(all_finite(in.loop_w_m_0_m_rad_s) && all_finite(in.raw_w_m_0_m_rad_s), "loop rates finite");
  check(std::isfinite(in.torque.tau_a_N_m) && std::isfinite(in.torque.tau_e_N_m), "torque finite");
  const auto& cc = f.config().controller;
  check(std::abs(in.torque.tau_a_N_m) <= cc.tau_max_a_N_m &&
            std::abs(in.torque.tau_e_N_m) <= cc.tau_max_e_N_m,
        "torque within its limits");
  check(static_cast<std::size_t>(f.mode()) < fw::kModeCount, "mode valid");
  check_monotone(before.firmware, after.firmware, before.firmware.size(),
                 "firmware counters never decrease");
  check_monotone(before.health, after.health, before.health.size(),
                 "health counters never decrease");
  check_monotone(before.fusion, after.fusion, before.fusion.size(),
                 "fusion counters never decrease");
  check_monotone(before.rx, after.rx, before.rx.size(), "receiver counters never decrease");
  check_monotone(before.scheduler, after.scheduler, before.scheduler.size(),
                 "scheduler counters never decrease");
  if (after.firmware[kDriverRestarts] == before.firmware[kDriverRestarts]) {
    // A driver restart (leaving SAFE) builds a new DTG driver: its counters start again.
    check_monotone(before.dtg, after.dtg, before.dtg.size(), "DTG counters never decrease");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzInput in(data, size);
  const double psi_m = (static_cast<double>(in.u8()) - 128.0) * (170.0 / 128.0) * kDeg;
  const double theta_m = (-20.0 + static_cast<double>(in.u8()) * (80.0 / 255.0)) * kDeg;
  const std::uint8_t header = in.u8();
  bool background_ins = (header & 1U) == 0;
  const bool stay_in_align = (header & 2U) != 0;

  // The bench (about 100 kB) lives in one static buffer, built and destroyed per input: a heap
  // block of that size is mapped afresh (page faults, shadow memory) on every input.
  alignas(Bench) static std::array<std::byte, sizeof(Bench)> storage;
  struct Destroy {
    void operator()(Bench* b) const { b->~Bench(); }
  };
  const std::unique_ptr<Bench, Destroy> bench(new (storage.data()) Bench(psi_m, theta_m));
  check(bench->start(), "the firmware starts on the simulated board");
  Host host(*bench);
  const fw::Firmware& f = bench->firmware();
  std::uint64_t ticks = 0;
  Snapshot before = Snapshot::of(f);
  auto tick = [&] {
    if (background_ins && ticks % kInsEveryTicks == 0) {
      host.send_ins_sample();
    }
    bench->tick();
    ++ticks;
    const Snapshot after = Snapshot::of(f);
    check_state(f, before, after);
    host.check_sent(f);
    before = after;
  };
  // Boot: the DTG start-up, the encoders, ALIGN; then (unless told) the first sample aligns.
  const bool background_after_boot = background_ins;
  background_ins = false;
  while (f.mode() != fw::Mode::kAlign && ticks < kMaxBootTicks) {
    tick();
  }
  check(f.mode() == fw::Mode::kAlign, "the firmware boots to ALIGN");
  if (!stay_in_align) {
    background_ins = true;
    ticks = 0;
    while (f.mode() != fw::Mode::kStabilize && ticks < kMaxBootTicks) {
      tick();
    }
    check(f.mode() == fw::Mode::kStabilize, "a healthy INS sample aligns the firmware");
  }
  const std::uint64_t boot_ticks = f.scheduler().counters().ticks;
  background_ins = background_after_boot;

  ticks = 0;
  while (in.remaining() > 0 && ticks < kMaxTicks) {
    const auto r = in.bytes<12>();
    const unsigned event = r[0] >> 5U;
    if ((r[0] & 0x10U) != 0) {
      background_ins = !background_ins;
    }
    for (unsigned i = 0; i < (r[0] & 0x0FU) && ticks < kMaxTicks; ++i) {
      tick();
    }
    if (event == 6) {
      bench->gimbal_node().force_bus_off();
    } else if (event == 7) {
      for (unsigned i = 0; i < kSilenceTicks && ticks < kMaxTicks; ++i) {
        tick();
      }
    } else {
      host.send_record(r);
    }
  }
  for (unsigned i = 0; i < kTailTicks && ticks < kMaxTicks + kTailTicks; ++i) {
    tick();  // what the last frames did
  }
  if (std::getenv("GIMBAL_FUZZ_VERBOSE") != nullptr) {  // what an input reached, for a person
    const fw::FirmwareCounters& c = f.counters();
    std::fprintf(
        stderr,
        "firmware_can_fuzz: %llu boot ticks, %llu ticks, mode %s, aligns %llu, INS "
        "samples %llu, fused %llu, commands %llu accepted %llu rejected, rx rejected %u\n",
        static_cast<unsigned long long>(boot_ticks), static_cast<unsigned long long>(ticks),
        fw::to_string(f.mode()), static_cast<unsigned long long>(c.aligns),
        static_cast<unsigned long long>(c.ins_samples),
        static_cast<unsigned long long>(f.estimator().counters().fused),
        static_cast<unsigned long long>(c.commands_accepted),
        static_cast<unsigned long long>(c.commands_rejected), f.receiver().counters().rejected());
  }
  return 0;
}
