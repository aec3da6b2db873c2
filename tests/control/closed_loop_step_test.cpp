// The Stabilizer closing the loop on the linear model (fine RK4, zero-order-hold torque): a
// step of the inertial rate set-point. The natural frequency and damping are identified from
// the sampled joint-rate response: the deviation d[k] = y[k] - y_set obeys, for a second-order
// loop, d[k] = -a1 d[k-1] - a0 d[k-2]; a least-squares fit of (a1, a0) gives the discrete
// poles z, and s = ln(z) / T gives wn = |s|, xi = -Re(s) / |s|. (A fit of the continuous
// closed-loop step response with its zero at -wn / (2 xi) would be biased by the sampled
// loop's different zero, see pole_matching.hpp; the poles are what the design sets.)
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <ostream>
#include <vector>

#include "gimbal/control/pole_matching.hpp"
#include "linear_plant_sim.hpp"

namespace gimbal::ctl {
namespace {

struct Identified {
  double wn_hz = 0.0;
  double xi = 0.0;
};

Identified identify_second_order(const std::vector<double>& y, double y_set, double dt_s) {
  Eigen::Matrix2d normal = Eigen::Matrix2d::Zero();
  Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
  for (std::size_t k = 2; k < y.size(); ++k) {
    const Eigen::Vector2d phi(-(y[k - 1] - y_set), -(y[k - 2] - y_set));
    normal += phi * phi.transpose();
    rhs += phi * (y[k] - y_set);
  }
  const Eigen::Vector2d a = normal.ldlt().solve(rhs);  // (a1, a0)
  const std::complex<double> disc = std::sqrt(std::complex<double>(a(0) * a(0) - 4.0 * a(1)));
  const std::complex<double> z = 0.5 * (-a(0) + disc);
  const std::complex<double> s = std::log(z) / dt_s;
  return {std::abs(s) / (2.0 * std::numbers::pi), -s.real() / std::abs(s)};
}

struct StepCase {
  double wn_hz, xi, rate_hz;
  int axis;  // 0: azimuth (r_md step), 1: elevation (q_md step)
};

void PrintTo(const StepCase& c, std::ostream* os) {
  *os << c.wn_hz << " Hz, xi " << c.xi << ", " << c.rate_hz << " Hz, axis " << c.axis;
}

class ClosedLoopStep : public ::testing::TestWithParam<StepCase> {};

TEST_P(ClosedLoopStep, IdentifiedNaturalFrequencyAndDampingMatchDesignWithinTenPercent) {
  const StepCase c = GetParam();
  const LinearModel model = linearize_at_paper_point(GimbalParams{});
  StabilizerConfig cfg;
  cfg.wn_hz = c.wn_hz;
  cfg.xi = c.xi;
  cfg.rate_hz = c.rate_hz;
  Stabilizer stab;
  ASSERT_EQ(stab.configure(cfg, model), StabilizerStatus::kOk);
  test::LinearPlantSim plant(model);

  const double step_rad_s = 0.01;
  const double dt_s = 1.0 / c.rate_hz;
  const int steps = static_cast<int>(0.04 * c.rate_hz);  // 40 ms: the transient is ~10 ms
  const auto log = test::run_closed_loop(stab, plant, dt_s, steps, c.axis == 0 ? step_rad_s : 0.0,
                                         c.axis == 1 ? step_rad_s : 0.0);
  std::vector<double> y;
  for (const auto& s : log) {
    ASSERT_FALSE(s.out.saturated_a || s.out.saturated_e);
    y.push_back(c.axis == 0 ? s.in.psi_m_rate_rad_s : s.in.theta_m_rate_rad_s);
  }
  const Identified id = identify_second_order(y, step_rad_s, dt_s);
  std::printf("axis %d at %.0f Hz: identified wn %.3f Hz, xi %.4f\n", c.axis, c.rate_hz, id.wn_hz,
              id.xi);
  EXPECT_NEAR(id.wn_hz / c.wn_hz, 1.0, 0.10) << "wn identified " << id.wn_hz << " Hz";
  EXPECT_NEAR(id.xi / c.xi, 1.0, 0.10) << "xi identified " << id.xi;
  // Integral action: the set-point is reached.
  EXPECT_NEAR(y.back(), step_rad_s, 1e-4 * step_rad_s);
  // The other axis stays still: the inversion decouples through M0's product of inertia.
  const double other =
      c.axis == 0 ? log.back().in.theta_m_rate_rad_s : log.back().in.psi_m_rate_rad_s;
  EXPECT_LT(std::abs(other), 1e-4 * step_rad_s);
}

INSTANTIATE_TEST_SUITE_P(PaperAndSlowDesigns, ClosedLoopStep,
                         ::testing::Values(StepCase{100.0, 0.8, 2000.0, 0},
                                           StepCase{100.0, 0.8, 2000.0, 1},
                                           StepCase{50.0, 0.8, 4000.0, 0},
                                           StepCase{50.0, 0.8, 4000.0, 1}));

// [controller] wn_elevation_hz: the elevation's own, slower loop (an axis with a structural
// mode, docs/tuning.md) while the azimuth keeps wn_hz; each axis steps at its own natural
// frequency, and the inversion still keeps the other still.
TEST(ClosedLoopStepPerAxis, EachAxisClosesAtItsOwnNaturalFrequency) {
  const LinearModel model = linearize_at_paper_point(GimbalParams{});
  StabilizerConfig cfg;
  cfg.wn_hz = 100.0;
  cfg.wn_e_hz = 30.0;
  Stabilizer stab;
  ASSERT_EQ(stab.configure(cfg, model), StabilizerStatus::kOk);
  const double dt_s = 1.0 / cfg.rate_hz;
  EXPECT_DOUBLE_EQ(stab.kp_discrete(1),
                   pole_matched_pi_gains(2.0 * std::numbers::pi * 30.0, cfg.xi, dt_s).kp_1_s);
  EXPECT_DOUBLE_EQ(stab.ki_discrete(0),
                   pole_matched_pi_gains(2.0 * std::numbers::pi * 100.0, cfg.xi, dt_s).ki_1_s2);
  for (int axis : {0, 1}) {
    test::LinearPlantSim plant(model);
    stab.reset();
    const double step_rad_s = 0.01;
    const auto log = test::run_closed_loop(stab, plant, dt_s, 200, axis == 0 ? step_rad_s : 0.0,
                                           axis == 1 ? step_rad_s : 0.0);
    std::vector<double> y;
    for (const auto& s : log) {
      y.push_back(axis == 0 ? s.in.psi_m_rate_rad_s : s.in.theta_m_rate_rad_s);
    }
    const Identified id = identify_second_order(y, step_rad_s, dt_s);
    EXPECT_NEAR(id.wn_hz / (axis == 0 ? 100.0 : 30.0), 1.0, 0.10) << "axis " << axis;
    EXPECT_NEAR(y.back(), step_rad_s, 1e-3 * step_rad_s) << "axis " << axis;
    const double other =
        axis == 0 ? log.back().in.theta_m_rate_rad_s : log.back().in.psi_m_rate_rad_s;
    EXPECT_LT(std::abs(other), 1e-4 * step_rad_s) << "axis " << axis;
  }
  // An axis's own wn meets the rule wn_hz meets.
  cfg.wn_e_hz = 400.0;  // 2 pi 400 / 2000 > 1
  EXPECT_EQ(stab.configure(cfg, model), StabilizerStatus::kBadGains);
  cfg.wn_e_hz = -1.0;
  EXPECT_EQ(stab.configure(cfg, model), StabilizerStatus::kBadGains);
}

}  // namespace
}  // namespace gimbal::ctl
