// The closed loop driven by a recorded motion (sim::MotionTrack) instead of the analytic one:
// the paper scenario's motion, recorded at 200 Hz with the INS quantization, gives the same
// filter-on figures as the analytic run, and the loop without the filter still drifts.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "gimbal/closed_loop/closed_loop.hpp"
#include "gimbal/scenario/motion_track.hpp"

namespace gimbal::sim::closed_loop {
namespace {

constexpr double kLsb = 0.0054931640625 * est::units::kDeg;  // INS angle quantum
constexpr double kRateHz = 200.0;

double quantize(double a) { return kLsb * std::round(a / kLsb); }

// The paper motion as an INS and base-encoder recording over [-1, 31] s (the run's 30 s lie
// inside the span, away from its ends).
std::shared_ptr<const sim::MotionTrack> paper_track() {
  const sim::VehicleMotion m(sim::paper_motion(), false, 0.0);
  std::vector<sim::TrackSample> rec;
  for (int i = -200; i <= 31 * 200; ++i) {
    const double t = i / kRateHz;
    const sim::MotionSample s = m.sample(t);
    rec.push_back({t, quantize(s.roll.angle_rad), quantize(s.pitch.angle_rad),
                   quantize(s.yaw.angle_rad), quantize(s.psi_t.angle_rad)});
  }
  auto track = sim::MotionTrack::build(rec);
  EXPECT_TRUE(track.has_value()) << track.error();
  return track ? std::make_shared<const sim::MotionTrack>(std::move(*track)) : nullptr;
}

RunSummary run(bool bias_estimation, std::shared_ptr<const sim::MotionTrack> track) {
  sim::SimConfig c = sim::default_config();
  c.scenario.duration_s = 30.0;
  c.scenario.bias_estimation = bias_estimation;
  c.scenario.motion_track = std::move(track);
  auto r = run_closed_loop(c);
  EXPECT_TRUE(r.has_value()) << r.error();
  return r ? r->summary : RunSummary{};
}

// 30 s of the paper scenario (seed 1), analytic motion against its recording. What differs
// between the two is what the track leaves out (motion_track.hpp): the structural component
// of roll, pitch and yaw (0.01 deg at 101 rad/s, smoothed away) and a residue of quantization
// noise (attitude 0.018 deg/s RMS, psi_t 0.10 deg/s). Measured (analytic / track / static,
// i.e. no motion at all):
//   filter on:  sight drift 0.1486 / 0.1514 / 0.1552 deg; bias error RMS y 20.568 / 20.569 /
//               20.387 deg/h, z 35.292 / 35.295 / 35.286 deg/h;
//   filter off: sight drift 1.426 / 1.428 / 1.433 deg;
//   base tone at 60 rad/s (the turret oscillation, in az): 1683 / 1673 / 0 urad; at 101 rad/s
//               az 346 / 172, el 173.5 / 5.2 urad.
// The drift is mostly the DTG bias's, so the motion moves it little: the margins (3% on the
// drift, 0.5% on the bias RMS) lie between the measured difference (1.9%, 0.02%) and the one
// that dropping the motion altogether makes (4.4%, 0.9%). The base tones show the motion
// itself: 60 rad/s passes the psi_t smoothing with 0.995 (margin 2%); at 101 rad/s the
// analytic base sees the structural component twice in az (yaw and psi_t, 175 urad each) and
// once in el (pitch, roll), the track keeps psi_t's (0.96) and 0.03 of the attitude's.
TEST(MotionTrackClosedLoop, RecordedPaperMotionGivesTheAnalyticFigures) {
  const auto track = paper_track();
  ASSERT_NE(track, nullptr);
  const RunSummary on_a = run(true, nullptr);
  const RunSummary on_t = run(true, track);
  const RunSummary off_a = run(false, nullptr);
  const RunSummary off_t = run(false, track);

  EXPECT_NEAR(on_t.los_drift_total_deg, on_a.los_drift_total_deg, 0.03 * on_a.los_drift_total_deg);
  EXPECT_NEAR(on_t.bias_error_rms_y_deg_h, on_a.bias_error_rms_y_deg_h,
              0.005 * on_a.bias_error_rms_y_deg_h);
  EXPECT_NEAR(on_t.bias_error_rms_z_deg_h, on_a.bias_error_rms_z_deg_h,
              0.005 * on_a.bias_error_rms_z_deg_h);
  // Without the filter the sight drifts, with either motion (as PaperScenario checks).
  EXPECT_GT(off_t.los_drift_total_deg, 5.0 * on_t.los_drift_total_deg);
  EXPECT_NEAR(off_t.los_drift_total_deg, off_a.los_drift_total_deg,
              0.03 * off_a.los_drift_total_deg);

  // The disturbance is there: the base's tones.
  EXPECT_NEAR(on_t.base_tone_az_urad[0], on_a.base_tone_az_urad[0],
              0.02 * on_a.base_tone_az_urad[0]);
  EXPECT_GT(on_a.base_tone_az_urad[0], 1000.0);
  EXPECT_NEAR(on_t.base_tone_az_urad[1], 0.5 * on_a.base_tone_az_urad[1],
              0.05 * on_a.base_tone_az_urad[1]);
  EXPECT_LT(on_t.base_tone_el_urad[1], 0.06 * on_a.base_tone_el_urad[1]);
}

}  // namespace
}  // namespace gimbal::sim::closed_loop
