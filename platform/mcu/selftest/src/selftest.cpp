#include "gimbal/platform/mcu/selftest/selftest.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <span>

#include "gimbal/control/linear_model.hpp"
#include "gimbal/estimator/frames.hpp"
#include "gimbal/estimator/rotation.hpp"
#include "gimbal/estimator/units.hpp"
#include "gimbal/plant/integrator.hpp"
#include "gimbal/scenario/firmware_inputs.hpp"

namespace gimbal::selftest {

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kRadSToDegH = kRadToDeg * 3600.0;
constexpr std::size_t kMaxPendingIns = 8;

struct AzEl {
  double az_rad;
  double el_rad;
};
AzEl az_el_of(const Eigen::Vector3d& d) {
  return {std::atan2(d.y(), d.x()), std::atan2(-d.z(), std::hypot(d.x(), d.y()))};
}

fw::FusionConfig fusion_config(const SelftestConfig& c) {
  fw::FusionConfig f;
  f.step_period_ns = sim::to_ns(1.0 / c.estimator_rate_hz);
  return f;
}

class ScopedSection {
 public:
  ScopedSection(SectionProbe* p, Section s) : p_(p), s_(s) {
    if (p_ != nullptr) {
      p_->begin(s_);
    }
  }
  ~ScopedSection() {
    if (p_ != nullptr) {
      p_->end(s_);
    }
  }
  ScopedSection(const ScopedSection&) = delete;
  ScopedSection& operator=(const ScopedSection&) = delete;

 private:
  SectionProbe* p_;
  Section s_;
};

}  // namespace

ClosedLoopSelftest::ClosedLoopSelftest(const SelftestConfig& config)
    : config_(config),
      motion_(sim::paper_motion(), est::EkfConfig{}.earth_rate_enabled,
              est::EkfConfig{}.latitude_rad),
      dyn_(ctl::GimbalParams{}),
      dtg_(sim::DtgConfig{}, 1.0 / config.inner_rate_hz, config.seed),
      ins_(sim::InsConfig{}, config.seed),
      encoders_(sim::EncoderConfig{}, config.seed) {
  fw::InnerLoopConfig lc;
  lc.controller.rate_hz = config_.inner_rate_hz;
  lc.model = ctl::linearize_at_paper_point(dyn_.params());
  lc.sample_rate_hz = config_.inner_rate_hz;
  if (!loop_.configure(lc)) {
    setup_failure_ = "the stabilizer refused its config";
  }
  fw::EstimatorStepConfig ec;
  ec.ekf.rate_hz = config_.estimator_rate_hz;
  ec.fusion = fusion_config(config_);
  if (!estimator_.configure(ec)) {
    setup_failure_ = "the estimator refused its config";
  }
}

