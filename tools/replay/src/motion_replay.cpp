#include "gimbal/replay/motion_replay.hpp"

#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <optional>
#include <utility>

#include "gimbal/drivers/can/ins_sample.hpp"
#include "gimbal/estimator/ekf_config.hpp"
#include "gimbal/scenario/motion.hpp"

namespace gimbal::replay {

namespace can = drivers::can;

namespace {

/// The INS samples from `next_frame` (a LoadedCapture's frames or a CaptureStream's), placed
/// on the capture's clock (its first segment's offset), in scenario time.
template <class NextFrame>
MotionInput motion_input_from(NextFrame&& next_frame, std::int64_t clock_offset_us,
                              const CaptureHeader& header) {
  MotionInput in;
  can::GimbalReceiver rx;
  can::InsSampleAssembler assembler;
  std::vector<std::pair<std::uint64_t, can::InsSample>> samples;
  while (const LoadedCapture::Frame* fp = next_frame()) {
    const LoadedCapture::Frame& f = *fp;
    if (!is_gimbal_rx_id(f.id)) {
      continue;
    }
    const std::int64_t t = static_cast<std::int64_t>(f.time_us) - clock_offset_us;
    if (t < 0) {
      continue;
    }
    can::InsSample s;
    const bool accepted = can::is_accepted(
        rx.receive(f.id, false, f.data.data(), f.dlc, static_cast<std::uint64_t>(t)));
    // INS_Rates2 comes after the frame that published its sample: add it to that sample.
    if (accepted && !samples.empty()) {
      (void)can::InsSampleAssembler::complete_r(rx, samples.back().second);
    }
    if (accepted && assembler.poll(rx, s)) {
      if (s.attitude_valid && s.heading_valid) {
        samples.emplace_back(s.validity_time_us, s);
      } else {
        ++in.unusable;
      }
    }
  }
  in.rx = rx.counters();
  if (samples.empty()) {
    return in;
  }
  const std::optional<double> epoch_us = header.number("scenario_epoch_us");
  const double epoch =
      epoch_us ? *epoch_us * 1e-6 : static_cast<double>(samples.front().first) * 1e-6;
  in.epoch_s = epoch;
  in.samples.reserve(samples.size());
  in.rates_rad_s.reserve(samples.size());
  for (const auto& [valid_us, s] : samples) {
    sim::TrackSample t;
    t.t_s = static_cast<double>(valid_us) * 1e-6 - epoch;
    t.roll_rad = s.roll_rad;
    t.pitch_rad = s.pitch_rad;
    t.heading_rad = s.heading_rad;
    in.samples.push_back(t);
    in.rates_rad_s.push_back(
        {s.p_rad_s, s.q_rad_s, s.r_valid ? s.r_rad_s : std::numeric_limits<double>::quiet_NaN()});
  }
  return in;
}

}  // namespace

MotionInput motion_input(const LoadedCapture& capture) {
  std::size_t i = 0;
  return motion_input_from(
      [&]() -> const LoadedCapture::Frame* {
        return i < capture.frames.size() ? &capture.frames[i++] : nullptr;
      },
      capture.report.clock_offset_us, capture.header);
}

MotionInput motion_input(std::istream& in, const CaptureScan& scan) {
  CaptureStream stream(in, scan.options);
  LoadedCapture::Frame f;
  return motion_input_from(
      [&]() -> const LoadedCapture::Frame* { return stream.next(f) ? &f : nullptr; },
      scan.report.clock_offset_us, scan.header);
}

std::expected<MotionReplayResult, std::string> replay_motion(const LoadedCapture& capture,
                                                             sim::SimConfig config,
                                                             double max_duration_s,
                                                             const sim::TrackOptions& options) {
  return replay_motion(motion_input(capture), std::move(config), max_duration_s, options);
}

std::expected<MotionReplayResult, std::string> replay_motion(const MotionInput& in,
                                                             sim::SimConfig config,
                                                             double max_duration_s,
                                                             const sim::TrackOptions& options) {
  MotionReplayResult r;
  r.samples = in.samples.size();
  r.unusable = in.unusable;
  r.ins_rx = in.rx;
  if (in.samples.empty()) {
    return std::unexpected(
        "the capture has no usable INS sample (INS_Attitude1, INS_Attitude2 and INS_Rates1 with "
        "one validity time, attitude and heading valid)");
  }
  // Scenario time starts at 0: drop what the INS sent before the epoch.
  std::vector<sim::TrackSample> samples;
  std::vector<std::array<double, 3>> rates;
  for (std::size_t i = 0; i < in.samples.size(); ++i) {
    if (in.samples[i].t_s >= 0.0) {
      samples.push_back(in.samples[i]);
      rates.push_back(in.rates_rad_s[i]);
    }
  }
  auto track = sim::MotionTrack::build(samples, options);
  if (!track) {
    return std::unexpected("the recorded motion: " + track.error());
  }
  r.track = std::make_shared<const sim::MotionTrack>(std::move(*track));
  const double span = r.track->end_s();
  const double period = 1.0 / config.scenario.estimator_rate_hz;
  double duration = std::floor(span / period) * period;
  if (max_duration_s > 0.0) {
    duration = std::min(duration, max_duration_s);
  }
  if (duration < 1.0) {
    return std::unexpected(fmt::format(
        "the recorded motion spans {:.3f} s from the scenario's t = 0: too short to run", span));
  }
  r.duration_s = duration;

  // Consistency: the track's inertial body rate against the INS gyros.
  const sim::VehicleMotion motion(config.scenario.motion, r.track,
                                  config.scenario.earth_rate_enabled, config.scenario.latitude_rad);
  double sum[3] = {0, 0, 0};
  std::size_t n[3] = {0, 0, 0};
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (samples[i].t_s < r.track->begin_s() + 0.2 || samples[i].t_s > r.track->end_s() - 0.2) {
      continue;  // the ends of the smoothing
    }
    const Eigen::Vector3d w = motion.sample(samples[i].t_s).w_b_0_b_rad_s;
    for (int a = 0; a < 3; ++a) {
      if (std::isfinite(rates[i][static_cast<std::size_t>(a)])) {
        const double d = (rates[i][static_cast<std::size_t>(a)] - w[a]) / est::units::kDeg;
        sum[a] += d * d;
        ++n[a];
      }
    }
  }
  for (int a = 0; a < 3; ++a) {
    r.rate_consistency_rms_deg_s[a] = n[a] > 0 ? std::sqrt(sum[a] / static_cast<double>(n[a]))
                                               : std::numeric_limits<double>::quiet_NaN();
  }

  config.scenario.motion_track = r.track;
  config.scenario.duration_s = duration;
  sim::closed_loop::RunOptions opt;
  opt.record_series = true;
  for (const bool on : {true, false}) {
    sim::SimConfig c = config;
    c.scenario.bias_estimation = on;
    auto run = sim::closed_loop::run_closed_loop(c, opt);
    if (!run) {
      return std::unexpected(fmt::format("bias estimation {}: {}", on ? "on" : "off", run.error()));
    }
    (on ? r.filter_on : r.filter_off) = std::move(*run);
  }
  return r;
}

}  // namespace gimbal::replay
