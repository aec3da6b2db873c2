// Anti-windup: a large rate step against a small torque limit. While the command is clamped
// and the error pushes further into the clamp the integral must not move, so it stays within
// what the limit itself needs (a computed bound); once the rate crosses the set-point (the
// error reverses) the loop must settle within a few design time constants. The same case with
// anti-windup disabled (a config switch that exists for this test) winds up and overshoots for
// a long time, so the bounds below are ones a plain integrator breaks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <vector>

#include "linear_plant_sim.hpp"

namespace gimbal::ctl {
namespace {

struct WindupCase {
  int axis;  // 0: azimuth rate step (r_md), 1: elevation rate step (q_md)
  double step_rad_s;
  double tau_max_N_m;
  double duration_s;
};

struct WindupRun {
  int held_steps = 0;        ///< steps the stabilizer reported the integral held
  int held_unsaturated = 0;  ///< held although the output was not clamped (must be 0)
  int integral_moves_while_held = 0;
  double max_abs_integral_rad = 0.0;
  double integral_bound_rad = 0.0;  ///< what +-tau_max (plus the trim) needs, doubled
  double overshoot_rad_s = 0.0;     ///< beyond the set-point, in the step's direction
  bool crossed = false;             ///< the error reversed
  bool settled = false;             ///< within 1 % of the step at the end of the run
  /// From the first crossing to the last sample outside 1 % (the rest of the run if never
  /// settled); <= 0 when the rate entered the band before it crossed.
  double settle_after_crossing_s = 0.0;
};

WindupRun run(const WindupCase& c, bool anti_windup) {
  const LinearModel model = linearize_at_paper_point(GimbalParams{});
  StabilizerConfig cfg;
  cfg.anti_windup = anti_windup;
  (c.axis == 0 ? cfg.tau_max_a_N_m : cfg.tau_max_e_N_m) = c.tau_max_N_m;
  Stabilizer stab;
  EXPECT_EQ(stab.configure(cfg, model), StabilizerStatus::kOk);
  double r_bound_rad = 0.0;
  test::LinearPlantSim plant(model, 4);
  const double dt_s = 1.0 / cfg.rate_hz;
  const auto idx = static_cast<Eigen::Index>(c.axis);
  // With the integral alone in the command: tau_i = M0_ii ki_d I_i + trim_i.
  r_bound_rad = 2.0 * (c.tau_max_N_m + std::abs(model.tau_trim_N_m(idx))) /
                (stab.ki_discrete() * model.M0_kg_m2(idx, idx));
  const auto log =
      test::run_closed_loop(stab, plant, dt_s, static_cast<int>(c.duration_s * cfg.rate_hz),
                            c.axis == 0 ? c.step_rad_s : 0.0, c.axis == 1 ? c.step_rad_s : 0.0);
  WindupRun r;
  r.integral_bound_rad = r_bound_rad;
  const double sign = c.step_rad_s > 0.0 ? 1.0 : -1.0;
  Eigen::Vector2d prev_integral = Eigen::Vector2d::Zero();
  std::size_t first_cross = log.size();
  std::size_t last_outside = 0;
  for (std::size_t k = 0; k < log.size(); ++k) {
    const test::LoopSample& s = log[k];
    const double y = c.axis == 0 ? s.in.psi_m_rate_rad_s : s.in.theta_m_rate_rad_s;
    const double e = c.step_rad_s - y;  // joint-rate error of the stepped axis
    const bool clamped = c.axis == 0 ? s.out.saturated_a : s.out.saturated_e;
    if (c.axis == 0 ? s.out.integral_held_a : s.out.integral_held_e) {
      ++r.held_steps;
      r.held_unsaturated += clamped ? 0 : 1;
      r.integral_moves_while_held += s.integral_rad(idx) != prev_integral(idx) ? 1 : 0;
    }
    prev_integral = s.integral_rad;
    r.max_abs_integral_rad = std::max(r.max_abs_integral_rad, std::abs(s.integral_rad(idx)));
    if (first_cross == log.size() && sign * e < 0.0) {
      first_cross = k;
    }
    r.overshoot_rad_s = std::max(r.overshoot_rad_s, -sign * e);
    if (std::abs(e) > 0.01 * std::abs(c.step_rad_s)) {
      last_outside = k;
    }
  }
  r.crossed = first_cross < log.size();
  r.settled = last_outside + 1 < log.size();
  r.settle_after_crossing_s =
      (static_cast<double>(last_outside) - static_cast<double>(first_cross)) * dt_s;
  return r;
}

void PrintTo(const WindupCase& c, std::ostream* os) {
  *os << "axis " << c.axis << ", step " << c.step_rad_s << " rad/s, limit " << c.tau_max_N_m
      << " N m";
}

class AntiWindup : public ::testing::TestWithParam<WindupCase> {};

TEST_P(AntiWindup, IntegralHoldsWhileSaturatedAndLoopRecoversWithoutLongOvershoot) {
  const WindupCase c = GetParam();
  const WindupRun aw = run(c, true);
  const WindupRun plain = run(c, false);
  const double overshoot_bound = 0.02 * std::abs(c.step_rad_s);
  const double settle_bound_s = 0.02;  // 10 closed-loop time constants 1/(xi wn) = 2 ms

  EXPECT_GT(aw.held_steps, 100) << "the case must saturate for a while";
  EXPECT_EQ(aw.held_unsaturated, 0);
  EXPECT_EQ(aw.integral_moves_while_held, 0);
  EXPECT_LT(aw.max_abs_integral_rad, aw.integral_bound_rad);
  EXPECT_TRUE(aw.crossed);
  EXPECT_TRUE(aw.settled);
  EXPECT_LT(aw.overshoot_rad_s, overshoot_bound);
  EXPECT_LT(aw.settle_after_crossing_s, settle_bound_s);
  // The plain integrator breaks both bounds in the same case.
  EXPECT_EQ(plain.held_steps, 0);
  EXPECT_GT(plain.max_abs_integral_rad, 100.0 * plain.integral_bound_rad);
  EXPECT_GT(plain.overshoot_rad_s, 10.0 * overshoot_bound);
  EXPECT_GT(plain.settle_after_crossing_s, 10.0 * settle_bound_s);
  std::printf(
      "axis %d: overshoot %.3g (plain %.3g) rad/s, settle %.3g (plain %.3g%s) s, "
      "max |I| %.3g (plain %.3g, bound %.3g) rad, %d held steps\n",
      c.axis, aw.overshoot_rad_s, plain.overshoot_rad_s, aw.settle_after_crossing_s,
      plain.settle_after_crossing_s, plain.settled ? "" : ", not settled", aw.max_abs_integral_rad,
      plain.max_abs_integral_rad, aw.integral_bound_rad, aw.held_steps);
}

INSTANTIATE_TEST_SUITE_P(BothAxesBothSigns, AntiWindup,
                         ::testing::Values(WindupCase{0, 1.0, 1.0, 4.0},
                                           WindupCase{0, -0.5, 1.0, 4.0},
                                           WindupCase{1, 0.2, 0.9, 1.5}));

}  // namespace
}  // namespace gimbal::ctl
