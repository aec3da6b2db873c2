// Every kind of the fault schedule through the whole firmware in lock-step (config [faults] ->
// FaultInjector -> the simulated devices -> the drivers): each shows in the counters of the
// part that must see it. And the plan of 100 INS drops that used to stop the run with "too
// many fault rules" now runs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "gimbal/drivers/can/messages.hpp"
#include "gimbal/lockstep/firmware_loop.hpp"

namespace gimbal::sim::lockstep {
namespace {

using sim::FaultEvent;
using sim::FaultJoint;
using sim::FaultKind;
namespace enc = drivers::encoder;

/// What the drivers and the wire counted, at the run's last tick.
struct Seen {
  drivers::dtg::DtgHealth dtg{};
  enc::DriverCounters encoders{};
  std::array<enc::ChannelCounters, 3> channel{};
  sim::can::WireCounters wire{};
  drivers::can::RxCounters rx{};
};

struct Outcome {
  FirmwareRunOutput out;
  Seen seen;
};

Outcome run_with(const std::vector<FaultEvent>& events, double duration_s = 1.0) {
  sim::SimConfig c = sim::default_config();
  c.scenario.duration_s = duration_s;
  c.faults.events = events;
  Outcome r;
  auto hook = [&r](double, const fw::Firmware& f, SimBoard& b, const FaultInjector&) {
    if (const drivers::dtg::DtgDriver* dtg = f.dtg()) {
      r.seen.dtg = dtg->health();
    }
    if (const enc::EncoderDriver* e = f.encoders()) {
      r.seen.encoders = e->counters();
      for (std::size_t j = 0; j < 3; ++j) {
        r.seen.channel[j] = e->counters(static_cast<enc::Joint>(j));
      }
    }
    r.seen.wire = b.wire().counters();
    r.seen.rx = f.receiver().counters();
  };
  auto out = run_closed_loop_through_firmware(c, {}, {}, {}, {}, hook);
  EXPECT_TRUE(out.has_value()) << out.error();
  if (out) {
    r.out = *out;
    EXPECT_EQ(r.out.faults_applied[static_cast<std::size_t>(events.front().kind)], events.size());
  }
  return r;
}

const enc::ChannelCounters& channel(const Outcome& r, FaultJoint j) {
  return r.seen.channel[static_cast<std::size_t>(j)];
}

TEST(FaultScheduleRun, DtgFramesReachTheDriversChecks) {
  EXPECT_EQ(run_with({{.time_s = 0.5, .kind = FaultKind::kDtgCrc, .count = 3}}).seen.dtg.crc_errors,
            3U);
  const Outcome glitch = run_with({{.time_s = 0.5, .kind = FaultKind::kDtgGlitch, .count = 3}});
  EXPECT_EQ(glitch.seen.dtg.crc_errors + glitch.seen.dtg.marker_errors, 3U);
  EXPECT_EQ(run_with({{.time_s = 0.5, .kind = FaultKind::kDtgAllZero, .count = 2}})
                .seen.dtg.all_zero_frames,
            2U);
  EXPECT_EQ(run_with({{.time_s = 0.5, .kind = FaultKind::kDtgAllOne, .count = 2}})
                .seen.dtg.all_one_frames,
            2U);
  EXPECT_EQ(run_with({{.time_s = 0.5, .kind = FaultKind::kDtgRepeat, .count = 2}})
                .seen.dtg.repeated_samples,
            2U);
  EXPECT_EQ(
      run_with({{.time_s = 0.5, .kind = FaultKind::kDtgDrop, .count = 3}}).seen.dtg.skipped_samples,
      3U);
  // Stuck for 2 ms: the transfers at 0.5, 0.5005, 0.501 and 0.5015 s repeat the last frame.
  EXPECT_EQ(run_with({{.time_s = 0.5, .kind = FaultKind::kDtgStuck, .duration_s = 0.002}})
                .seen.dtg.repeated_samples,
            4U);
}

TEST(FaultScheduleRun, EncoderEdgesReachTheDecoder) {
  const Outcome glitch = run_with({{.time_s = 0.5,
                                    .kind = FaultKind::kEncoderGlitch,
                                    .count = 3,
                                    .joint = FaultJoint::kAzimuth,
                                    .width_s = 0.5e-6}});  // inside the 1-us glitch filter
  EXPECT_EQ(channel(glitch, FaultJoint::kAzimuth).glitches, 3U);
  const Outcome illegal = run_with(
      {{.time_s = 0.5, .kind = FaultKind::kEncoderIllegal, .joint = FaultJoint::kElevation}});
  EXPECT_EQ(channel(illegal, FaultJoint::kElevation).illegal_both_lines, 1U);
  const Outcome storm = run_with({{.time_s = 0.5, .kind = FaultKind::kEncoderStorm}});
  EXPECT_EQ(channel(storm, FaultJoint::kBase).storms, 1U);
  const Outcome lost = run_with(
      {{.time_s = 0.5, .kind = FaultKind::kEncoderLostEdges, .joint = FaultJoint::kAzimuth}});
  EXPECT_GE(channel(lost, FaultJoint::kAzimuth).illegal_no_change, 1U);
  // The simulated board's encoders have no index: a spurious pulse is on a line no encoder
  // uses (both its edges counted), a missing one changes nothing.
  EXPECT_EQ(run_with({{.time_s = 0.5, .kind = FaultKind::kEncoderIndexSpurious}})
                .seen.encoders.unknown_line_events,
            2U);
  const Outcome missing = run_with({{.time_s = 0.5, .kind = FaultKind::kEncoderIndexMissing}});
  EXPECT_EQ(missing.seen.encoders.unknown_line_events, 0U);
  EXPECT_EQ(missing.out.health.encoder_fault_events, 0U);
}

TEST(FaultScheduleRun, CanFaultsReachTheReceiver) {
  const Outcome drop =
      run_with({{.time_s = 0.2, .kind = FaultKind::kCanDrop, .count = 100, .can_id = 0x100}});
  EXPECT_EQ(drop.seen.wire.dropped, 100U);
  const Outcome late = run_with({{.time_s = 0.5,
                                  .kind = FaultKind::kCanDelay,
                                  .count = 3,
                                  .can_id = 0x101,
                                  .delay_s = 0.08}});
  // Each late frame is refused: by its counter, which 16 newer frames of its message passed (a
  // repeat or a jump modulo 15), or by its age, 30 ms over the limit. A jump moves the
  // receiver's reference, which may cost the next frame in sequence (docs/protocols/can.md).
  const std::uint32_t late_refused =
      late.seen.rx.repeated_counter + late.seen.rx.counter_jump + late.seen.rx.stale;
  EXPECT_EQ(late.seen.rx.rejected(), late_refused);
  EXPECT_GE(late_refused, 3U);
  EXPECT_LE(late_refused, 6U);
  const Outcome bad = run_with({{.time_s = 0.5,
                                 .kind = FaultKind::kCanCorrupt,
                                 .count = 2,
                                 .can_id = 0x102,
                                 .byte_index = 5,
                                 .xor_mask = 0x40}});
  EXPECT_EQ(bad.seen.rx.bad_crc, 2U);
  const Outcome twice =
      run_with({{.time_s = 0.5, .kind = FaultKind::kCanDuplicate, .count = 2, .can_id = 0x103}});
  EXPECT_EQ(twice.seen.rx.repeated_counter, 2U);
  // 8 kHz of INS_Attitude1 identifiers with a zero payload for 0.1 s: 800 frames, each refused.
  const Outcome flood = run_with(
      {{.time_s = 0.5, .kind = FaultKind::kCanFlood, .duration_s = 0.1, .rate_hz = 8000.0}});
  EXPECT_EQ(flood.seen.wire.flood_frames, 800U);
  EXPECT_EQ(flood.seen.rx.bad_crc, 800U);
  const Outcome off = run_with({{.time_s = 0.3, .kind = FaultKind::kCanBusOff, .duration_s = 0.3}});
  EXPECT_EQ(off.out.health.bus_off_events, 1U);
  EXPECT_GE(off.out.health.ins_silent_events, 1U);  // 300 ms without INS frames
  EXPECT_EQ(off.out.final_mode, fw::Mode::kStabilize);
}

TEST(FaultScheduleRun, InsFaultsReachTheReceiverAndTheHealthMonitor) {
  const Outcome silent =
      run_with({{.time_s = 0.3, .kind = FaultKind::kInsSilence, .duration_s = 0.3}});
  EXPECT_EQ(silent.out.health.ins_silent_events, 1U);
  // 0.2 s of 200-Hz samples, four time-tagged frames each, 80 ms old: every one stale.
  const Outcome stale =
      run_with({{.time_s = 0.5, .kind = FaultKind::kInsStale, .duration_s = 0.2, .age_s = 0.08}});
  EXPECT_EQ(stale.seen.rx.stale, 160U);
  // 0.1 s frozen: 20 samples, each message's counter repeated after the first; then on.
  const Outcome frozen =
      run_with({{.time_s = 0.5, .kind = FaultKind::kInsFrozenCounter, .duration_s = 0.1}});
  EXPECT_EQ(frozen.seen.rx.repeated_counter, 4U * 19U);
  EXPECT_EQ(frozen.seen.rx.counter_jump, 0U);
  EXPECT_EQ(frozen.seen.rx.accepted_after_gap, 0U);
}

TEST(FaultScheduleRun, CpuStallsAreMissedDeadlinesForTheScheduler) {
  const Outcome r =
      run_with({{.time_s = 0.5, .kind = FaultKind::kCpuStall, .count = 3, .stall_s = 0.002}});
  // Each stalled tick wakes 2 ms late and overruns; the grid skips 3 ticks after each.
  EXPECT_EQ(r.out.scheduler.overruns, 3U);
  EXPECT_EQ(r.out.scheduler.skipped_ticks, 9U);
  EXPECT_EQ(r.out.scheduler.max_consecutive_overruns, 3U);
}

/// The bias estimate and its sigma at the run's end, and the simulated truth (deg/h).
struct BiasAtEnd {
  est::Vec3 estimate_deg_h = est::Vec3::Zero();
  est::Vec3 sigma_deg_h = est::Vec3::Zero();
  Eigen::Vector2d truth_deg_h = Eigen::Vector2d::Zero();
  std::uint64_t skipped_ticks = 0;
  std::uint64_t gated = 0;  ///< INS fusions the gate refused
};

BiasAtEnd bias_with_stalls(double every_s, double stall_s, double duration_s) {
  std::vector<FaultEvent> events;
  for (double t = 1.0; every_s > 0.0 && t < duration_s; t += every_s) {
    events.push_back({.time_s = t, .kind = FaultKind::kCpuStall, .count = 1, .stall_s = stall_s});
  }
  sim::SimConfig c = sim::default_config();
  c.scenario.duration_s = duration_s;
  c.faults.events = events;
  BiasAtEnd r;
  auto hook = [&r](double, const fw::Firmware& f, SimBoard& b) {
    const est::AttitudeBiasEkf& ekf = f.estimator().ekf();
    r.estimate_deg_h = ekf.bias_rad_s() / est::units::kDegPerHour;
    r.sigma_deg_h = ekf.bias_sigma_rad_s() / est::units::kDegPerHour;
    r.truth_deg_h = b.dtg_bias_rad_s() / est::units::kDegPerHour;
  };
  auto out = run_closed_loop_through_firmware(c, {}, {}, hook);
  EXPECT_TRUE(out.has_value()) << out.error();
  if (out) {
    r.skipped_ticks = out->scheduler.skipped_ticks;
    r.gated = out->fusion.gated;
    EXPECT_EQ(out->final_mode, fw::Mode::kStabilize);
  }
  return r;
}

// A loaded Linux host (the CI smoke's 3.7 % skipped ticks at 2 kHz, 2026-12-25): a 3-ms stall
// every 50 ms skips 5 % of the ticks. The firmware tells the estimator the attitude error each
// stall leaves from the motion it sees (StallErrorModel), so the bias stays within the CI
// smoke's 30 deg/h of the truth and its sigma within 2x of a run without stalls; with the
// gimbal's worst-case acceleration (50 rad/s^2) for every stall the sigma was 5-10x.
TEST(FaultScheduleRun, StallsOfALoadedHostKeepTheBiasEstimate) {
  const double duration_s = 20.0;
  const BiasAtEnd clean = bias_with_stalls(0.0, 0.0, duration_s);
  const BiasAtEnd loaded = bias_with_stalls(0.05, 0.003, duration_s);
  std::printf(
      "bias at 20 s [deg/h]: clean y %.2f z %.2f (sigma %.2f %.2f); "
      "%llu skipped ticks: y %.2f z %.2f (sigma %.2f %.2f); truth y %.2f z %.2f\n",
      clean.estimate_deg_h.y(), clean.estimate_deg_h.z(), clean.sigma_deg_h.y(),
      clean.sigma_deg_h.z(), static_cast<unsigned long long>(loaded.skipped_ticks),
      loaded.estimate_deg_h.y(), loaded.estimate_deg_h.z(), loaded.sigma_deg_h.y(),
      loaded.sigma_deg_h.z(), loaded.truth_deg_h.x(), loaded.truth_deg_h.y());
  EXPECT_EQ(clean.skipped_ticks, 0U);
  EXPECT_GE(loaded.skipped_ticks, 1900U);  // 5 per stall: 5 % of the 40 000 ticks
  EXPECT_EQ(loaded.gated, 0U);
  for (int axis = 1; axis < 3; ++axis) {
    EXPECT_LE(std::abs(loaded.estimate_deg_h(axis) - loaded.truth_deg_h(axis - 1)), 30.0) << axis;
    EXPECT_LE(loaded.sigma_deg_h(axis), 2.0 * clean.sigma_deg_h(axis)) << axis;
  }
}

// Long stalls while the vehicle moves (25 ms every 0.5 s): the rates held over 25 ms leave a
// real attitude error, which the variance the estimator is told must cover, so that no INS
// fusion after a stall fails the gate, and the bias it ends with is within 3 sigma of the truth
// (each stall costs information: the sigma is larger than without stalls, and honest).
TEST(FaultScheduleRun, LongStallsLeaveNoFusionToTheGate) {
  const BiasAtEnd r = bias_with_stalls(0.5, 0.025, 20.0);
  std::printf(
      "25-ms stalls every 0.5 s: %llu skipped ticks, %llu gated, bias y %.2f z %.2f "
      "(sigma %.2f %.2f), truth y %.2f z %.2f\n",
      static_cast<unsigned long long>(r.skipped_ticks), static_cast<unsigned long long>(r.gated),
      r.estimate_deg_h.y(), r.estimate_deg_h.z(), r.sigma_deg_h.y(), r.sigma_deg_h.z(),
      r.truth_deg_h.x(), r.truth_deg_h.y());
  EXPECT_GE(r.skipped_ticks, 38U * 49U);
  EXPECT_EQ(r.gated, 0U);
  for (int axis = 1; axis < 3; ++axis) {
    EXPECT_LE(std::abs(r.estimate_deg_h(axis) - r.truth_deg_h(axis - 1)), 3.0 * r.sigma_deg_h(axis))
        << axis;
  }
}

// A babbling host that passes every check: GMB_ParamReq frames (zero payload: Info) with their
// E2E CRC and counter, at 1 000 and 8 000 per second. The firmware answers one per tick: at 1 000
// every one; at 8 000 (4 a tick) the queue fills and the rest are dropped and counted.
TEST(FaultScheduleRun, AProtectedFloodOfParamRequestsIsAnsweredOnePerTick) {
  for (const double rate_hz : {1000.0, 8000.0}) {
    sim::SimConfig c = sim::default_config();
    c.scenario.duration_s = 1.0;
    c.faults.events = {{.time_s = 0.25,
                        .kind = FaultKind::kCanFlood,
                        .duration_s = 0.5,
                        .can_id = drivers::can::ParamReq::kId,
                        .rate_hz = rate_hz,
                        .e2e = 1}};
    fw::ParamLinkCounters seen{};
    auto hook = [&](double, const fw::Firmware& f, SimBoard&) { seen = f.param_link().counters(); };
    auto out = run_closed_loop_through_firmware(c, {}, {}, hook);
    ASSERT_TRUE(out.has_value()) << out.error();
    const auto sent = static_cast<std::uint64_t>(rate_hz * 0.5);
    EXPECT_EQ(seen.requests, sent) << rate_hz;
    EXPECT_EQ(seen.refused_frames, 0U) << rate_hz;
    EXPECT_EQ(seen.answered + seen.dropped, sent) << rate_hz;
    if (rate_hz <= 2000.0) {
      EXPECT_EQ(seen.dropped, 0U);
    } else {
      EXPECT_GE(seen.dropped, sent / 2) << "at most one answered per 2-kHz tick";
      EXPECT_LE(seen.answered, 1000U + fw::ParamLink::kQueueDepth);
    }
    EXPECT_EQ(out->final_mode, fw::Mode::kStabilize) << rate_hz;
  }
}

TEST(FaultScheduleRun, AHundredInsDropsRunWhereTheyStoppedTheRunBefore) {
  FirmwareFaultPlan plan;
  for (int i = 0; i < 100; ++i) {
    plan.ins_frame_drop_s.push_back(0.1 + 0.05 * i);  // 100 separate drops over 5 s
  }
  sim::SimConfig c = sim::default_config();
  c.scenario.duration_s = 5.5;
  auto r = run_closed_loop_through_firmware(c, {}, plan);
  ASSERT_TRUE(r.has_value()) << r.error();
  EXPECT_EQ(r->can_rx.frames_lost, 100U);
  EXPECT_EQ(r->faults_applied[static_cast<std::size_t>(FaultKind::kCanDrop)], 100U);
  EXPECT_EQ(r->final_mode, fw::Mode::kStabilize);
}

}  // namespace
}  // namespace gimbal::sim::lockstep
