#include "gimbal/replay/estimator_replay.hpp"

#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <memory>

#include "gimbal/drivers/can/messages.hpp"
#include "gimbal/drivers/encoder/quadrature.hpp"
#include "gimbal/estimator/ekf_config.hpp"
#include "gimbal/estimator/frames.hpp"
#include "gimbal/estimator/rotation.hpp"
#include "gimbal/firmware/estimation/estimator_step.hpp"
#include "gimbal/firmware/health/health_monitor.hpp"
#include "gimbal/firmware/ins/ins_input.hpp"

namespace gimbal::replay {

namespace can = drivers::can;

namespace {

using est::units::kDeg;
using est::units::kDegPerHour;
/// The four GMB_Est* frames of one estimator step.
struct StepGroup {
  std::int32_t step = -1;
  bool have_dtg = false, have_enc = false, have_time = false, have_ins = false;
  can::EstDtg dtg;
  can::EstEncoders enc;
  can::EstTime time;
  can::EstIns ins;
  std::uint64_t last_frame_us = 0;  ///< gimbal time of the last frame of the group
  std::uint64_t line = 0;           ///< capture line of the last frame of the group
  [[nodiscard]] bool any() const { return have_dtg || have_enc || have_time || have_ins; }
  [[nodiscard]] bool complete() const { return have_dtg && have_enc && have_time && have_ins; }
};

class Replayer {
 public:
  Replayer(const fw::FirmwareConfig& config, EstimatorReplayResult& out,
           const EstimatorSinks& sinks)
      : config_(config),
        out_(out),
        sinks_(sinks),
        ins_rx_(config.can_rx),
        est_(std::make_unique<fw::EstimatorStep>()) {}

  std::expected<void, std::string> configure() {
    if (!est_->configure({.ekf = config_.estimator, .fusion = config_.fusion})) {
      return std::unexpected("the estimator refused the config's EKF or fusion settings");
    }
    if (!health_.configure(config_.health)) {
      return std::unexpected("the health monitor refused the config's health settings");
    }
    return {};
  }

  void frame(const LoadedCapture::Frame& f, std::int64_t offset_us) {
    const std::int64_t tg = static_cast<std::int64_t>(f.time_us) - offset_us;
    if (tg < 0) {
      ++out_.frames_before_zero;  // before the gimbal clock's zero: cannot be placed
      return;
    }
    const auto t_us = static_cast<std::uint64_t>(tg);
    if (is_gimbal_rx_id(f.id)) {
      const can::RxVerdict v = ins_rx_.receive(f.id, false, f.data.data(), f.dlc, t_us);
      can::InsSample s;
      if (can::is_accepted(v) && assembler_.poll(ins_rx_, s)) {
        ++out_.ins_samples;
        latest_ins_ = s;
        have_ins_ = true;
        if (fw::InsInput::usable(s)) {
          pending_.push_back({.attitude = {s.roll_rad, s.pitch_rad, s.heading_rad},
                              .validity_ns = s.validity_time_us * 1000U,
                              .rx_ns = s.rx_time_us * 1000U});
        } else {
          ++out_.ins_unusable;
        }
      }
      return;
    }
    const can::RxVerdict v = host_rx_.receive(f.id, false, f.data.data(), f.dlc, t_us);
    if (!can::is_accepted(v)) {
      return;
    }
    switch (f.id) {
      case can::EstDtg::kId:
        add(host_rx_.latest<can::EstDtg>().value, t_us, f.line);
        break;
      case can::EstEncoders::kId:
        add(host_rx_.latest<can::EstEncoders>().value, t_us, f.line);
        break;
      case can::EstTime::kId:
        add(host_rx_.latest<can::EstTime>().value, t_us, f.line);
        break;
      case can::EstIns::kId:
        add(host_rx_.latest<can::EstIns>().value, t_us, f.line);
        break;
      case can::TlmBias::kId:
        recorded_bias(host_rx_.latest<can::TlmBias>().value, t_us);
        break;
      default:
        break;
    }
  }

