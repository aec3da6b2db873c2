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
#include "gimbal/firmware/estimation/fusion_estimator.hpp"

namespace gimbal::replay {

namespace can = drivers::can;

namespace {

constexpr double kDegH = est::units::kDegPerHour;
constexpr double kDeg = est::units::kDeg;
/// The four GMB_Est* frames of one estimator step.
struct StepGroup {
  std::int32_t step = -1;
  bool have_dtg = false, have_enc = false, have_time = false, have_ins = false;
  can::EstDtg dtg;
  can::EstEncoders enc;
  can::EstTime time;
  can::EstIns ins;
  std::uint64_t last_frame_us = 0;  ///< gimbal time of the last frame of the group
  [[nodiscard]] bool any() const { return have_dtg || have_enc || have_time || have_ins; }
  [[nodiscard]] bool complete() const { return have_dtg && have_enc && have_time && have_ins; }
};

bool ins_usable(const can::InsSample& s) {
  return s.attitude_valid && s.heading_valid && s.time_synced;
}

class Replayer {
 public:
  Replayer(const fw::FirmwareConfig& config, EstimatorReplayResult& out)
      : config_(config),
        out_(out),
        ins_rx_(config.can_rx),
        est_(std::make_unique<fw::FusionEstimator>()) {}

  std::expected<void, std::string> configure() {
    if (!est_->configure(config_.estimator, config_.fusion)) {
      return std::unexpected("the estimator refused the config's EKF or fusion settings");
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
        if (ins_usable(s)) {
          pending_.push_back(s);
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
        add(host_rx_.latest<can::EstDtg>().value, t_us);
        break;
      case can::EstEncoders::kId:
        add(host_rx_.latest<can::EstEncoders>().value, t_us);
        break;
      case can::EstTime::kId:
        add(host_rx_.latest<can::EstTime>().value, t_us);
        break;
      case can::EstIns::kId:
        add(host_rx_.latest<can::EstIns>().value, t_us);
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
    const fw::FusionCounters& c = est_->counters();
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
  void begin(std::uint32_t step, std::uint64_t t_us) {
    if (group_.step != static_cast<std::int32_t>(step)) {
      if (group_.any()) {
        ++out_.incomplete_steps;
      }
      group_ = StepGroup{};
      group_.step = static_cast<std::int32_t>(step);
    }
    group_.last_frame_us = t_us;
  }
  void add(const can::EstDtg& m, std::uint64_t t) {
    begin(m.step, t);
    group_.dtg = m;
    group_.have_dtg = true;
    maybe_step();
  }
  void add(const can::EstEncoders& m, std::uint64_t t) {
    begin(m.step, t);
    group_.enc = m;
    group_.have_enc = true;
    maybe_step();
  }
  void add(const can::EstTime& m, std::uint64_t t) {
    begin(m.step, t);
    group_.time = m;
    group_.have_time = true;
    maybe_step();
  }
  void add(const can::EstIns& m, std::uint64_t t) {
    begin(m.step, t);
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
      pending_.clear();
      return;
    }
    const std::uint64_t period_us = config_.fusion.step_period_ns / 1000U;
    if (have_step_ && step_us - last_step_us_ > period_us + period_us / 2) {
      ++out_.step_time_gaps;  // a hole (lost steps): the increments of the lost steps too
    }
    if (!have_step_) {
      first_step_us_ = step_us;
    }
    have_step_ = true;
    last_step_us_ = step_us;
    const std::uint64_t step_ns = step_us * 1000U;
    const double dt_s = static_cast<double>(g.time.step_dt_us) * 1e-6;
    const est::JointAngles enc = continuous(g.enc);

    std::uint32_t fused = 0;
    std::uint32_t gated = 0;
    double nis = 0.0;
    if (align_requested_ || !est_->aligned()) {
      if (!pending_.empty()) {
        const can::InsSample& s = pending_.back();
        if (est_->align(step_ns, {s.roll_rad, s.pitch_rad, s.heading_rad}, enc) ==
            est::EkfStatus::kOk) {
          align_requested_ = false;
          ++out_.aligns;
          fused = 1;
        }
      }
    } else {
      const double r_m = dt_s > 0.0 ? g.dtg.dtheta_r_rad / dt_s : 0.0;
      const bool fresh =
          have_ins_ && latest_ins_.rates_valid && step_us >= latest_ins_.rx_time_us &&
          (step_us - latest_ins_.rx_time_us) * 1000U <= config_.health.ins_timeout_ns;
      const double p = fresh ? latest_ins_.p_rad_s : 0.0;
      const double q = fresh ? latest_ins_.q_rad_s : 0.0;
      const double p_m = est::roll_rate_from_kinematics(p, q, r_m, enc);
      est::RateIncrement inc{est::Vec3(p_m * dt_s, g.dtg.dtheta_q_rad, g.dtg.dtheta_r_rad), dt_s,
                             enc.theta_m_rad};
      if (!fresh) {
        inc.extra_rate_psd_rad2_s.x() = config_.ins_outage_roll_rate_psd_rad2_s;
      }
      if (est_->propagate(step_ns, inc, enc) != est::EkfStatus::kOk) {
        align_requested_ = true;
      }
      for (const can::InsSample& s : pending_) {
        const fw::FuseOutcome r =
            est_->fuse(s.validity_time_us * 1000U, {s.roll_rad, s.pitch_rad, s.heading_rad});
        fused += r.verdict == fw::FuseVerdict::kFused ? 1U : 0U;
        gated += r.verdict == fw::FuseVerdict::kGated ? 1U : 0U;
        if (r.verdict == fw::FuseVerdict::kFused || r.verdict == fw::FuseVerdict::kGated) {
          nis = r.update.nis;
        }
      }
    }
    pending_.clear();
    ((fused > 0) == g.ins.ins_fused ? out_.fused_agree : out_.fused_disagree) += 1;
    record(step_us, fused, gated, nis, g.ins.ins_fused);
  }

  void record(std::uint64_t step_us, std::uint32_t fused, std::uint32_t gated, double nis,
              bool recorded_fused) {
    const est::AttitudeBiasEkf& ekf = est_->ekf();
    StateRecord r;
    r.t_s = static_cast<double>(step_us - first_step_us_) * 1e-6;
    r.step_time_us = step_us;
    r.aligned = est_->aligned() && !align_requested_;
    if (r.aligned) {
      const est::Vec3 e = est::euler_from_C_n_b(ekf.C_n_m()) / kDeg;
      r.roll_deg = e.x();
      r.pitch_deg = e.y();
      r.yaw_deg = e.z();
      const est::Vec3 b = ekf.bias_rad_s() / kDegH;
      const est::Vec3 bs = ekf.bias_sigma_rad_s() / kDegH;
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
    out_.states.push_back(r);
  }

  void recorded_bias(const can::TlmBias& m, std::uint64_t t_us) {
    RecordedEstimate e;
    e.t_s =
        have_step_ ? (static_cast<double>(t_us) - static_cast<double>(first_step_us_)) * 1e-6 : 0.0;
    e.bias_deg_h[0] = m.bx_rad_s / kDegH;
    e.bias_deg_h[1] = m.by_rad_s / kDegH;
    e.bias_deg_h[2] = m.bz_rad_s / kDegH;
    out_.recorded.push_back(e);
    if (!out_.states.empty() && out_.states.back().aligned) {
      const StateRecord& s = out_.states.back();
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
  can::GimbalReceiver ins_rx_;
  can::HostReceiver host_rx_;
  can::InsSampleAssembler assembler_;
  std::unique_ptr<fw::FusionEstimator> est_;
  std::vector<can::InsSample> pending_;
  can::InsSample latest_ins_{};
  bool have_ins_ = false;
  StepGroup group_;
  est::JointAngles enc_{};
  bool have_enc_ = false;
  bool have_step_ = false;
  bool align_requested_ = false;
  std::uint64_t last_step_us_ = 0;
  std::uint64_t first_step_us_ = 0;
  double sum_sq_[3] = {0, 0, 0};
};

}  // namespace

std::expected<EstimatorReplayResult, std::string> replay_estimator(
    LoadedCapture& capture, const fw::FirmwareConfig& config) {
  const auto wall0 = std::chrono::steady_clock::now();
  if (capture.report.clock_source.empty()) {
    find_clock_offset(capture);
  }
  EstimatorReplayResult out;
  out.input = capture.report;
  Replayer r(config, out);
  if (auto ok = r.configure(); !ok) {
    return std::unexpected(ok.error());
  }
  out.states.reserve(capture.frames.size() / 8 + 16);
  for (const LoadedCapture::Frame& f : capture.frames) {
    r.frame(f, capture.report.clock_offset_us);
  }
  r.finish();
  if (out.steps == 0) {
    return std::unexpected(
        "the capture has no complete estimator step (GMB_EstDtg, GMB_EstEncoders, GMB_EstTime "
        "and GMB_EstIns with one step index): record it with [firmware] "
        "publish_estimator_inputs = true");
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return out;
}

}  // namespace gimbal::replay
