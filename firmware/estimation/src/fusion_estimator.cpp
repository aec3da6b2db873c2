#include "gimbal/firmware/estimation/fusion_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "gimbal/estimator/units.hpp"

namespace gimbal::fw {

namespace {

bool finite(const InsAttitude& a) {
  return std::isfinite(a.roll_rad) && std::isfinite(a.pitch_rad) && std::isfinite(a.heading_rad);
}

bool finite(const est::JointAngles& j) {
  return std::isfinite(j.psi_t_rad) && std::isfinite(j.psi_m_rad) && std::isfinite(j.theta_m_rad);
}

/// a + f (b - a) along the shorter way round (an encoder angle may wrap between two steps).
double lerp_angle(double a, double b, double f) { return a + f * est::wrap_pi(b - a); }

est::JointAngles lerp(const est::JointAngles& a, const est::JointAngles& b, double f) {
  return {lerp_angle(a.psi_t_rad, b.psi_t_rad, f), lerp_angle(a.psi_m_rad, b.psi_m_rad, f),
          lerp_angle(a.theta_m_rad, b.theta_m_rad, f)};
}

est::AttitudeMeasurement measurement(const InsAttitude& ins, const est::JointAngles& enc) {
  return {ins.roll_rad, ins.pitch_rad, ins.heading_rad, enc};
}

}  // namespace

gimbal::Result<void, FusionError> FusionEstimator::configure(const est::EkfConfig& ekf,
                                                             const FusionConfig& fusion) {
  configured_ = false;
  aligned_ = false;
  if (fusion.history_steps < 1 || fusion.history_steps > kMaxHistorySteps) {
    return std::unexpected(FusionError::kBadHistory);
  }
  if (fusion.step_period_ns == 0) {
    return std::unexpected(FusionError::kBadPeriod);
  }
  if (fusion.gap_ns < fusion.step_period_ns) {
    return std::unexpected(FusionError::kBadGap);
  }
  if (ekf_.configure(ekf) != est::EkfStatus::kOk) {
    return std::unexpected(FusionError::kBadEkfConfig);
  }
  config_ = fusion;
  counters_ = {};
  history_.set_capacity(fusion.history_steps);
  pending_.clear();
  configured_ = true;
  return {};
}

gimbal::Result<void, FusionError> FusionEstimator::retune(const est::EkfConfig& ekf) {
  if (!configured_) {
    return std::unexpected(FusionError::kNotConfigured);
  }
  if (ekf_.retune(ekf) != est::EkfStatus::kOk) {  // refused: left as it was
    return std::unexpected(FusionError::kBadEkfConfig);
  }
  for (std::size_t i = 0; i < history_.size(); ++i) {
    // Same checks as the one above: cannot be refused.
    static_cast<void>(step(i).start.retune(ekf));
  }
  return {};
}

est::EkfStatus FusionEstimator::align(std::uint64_t t_ns, const InsAttitude& ins,
                                      const est::JointAngles& enc) {
  if (!configured_) {
    return est::EkfStatus::kBadConfig;
  }
  if (!finite(ins) || !finite(enc)) {
    return est::EkfStatus::kBadInput;
  }
  const est::EkfStatus st =
      have_warm_prior_
          ? ekf_.initialize(measurement(ins, enc), warm_prior_.bias_rad_s, warm_prior_.sigma_rad_s)
          : ekf_.initialize(measurement(ins, enc));
  const bool warm = have_warm_prior_ && st == est::EkfStatus::kOk;
  warm_check_left_ = warm ? kWarmCheckMaxUpdates : 0U;
  counters_.warm_priors += warm ? 1U : 0U;
  have_warm_prior_ = false;
  if (st != est::EkfStatus::kOk) {
    return st;
  }
  aligned_ = true;
  history_.clear();
  pending_.clear();
  last_step_ns_ = t_ns;
  align_ns_ = t_ns;
  last_fused_validity_ns_ = t_ns;
  enc_last_ = enc;
  return est::EkfStatus::kOk;
}

est::EkfStatus FusionEstimator::propagate(std::uint64_t t_ns, const est::RateIncrement& inc,
                                          const est::JointAngles& enc_at_t) {
  if (!aligned_) {
    return est::EkfStatus::kNotInitialized;
  }
  if (t_ns <= last_step_ns_ || !finite(enc_at_t)) {
    return est::EkfStatus::kBadInput;
  }
  if (!config_.latency_compensation) {
    const est::EkfStatus st = ekf_.propagate(inc);
    if (st == est::EkfStatus::kOk) {
      last_step_ns_ = t_ns;
      enc_last_ = enc_at_t;
    }
    return st;
  }
  const est::AttitudeBiasEkf before = ekf_;
  const est::EkfStatus st = ekf_.propagate(inc);
  if (st != est::EkfStatus::kOk) {
    return st;
  }
  Step& s = history_.slot_back_dropping();  // every field set below
  s.t_start_ns = last_step_ns_;
  s.t_end_ns = t_ns;
  s.inc = inc;
  s.enc_start = enc_last_;
  s.enc_end = enc_at_t;
  s.start = before;
  s.n_fusions = 0;
  last_step_ns_ = t_ns;
  enc_last_ = enc_at_t;
  fuse_pending();
  return est::EkfStatus::kOk;
}

std::uint64_t FusionEstimator::horizon_ns() const {
  if (history_.empty()) {
    return last_step_ns_;
  }
  return history_[0].t_start_ns + 1;
}

bool FusionEstimator::is_after_gap(std::uint64_t validity_ns) const {
  return validity_ns > last_fused_validity_ns_ &&
         validity_ns - last_fused_validity_ns_ > config_.gap_ns;
}

void FusionEstimator::warm_check(const FuseOutcome& out) {
  if (warm_check_left_ == 0 || out.verdict != FuseVerdict::kFused) {
    return;
  }
  --warm_check_left_;
  const est::Vec3 z = ekf_.bias_prior_consistency();
  const est::Vec3 var = ekf_.covariance().diagonal().tail<3>();
  bool outweighed = true;
  for (int i = 0; i < 3; ++i) {
    if (!warm_prior_.warm[i]) {
      continue;
    }
    if (!(std::abs(z(i)) <= kWarmCheckSigmas)) {
      // The history's snapshots too: a replay from one must not bring the prior back.
      ekf_.restart_bias_cold();
      for (std::size_t k = 0; k < history_.size(); ++k) {
        step(k).start.restart_bias_cold();
      }
      ++counters_.warm_prior_rejected;
      warm_check_left_ = 0;
      return;
    }
    const double prior_var = warm_prior_.sigma_rad_s(i) * warm_prior_.sigma_rad_s(i);
    outweighed = outweighed && var(i) < kWarmCheckDoneFraction * prior_var;
  }
  if (outweighed) {
    warm_check_left_ = 0;
  }
}

void FusionEstimator::count(FuseOutcome& out) {
  warm_check(out);
  switch (out.verdict) {
    case FuseVerdict::kFused:
      ++counters_.fused;
      counters_.after_gap += out.after_gap ? 1U : 0U;
      break;
    case FuseVerdict::kGated:
      ++counters_.gated;
      break;
    case FuseVerdict::kTooOld:
      ++counters_.too_old;
      break;
    case FuseVerdict::kBadInput:
      ++counters_.bad_input;
      break;
    case FuseVerdict::kDeferred:
      ++counters_.deferred;
      break;
    case FuseVerdict::kNotAligned:
      break;
  }
}

FuseOutcome FusionEstimator::fuse(std::uint64_t validity_ns, const InsAttitude& ins) {
  FuseOutcome out;
  if (!aligned_) {
    out.verdict = FuseVerdict::kNotAligned;
    return out;
  }
  out.delay_ns = validity_ns <= last_step_ns_ ? last_step_ns_ - validity_ns : 0;
  if (!finite(ins)) {
    out.verdict = FuseVerdict::kBadInput;
  } else if (!config_.latency_compensation || validity_ns == last_step_ns_) {
    // The paper's way, or a measurement at the last step: no replay (the same bits).
    out = fuse_at_last_step(validity_ns, ins, enc_last_);
  } else if (validity_ns > last_step_ns_) {
    if (validity_ns - last_step_ns_ > config_.step_period_ns ||
        !pending_.push_back({validity_ns, ins})) {
      out.verdict = FuseVerdict::kBadInput;
    } else {
      out.verdict = FuseVerdict::kDeferred;
    }
  } else if (validity_ns < horizon_ns()) {
    out.verdict = FuseVerdict::kTooOld;
  } else {
    out = fuse_in_history(validity_ns, ins);
  }
  count(out);
  return out;
}

FuseOutcome FusionEstimator::fuse_at_last_step(std::uint64_t validity_ns, const InsAttitude& ins,
                                               const est::JointAngles& enc) {
  FuseOutcome out;
  out.delay_ns = validity_ns <= last_step_ns_ ? last_step_ns_ - validity_ns : 0;
  // Compensation on: the fusion is stored in the last step, so that a later replay keeps it.
  Step* last =
      (config_.latency_compensation && !history_.empty()) ? &step(history_.size() - 1) : nullptr;
  if (last != nullptr && last->n_fusions == kMaxFusionsPerStep) {
    out.verdict = FuseVerdict::kBadInput;
    return out;
  }
  out.after_gap = is_after_gap(validity_ns);
  const est::AttitudeMeasurement z = measurement(ins, enc);
  out.update = out.after_gap ? ekf_.update_attitude_only(z) : ekf_.update(z);
  out.verdict = out.update.accepted ? FuseVerdict::kFused : FuseVerdict::kGated;
  if (out.update.accepted) {
    last_fused_validity_ns_ = std::max(last_fused_validity_ns_, validity_ns);
    if (last != nullptr) {
      last->fusions[last->n_fusions++] = {validity_ns, ins, out.after_gap};
    }
  }
  return out;
}

FuseOutcome FusionEstimator::fuse_in_history(std::uint64_t validity_ns, const InsAttitude& ins) {
  FuseOutcome out;
  out.delay_ns = last_step_ns_ - validity_ns;
  // The step that contains the validity time, t_start < v <= t_end (newest first: the delay
  // is usually a few steps).
  std::size_t j = history_.size() - 1;
  while (j > 0 && step(j).t_start_ns >= validity_ns) {
    --j;
  }
  Step& s = step(j);
  if (s.n_fusions == kMaxFusionsPerStep) {
    out.verdict = FuseVerdict::kBadInput;
    return out;
  }
  // Insert in validity order, after the ones valid at the same time.
  std::size_t at = s.n_fusions;
  while (at > 0 && s.fusions[at - 1].validity_ns > validity_ns) {
    s.fusions[at] = s.fusions[at - 1];
    --at;
  }
  out.after_gap = is_after_gap(validity_ns);
  s.fusions[at] = {validity_ns, ins, out.after_gap};
  ++s.n_fusions;
  out.update = replay(j, at);
  out.verdict = out.update.accepted ? FuseVerdict::kFused : FuseVerdict::kGated;
  if (out.update.accepted) {
    last_fused_validity_ns_ = std::max(last_fused_validity_ns_, validity_ns);
  } else {
    // Gated: it changed nothing in the replay; drop it so later replays skip it too.
    for (std::size_t i = at; i + 1 < s.n_fusions; ++i) {
      s.fusions[i] = s.fusions[i + 1];
    }
    --s.n_fusions;
  }
  return out;
}

est::UpdateResult FusionEstimator::replay(std::size_t first, std::size_t marked) {
  ekf_ = step(first).start;
  est::UpdateResult r = run_step(step(first), marked);
  for (std::size_t i = first + 1; i < history_.size(); ++i) {
    Step& s = step(i);
    s.start = ekf_;
    static_cast<void>(run_step(s, kMaxFusionsPerStep));
  }
  counters_.replayed_steps += history_.size() - first;
  return r;
}

est::UpdateResult FusionEstimator::run_step(Step& s, std::size_t marked) {
  est::UpdateResult marked_result;
  const auto span = static_cast<double>(s.t_end_ns - s.t_start_ns);
  double done = 0.0;  // fraction of the step propagated so far
  auto advance_to = [&](double f) {
    if (f <= done) {
      return;
    }
    est::RateIncrement part = s.inc;
    if (!(done == 0.0 && f == 1.0)) {  // the whole step: the stored increment, bit for bit
      const double piece = f - done;
      part.dtheta_m_rad = s.inc.dtheta_m_rad * piece;
      part.dt_s = s.inc.dt_s * piece;
    }
    // The stored increment was accepted once; a part of it (dt > 0) is accepted again.
    static_cast<void>(ekf_.propagate(part));
    done = f;
  };
  for (std::size_t i = 0; i < s.n_fusions; ++i) {
    const StoredFusion& f = s.fusions[i];
    const bool at_end = f.validity_ns == s.t_end_ns;
    const double a = at_end ? 1.0 : static_cast<double>(f.validity_ns - s.t_start_ns) / span;
    advance_to(a);
    const est::JointAngles enc = at_end ? s.enc_end : lerp(s.enc_start, s.enc_end, a);
    const est::AttitudeMeasurement z = measurement(f.ins, enc);
    const est::UpdateResult r = f.attitude_only ? ekf_.update_attitude_only(z) : ekf_.update(z);
    if (i == marked) {
      marked_result = r;
    }
  }
  advance_to(1.0);
  return marked_result;
}

void FusionEstimator::fuse_pending() {
  // In validity order; the ones still ahead of the last step stay.
  while (!pending_.empty()) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < pending_.size(); ++i) {
      if (pending_[i].validity_ns < pending_[best].validity_ns) {
        best = i;
      }
    }
    const Pending p = pending_[best];
    if (p.validity_ns > last_step_ns_) {
      return;
    }
    pending_.erase(best);
    FuseOutcome out = p.validity_ns == last_step_ns_
                          ? fuse_at_last_step(p.validity_ns, p.ins, enc_last_)
                          : fuse_in_history(p.validity_ns, p.ins);
    count(out);
    last_deferred_ = out;
  }
}

void FusionEstimator::reset_bias() {
  ekf_.reset_bias();
  history_.clear();
}

}  // namespace gimbal::fw
