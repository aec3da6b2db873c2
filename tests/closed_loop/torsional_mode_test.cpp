// A gimbal with a torsional mode between motor and payload ([truth] drive_elevation), which the
// paper's rigid-body loop does not model: untuned, the loop shakes; with its bandwidth lowered
// and a notch on the mode, it is back to a few microradians.
#include <gtest/gtest.h>

#include "gimbal/closed_loop/closed_loop.hpp"
#include "gimbal/plant/drive_train.hpp"
#include "gimbal/plant/gimbal_dynamics.hpp"

namespace gimbal::sim::closed_loop {
namespace {

/// The paper's scenario for 10 s on a gimbal whose elevation shaft rings at 150 Hz with damping
/// 0.02 (a 0.02 kg m^2 rotor on the payload's 0.18 kg m^2).
sim::SimConfig flexible_elevation() {
  sim::SimConfig c = sim::default_config();
  c.scenario.duration_s = 10.0;
  c.scenario.bias_estimation = true;
  const double j_p = sim::plant::GimbalDynamics(c.plant).mass_matrix_kg_m2(0.0)(1, 1);
  c.truth.drive.elevation = sim::plant::for_mode(150.0, 0.02, 0.02, j_p);
  return c;
}

TEST(TorsionalMode, ThePaperLoopShakesOnAFlexibleShaft) {
  auto rigid = run_closed_loop([] {
    sim::SimConfig c = sim::default_config();
    c.scenario.duration_s = 10.0;
    return c;
  }());
  auto flexible = run_closed_loop(flexible_elevation());
  ASSERT_TRUE(rigid && flexible);
  EXPECT_LT(rigid->summary.los_jitter_rms_urad, 10.0);
  // In a 20-s gimbal-sim run: 1.86 mrad of jitter, the sight line 52 deg off (torque-limited
  // shaking).
  EXPECT_GT(flexible->summary.los_jitter_rms_urad, 1000.0);
  EXPECT_GT(flexible->summary.los_drift_total_deg, 10.0);
}

TEST(TorsionalMode, ALowerBandwidthAndANotchOnTheModeSettleIt) {
  sim::SimConfig c = flexible_elevation();
  c.controller.wn_hz = 30.0;
  auto lowered = run_closed_loop(c);  // no notch: still unstable at 30 Hz
  c.controller.notch_e[0] = {.center_hz = 150.0, .bandwidth_hz = 60.0, .depth_db = 20.0};
  c.controller.notch_count_e = 1;
  auto notched = run_closed_loop(c);
  ASSERT_TRUE(lowered && notched);
  EXPECT_GT(lowered->summary.los_jitter_rms_urad, 1000.0);
  // In a 20-s gimbal-sim run: 12.8 urad, 0.145 deg of drift (the rigid paper loop: 6.9 urad,
  // 0.136 deg).
  EXPECT_LT(notched->summary.los_jitter_rms_urad, 20.0);
  EXPECT_LT(notched->summary.los_drift_total_deg, 0.3);
}

}  // namespace
}  // namespace gimbal::sim::closed_loop