  void finish() {
    if (group_.any()) {
      ++out_.incomplete_steps;
    }
    out_.input.ins_rx = ins_rx_.counters();
    out_.input.host_rx = host_rx_.counters();
    const fw::FusionCounters& c = est_->fusion().counters();
    out_.fused = c.fused;
    out_.gated = c.gated;
    out_.too_old = c.too_old;
    if (out_.vs_recorded_count > 0) {
      for (int i = 0; i < 3; ++i) {
        out_.vs_recorded_rms_deg_h[i] =
            std::sqrt(sum_sq_[i] / static_cast<double>(out_.vs_recorded_count));
      }
    } else {
      for (int i = 0; i < 3; ++i) {
        out_.vs_recorded_rms_deg_h[i] = out_.vs_recorded_max_deg_h[i] =
            std::numeric_limits<double>::quiet_NaN();
      }
    }
  }

 private:
  void begin(std::uint32_t step, std::uint64_t t_us, std::uint64_t line) {
    if (group_.step != static_cast<std::int32_t>(step)) {
      if (group_.any()) {
        ++out_.incomplete_steps;
      }
      group_ = StepGroup{};
      group_.step = static_cast<std::int32_t>(step);
    }
    group_.last_frame_us = t_us;
    group_.line = line;
  }
  void add(const can::EstDtg& m, std::uint64_t t, std::uint64_t line) {
    begin(m.step, t, line);
    group_.dtg = m;
    group_.have_dtg = true;
    maybe_step();
  }
  void add(const can::EstEncoders& m, std::uint64_t t, std::uint64_t line) {
    begin(m.step, t, line);
    group_.enc = m;
    group_.have_enc = true;
    maybe_step();
  }
  void add(const can::EstTime& m, std::uint64_t t, std::uint64_t line) {
    begin(m.step, t, line);
    group_.time = m;
    group_.have_time = true;
    maybe_step();
  }
  void add(const can::EstIns& m, std::uint64_t t, std::uint64_t line) {
    begin(m.step, t, line);
    group_.ins = m;
    group_.have_ins = true;
    maybe_step();
  }

  void maybe_step() {
    if (group_.complete()) {
      step(group_);
      group_ = StepGroup{};
    }
  }

  /// The 64-bit gimbal time of a 32-bit step time, from the time its frame was received.
  static std::uint64_t unwrap32(std::uint64_t near_us, std::uint32_t t32) {
    const auto d = static_cast<std::int32_t>(static_cast<std::uint32_t>(near_us) - t32);
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(near_us) - d);
  }

  est::JointAngles continuous(const can::EstEncoders& e) {
    est::JointAngles j{e.psi_t_rad, e.psi_m_rad, e.theta_m_rad};
    if (have_enc_) {
      j.psi_t_rad = enc_.psi_t_rad + drivers::encoder::wrap_pi(e.psi_t_rad - enc_.psi_t_rad);
      j.psi_m_rad = enc_.psi_m_rad + drivers::encoder::wrap_pi(e.psi_m_rad - enc_.psi_m_rad);
    }
    enc_ = j;
    have_enc_ = true;
    return j;
  }

