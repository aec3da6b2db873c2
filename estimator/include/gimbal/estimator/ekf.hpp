// Error-state extended Kalman filter of Section 3: sight-line attitude C^(n,m) and gyro biases.
//
// Nominal state: C_hat = C^(n,m) estimate, b_hat (3, rad/s, m axes). Error state
// dx = [dpsi(3), db(3)] with the convention (docs/conventions.md):
//   C_true = (I - [dpsi x]) C_hat          (eq. 14)
//   b_true = b_hat + db
// which gives the error dynamics dpsi' = +C_hat T db + C_hat T n (not the -C_hat of eq. 16 as
// printed), and the measurement z = vee(log(C_hat C_mea^T)) = dpsi - dpsi_mea (eq. 25 to first
// order is I + Psi - Psi_mea), H = [I 0].
//
// Bias states: x is the error of the rebuilt roll rate that comes from the INS (p, q through
// eq. 4); y, z are the DTG biases. The raw rate vector [p_m(eq. 4 with raw r_m), q_m, r_m]
// carries T b with T = [1 0 -tan(theta_m); 0 1 0; 0 0 1] (or I with the coupling off).
//
// With EkfConfig::ins_error_model = kGaussMarkov the filter carries three more states, the
// INS's Euler-angle errors e (roll, pitch, heading; e_true = e_hat + de), each first-order
// Gauss-Markov. The measurement is formed from the INS angles minus e_hat, and its error in
// n is J_ins de (attitude_measurement.hpp), so H = [I 0 -J_ins] (docs/estimator.md, "A
// correlated INS"). covariance() stays the [dpsi, db] block either way.
//
// Pure: no heap, no exceptions, no clock: every call carries its own dt or sample.
#pragma once

#include <Eigen/Dense>

#include "gimbal/estimator/attitude_measurement.hpp"
#include "gimbal/estimator/ekf_config.hpp"

