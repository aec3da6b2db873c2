// The simulated gimbal rests on its mechanical stops (fw::ModeConfig's cage limits): with the
// torques off it swings no further, as the real one would not (before, the fault soak's long
// stalls in SAFE left it past -90 deg of elevation, upside down). The runs inside the stops
// are unchanged: tests/lockstep's figures are the same.
#include <gtest/gtest.h>

#include <numbers>

#include "gimbal/firmware/modes/mode_machine.hpp"
#include "gimbal/lockstep/sim_board.hpp"

namespace gimbal::sim::lockstep {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(SimBoardStops, AJointSwingingOutRestsOnItsStop) {
  sim::SimConfig c = sim::default_config();
  c.scenario.initial_theta_m_rate_rad_s = -2.0;  // falling towards the -20 deg stop
  c.scenario.initial_psi_m_rate_rad_s = 6.0;     // and the azimuth towards +170 deg
  auto made = SimBoard::create(c);
  ASSERT_TRUE(made.has_value()) << made.error();
  SimBoard& b = **made;
  b.start_scenario(0);
  ASSERT_FALSE(b.torque().enabled());
  const fw::ModeConfig stops{};
  double lowest = 0.0;
  for (std::uint64_t k = 1; k <= 2000; ++k) {  // 1 s
    b.advance_to(k * 500'000);
    lowest = std::min(lowest, b.state().theta_m_rad);
    EXPECT_LE(b.state().psi_m_rad, stops.cage_psi_m_max_rad) << k;
  }
  EXPECT_DOUBLE_EQ(lowest, stops.cage_theta_m_min_rad);
  EXPECT_NEAR(stops.cage_theta_m_min_rad, -20.0 * kDeg, 1e-12);
  EXPECT_GE(b.state().theta_m_rad, stops.cage_theta_m_min_rad);
  EXPECT_TRUE(b.plant_finite());
}

}  // namespace
}  // namespace gimbal::sim::lockstep
