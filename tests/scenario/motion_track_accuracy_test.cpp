// Recorded motion (motion_track.hpp): a track built from the analytic motion (paper, rough)
// sampled at 200 Hz with the INS quantization reproduces its angle, rate and acceleration
// within a budget derived from the smoothing, with exact or jittered validity times; the
// heading is unwrapped.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "gimbal/scenario/motion_track.hpp"
#include "motion_track_recording.hpp"

namespace gimbal::sim {
namespace {

using track_test::build;
using track_test::kDeg;
using track_test::kPi;
using track_test::record;

struct MaxError {
  double angle = 0.0, rate = 0.0, accel = 0.0;           // largest |error|
  double angle_ss = 0.0, rate_ss = 0.0, accel_ss = 0.0;  // sums of squares
  int n = 0;
};

void take(MaxError& e, const AngleState& got, const AngleState& want) {
  const double a = std::remainder(got.angle_rad - want.angle_rad, 2 * kPi);
  const double r = got.rate_rad_s - want.rate_rad_s;
  const double c = got.accel_rad_s2 - want.accel_rad_s2;
  e.angle = std::max(e.angle, std::abs(a));
  e.rate = std::max(e.rate, std::abs(r));
  e.accel = std::max(e.accel, std::abs(c));
  e.angle_ss += a * a;
  e.rate_ss += r * r;
  e.accel_ss += c * c;
  ++e.n;
}

// Largest track - analytic error per axis over [a, b], every 1.3 ms (off the 5 ms grid). The
// reference of roll, pitch and yaw is the profile without its structural component, which the
// 0.1 s smoothing removes (see the header); psi_t's keeps it (its 0.03 s window passes it).
std::array<MaxError, 4> errors(const MotionTrack& tr, const MotionProfile& p, double a, double b) {
  std::array<MaxError, 4> e{};
  for (double t = a; t <= b; t += 1.3e-3) {
    take(e[0], tr.roll(t), evaluate_angle(p.roll, t));
    take(e[1], tr.pitch(t), evaluate_angle(p.pitch, t));
    take(e[2], tr.yaw(t), evaluate_angle(p.yaw, t));
    AngleState psi_t = evaluate_angle(p.psi_t, t);
    const AngleState d = evaluate_terms(p.structural, t);
    psi_t.angle_rad += d.angle_rad;
    psi_t.rate_rad_s += d.rate_rad_s;
    psi_t.accel_rad_s2 += d.accel_rad_s2;
    take(e[3], tr.psi_t(t), psi_t);
  }
  return e;
}

// Tolerances, in degrees: largest and RMS |track - analytic| for the attitude axes and psi_t.
struct Budget {
  double angle, rate, accel, angle_rms, rate_rms, accel_rms;
};

void expect_within(const char* what, const std::array<MaxError, 4>& e, const Budget& att,
                   const Budget& psi_t) {
  const char* axis[] = {"roll", "pitch", "yaw", "psi_t"};
  for (std::size_t i = 0; i < 4; ++i) {
    const Budget& b = i < 3 ? att : psi_t;
    const double n = e[i].n;
    const double rms[] = {std::sqrt(e[i].angle_ss / n) / kDeg, std::sqrt(e[i].rate_ss / n) / kDeg,
                          std::sqrt(e[i].accel_ss / n) / kDeg};
    std::printf(
        "%s %-5s: max (rms) angle %.5f (%.5f) deg  rate %.4f (%.4f) deg/s  accel %.2f "
        "(%.2f) deg/s^2\n",
        what, axis[i], e[i].angle / kDeg, rms[0], e[i].rate / kDeg, rms[1], e[i].accel / kDeg,
        rms[2]);
    EXPECT_LT(e[i].angle / kDeg, b.angle) << what << axis[i];
    EXPECT_LT(e[i].rate / kDeg, b.rate) << what << axis[i];
    EXPECT_LT(e[i].accel / kDeg, b.accel) << what << axis[i];
    EXPECT_LT(rms[0], b.angle_rms) << what << axis[i];
    EXPECT_LT(rms[1], b.rate_rms) << what << axis[i];
    EXPECT_LT(rms[2], b.accel_rms) << what << axis[i];
  }
}

// The error budget. Two terms, both computed from the smoother's frequency response H (Hann-
// weighted quadratic, 200 Hz; attitude 0.15 s: H(60) = 0.66, H(101) = 0.030; psi_t 0.04 s:
// H(60) = 0.995, H(101) = 0.96, H(258) = 0.30) and the spline's derivatives:
//   - the quantization, white with sigma = LSB / sqrt(12) = 0.0016 deg, through H: RMS
//     0.0005 deg, 0.018 deg/s, 1.0 deg/s^2 on the attitude; 0.0009 deg, 0.10 deg/s,
//     19 deg/s^2 on psi_t;
//   - what the smoothing leaves of the structural component (the attitude reference has none)
//     or takes from it and from the turret tone (psi_t's reference has both): attitude
//     0.030 * 0.01 deg * (1, 101, 101^2) = 0.0003 deg, 0.030 deg/s, 3.1 deg/s^2 amplitude
//     for the paper, three times that for "rough"; the vehicle's own 0.3-2.1 rad/s motion
//     passes with |1 - H| < 1e-6.
// Their RMS sum predicts the measured RMS to 5% (paper roll: rate 0.028 deg/s predicted and
// measured, accel 2.42 vs 2.41 deg/s^2). The tolerances are the measured figures (in the
// comments) with a margin of 1.2 on RMS and 1.5 on the largest error (a max over 45000 points
// of a noise-like error, about 4 sigma): a different rounding of the recording moves them.
TEST(MotionTrack, RecordedPaperMotionReproducesTheAnalyticOneWithinTheBudget) {
  const MotionProfile p = paper_motion();
  const MotionTrack tr = build(record(p, 0.0, 60.0));
  // Measured: attitude max 0.0019 deg, 0.100 deg/s, 6.7 deg/s^2; RMS 0.00052, 0.0279, 2.41.
  // psi_t max 0.0032 deg, 0.395 deg/s, 75.4 deg/s^2; RMS 0.00097, 0.109, 19.5.
  expect_within("paper", errors(tr, p, 1.0, 59.0), {0.003, 0.15, 10.0, 0.00062, 0.034, 2.9},
                {0.005, 0.6, 115.0, 0.0012, 0.13, 23.5});
  // Within 0.2 s of the ends the fits are one-sided (there only the max is checked; the RMS
  // is below it). Measured max (either end): attitude
  // 0.0072 deg, 0.245 deg/s, 35.8 deg/s^2; psi_t 0.0047 deg, 1.44 deg/s, 261 deg/s^2.
  const Budget att_edge{0.011, 0.37, 54.0, 0.011, 0.37, 54.0};
  const Budget psi_t_edge{0.007, 2.2, 400.0, 0.007, 2.2, 400.0};
  expect_within("paper start", errors(tr, p, 1e-6, 0.2), att_edge, psi_t_edge);
  expect_within("paper end", errors(tr, p, 59.8, 60.0 - 1e-6), att_edge, psi_t_edge);

  // What the build found: the grid, and the residual (recorded - track), which on the attitude
  // is the structural component it removed (0.97 * 0.01 deg / sqrt(2) = 0.0069 deg) and the
  // quantization (0.0016 deg) in quadrature: 0.0070 deg; on psi_t part of the quantization.
  const TrackFit& f = tr.fit();
  EXPECT_NEAR(f.period_s, 0.005, 1e-12);
  EXPECT_EQ(f.samples, 12001U);
  EXPECT_EQ(tr.samples(), 12001U);
  EXPECT_EQ(f.window_points, 31U);
  for (const double r :
       {f.residual_rms_roll_rad, f.residual_rms_pitch_rad, f.residual_rms_heading_rad}) {
    EXPECT_NEAR(r / kDeg, 0.0070, 0.0004);
  }
  EXPECT_GT(f.residual_rms_psi_t_rad / kDeg, 0.0010);
  EXPECT_LT(f.residual_rms_psi_t_rad / kDeg, 0.0016);
}

TEST(MotionTrack, RecordedRoughMotionReproducesTheAnalyticOneWithinTheBudget) {
  const MotionProfile p = *motion_preset("rough");
  const MotionTrack tr = build(record(p, 0.0, 60.0));
  // Measured: attitude max 0.00235 deg, 0.145 deg/s, 12.7 deg/s^2; RMS 0.0008, 0.0669, 6.60.
  // psi_t max 0.0053 deg, 0.568 deg/s, 102 deg/s^2; RMS 0.00163, 0.159, 26.6.
  expect_within("rough", errors(tr, p, 1.0, 59.0), {0.0035, 0.22, 19.0, 0.00096, 0.080, 8.0},
                {0.008, 0.85, 155.0, 0.002, 0.19, 32.0});
  // Ends, measured max: attitude 0.020 deg, 0.67 deg/s, 98 deg/s^2; psi_t 0.012 deg,
  // 4.67 deg/s, 777 deg/s^2 (its 60 rad/s tone over a one-sided 0.045 s fit).
  const Budget att_edge{0.03, 1.0, 150.0, 0.03, 1.0, 150.0};
  const Budget psi_t_edge{0.019, 7.0, 1170.0, 0.019, 7.0, 1170.0};
  expect_within("rough start", errors(tr, p, 1e-6, 0.2), att_edge, psi_t_edge);
  expect_within("rough end", errors(tr, p, 59.8, 60.0 - 1e-6), att_edge, psi_t_edge);
}

TEST(MotionTrack, TimingJitterIsResampledOntoTheGrid) {
  // Validity times off the 5 ms grid by up to +-1 ms (a fixed pseudo-random pattern), each
  // message holding the motion at its own time. The grid keeps the median period and the
  // linear resampling adds at most f'' * 1 ms * 4 ms / 2: 0.0007 deg on psi_t's 60 rad/s tone,
  // nothing visible on the attitude.
  const MotionProfile p = paper_motion();
  std::vector<TrackSample> s = record(p, 0.0, 60.0);
  const VehicleMotion m(p, false, 0.0);
  std::uint32_t x = 12345;
  for (std::size_t i = 1; i + 1 < s.size(); ++i) {
    x = x * 1664525U + 1013904223U;
    const double t = s[i].t_s + 1e-3 * (static_cast<double>(x >> 8) / (1 << 24) * 2.0 - 1.0);
    const MotionSample ms = m.sample(t);
    s[i].t_s = t;
    s[i].roll_rad = track_test::quantize(ms.roll.angle_rad);
    s[i].pitch_rad = track_test::quantize(ms.pitch.angle_rad);
    s[i].heading_rad = track_test::quantize(ms.yaw.angle_rad);
    s[i].psi_t_rad = track_test::quantize(ms.psi_t.angle_rad);
  }
  const MotionTrack tr = build(s);
  EXPECT_NEAR(tr.fit().period_s, 0.005, 0.0005);
  EXPECT_EQ(tr.end_s(), 60.0);
  // Measured: attitude as without jitter (max 0.0019 deg, 0.090 deg/s, 6.8 deg/s^2; RMS
  // 0.00052, 0.0268, 2.28); psi_t max 0.0045 deg, 0.432 deg/s, 68 deg/s^2, RMS 0.00136, 0.123,
  // 18.6: the resampling's share shows in its angle. Same margins as above.
  expect_within("paper jitter", errors(tr, p, 1.0, 59.0), {0.003, 0.15, 10.0, 0.00062, 0.034, 2.9},
                {0.0068, 0.65, 102.0, 0.0017, 0.15, 23.0});
}

TEST(MotionTrack, HeadingIsUnwrapped) {
  // The recording's heading jumps between about 0 and 2 pi; the track's does not.
  const std::vector<TrackSample> s = record(paper_motion(), 0.0, 30.0);
  const auto [lo, hi] = std::minmax_element(
      s.begin(), s.end(),
      [](const TrackSample& a, const TrackSample& b) { return a.heading_rad < b.heading_rad; });
  ASSERT_LT(lo->heading_rad, 0.1);
  ASSERT_GT(hi->heading_rad, 2 * kPi - 0.1);
  const MotionTrack tr = build(s);
  for (double t = 0.0; t < 30.0; t += 0.01) {
    EXPECT_LT(std::abs(tr.yaw(t).angle_rad - evaluate_angle(paper_motion().yaw, t).angle_rad),
              0.01 * kDeg)
        << t;
  }
}

}  // namespace
}  // namespace gimbal::sim