namespace gimbal::est {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat9 = Eigen::Matrix<double, 9, 9>;
using Mat63 = Eigen::Matrix<double, 6, 3>;

/// Integrated raw rates of m over one estimator period.
struct RateIncrement {
  Vec3 dtheta_m_rad = Vec3::Zero();  ///< int w_m_0_m dt: x from eq. (4) with the raw r_m, y,z DTG
  double dt_s = 0.0;
  double theta_m_rad = 0.0;  ///< elevation over the period (for T)
  /// White rate noise over this period on top of the configured one, PSD per raw axis
  /// (rad^2/s). Zero normally; the firmware sets x while eq. (4) has no INS p, q (an INS
  /// silence), so the covariance grows with the roll error it cannot see.
  Vec3 extra_rate_psd_rad2_s = Vec3::Zero();
};

struct UpdateResult {
  Vec3 innovation_rad = Vec3::Zero();  ///< z = vee(log(C_hat C_mea^T)), in n
  Mat3 innovation_cov_rad2 = Mat3::Zero();
  double nis = 0.0;  ///< innovation' S^-1 innovation (chi-square, 3 dof)
  /// false: gated out (nis above the gate), S not invertible, or a result that would not be
  /// finite or would leave a variance not positive (the state then unchanged)
  bool accepted = false;
};

/// kSingularGeometry: a propagation at an elevation where eq. (4) and the coupling T are
/// singular (|cos(theta_m)| < kMinCosElevation): refused, the state unchanged.
enum class EkfStatus { kOk, kBadConfig, kNotInitialized, kBadInput, kSingularGeometry };

/// Eq. (4) divides by cos(theta_m) and T holds tan(theta_m): at +-90 deg elevation both are
/// singular (in double, tan(pi/2) = 1.6e16, and one step then grows P by 1e21 until an update's
/// cancellation leaves a negative variance). A propagation with |cos(theta_m)| below this is
/// refused. The band is |theta_m| > 89.99943 deg, where eq. (4) multiplies the INS rate errors
/// by more than 1e5: narrower than one LSB of the DBC's elevation encoder signal (0.0055 deg), so
/// +-90 deg itself is the only encoder value on the bus inside it; just outside (89.99 deg, one
/// LSB below 90) the model holds and the covariance stays positive definite (tests/estimator,
/// ekf_elevation_singularity_test). The measurement (22)-(26) has no such singularity: an
/// update at 90 deg is fused as any other.
inline constexpr double kMinCosElevation = 1e-5;

class AttitudeBiasEkf {
 public:
  [[nodiscard]] EkfStatus configure(const EkfConfig& config);
  /// A change on the running filter (docs/firmware/parameters.md): configure()'s checks and
  /// noise model, with the attitude, the bias and the covariance kept. Refused: unchanged.
  [[nodiscard]] EkfStatus retune(const EkfConfig& config);
  /// Initial attitude from one measurement (eq. 22), bias b0, covariance from the priors.
  [[nodiscard]] EkfStatus initialize(const AttitudeMeasurement& z,
                                     const Vec3& b0_rad_s = Vec3::Zero());
  /// The same, with the bias's prior standard deviations given (a warm start,
  /// warm_start.hpp): finite and > 0, else kBadInput.
  [[nodiscard]] EkfStatus initialize(const AttitudeMeasurement& z, const Vec3& b0_rad_s,
                                     const Vec3& bias_sigma_rad_s);
  /// DCM step (12)-(13) with the bias-corrected increment and the covariance step. kBadInput
  /// (a non-finite input, dt <= 0, or a result that is not finite) and kSingularGeometry
  /// (|cos(inc.theta_m_rad)| < kMinCosElevation) leave the state as it was.
  [[nodiscard]] EkfStatus propagate(const RateIncrement& inc);
  /// Measurement update (22)-(26), Joseph form, then the error-state reset.
  [[nodiscard]] UpdateResult update(const AttitudeMeasurement& z);
  /// The same update with the bias rows of the gain set to zero (a Schmidt, "consider" update):
  /// the attitude is corrected exactly as update() would correct it, the bias estimate and the
  /// bias covariance are left untouched, and the Joseph form keeps P the covariance of this
  /// suboptimal gain. The innovation gate applies as in update(). Used for the first fusion
  /// after an INS gap (docs/firmware/estimation.md).
  [[nodiscard]] UpdateResult update_attitude_only(const AttitudeMeasurement& z);
  /// Forget the bias estimate (operator "bias reset"): b_hat = 0, bias covariance = prior.
  void reset_bias();

  /// How far the bias estimate has moved from its prior, per axis, in standard deviations of
  /// the movement the filter's own model predicts (docs/estimator.md, "Warm start"): since
  /// initialize() or reset_bias(), b_hat - m with m the prior mean carried by the bias model,
  /// against the variance sum over the updates of (K S K^T)_bb, each carried the same way.
  /// If the prior is right, each axis is a standard normal; a prior off by e reads about
  /// sqrt(1 - P_bb/P_bb,0) e / sigma_0. 0 on an axis no update has moved yet.
  [[nodiscard]] Vec3 bias_prior_consistency() const;
  /// A cold start from here (what a warm start falls back on when the updates contradict its
  /// prior; docs/estimator.md, "Warm start"): the bias 0 with the cold prior and no cross-
  /// covariance, the attitude kept with its prior covariance, as initialize() leaves them. The
  /// INS-error states (kGaussMarkov) are not the bias's: they are kept with their covariance, and
  /// the attitude's prior gains the part they explain, P_pe P_ee^-1 P_ep.
  void restart_bias_cold();

  /// Raw rate vector minus the effective bias T b_hat (what the inner loop should use).
  [[nodiscard]] Vec3 corrected_rate(const Vec3& raw_w_m_0_m_rad_s, double theta_m_rad) const;
  [[nodiscard]] Mat3 coupling(double theta_m_rad) const;  ///< T

