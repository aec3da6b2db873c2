#include "gimbal/firmware/estimation/estimator_step.hpp"

#include "gimbal/estimator/units.hpp"

namespace gimbal::fw {

bool EstimatorStep::configure(const EstimatorStepConfig& config) {
  if (!fusion_.configure(config.ekf, config.fusion)) {
    return false;
  }
  config_ = config;
  align_requested_ = true;
  aligns_ = 0;
  clear_increment();
  return true;
}

bool EstimatorStep::retune(const est::EkfConfig& ekf) {
  if (!fusion_.retune(ekf)) {
    return false;
  }
  config_.ekf = ekf;
  return true;
}

void EstimatorStep::integrate(const est::Vec3& raw_w_m_0_m_rad_s, std::uint64_t dt_ns,
                              bool ins_rates, double missed_var_rad2) {
  increment_rad_ += raw_w_m_0_m_rad_s * est::units::seconds(dt_ns);
  dt_ns_ += dt_ns;
  missed_var_rad2_ += missed_var_rad2;
  ++ticks_;
  ticks_without_ins_rates_ += ins_rates ? 0U : 1U;
}

est::RateIncrement EstimatorStep::take_increment(double theta_m_rad) {
  const double dt_s = est::units::seconds(dt_ns_);
  est::RateIncrement inc{increment_rad_, dt_s, theta_m_rad};
  if (ticks_without_ins_rates_ > 0 && ticks_ > 0) {
    inc.extra_rate_psd_rad2_s.x() = config_.ins_outage_roll_rate_psd_rad2_s *
                                    static_cast<double>(ticks_without_ins_rates_) /
                                    static_cast<double>(ticks_);
  }
  if (missed_var_rad2_ > 0.0 && dt_s > 0.0) {
    inc.extra_rate_psd_rad2_s.array() += missed_var_rad2_ / dt_s;  // variance = psd dt
  }
  clear_increment();
  return inc;
}

void EstimatorStep::clear_increment() {
  increment_rad_.setZero();
  dt_ns_ = 0;
  missed_var_rad2_ = 0.0;
  ticks_ = 0;
  ticks_without_ins_rates_ = 0;
}

est::EkfStatus EstimatorStep::align_now(std::uint64_t t_ns, const InsFix& fix,
                                        const est::JointAngles& encoders) {
  const est::EkfStatus st = fusion_.align(t_ns, fix.attitude, encoders);
  if (st == est::EkfStatus::kOk) {
    align_requested_ = false;
    ++aligns_;
  }
  clear_increment();
  return st;
}

EstimatorStepResult EstimatorStep::step(std::uint64_t step_ns, const est::RateIncrement& inc,
                                        const EstimatorStepContext& ctx,
                                        std::span<const InsFix> fixes, HealthMonitor* health) {
  EstimatorStepResult r;
  if (align_requested_ || !fusion_.aligned()) {
    if (!fixes.empty() && ctx.may_align) {
      const InsFix& fix = fixes.back();
      if (fusion_.align(step_ns, fix.attitude, ctx.encoders) == est::EkfStatus::kOk) {
        align_requested_ = false;
        ++aligns_;
        r.aligned = true;
        r.fix_validity_ns = fix.validity_ns;
        r.fix_rx_ns = fix.rx_ns;
      }
    }
    return r;
  }
  r.propagated = true;
  r.propagate_status = fusion_.propagate(step_ns, inc, ctx.encoders);
  if (r.propagate_status != est::EkfStatus::kOk) {
    align_requested_ = true;  // a non-finite increment or a singular elevation: from the INS
  }
  for (std::size_t i = 0; i < fixes.size() && ctx.may_fuse; ++i) {
    const InsFix& fix = fixes[i];
    const FuseOutcome o = fusion_.fuse(fix.validity_ns, fix.attitude);
    const bool ok = o.verdict == FuseVerdict::kFused;
    const bool gated = o.verdict == FuseVerdict::kGated;
    ++r.tried;
    r.fused += ok ? 1U : 0U;
    r.gated += gated ? 1U : 0U;
    r.nis_last_tried = o.update.nis;
    if (ok || gated) {
      r.nis_last_decided = o.update.nis;
    }
    r.fix_validity_ns = fix.validity_ns;
    r.fix_rx_ns = fix.rx_ns;
    if (health == nullptr) {
      continue;
    }
    const est::AttitudeBiasEkf& ekf = fusion_.ekf();
    health->on_estimator({.now_ns = step_ns,
                          .fused = ok,
                          .gated = gated,
                          .nis = o.update.nis,
                          .covariance_healthy = ekf.covariance_healthy(),
                          .attitude_sigma_rad = ekf.attitude_sigma_rad()});
    if (health->reactions().estimator_realign) {
      align_requested_ = true;  // a one-shot of this on_estimator() call
      r.divergence_realign = true;
      break;
    }
  }
  return r;
}

}  // namespace gimbal::fw
