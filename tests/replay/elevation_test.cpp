// An elevation encoder at 90 deg (inside the DBC's [-90, 90], with a valid CRC) is where eq. (4)
// and the bias coupling are singular: the replay must never write a NaN or negative sigma
// there; the estimator refuses those steps, the replay counts and reports them.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "gimbal/drivers/can/messages.hpp"
#include "gimbal/replay/estimator_replay.hpp"
#include "gimbal/replay/state_history.hpp"
#include "replay_support.hpp"

namespace gimbal::replay {
namespace {

using namespace test;  // NOLINT(google-build-using-namespace): the tests' helpers
namespace can = drivers::can;

/// Sets EncEl of every GMB_EstEncoders from capture time `from_us` on.
void set_elevation(LoadedCapture& c, double theta_m_rad, std::uint64_t from_us) {
  for (LoadedCapture::Frame& f : c.frames) {
    can::EstEncoders e;
    if (f.time_us >= from_us && decode(f, e)) {
      e.theta_m_rad = theta_m_rad;
      encode_into(f, e);
    }
  }
}

TEST(ReplayElevation, At90DegNoSigmaIsNanOrNegativeAndTheStepsAreReported) {
  LoadedCapture c = load_file("paper_seed1_10s.log");
  set_elevation(c, 0.5 * std::numbers::pi, 5'000'000);
  auto r = replay_estimator(c, default_firmware_config());
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->input.host_rx.out_of_range, 0U);  // 90 deg is inside the DBC's range
  for (const StateRecord& s : r->states) {
    for (int i = 0; i < 3; ++i) {
      ASSERT_TRUE(std::isfinite(s.bias_sigma_deg_h[i]) && s.bias_sigma_deg_h[i] >= 0.0)
          << "t " << s.t_s << " axis " << i << ": " << s.bias_sigma_deg_h[i];
      ASSERT_TRUE(std::isfinite(s.attitude_sigma_deg[i]) && s.attitude_sigma_deg[i] >= 0.0)
          << "t " << s.t_s << " axis " << i << ": " << s.attitude_sigma_deg[i];
      ASSERT_TRUE(std::isfinite(s.bias_deg_h[i])) << "t " << s.t_s;
    }
  }
  EXPECT_EQ(states_csv(r->states).find("nan"), std::string::npos);
  EXPECT_GT(r->singular_steps, 400U);  // 5 s at 200 Hz, every other step (re-align between)
  EXPECT_GT(r->beyond_elevation_limit, 900U);
  ASSERT_FALSE(r->problems.empty());
  EXPECT_NE(r->problems.front().find("singular"), std::string::npos) << r->problems.front();
}

TEST(ReplayElevation, OneEncoderStepBelow90DegReplaysWithFiniteSigmas) {
  LoadedCapture c = load_file("paper_seed1_10s.log");
  set_elevation(c, (90.0 - 0.0054931640625) * est::units::kDeg, 5'000'000);
  auto r = replay_estimator(c, default_firmware_config());
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->singular_steps, 0U);
  EXPECT_GT(r->beyond_elevation_limit, 900U);  // counted: beyond controller.max_elevation_deg
  EXPECT_EQ(states_csv(r->states).find("nan"), std::string::npos);
  for (const StateRecord& s : r->states) {
    ASSERT_TRUE(std::isfinite(s.bias_sigma_deg_h[1]) && s.bias_sigma_deg_h[1] >= 0.0);
  }
}

}  // namespace
}  // namespace gimbal::replay