  [[nodiscard]] bool initialized() const { return initialized_; }
  [[nodiscard]] const Mat3& C_n_m() const { return c_n_m_; }
  [[nodiscard]] const Vec3& bias_rad_s() const { return b_rad_s_; }
  [[nodiscard]] const Mat6& covariance() const { return p_; }
  [[nodiscard]] Vec3 bias_sigma_rad_s() const { return p_.diagonal().tail<3>().cwiseSqrt(); }
  [[nodiscard]] Vec3 attitude_sigma_rad() const { return p_.diagonal().head<3>().cwiseSqrt(); }
  /// The INS Euler-error states (kGaussMarkov; zero and unused with kWhite).
  [[nodiscard]] bool ins_error_states() const {
    return config_.ins_error_model == InsErrorModel::kGaussMarkov;
  }
  [[nodiscard]] const Vec3& ins_error_rad() const { return e_rad_; }
  [[nodiscard]] Vec3 ins_error_sigma_rad() const { return p_ee_.diagonal().cwiseSqrt(); }
  /// The whole covariance, [dpsi, db, de] (de's rows and columns zero with kWhite).
  [[nodiscard]] Mat9 full_covariance() const;
  /// Covariance finite, symmetric and positive definite (for the health monitor).
  [[nodiscard]] bool covariance_healthy() const;
  [[nodiscard]] const EkfConfig& config() const { return config_; }

 private:
  EkfConfig config_{};
  Mat3 c_n_m_ = Mat3::Identity();
  Vec3 b_rad_s_ = Vec3::Zero();
  Mat6 p_ = Mat6::Identity();
  Vec3 w_ie_n_rad_s_ = Vec3::Zero();
  Vec3 q_n_ = Vec3::Zero();                      ///< white rate noise PSD per axis
  Vec3 q_b_ = Vec3::Zero();                      ///< bias driving noise PSD per axis
  Vec3 prior_mean_rad_s_ = Vec3::Zero();         ///< m of bias_prior_consistency()
  Vec3 prior_moved_var_rad2_s2_ = Vec3::Zero();  ///< its predicted variance of b_hat - m
  Vec3 e_rad_ = Vec3::Zero();                    ///< INS Euler-error estimate (kGaussMarkov)
  Mat63 p_xe_ = Mat63::Zero();                   ///< covariance of [dpsi, db] with de
  Mat3 p_ee_ = Mat3::Zero();                     ///< covariance of de
  Vec3 q_e_ = Vec3::Zero();  ///< its driving noise PSD per angle, 2 sigma^2 / tau
  /// J_ins of the last measurement (either model): how a switch to kGaussMarkov on the running
  /// filter correlates the attitude with the new states, as initialize() does.
  Mat3 j_ins_last_ = Mat3::Zero();
  [[nodiscard]] UpdateResult update_impl(const AttitudeMeasurement& z, bool estimate_bias);
  /// update_impl with the INS Euler-error states (ekf_ins_error.cpp).
  [[nodiscard]] UpdateResult update_with_ins_error(const AttitudeMeasurement& z,
                                                   bool estimate_bias);
  struct InsErrorStep {
    Vec3 e_rad;
    Mat63 p_xe;
    Mat3 p_ee;
  };
  /// One step of the INS Euler-error states over dt: their nominal value and covariance blocks,
  /// with A = Phi_psi_b and D = Phi_b_b of this step (ekf_ins_error.cpp).
  [[nodiscard]] InsErrorStep ins_error_step(double dt_s, const Mat3& a, const Vec3& d) const;
  void reset_ins_error();  ///< e_hat = 0, P_ee its prior, no cross-covariance
  /// After reset_ins_error(), the attitude's error taken to be J de plus the rest: the
  /// attitude's covariance gains J P_ee J^T and P_pe = J P_ee (kGaussMarkov only).
  void correlate_attitude_with_ins_error(const Mat3& j_ins);

  bool configured_ = false;
  bool initialized_ = false;
};

}  // namespace gimbal::est
