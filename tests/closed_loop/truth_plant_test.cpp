// A simulated gimbal that differs from the firmware's model of it ([truth]): lighter or heavier,
// with more friction, or with a torsional mode between motor and payload, which the paper's
// rigid-body loop does not model (untuned, the loop shakes; with its bandwidth lowered and a
// notch on the mode, it is back to a few microradians).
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

TEST(TruthPlant, ByDefaultTheSimulatedGimbalIsTheModel) {
  const sim::SimConfig c = sim::default_config();
  const ctl::GimbalParams p = sim::true_plant(c);
  EXPECT_EQ(p.m_m_kg, c.plant.m_m_kg);
  EXPECT_EQ(p.J_Gm_m_kg_m2, c.plant.J_Gm_m_kg_m2);
  EXPECT_EQ(p.b_e_N_m_s_rad, c.plant.b_e_N_m_s_rad);
}

TEST(TruthPlant, TheScaleScalesTheJointMassMatrixAndFrictionAdds) {
  sim::SimConfig c = sim::default_config();
  c.truth.inertia_scale = 0.6;
  c.truth.friction_add_e_N_m_s_rad = 0.5;
  const ctl::GimbalParams p = sim::true_plant(c);
  const Eigen::Matrix2d model = sim::plant::GimbalDynamics(c.plant).mass_matrix_kg_m2(0.3);
  const Eigen::Matrix2d truth = sim::plant::GimbalDynamics(p).mass_matrix_kg_m2(0.3);
  EXPECT_LT((truth - 0.6 * model).norm(), 1e-12 * model.norm());
  EXPECT_DOUBLE_EQ(p.b_e_N_m_s_rad, c.plant.b_e_N_m_s_rad + 0.5);
  EXPECT_EQ(p.b_a_N_m_s_rad, c.plant.b_a_N_m_s_rad);
}

// The dynamic inversion with the inertia 40 % too high or 60 % too low changes the loop gain by
// 1.67 or 0.63: the paper's loop stays stable on both (6.8 and 7.1 urad in 20-s gimbal-sim runs,
// with 0.5 N m s/rad of friction added).
TEST(TruthPlant, ThePaperLoopHoldsALighterAndAHeavierGimbal) {
  for (const double scale : {0.6, 1.6}) {
    sim::SimConfig c = sim::default_config();
    c.scenario.duration_s = 10.0;
    c.truth.inertia_scale = scale;
    c.truth.friction_add_e_N_m_s_rad = 0.5;
    auto r = run_closed_loop(c);
    ASSERT_TRUE(r) << r.error();
    EXPECT_LT(r->summary.los_jitter_rms_urad, 10.0) << scale;
    EXPECT_LT(r->summary.los_drift_total_deg, 0.3) << scale;
  }
}

}  // namespace
}  // namespace gimbal::sim::closed_loop