  void step(const StepGroup& g) {
    ++out_.steps;
    const std::uint64_t step_us = unwrap32(g.last_frame_us, g.time.step_time_us);
    if (have_step_ && step_us <= last_step_us_) {
      ++out_.step_time_gaps;  // not after the previous step: the estimator cannot take it
      if (out_.steps_not_after++ == 0) {
        out_.steps_not_after_first_line = g.line;
      }
      pending_.clear();
      return;
    }
    const std::uint64_t period_us = config_.fusion.step_period_ns / 1000U;
    const double step_dt_s = static_cast<double>(g.time.step_dt_us) * 1e-6;
    double lost_s = 0.0;  // time of the steps lost before this one (their frames are missing)
    if (have_step_ && step_us - last_step_us_ > period_us + period_us / 2) {
      ++out_.step_time_gaps;  // a hole (lost steps): the increments of the lost steps too
      lost_s = std::max(0.0, static_cast<double>(step_us - last_step_us_) * 1e-6 - step_dt_s);
      out_.lost_steps += (step_us - last_step_us_ + period_us / 2) / period_us - 1U;
    }
    if (!have_step_) {
      first_step_us_ = step_us;
    }
    have_step_ = true;
    last_step_us_ = step_us;
    const std::uint64_t step_ns = step_us * 1000U;
    const est::JointAngles enc = continuous(g.enc);
    if (std::abs(enc.theta_m_rad) > config_.controller.max_elevation_rad &&
        out_.beyond_elevation_limit++ == 0) {
      out_.beyond_elevation_first_line = g.line;
    }

    // The firmware's own estimator step, on the increment the firmware propagated (rebuilt
    // from the recorded frames; ALIGN does not need one) and the health monitor's divergence
    // rule.
    est::RateIncrement inc;
    if (est_->aligned()) {
      inc = recorded_increment(g, step_us, step_dt_s, lost_s, enc);
    }
    const fw::EstimatorStepResult r =
        est_->step(step_ns, inc, {.encoders = enc}, pending_, &health_);
    if (r.propagated && r.propagate_status == est::EkfStatus::kSingularGeometry &&
        out_.singular_steps++ == 0) {
      out_.singular_first_line = g.line;
    }
    out_.aligns += r.aligned ? 1U : 0U;
    out_.divergence_realigns += r.divergence_realign ? 1U : 0U;
    const std::uint32_t fused = r.aligned ? 1U : r.fused;
    pending_.clear();
    ((fused > 0) == g.ins.ins_fused ? out_.fused_agree : out_.fused_disagree) += 1;
    record(step_us, fused, r.gated, r.nis_last_decided, g.ins.ins_fused);
  }

  /// The step's increment from its GMB_EstDtg frame, over the time that passed, the lost steps'
  /// too (docs/tools/replay.md, "Lost steps"): eq. (4) rebuilds their roll rate as this step's,
  /// and their DTG increments are taken as the bias the loop held (it holds the bias-corrected
  /// rate at zero).
  est::RateIncrement recorded_increment(const StepGroup& g, std::uint64_t step_us, double step_dt_s,
                                        double lost_s, const est::JointAngles& enc) const {
    const double dt_s = step_dt_s + lost_s;
    const double r_m = step_dt_s > 0.0 ? g.dtg.dtheta_r_rad / step_dt_s : 0.0;
    const bool fresh = have_ins_ && latest_ins_.rates_valid && step_us >= latest_ins_.rx_time_us &&
                       (step_us - latest_ins_.rx_time_us) * 1000U <= config_.health.ins_timeout_ns;
    const double p = fresh ? latest_ins_.p_rad_s : 0.0;
    const double q = fresh ? latest_ins_.q_rad_s : 0.0;
    const double p_m = est::roll_rate_from_kinematics(p, q, r_m, enc);
    // Over lost steps: eq. (4)'s roll rate is held from this step's INS for as long as the
    // firmware holds INS rates fresh (health.ins_timeout_ns); past that, as in an INS
    // silence, without p, q and with the outage noise. The DTG axes: the bias the loop held.
    const double hold_s =
        fresh ? std::min(lost_s, static_cast<double>(config_.health.ins_timeout_ns) * 1e-9) : 0.0;
    const double blind_s = dt_s - step_dt_s - hold_s;
    const double p_m_blind = est::roll_rate_from_kinematics(0.0, 0.0, r_m, enc);
    const est::Vec3 held =
        est_->ekf().coupling(enc.theta_m_rad) * est_->ekf().bias_rad_s() * lost_s;
    est::RateIncrement inc{
        est::Vec3(lost_s > 0.0 ? p_m * (step_dt_s + hold_s) + p_m_blind * blind_s : p_m * dt_s,
                  g.dtg.dtheta_q_rad + held.y(), g.dtg.dtheta_r_rad + held.z()),
        dt_s, enc.theta_m_rad};
    if (!fresh) {
      inc.extra_rate_psd_rad2_s.x() = config_.ins_outage_roll_rate_psd_rad2_s;
    } else if (blind_s > 0.0) {
      inc.extra_rate_psd_rad2_s.x() = config_.ins_outage_roll_rate_psd_rad2_s * blind_s / dt_s;
    }
    return inc;
  }

