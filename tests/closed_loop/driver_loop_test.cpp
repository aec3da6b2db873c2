// The paper scenario's closed-loop figures reached through platform/sim and the real drivers
// (run_closed_loop_through_drivers): DTG over SPI, encoders over GPIO edges, INS over CAN,
// torques through hal::TorqueOutput, on the simulated clock. Same seeds and thresholds as
// acceptance_test.cpp, plus the drivers' fault counters: zero on a clean run, and the injected
// faults (DTG CRC errors, a lost INS frame) counted while the drift figure still holds.
//
// Under GIMBAL_TEST_REDUCED (the sanitizer preset) the runs are 2 seeds of 30 s, and the
// figures defined over 120 s skip, saying so (as acceptance_test.cpp does).
#include "gimbal/closed_loop/driver_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <future>
#include <iostream>
#include <numbers>

#include "gimbal/closed_loop/monte_carlo.hpp"
#include "gimbal/drivers/can/can_port.hpp"
#include "gimbal/drivers/can/ins_sample.hpp"
#include "gimbal/platform/sim/sim_clock.hpp"
#include "gimbal/platform/sim/sim_ins_node.hpp"
#include "gimbal/platform/sim/sim_torque_output.hpp"
#include "gimbal/sim/can/sim_can_bus.hpp"

