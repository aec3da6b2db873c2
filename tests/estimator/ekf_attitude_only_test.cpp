// The Schmidt ("consider") update used for the first INS fusion after a gap: the attitude is
// corrected exactly as the full update corrects it, the bias estimate and its covariance are
// left untouched, and the covariance stays the honest one of that suboptimal gain.
#include <gtest/gtest.h>

#include "ekf_truth_sim.hpp"

namespace gimbal::est {
namespace {

// A filter that has converged for 30 s and then coasted for gap_s without measurements, so
// that the attitude and bias errors are strongly correlated (the case the gap rule is for).
struct Coasted {
  AttitudeBiasEkf ekf;
  testing::EkfTruthSim sim;
};

Coasted coasted(double gap_s) {
  EkfConfig c;
  c.earth_rate_enabled = false;
  const Vec3 b_true = Vec3(1.0, 80.0, -60.0) * units::kDegPerHour;
  Coasted out{AttitudeBiasEkf{},
              testing::EkfTruthSim(c, 11, {0.2, -0.3, 0.4}, Vec3(0.01, -0.02, 0.015), b_true)};
  EXPECT_EQ(out.ekf.configure(c), EkfStatus::kOk);
  EXPECT_EQ(out.ekf.initialize(out.sim.measure()), EkfStatus::kOk);
  const int converge = 200 * 30;
  const int gap = static_cast<int>(gap_s * 200.0);
  for (int k = 0; k < converge + gap; ++k) {
    EXPECT_EQ(out.ekf.propagate(out.sim.step(0.005)), EkfStatus::kOk);
    if (k < converge) {
      static_cast<void>(out.ekf.update(out.sim.measure()));
    }
  }
  return out;
}

TEST(EkfAttitudeOnly, CorrectsTheAttitudeAsTheFullUpdateAndLeavesTheBiasAlone) {
  Coasted a = coasted(10.0);
  AttitudeBiasEkf full = a.ekf;
  const AttitudeMeasurement z = a.sim.measure();
  const Vec3 bias_before = a.ekf.bias_rad_s();
  const Mat3 p_bb_before = a.ekf.covariance().bottomRightCorner<3, 3>();
  const UpdateResult r_full = full.update(z);
  const UpdateResult r = a.ekf.update_attitude_only(z);
  ASSERT_TRUE(r.accepted);
  ASSERT_TRUE(r_full.accepted);
  EXPECT_EQ(r.innovation_rad, r_full.innovation_rad);
  EXPECT_EQ(r.nis, r_full.nis);
  // Same attitude correction K_a z (K_a = P_pp S^-1 in both).
  EXPECT_LT(log_so3(a.ekf.C_n_m() * full.C_n_m().transpose()).norm(), 1e-12);
  // The full update moves the bias (the 10-s coast correlated attitude and bias); this one
  // does not, and leaves the bias covariance as it was.
  EXPECT_GT((full.bias_rad_s() - bias_before).norm(), 0.01 * units::kDegPerHour);
  EXPECT_EQ(a.ekf.bias_rad_s(), bias_before);
  EXPECT_LT((a.ekf.covariance().bottomRightCorner<3, 3>() - p_bb_before).norm(),
            1e-12 * p_bb_before.norm());
  EXPECT_TRUE(a.ekf.covariance_healthy());
  // With H = [I 0] the attitude block of the Joseph form depends on the attitude rows of the
  // gain only: it is the full update's.
  const Mat3 p_pp = a.ekf.covariance().topLeftCorner<3, 3>();
  EXPECT_LT((p_pp - full.covariance().topLeftCorner<3, 3>()).norm(), 1e-9 * p_pp.norm());
}

TEST(EkfAttitudeOnly, TheInnovationGateStillApplies) {
  Coasted a = coasted(1.0);
  AttitudeMeasurement z = a.sim.measure();
  z.yaw_rad += 5.0 * units::kDeg;  // far outside S
  const Mat3 c_before = a.ekf.C_n_m();
  const UpdateResult r = a.ekf.update_attitude_only(z);
  EXPECT_FALSE(r.accepted);
  EXPECT_GT(r.nis, a.ekf.config().innovation_gate_nis);
  EXPECT_EQ(a.ekf.C_n_m(), c_before);
}

TEST(EkfAttitudeOnly, BiasEstimationResumesWithTheNextFullUpdates) {
  Coasted a = coasted(10.0);
  static_cast<void>(a.ekf.update_attitude_only(a.sim.measure()));
  for (int k = 0; k < 200 * 20; ++k) {
    ASSERT_EQ(a.ekf.propagate(a.sim.step(0.005)), EkfStatus::kOk);
    static_cast<void>(a.ekf.update(a.sim.measure()));
  }
  const Vec6 dx = a.sim.error_of(a.ekf);
  const Vec3 sigma_b = a.ekf.bias_sigma_rad_s();
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::abs(dx(3 + i)), 4.0 * sigma_b(i)) << "axis " << i;
  }
}

}  // namespace
}  // namespace gimbal::est