  void record(std::uint64_t step_us, std::uint32_t fused, std::uint32_t gated, double nis,
              bool recorded_fused) {
    const est::AttitudeBiasEkf& ekf = est_->ekf();
    StateRecord r;
    r.t_s = static_cast<double>(step_us - first_step_us_) * 1e-6;
    r.step_time_us = step_us;
    r.aligned = est_->aligned();
    if (r.aligned) {
      const est::Vec3 e = est::euler_from_C_n_b(ekf.C_n_m()) / kDeg;
      r.roll_deg = e.x();
      r.pitch_deg = e.y();
      r.yaw_deg = e.z();
      const est::Vec3 b = ekf.bias_rad_s() / kDegPerHour;
      const est::Vec3 bs = ekf.bias_sigma_rad_s() / kDegPerHour;
      const est::Vec3 as = ekf.attitude_sigma_rad() / kDeg;
      for (int i = 0; i < 3; ++i) {
        r.bias_deg_h[i] = b[i];
        r.bias_sigma_deg_h[i] = bs[i];
        r.attitude_sigma_deg[i] = as[i];
      }
    }
    r.nis = nis;
    r.fused = fused;
    r.gated = gated;
    r.recorded_fused = recorded_fused;
    out_.last_state = r;
    if (sinks_.state) {
      sinks_.state(r);
    }
  }

  void recorded_bias(const can::TlmBias& m, std::uint64_t t_us) {
    RecordedEstimate e;
    e.t_s =
        have_step_ ? (static_cast<double>(t_us) - static_cast<double>(first_step_us_)) * 1e-6 : 0.0;
    e.bias_deg_h[0] = m.bx_rad_s / kDegPerHour;
    e.bias_deg_h[1] = m.by_rad_s / kDegPerHour;
    e.bias_deg_h[2] = m.bz_rad_s / kDegPerHour;
    ++out_.recorded_frames;
    if (sinks_.recorded) {
      sinks_.recorded(e);
    }
    if (out_.last_state && out_.last_state->aligned) {
      const StateRecord& s = *out_.last_state;
      for (int i = 0; i < 3; ++i) {
        const double d = s.bias_deg_h[i] - e.bias_deg_h[i];
        sum_sq_[i] += d * d;
        out_.vs_recorded_max_deg_h[i] = std::max(out_.vs_recorded_max_deg_h[i], std::abs(d));
      }
      ++out_.vs_recorded_count;
    }
  }

  const fw::FirmwareConfig& config_;
  EstimatorReplayResult& out_;
  const EstimatorSinks& sinks_;
  can::GimbalReceiver ins_rx_;
  can::HostReceiver host_rx_;
  can::InsSampleAssembler assembler_;
  std::unique_ptr<fw::EstimatorStep> est_;
  std::vector<fw::InsFix> pending_;
  can::InsSample latest_ins_{};
  bool have_ins_ = false;
  StepGroup group_;
  est::JointAngles enc_{};
  bool have_enc_ = false;
  bool have_step_ = false;
  fw::HealthMonitor health_;  ///< its estimator rules only: on_estimator() as the firmware calls it
  std::uint64_t last_step_us_ = 0;
  std::uint64_t first_step_us_ = 0;
  double sum_sq_[3] = {0, 0, 0};
};

/// Why the replay has no estimate at all (empty: it has one).
std::string unusable(const EstimatorReplayResult& r) {
  if (r.steps == 0) {
    return "the capture has no complete estimator step (GMB_EstDtg, GMB_EstEncoders, GMB_EstTime "
           "and GMB_EstIns with one step index): record it with [firmware] "
           "publish_estimator_inputs = true";
  }
  if (r.ins_samples == r.ins_unusable) {
    return fmt::format(
        "the capture has no usable INS sample ({} complete, {} of them unusable; {} INS frames "
        "accepted, {} rejected): the estimator never aligned",
        r.ins_samples, r.ins_unusable, r.input.ins_rx.accepted, r.input.ins_rx.rejected());
  }
  if (r.aligns == 0) {
    return fmt::format("the estimator never aligned in {} steps ({} usable INS samples)", r.steps,
                       r.ins_samples - r.ins_unusable);
  }
  if (r.fused == 0) {
    return fmt::format(
        "no INS attitude was fused after the alignment ({} gated, {} too old): the bias "
        "estimate is the prior",
        r.gated, r.too_old);
  }
  return {};
}

/// What makes the final estimate not the whole capture's (empty: nothing).
std::vector<std::string> problems(const EstimatorReplayResult& r) {
  std::vector<std::string> p;
  if (r.steps_not_after > 0) {
    p.push_back(fmt::format(
        "{} estimator steps, from line {} on, have a step time not after the previous step's "
        "(the gimbal's clock went back): not replayed",
        r.steps_not_after, r.steps_not_after_first_line));
  }
  if (r.singular_steps > 0) {
    p.push_back(fmt::format(
        "{} estimator steps, from line {} on, at an elevation where eq. (4) is singular (|cos "
        "theta_m| < {:g}): refused by the estimator, which re-aligned",
        r.singular_steps, r.singular_first_line, est::kMinCosElevation));
  }
  if (!r.last_state || !r.last_state->aligned) {
    p.push_back("the estimator is not aligned at the end of the capture");
  }
  return p;
}

/// The verdict after the last frame: no estimate (an error), or the problems.
std::expected<EstimatorReplayResult, std::string> conclude(
    EstimatorReplayResult&& out, std::chrono::steady_clock::time_point wall0) {
  if (auto bad = unusable(out); !bad.empty()) {
    return std::unexpected(bad);
  }
  out.problems = problems(out);
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return std::move(out);
}

}  // namespace