SelftestSummary ClosedLoopSelftest::run(SectionProbe* probe) {
  SelftestSummary s;
  if (setup_failure_ != nullptr) {
    s.failure = setup_failure_;
    return s;
  }
  const double T = 1.0 / config_.inner_rate_hz;
  const auto steps_per_est =
      static_cast<std::uint64_t>(std::llround(config_.inner_rate_hz / config_.estimator_rate_hz));
  const auto total_steps = static_cast<std::uint64_t>(std::llround(config_.duration_s / T));
  const est::AttitudeBiasEkf& ekf = estimator_.ekf();
  const std::uint64_t T_ns = sim::to_ns(T);
  auto base_at = [this](double t_s) { return sim::base_motion(motion_.sample(t_s)); };

  sim::plant::GimbalState state{};
  std::optional<sim::InsSample> latest_ins;
  std::array<fw::InsFix, kMaxPendingIns> pending{};
  std::size_t n_pending = 0;

  Eigen::Vector3d los_start = Eigen::Vector3d::UnitX();
  AzEl start_ae{0.0, 0.0};
  double cos_el0 = 1.0;
  double tau_sq_a = 0.0;
  double tau_sq_e = 0.0;
  double err_sq_y = 0.0;
  double err_sq_z = 0.0;
  std::uint64_t err_n = 0;
  const double window_start_s = 0.5 * config_.duration_s;

  auto fail = [&s](const char* what) {
    s.failure = what;
    return s;
  };

  for (std::uint64_t k = 0; k <= total_steps; ++k) {
    const double t = static_cast<double>(k) * T;
    const sim::MotionSample ms = motion_.sample(t);
    const sim::plant::BaseMotion base = sim::base_motion(ms);
    const sim::plant::GimbalKinematics kin = dyn_.kinematics(state, base);
    const est::JointAngles joints_true{ms.psi_t.angle_rad, state.psi_m_rad, state.theta_m_rad};
    const est::JointAngles enc = encoders_.measure(joints_true);

    // 1. The INS message received at t_k, if any (ALIGN on the first one).
    bool aligned_now = false;
    if (auto msg = ins_.poll(t, motion_)) {
      ++s.ins_messages;
      latest_ins = *msg;
      last_z_ = {msg->roll_rad, msg->pitch_rad, msg->yaw_rad, enc};
      const fw::InsFix fix = sim::fix_of(*msg);
      if (!estimator_.fusion().aligned()) {
        if (estimator_.align_now(sim::to_ns(t), fix, enc) != est::EkfStatus::kOk) {
          return fail("the first attitude measurement was refused");
        }
        aligned_now = true;
      } else if (n_pending < kMaxPendingIns) {
        pending[n_pending++] = fix;
      }
    }

    // 2. Estimator tick: propagate over [t_k - T_est, t_k), then fuse what arrived by t_k.
    if (k > 0 && k % steps_per_est == 0 && estimator_.fusion().aligned() && !aligned_now) {
      last_inc_ = estimator_.take_increment(enc.theta_m_rad);
      fw::EstimatorStepResult r;
      {
        const ScopedSection timed(probe, Section::kEstimatorStep);
        r = estimator_.step(sim::to_ns(t), last_inc_, {.encoders = enc},
                            std::span<const fw::InsFix>(pending.data(), n_pending), nullptr);
      }
      if (r.propagate_status != est::EkfStatus::kOk) {
        return fail("the estimator refused its rate increment");
      }
      s.updates_accepted += r.fused;
      s.updates_rejected += r.gated;
      if (r.fused + r.gated > 0) {
        s.last_nis = r.nis_last_decided;
      }
      n_pending = 0;
      if (!ekf.C_n_m().allFinite() || !ekf.covariance().allFinite()) {
        return fail("the estimator state is not finite");
      }
    }

    // 3.-4. The inner-loop step of the core: eq. (4) with the latest INS p, q, the raw
    //       increment, the bias correction, the joint rates, guidance and the stabilizer.
    const sim::DtgReading gyro = dtg_.measure(kin.w_m_0_m_rad_s);
    const fw::InnerLoopInput in =
        sim::inner_input(T_ns, t, gyro, enc, latest_ins, config_.bias_estimation);
    ctl::StabilizerOutput u;
    {
      const ScopedSection timed(probe, Section::kInnerStep);
      u = loop_.step(in, estimator_).torque;
    }
    if (u.status != ctl::StabilizerStatus::kOk) {
      return fail("the stabilizer refused its input");
    }

    // Figures at t_k: the true sight line in inertial space against its start.
    const Eigen::Matrix3d c_0_n = motion_.C_0_n(t);
    const Eigen::Vector3d los = (c_0_n * ms.C_n_b * est::C_b_m(joints_true).col(0)).normalized();
    if (k == 0) {
      los_start = los;
      start_ae = az_el_of(los);
      cos_el0 = std::cos(start_ae.el_rad);
    }
    const AzEl ae = az_el_of(los);
    s.los_drift_az_deg = est::wrap_pi(ae.az_rad - start_ae.az_rad) * cos_el0 * kRadToDeg;
    s.los_drift_el_deg = (ae.el_rad - start_ae.el_rad) * kRadToDeg;
    s.los_drift_total_deg = std::atan2(los_start.cross(los).norm(), los_start.dot(los)) * kRadToDeg;
    s.los_drift_max_deg = std::max(s.los_drift_max_deg, s.los_drift_total_deg);
    const Eigen::Vector2d b_true = dtg_.true_bias_rad_s();
    if (estimator_.fusion().aligned() && t >= window_start_s) {
      const double ey = (ekf.bias_rad_s().y() - b_true.x()) * kRadSToDegH;
      const double ez = (ekf.bias_rad_s().z() - b_true.y()) * kRadSToDegH;
      err_sq_y += ey * ey;
      err_sq_z += ez * ez;
      ++err_n;
    }
    tau_sq_a += u.tau_a_N_m * u.tau_a_N_m;
    tau_sq_e += u.tau_e_N_m * u.tau_e_N_m;
    s.saturated_steps += (u.saturated_a || u.saturated_e) ? 1U : 0U;
    if (k == total_steps) {
      const Eigen::Matrix3d c_n_m_true = ms.C_n_b * est::C_b_m(joints_true);
      s.att_err_deg = est::log_so3(ekf.C_n_m() * c_n_m_true.transpose()).norm() * kRadToDeg;
      s.bias_true_y_deg_h = b_true.x() * kRadSToDegH;
      s.bias_true_z_deg_h = b_true.y() * kRadSToDegH;
      break;
    }

    // 5. Plant from t_k to t_k+1 with the torque held (one RK4 step, as the paper scenario).
    state = sim::plant::rk4_step(dyn_, state, t, T,
                                 sim::plant::JointTorques{u.tau_a_N_m, u.tau_e_N_m}, base_at);
    if (!std::isfinite(state.psi_m_rad) || !std::isfinite(state.theta_m_rad) ||
        !std::isfinite(state.psi_m_rate_rad_s) || !std::isfinite(state.theta_m_rate_rad_s)) {
      return fail("the plant state is not finite");
    }
  }

  s.inner_steps = total_steps + 1;
  s.sim_s = static_cast<double>(total_steps) * T;
  const est::Vec3 b = ekf.bias_rad_s() * kRadSToDegH;
  s.bias_est_x_deg_h = b.x();
  s.bias_est_y_deg_h = b.y();
  s.bias_est_z_deg_h = b.z();
  const est::Vec3 bs = ekf.bias_sigma_rad_s() * kRadSToDegH;
  s.bias_sigma_y_deg_h = bs.y();
  s.bias_sigma_z_deg_h = bs.z();
  const auto n = static_cast<double>(std::max<std::uint64_t>(err_n, 1));
  s.bias_error_rms_y_deg_h = std::sqrt(err_sq_y / n);
  s.bias_error_rms_z_deg_h = std::sqrt(err_sq_z / n);
  const auto steps = static_cast<double>(s.inner_steps);
  s.torque_rms_a_N_m = std::sqrt(tau_sq_a / steps);
  s.torque_rms_e_N_m = std::sqrt(tau_sq_e / steps);
  s.psi_m_deg = state.psi_m_rad * kRadToDeg;
  s.theta_m_deg = state.theta_m_rad * kRadToDeg;

  // The self-checks.
  if (!ekf.covariance_healthy()) {
    return fail("the filter's covariance is not healthy");
  }
  if (s.updates_accepted + 2 < s.ins_messages || s.updates_rejected > 0) {
    return fail("INS updates were gated out");
  }
  return s;
}

}  // namespace gimbal::selftest