namespace gimbal::loop {
namespace {

bool reduced() { return std::getenv("GIMBAL_TEST_REDUCED") != nullptr; }
double duration_s() { return reduced() ? 30.0 : 120.0; }

std::vector<std::uint64_t> seeds() {
  return reduced() ? std::vector<std::uint64_t>{1, 2}
                   : std::vector<std::uint64_t>{1, 2, 3, 4, 5, 6, 7, 8};
}

sim::SimConfig config(bool bias_estimation, std::uint64_t seed) {
  sim::SimConfig c = sim::default_config();
  c.scenario.bias_estimation = bias_estimation;
  c.scenario.duration_s = duration_s();
  c.scenario.seed = seed;
  return c;
}

/// Runs every seed, two at a time.
std::vector<DriverRunOutput> run(bool bias_estimation, const DriverFaultPlan& faults = {}) {
  std::vector<DriverRunOutput> out;
  const std::vector<std::uint64_t> s = seeds();
  for (std::size_t i = 0; i < s.size(); i += 2) {
    std::vector<std::future<std::expected<DriverRunOutput, std::string>>> jobs;
    for (std::size_t j = i; j < std::min(i + 2, s.size()); ++j) {
      jobs.push_back(std::async(std::launch::async, [&, j] {
        return run_closed_loop_through_drivers(config(bias_estimation, s[j]), {}, faults);
      }));
    }
    for (auto& f : jobs) {
      auto r = f.get();
      EXPECT_TRUE(r.has_value()) << r.error();
      if (r) {
        out.push_back(std::move(*r));
      }
    }
  }
  return out;
}

std::vector<RunSummary> summaries(const std::vector<DriverRunOutput>& runs) {
  std::vector<RunSummary> v;
  for (const DriverRunOutput& r : runs) {
    v.push_back(r.run.summary);
  }
  return v;
}

void print(const char* name, const std::vector<DriverRunOutput>& runs) {
  for (const DriverRunOutput& r : runs) {
    const RunSummary& s = r.run.summary;
    std::cout << name << " seed " << s.seed << ": drift az " << s.los_drift_az_deg << " el "
              << s.los_drift_el_deg << " total " << s.los_drift_total_deg << " deg; bias rms y "
              << s.bias_error_rms_y_deg_h << " z " << s.bias_error_rms_z_deg_h
              << " deg/h; convergence y " << s.bias_convergence_y_s << " z "
              << s.bias_convergence_z_s << " s; jitter " << s.los_jitter_rms_urad
              << " urad; faults " << r.health.fault_count() << "; wall " << s.wall_s << " s\n";
  }
}

struct Runs {
  std::vector<DriverRunOutput> off;
  std::vector<DriverRunOutput> on;
};
const Runs& runs() {
  static const Runs r = [] {
    Runs x{run(false), run(true)};
    print("off", x.off);
    print("on", x.on);
    return x;
  }();
  return r;
}

// ---- the simulated devices the loop adds (platform/sim/clock, torque, ins) ----

TEST(SimClock, MovesOnlyForwardAndOnlyWhenTold) {
  platform::sim::SimClock clock(100);
  hal::MonotonicClock& c = clock;
  EXPECT_EQ(c.now_ns(), 100U);
  clock.advance_ns(50);
  EXPECT_EQ(c.now_ns(), 150U);
  EXPECT_TRUE(clock.set_ns(1000));
  EXPECT_FALSE(clock.set_ns(999));  // refused: never backwards
  EXPECT_EQ(c.now_ns(), 1000U);
}

TEST(SimTorqueOutput, AppliesTheLastCommandOnlyWhileEnabled) {
  platform::sim::SimTorqueOutput out;
  EXPECT_FALSE(out.command({1.0, 2.0}).has_value());  // not enabled yet
  EXPECT_EQ(out.applied().tau_a_N_m, 0.0);
  ASSERT_TRUE(out.set_limits(5.0, 4.0).has_value());
  ASSERT_TRUE(out.enable(true).has_value());
  ASSERT_TRUE(out.command({1.0, -9.0}).has_value());
  EXPECT_EQ(out.applied().tau_a_N_m, 1.0);
  EXPECT_EQ(out.applied().tau_e_N_m, -4.0);  // clamped by the hal contract
  EXPECT_EQ(out.counters().clamped, 1U);
  ASSERT_TRUE(out.enable(false).has_value());
  EXPECT_EQ(out.applied().tau_a_N_m, 0.0);  // disabled: zero torque
  ASSERT_TRUE(out.enable(true).has_value());
  EXPECT_EQ(out.applied().tau_a_N_m, 0.0);  // re-enabled: nothing stale
  ASSERT_TRUE(out.command({2.0, 1.0}).has_value());
  out.fail_next_commands(1);
  EXPECT_FALSE(out.command({3.0, 3.0}).has_value());  // failed write: disabled, zero
  EXPECT_FALSE(out.enabled());
  EXPECT_EQ(out.applied().tau_a_N_m, 0.0);
  EXPECT_EQ(out.applied().tau_e_N_m, 0.0);
  ASSERT_TRUE(out.enable(true).has_value());
  EXPECT_FALSE(out.command({std::nan(""), 0.0}).has_value());  // non-finite: zero
  EXPECT_EQ(out.applied().tau_a_N_m, 0.0);
  EXPECT_EQ(out.failed_writes(), 1U);
}

TEST(SimInsNode, SamplesReachTheAssemblerThroughTheBusWithTheirValidityTime) {
  platform::sim::SimClock clock(0);
  sim::can::SimCanWire wire(clock);
  sim::can::SimCanNode ins_port(wire, 16);
  sim::can::SimCanNode gimbal_port(wire, 16);
  platform::sim::SimInsNode node(ins_port, {.scenario_epoch_ns = 2'000'000'000});
  drivers::can::GimbalReceiver rx;
  drivers::can::InsSampleAssembler assembler;
  for (int i = 0; i < 300; ++i) {  // 1.5 s: the 20-bit tag wraps once
    const double t_s = 0.005 * i;
    ASSERT_TRUE(clock.set_ns(2'000'000'000 + static_cast<std::uint64_t>(i) * 5'000'000));
    sim::InsSample s;
    s.validity_time_s = t_s;
    s.receive_time_s = t_s;
    s.roll_rad = 0.1;
    s.pitch_rad = -0.2;
    s.yaw_rad = -0.5;  // sent as a 0..2 pi heading
    s.w_b_0_b_rad_s = Eigen::Vector3d(0.01, -0.02, 0.03);
    ASSERT_TRUE(node.send(s).has_value());
    EXPECT_EQ(drivers::can::drain(gimbal_port, rx, 16), 4U);
    drivers::can::InsSample out;
    ASSERT_TRUE(assembler.poll(rx, out)) << i;
    EXPECT_EQ(out.validity_time_us, 2'000'000U + static_cast<std::uint64_t>(i) * 5'000U);
    EXPECT_NEAR(out.roll_rad, 0.1, 1e-4);
    EXPECT_NEAR(out.pitch_rad, -0.2, 1e-4);
    EXPECT_NEAR(std::remainder(out.heading_rad + 0.5, 2.0 * std::numbers::pi), 0.0, 1e-4);
    EXPECT_NEAR(out.q_rad_s, -0.02, 1.5e-4);
    EXPECT_TRUE(out.r_valid);
    EXPECT_TRUE(out.time_synced && out.attitude_valid && out.heading_valid && out.rates_valid);
  }
  EXPECT_EQ(rx.counters().rejected(), 0U);
  EXPECT_EQ(rx.counters().accepted, 1200U);
  EXPECT_EQ(node.counters().frames_sent, 1200U);
  EXPECT_EQ(node.counters().send_failures, 0U);
}

// ---- the paper scenario through the drivers ----

#define SKIP_IF_REDUCED()                                                                   \
  if (reduced()) {                                                                          \
    GTEST_SKIP() << "figure defined over 120 s; checked by the release run, not the short " \
                    "sanitizer run";                                                        \
  }

TEST(DriverLoop, RefusesAnInnerRateThatIsNotADtgDataRate) {
  sim::SimConfig c = sim::default_config();
  c.scenario.inner_rate_hz = 3000.0;
  c.scenario.estimator_rate_hz = 200.0;
  c.scenario.duration_s = 0.1;
  sim::apply_derived(c);
  const auto r = run_closed_loop_through_drivers(c);
  EXPECT_FALSE(r.has_value());
}

TEST(DriverLoop, ShortRunFilterBeatsTheRawLoopAndCountsNoFault) {
  const Runs& r = runs();
  ASSERT_EQ(r.off.size(), seeds().size());
  ASSERT_EQ(r.on.size(), seeds().size());
  for (std::size_t i = 0; i < r.on.size(); ++i) {
    const RunSummary& on = r.on[i].run.summary;
    EXPECT_LT(5.0 * on.los_drift_total_deg, r.off[i].run.summary.los_drift_total_deg);
    EXPECT_LT(on.bias_convergence_y_s, 10.0);
    EXPECT_LT(on.bias_convergence_z_s, 10.0);
  }
}

TEST(DriverLoop, CleanRunsCountNoDriverFault) {
  const Runs& r = runs();
  ASSERT_FALSE(r.on.empty());
  for (const auto* set : {&r.off, &r.on}) {
    for (const DriverRunOutput& o : *set) {
      const DriverHealth& h = o.health;
      EXPECT_EQ(h.fault_count(), 0U) << "seed " << o.run.summary.seed;
      EXPECT_EQ(h.dtg.crc_errors, 0U);
      EXPECT_EQ(h.dtg.skipped_samples, 0U);
      EXPECT_EQ(h.dtg.resets, 0U);
      EXPECT_TRUE(h.dtg_running_at_end);
      EXPECT_EQ(h.can_rx.rejected(), 0U);
      EXPECT_EQ(h.can_rx.frames_lost, 0U);
      EXPECT_EQ(h.torque.rejected, 0U);
      // Every INS sample sent was assembled and fused.
      EXPECT_EQ(h.ins_samples_sent, h.ins_samples_assembled);
      EXPECT_EQ(h.ins_samples_assembled, h.ins_samples_fused);
      EXPECT_GT(h.dtg.good_samples, 0U);
      EXPECT_GT(h.encoder_channel[1].edges + h.encoder_channel[2].edges, 0U);
    }
  }
}

TEST(DriverLoop, WithoutTheFilterTheSightDrifts2p5To4p5DegIn120s) {
  SKIP_IF_REDUCED();
  const Runs& r = runs();
  ASSERT_FALSE(r.off.empty());
  const SummaryStats st = summarize(summaries(r.off));
  EXPECT_GE(st.median.los_drift_az_deg, 2.5);
  EXPECT_LE(st.median.los_drift_az_deg, 4.5);
  EXPECT_GE(st.median.los_drift_el_deg, 2.5);
  EXPECT_LE(st.median.los_drift_el_deg, 4.5);
}

TEST(DriverLoop, WithTheFilterTheDriftIsNegligible) {
  SKIP_IF_REDUCED();
  const Runs& r = runs();
  ASSERT_FALSE(r.on.empty());
  const SummaryStats st = summarize(summaries(r.on));
  EXPECT_LE(st.median.los_drift_total_deg, 0.1);
  double worst = 0.0;
  for (const DriverRunOutput& o : r.on) {
    worst = std::max(worst, o.run.summary.los_drift_total_deg);
  }
  EXPECT_LE(worst, 0.25);
}

TEST(DriverLoop, BiasErrorRmsMeetsTheFigures) {
  SKIP_IF_REDUCED();
  const Runs& r = runs();
  ASSERT_FALSE(r.on.empty());
  const SummaryStats st = summarize(summaries(r.on));
  EXPECT_LE(st.median.bias_error_rms_y_deg_h, 10.0);
  EXPECT_LE(st.median.bias_error_rms_z_deg_h, 12.0);
}

TEST(DriverLoop, BiasEstimatesComeWithin10DegPerHourInUnder10s) {
  SKIP_IF_REDUCED();
  const Runs& r = runs();
  ASSERT_FALSE(r.on.empty());
  const SummaryStats st = summarize(summaries(r.on));
  EXPECT_LT(st.median.bias_convergence_y_s, 10.0);
  EXPECT_LT(st.median.bias_convergence_z_s, 10.0);
}

TEST(DriverLoop, InjectedFaultsAreCountedAndTheDriftFigureHolds) {
  const double d = duration_s();
  DriverFaultPlan faults;
  faults.dtg_crc_error_s = {0.25 * d, 0.5 * d, 0.75 * d};
  faults.ins_frame_drop_s = {0.4 * d};
  auto r = run_closed_loop_through_drivers(config(true, 1), {}, faults);
  ASSERT_TRUE(r.has_value()) << r.error();
  const DriverHealth& h = r->health;
  EXPECT_EQ(h.dtg.crc_errors, 3U);
  EXPECT_EQ(h.dtg.skipped_samples, 3U);  // each rejected frame's sample shows as a gap
  EXPECT_EQ(h.dtg_held_steps, 3U);
  EXPECT_EQ(h.dtg.resets, 0U);
  EXPECT_TRUE(h.dtg_running_at_end);
  EXPECT_EQ(h.can_frames_dropped_on_wire, 1U);
  EXPECT_EQ(h.can_rx.frames_lost, 1U);
  EXPECT_EQ(h.can_rx.accepted_after_gap, 1U);
  EXPECT_EQ(h.can_rx.rejected(), 0U);
  EXPECT_EQ(h.ins_samples_assembled + 1, h.ins_samples_sent);  // the sample missing a frame
  EXPECT_GT(h.fault_count(), 0U);
  const RunSummary& s = r->run.summary;
  std::cout << "faults seed 1: drift total " << s.los_drift_total_deg << " deg, bias rms y "
            << s.bias_error_rms_y_deg_h << " z " << s.bias_error_rms_z_deg_h << " deg/h\n";
  // One run: the median figure over 120 s; the worst-case one over the short sanitizer run.
  EXPECT_LE(s.los_drift_total_deg, reduced() ? 0.25 : 0.1);
}

}  // namespace
}  // namespace gimbal::loop