std::expected<EstimatorReplayResult, std::string> replay_estimator(
    LoadedCapture& capture, const fw::FirmwareConfig& config) {
  const auto wall0 = std::chrono::steady_clock::now();
  if (capture.report.clock_source.empty()) {
    find_clock_offset(capture);
  }
  EstimatorReplayResult out;
  out.input = capture.report;
  out.states.reserve(capture.frames.size() / 8 + 16);
  const EstimatorSinks keep{
      .state = [&out](const StateRecord& s) { out.states.push_back(s); },
      .recorded = [&out](const RecordedEstimate& e) { out.recorded.push_back(e); }};
  Replayer r(config, out, keep);
  if (auto ok = r.configure(); !ok) {
    return std::unexpected(ok.error());
  }
  for (std::size_t i = 0; i < capture.frames.size(); ++i) {
    const LoadedCapture::Frame& f = capture.frames[i];
    if (f.clock_outlier) {
      continue;  // counted in the input report: on no segment's clock
    }
    r.frame(f, clock_offset_at(capture.report, i));
  }
  r.finish();
  // The receivers' verdicts belong to the capture's report, also when the replay fails.
  capture.report = out.input;
  return conclude(std::move(out), wall0);
}

std::expected<EstimatorReplayResult, std::string> replay_estimator_stream(
    std::istream& in, CaptureScan& scan, const fw::FirmwareConfig& config,
    const EstimatorSinks& sinks) {
  const auto wall0 = std::chrono::steady_clock::now();
  EstimatorReplayResult out;
  out.input = scan.report;
  Replayer r(config, out, sinks);
  if (auto ok = r.configure(); !ok) {
    return std::unexpected(ok.error());
  }
  CaptureStream stream(in, scan.options);
  ClockCursor clock(scan.report, scan.clock_outlier_frames);
  LoadedCapture::Frame f;
  while (stream.next(f)) {
    if (const std::optional<std::int64_t> offset = clock.at(stream.frames() - 1)) {
      r.frame(f, *offset);
    }  // else: a clock outlier, counted in the input report
  }
  r.finish();
  scan.report = out.input;
  const InputReport& again = stream.report();
  if (again.data_frames != scan.report.data_frames ||
      again.lines.lines != scan.report.lines.lines ||
      again.lines.count != scan.report.lines.count) {
    return std::unexpected(fmt::format(
        "the capture changed between its two readings ({} lines, {} frames the first time; {} "
        "and {} the second): replay a copy that is not being written",
        scan.report.lines.lines, scan.report.data_frames, again.lines.lines, again.data_frames));
  }
  return conclude(std::move(out), wall0);
}

}  // namespace gimbal::replay
