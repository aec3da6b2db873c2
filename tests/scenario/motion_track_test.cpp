// Recorded motion (motion_track.hpp): its angle, rate and acceleration agree with one
// another; it holds outside its span; bad recordings are refused; VehicleMotion plays it;
// evaluating does not allocate. motion_track_accuracy_test.cpp checks it against the analytic
// motion it was recorded from.
#include "gimbal/scenario/motion_track.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <memory>
#include <vector>

#include "alloc_counter.hpp"
#include "gimbal/estimator/rotation.hpp"
#include "motion_track_recording.hpp"

namespace gimbal::sim {
namespace {

using track_test::build;
using track_test::kDeg;
using track_test::record;

// The track's rate is the derivative of its angle and its accel that of its rate. The spline is
// cubic per 5 ms interval, so a central difference with step k errs by at most k^2/6 J for the
// rate (J the largest jerk) and k/2 J for the accel (the rate is quadratic per interval; a
// difference across a node sees the jerk step, at most 2 J): those are the bounds, J measured
// from the track itself, plus rounding (1e-16 rad / k).
TEST(MotionTrack, RateIsTheDerivativeOfTheAngleAndAccelOfTheRate) {
  const MotionTrack tr = build(record(*motion_preset("rough"), 0.0, 20.0));
  const double h = tr.fit().period_s;
  constexpr double k = 1e-4;
  using Get = AngleState (MotionTrack::*)(double) const;
  for (const Get get :
       {&MotionTrack::roll, &MotionTrack::pitch, &MotionTrack::yaw, &MotionTrack::psi_t}) {
    const auto f = [&](double t) { return (tr.*get)(t); };
    double jerk = 0.0;  // max |accel'|: the accel is linear per interval
    for (double t = h / 2; t < 20.0; t += h) {
      jerk = std::max(jerk, std::abs(f(t + 1e-4).accel_rad_s2 - f(t - 1e-4).accel_rad_s2) / 2e-4);
    }
    ASSERT_GT(jerk, 0.0);
    const double rounding = 1e-16 / k;
    // Every point straddles a node (node + k / 2), so a step there would show as well.
    for (double t = 0.1 + k / 2; t < 19.9; t += 7 * h) {
      const double d_angle = (f(t + k).angle_rad - f(t - k).angle_rad) / (2 * k);
      const double d_rate = (f(t + k).rate_rad_s - f(t - k).rate_rad_s) / (2 * k);
      ASSERT_NEAR(f(t).rate_rad_s, d_angle, k * k / 6 * jerk + rounding) << t;
      ASSERT_NEAR(f(t).accel_rad_s2, d_rate, k / 2 * jerk + rounding) << t;
    }
  }
}

TEST(MotionTrack, HoldsTheEndAttitudeWithZeroRateOutsideItsSpan) {
  const MotionTrack tr = build(record(paper_motion(), 2.0, 12.0));
  EXPECT_DOUBLE_EQ(tr.begin_s(), 2.0);
  EXPECT_NEAR(tr.end_s(), 12.0, 1e-12);
  using Get = AngleState (MotionTrack::*)(double) const;
  for (const Get get :
       {&MotionTrack::roll, &MotionTrack::pitch, &MotionTrack::yaw, &MotionTrack::psi_t}) {
    const AngleState first = (tr.*get)(tr.begin_s() + 1e-9);
    const AngleState last = (tr.*get)(tr.end_s() - 1e-9);
    EXPECT_NE(first.rate_rad_s, 0.0);  // it moves inside
    for (const double t : {-5.0, 0.0, 2.0}) {
      const AngleState s = (tr.*get)(t);
      EXPECT_NEAR(s.angle_rad, first.angle_rad, 1e-9 * std::abs(first.rate_rad_s) + 1e-15);
      EXPECT_EQ(s.rate_rad_s, 0.0);
      EXPECT_EQ(s.accel_rad_s2, 0.0);
    }
    for (const double t : {tr.end_s(), 12.5, 1e6}) {
      const AngleState s = (tr.*get)(t);
      EXPECT_NEAR(s.angle_rad, last.angle_rad, 1e-9 * std::abs(last.rate_rad_s) + 1e-15);
      EXPECT_EQ(s.rate_rad_s, 0.0);
      EXPECT_EQ(s.accel_rad_s2, 0.0);
    }
  }
}

TEST(MotionTrack, WithoutSmoothingItGoesThroughTheRecording) {
  const std::vector<TrackSample> s = record(*motion_preset("rough"), 0.0, 5.0);
  const MotionTrack tr =
      build(s, TrackOptions{.smoothing_window_s = 0.0, .psi_t_smoothing_window_s = 0.0});
  EXPECT_EQ(tr.fit().window_points, 1U);
  for (const std::size_t i : {std::size_t{0}, std::size_t{1}, std::size_t{500}, s.size() - 1}) {
    EXPECT_NEAR(tr.roll(s[i].t_s + 1e-12).angle_rad, s[i].roll_rad, 1e-12) << i;
    EXPECT_NEAR(tr.psi_t(s[i].t_s + 1e-12).angle_rad, *s[i].psi_t_rad, 1e-12) << i;
  }
  EXPECT_LT(tr.fit().residual_rms_pitch_rad, 1e-12);
}

void expect_refused(const std::vector<TrackSample>& s, std::initializer_list<const char*> words,
                    const TrackOptions& o = {}) {
  const auto r = MotionTrack::build(s, o);
  ASSERT_FALSE(r.has_value());
  for (const char* w : words) {
    EXPECT_NE(r.error().find(w), std::string::npos) << r.error() << " lacks " << w;
  }
}

TEST(MotionTrack, BadRecordingsAreRefusedNamingTheSample) {
  const std::vector<TrackSample> good = record(paper_motion(), 0.0, 2.0);
  ASSERT_TRUE(MotionTrack::build(good).has_value());
  // 0.15 s at 200 Hz = 31 points; three windows = 93 samples.
  expect_refused(record(paper_motion(), 0.0, 0.45), {"91 samples", "93"});
  std::vector<TrackSample> s = good;
  s[10].roll_rad = std::nan("");
  expect_refused(s, {"sample 10", "not finite"});
  s = good;
  s[11].t_s = std::numeric_limits<double>::infinity();
  expect_refused(s, {"sample 11", "time"});
  s = good;
  s[20].t_s = s[19].t_s;
  expect_refused(s, {"sample 20", "t = 0.095", "not after"});
  s = good;
  for (std::size_t i = 30; i < s.size(); ++i) {
    s[i].t_s += 0.6;
  }
  expect_refused(s, {"sample 30", "t = 0.750", "gap of 0.605"});
  s = good;
  s[40].pitch_rad = -90.0 * kDeg;
  expect_refused(s, {"sample 40", "90 deg"});
  s = good;
  s[50].psi_t_rad.reset();
  expect_refused(s, {"sample 50", "psi_t missing"});
  expect_refused(good, {"smoothing"}, TrackOptions{.smoothing_window_s = -0.1});
  expect_refused(good, {"max_gap_s"}, TrackOptions{.max_gap_s = 0.0});
  // A gap just below the limit is fine, and the limit is the option's.
  s = good;
  for (std::size_t i = 30; i < s.size(); ++i) {
    s[i].t_s += 0.49;
  }
  EXPECT_TRUE(MotionTrack::build(s).has_value());
  expect_refused(s, {"sample 30", "max 0.300"}, TrackOptions{.max_gap_s = 0.3});
}

TEST(MotionTrack, VehicleMotionPlaysTheTrackAndKeepsTheProfilesRest) {
  const MotionProfile p = *motion_preset("rough");
  auto with = std::make_shared<const MotionTrack>(build(record(p, 0.0, 10.0)));
  auto without = std::make_shared<const MotionTrack>(build(record(p, 0.0, 10.0, false)));
  const VehicleMotion analytic(p, true, 39.9 * kDeg);
  const VehicleMotion a(p, with, true, 39.9 * kDeg);
  const VehicleMotion b(p, without, true, 39.9 * kDeg);
  EXPECT_EQ(a.track(), with);
  for (const double t : {0.5, 3.3, 9.9}) {
    const MotionSample sa = a.sample(t);
    const MotionSample sb = b.sample(t);
    const MotionSample s0 = analytic.sample(t);
    EXPECT_EQ(sa.roll.angle_rad, with->roll(t).angle_rad);
    EXPECT_EQ(sa.pitch.rate_rad_s, with->pitch(t).rate_rad_s);
    EXPECT_EQ(sa.yaw.accel_rad_s2, with->yaw(t).accel_rad_s2);
    EXPECT_EQ(sa.psi_t.rate_rad_s, with->psi_t(t).rate_rad_s);
    // Without a recorded psi_t: the profile's, structural component included.
    EXPECT_EQ(sb.psi_t.angle_rad, s0.psi_t.angle_rad);
    EXPECT_EQ(sb.psi_t.accel_rad_s2, s0.psi_t.accel_rad_s2);
    EXPECT_EQ(sb.roll.angle_rad, without->roll(t).angle_rad);
    EXPECT_EQ(sa.a_b_0_b_m_s2, s0.a_b_0_b_m_s2);
  }
  // The body rate is the rate of the played attitude (C_n_b' = C_n_b [w_b_n_b x]).
  for (const double t : {0.5, 3.3, 9.9}) {
    constexpr double k = 1e-5;
    const Eigen::Matrix3d c_dot = (a.sample(t + k).C_n_b - a.sample(t - k).C_n_b) / (2 * k);
    const MotionSample s = a.sample(t);
    EXPECT_LT((est::vee(s.C_n_b.transpose() * c_dot) - s.w_b_n_b_rad_s).norm(), 1e-8) << t;
  }
}

TEST(MotionTrack, EvaluatingDoesNotAllocate) {
  const MotionProfile p = paper_motion();
  auto tr = std::make_shared<const MotionTrack>(build(record(p, 0.0, 5.0)));
  const VehicleMotion m(p, tr, true, 0.7);
  double sum = 0.0;
  gimbal::testing::start_counting_allocations();
  for (double t = -1.0; t < 6.0; t += 0.0013) {
    sum += tr->roll(t).angle_rad + tr->pitch(t).rate_rad_s + tr->yaw(t).accel_rad_s2 +
           tr->psi_t(t).angle_rad + m.sample(t).w_t_0_t_rad_s.norm();
  }
  EXPECT_EQ(gimbal::testing::stop_counting_allocations(), 0);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace gimbal::sim
