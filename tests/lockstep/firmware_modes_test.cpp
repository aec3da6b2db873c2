// The firmware's modes through the whole firmware on the simulated board, in lock-step:
// HOLD bounds the sight line's drift,
// the earth-fixed option keeps it on the ground, SLEW and CAGE commanded over CAN as a host
// does (20 Hz frames, one with a bad CRC), the inner loop at 8 kHz, and INS latency
// compensation. The truth is the board's: LOS_0 = C_0_n C_n_b C_b_m e1 (x of m in the inertial
// frame 0), LOS_n = C_n_b C_b_m e1 on the ground.
//
// Figures (release build, /work/build-int/tests/lockstep/lockstep_tests):
//   HOLD, 100-Hz INS, 600 s: 0.006 deg from the engage direction at 600 s (max 0.046, RMS 0.022
//     over 300-600 s; bound 0.107) against STABILIZE's 0.172 deg drift;
//   earth-fixed HOLD 0.031 deg on the ground at 600 s; inertial HOLD 1.580 deg on the ground
//     (the earth-rate part for this sight: 1.611 deg, 9.68 deg/h); STABILIZE earth-fixed and
//     inertial end 1.610 deg apart;
//   SLEW 2 deg/s x 5 s: 9.996 deg; CAGE (10, 5) deg converged in 1.3 s, azimuth residual
//     0.060 deg max (the turret's 9.5-Hz vibration through the 20-Hz turret-rate filter);
//   8 kHz: drift and bias figures of 2 kHz (median bias error RMS 10-20 s: 4.6 / 5.0 deg/h
//     against 7.8 / 6.8), no overruns, the DTG at 4 kHz read every 2nd tick;
//   latency, 6 seeds x 120 s, pitch-bias error RMS median: 6.50 (none), 15.43 (20 ms,
//     uncompensated), 6.51 deg/h (20 ms, compensated).
//
// Under the sanitizer preset (GIMBAL_TEST_REDUCED=1, about 10x slower) the runs of 120 s and
// more skip, saying so; the short runs shrink.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <numbers>
#include <vector>

#include "gimbal/drivers/can/can_port.hpp"
#include "gimbal/drivers/can/codec.hpp"
#include "gimbal/drivers/can/command_messages.hpp"
#include "gimbal/drivers/can/messages.hpp"
#include "gimbal/estimator/frames.hpp"
#include "gimbal/estimator/rotation.hpp"
#include "gimbal/firmware/config/firmware_config.hpp"
#include "gimbal/lockstep/firmware_loop.hpp"
#include "gimbal/lockstep/sim_board.hpp"
#include "lockstep_test_support.hpp"

namespace gimbal::sim::lockstep {
namespace {

namespace can = drivers::can;
using est::Mat3;
using est::Vec3;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kEarthRate_rad_s = 7.292115e-5;

using test::median;
using test::paper;
using test::reduced;

#define SKIP_IF_REDUCED(what)                                                   \
  if (reduced()) {                                                              \
    GTEST_SKIP() << what                                                        \
                 << ": release preset only (GIMBAL_TEST_REDUCED set, the runs " \
                    "would take minutes under the sanitizers)";                 \
  }

double angle_between(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

/// The true sight line on the ground (n) and in inertial space (0).
Vec3 true_los_n(const SimBoard& b) {
  return b.motion_sample().C_n_b * est::C_b_m(b.joints_true()).col(0);
}
Vec3 true_los_0(const SimBoard& b) { return b.C_0_n() * true_los_n(b); }

/// The estimator's sight line and the angle between it and the truth.
Vec3 estimated_los_n(const fw::Firmware& f) { return f.estimator().ekf().C_n_m().col(0); }
double estimator_los_error_rad(const fw::Firmware& f, const SimBoard& b) {
  return angle_between(estimated_los_n(f), true_los_n(b));
}
/// The EKF's 1-sigma of the LOS direction: C_true = (I - [dpsi x]) C_hat with dpsi in n moves
/// the LOS by dpsi x l, so the direction error's variance is the trace of P_att projected
/// perpendicular to l (both axes of the 2-D error, i.e. the RMS of its magnitude).
double estimator_los_sigma_rad(const fw::Firmware& f) {
  const est::AttitudeBiasEkf& ekf = f.estimator().ekf();
  const Mat3 p = ekf.covariance().topLeftCorner<3, 3>();
  const Vec3 l = ekf.C_n_m().col(0);
  const Mat3 q = Mat3::Identity() - l * l.transpose();
  return std::sqrt((q * p * q).trace());
}

/// A host on the board's CAN node: one rolling counter per message, frames every 50 ms.
class Host {
 public:
  explicit Host(double inner_rate_hz)
      : ticks_per_frame_(std::llround(inner_rate_hz / 20.0)), inner_rate_hz_(inner_rate_hz) {}
  /// True on the ticks a 20-Hz frame is due.
  [[nodiscard]] bool due(double t_s) const {
    return std::llround(t_s * inner_rate_hz_) % ticks_per_frame_ == 0;
  }
  template <class Msg>
  void send(SimBoard& b, const Msg& m) {
    if (!b.host_can().send(can::to_hal(tx_.encode_next(m))).has_value()) {
      ++send_failures;
    }
  }
  /// The frame as it would go out, with its E2E CRC (byte 0) corrupted on the wire.
  template <class Msg>
  void send_with_bad_crc(SimBoard& b, const Msg& m) {
    can::RawFrame f = tx_.encode_next(m);
    f.data[0] = static_cast<std::uint8_t>(f.data[0] ^ 0x5A);
    if (!b.host_can().send(can::to_hal(f)).has_value()) {
      ++send_failures;
    }
  }
  int send_failures = 0;

 private:
  can::HostTransmitter tx_;
  long long ticks_per_frame_;
  double inner_rate_hz_;
};

// ---- 1, 2: HOLD and earth-fixed ------------------------------------------------------------

struct LosRunFigures {
  double engage_s = -1.0;  ///< first tick with the command applied (and the hold engaged)
  // Against the true LOS at engage, in inertial space (0) and on the ground (n), degrees.
  std::vector<double> t_s, err_0_deg, err_n_deg;   ///< 1 Hz
  std::vector<double> est_err_deg, est_sigma_deg;  ///< the estimator's, at the same samples
  std::vector<double> bias_err_deg_s;  ///< |b_hat - b_true| on y, z: what the loop does not see
  Vec3 ref_n = Vec3::UnitX();          ///< true LOS on the ground at engage
  Vec3 end_n = Vec3::UnitX();          ///< ... at the end
  double est_err_at_engage_deg = 0.0;  ///< |estimated - true LOS| at engage
  double est_err_max_deg = 0.0;        ///< over the run after engage
  double est_err_rms_deg = 0.0;
  double est_sigma_max_deg = 0.0;  ///< the EKF's LOS sigma, max after engage
  fw::Mode final_mode = fw::Mode::kBoot;
  std::uint64_t overruns = 0;
  std::uint64_t rejected = 0;

  [[nodiscard]] double err_0_at(double t) const { return at(err_0_deg, t); }
  [[nodiscard]] double err_n_at(double t) const { return at(err_n_deg, t); }
  /// Max of a series over [from, to].
  [[nodiscard]] double max_over(const std::vector<double>& v, double from, double to) const {
    double m = 0.0;
    for (std::size_t i = 0; i < t_s.size(); ++i) {
      if (t_s[i] >= from - 1e-9 && t_s[i] <= to + 1e-9) {
        m = std::max(m, v[i]);
      }
    }
    return m;
  }
  /// RMS of a series over [from, to].
  [[nodiscard]] double rms_over(const std::vector<double>& v, double from, double to) const {
    double s = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < t_s.size(); ++i) {
      if (t_s[i] >= from - 1e-9 && t_s[i] <= to + 1e-9) {
        s += v[i] * v[i];
        ++n;
      }
    }
    return n > 0 ? std::sqrt(s / n) : 0.0;
  }
  /// Mean of a series over [from, to].
  [[nodiscard]] double mean_over(const std::vector<double>& v, double from, double to) const {
    double s = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < t_s.size(); ++i) {
      if (t_s[i] >= from - 1e-9 && t_s[i] <= to + 1e-9) {
        s += v[i];
        ++n;
      }
    }
    return n > 0 ? s / n : 0.0;
  }

 private:
  [[nodiscard]] double at(const std::vector<double>& v, double t) const {
    for (std::size_t i = 0; i < t_s.size(); ++i) {
      if (std::abs(t_s[i] - t) < 1e-6) {
        return v[i];
      }
    }
    ADD_FAILURE() << "no sample at " << t << " s";
    return 0.0;
  }
};

/// Runs the scenario in STABILIZE with a GMB_CmdMode (ModeReq 0: no change; the hold and
/// earth-fixed flags) every 50 ms from t = 1 s, and measures the true LOS against its
/// direction at engage.
LosRunFigures run_stabilize(const sim::SimConfig& c, bool hold, bool earth_fixed) {
  LosRunFigures fig;
  Host host(c.scenario.inner_rate_hz);
  const auto rate = std::llround(c.scenario.inner_rate_hz);
  Vec3 ref_0 = Vec3::UnitX();
  Vec3 ref_n = Vec3::UnitX();
  double est_sq = 0.0;
  std::uint64_t est_n = 0;
  auto hook = [&](double t, const fw::Firmware& f, SimBoard& b) {
    if (t >= 1.0 - 1e-9 && host.due(t)) {
      host.send(b, can::CmdMode{.mode_req = 0, .hold = hold, .earth_fixed = earth_fixed});
    }
    if (fig.engage_s < 0.0) {
      const bool applied = f.counters().commands_accepted > 0 && f.mode() == fw::Mode::kStabilize &&
                           (!hold || f.guidance().hold_engaged());
      if (!applied) {
        return;
      }
      fig.engage_s = t;
      ref_0 = true_los_0(b);
      ref_n = true_los_n(b);
      fig.ref_n = ref_n;
      fig.est_err_at_engage_deg = estimator_los_error_rad(f, b) / kDeg;
    }
    const double e = estimator_los_error_rad(f, b) / kDeg;
    fig.est_err_max_deg = std::max(fig.est_err_max_deg, e);
    fig.est_sigma_max_deg = std::max(fig.est_sigma_max_deg, estimator_los_sigma_rad(f) / kDeg);
    est_sq += e * e;
    ++est_n;
    if (std::llround(t * static_cast<double>(rate)) % rate == 0) {
      fig.t_s.push_back(std::round(t));
      fig.err_0_deg.push_back(angle_between(true_los_0(b), ref_0) / kDeg);
      fig.err_n_deg.push_back(angle_between(true_los_n(b), ref_n) / kDeg);
      fig.est_err_deg.push_back(e);
      fig.est_sigma_deg.push_back(estimator_los_sigma_rad(f) / kDeg);
      const Vec3 b_hat = f.estimator().ekf().bias_rad_s();
      fig.bias_err_deg_s.push_back(
          std::hypot(b_hat.y() - b.dtg_bias_rad_s().x(), b_hat.z() - b.dtg_bias_rad_s().y()) /
          kDeg);
    }
    fig.end_n = true_los_n(b);
  };
  auto r = run_closed_loop_through_firmware(c, {}, {}, hook);
  EXPECT_TRUE(r.has_value()) << r.error();
  EXPECT_EQ(host.send_failures, 0);
  if (r) {
    fig.final_mode = r->final_mode;
    fig.overruns = r->scheduler.overruns;
    fig.rejected = r->counters.commands_rejected;
  }
  fig.est_err_rms_deg = est_n > 0 ? std::sqrt(est_sq / static_cast<double>(est_n)) : 0.0;
  return fig;
}

void print(const char* name, const LosRunFigures& f, double end_s) {
  std::printf(
      "%-28s engage %.4f s; LOS vs engage: inertial %.4f deg at %.0f s, %.4f at %.0f s; ground "
      "%.4f deg at %.0f s; estimator LOS error at engage %.4f, rms %.4f, max %.4f deg, EKF sigma "
      "max %.4f deg\n",
      name, f.engage_s, f.err_0_at(end_s / 2), end_s / 2, f.err_0_at(end_s), end_s,
      f.err_n_at(end_s), end_s, f.est_err_at_engage_deg, f.est_err_rms_deg, f.est_err_max_deg,
      f.est_sigma_max_deg);
}

/// The hold's bound from the estimator's accuracy (docs/firmware/guidance.md, HOLD). The hold
/// keeps the *estimated* LOS on its reference, the estimate at engage, and the true pointing
/// error obeys e' = -(u + b) with b the rate error the inner loop does not see (the bias
/// estimate's error), so e is the sum of
/// - the estimator's LOS error now, low-passed by the hold loop, minus its error at engage:
///   within 3 EKF LOS sigma (the largest over the interval checked) plus the error at engage
///   (measured);
/// - the bias residual through G(s) = s / (s^2 + K_p s + K_i), whose gain peaks at 1 / K_p =
///   5 s (at w_h = 0.1 rad/s): within 3 x 5 s x the residual's RMS over the interval
///   (measured from the truth; 7-10 deg/h per axis in the paper scenario, 0.014-0.02 deg).
double hold_bound_deg(const LosRunFigures& f, double from_s, double to_s) {
  const double k_p = fw::GuidanceConfig{}.hold_gain_1_s;  // the firmware's default, 0.2 /s
  return f.est_err_at_engage_deg + 3.0 * f.max_over(f.est_sigma_deg, from_s, to_s) +
         3.0 / k_p * f.rms_over(f.bias_err_deg_s, from_s, to_s);
}

TEST(FirmwareHold, BoundsTheSightLineDriftOver600sWhileStabilizeDrifts) {
  SKIP_IF_REDUCED("two 600-s runs");
  sim::SimConfig c = paper(1, 600.0);
  c.sensors.ins.rate_hz = 100.0;  // the estimator stays at 200 Hz
  const LosRunFigures stab = run_stabilize(c, false, false);
  const LosRunFigures hold = run_stabilize(c, true, false);
  print("STABILIZE", stab, 600.0);
  print("STABILIZE+HOLD", hold, 600.0);
  ASSERT_GE(hold.engage_s, 1.0);
  ASSERT_LT(hold.engage_s, 1.01);
  EXPECT_EQ(stab.final_mode, fw::Mode::kStabilize);
  EXPECT_EQ(hold.final_mode, fw::Mode::kStabilize);
  EXPECT_EQ(hold.rejected, 0U);
  EXPECT_EQ(hold.overruns, 0U);

  const double stab_600 = stab.err_0_at(600.0);
  const double hold_600 = hold.err_0_at(600.0);
  const double bound = hold_bound_deg(hold, 300.0, 600.0);
  // No growth between 300 s and 600 s beyond the noise: the mean error over the last 50 s
  // against the mean over 300-350 s, within the error's own RMS over 300-600 s (the wander the
  // bound above describes; STABILIZE's drift grows by several times that).
  const double sigma = hold.max_over(hold.est_sigma_deg, 300.0, 600.0);
  const double noise = hold.rms_over(hold.err_0_deg, 300.0, 600.0);
  const double growth =
      hold.mean_over(hold.err_0_deg, 550.0, 600.0) - hold.mean_over(hold.err_0_deg, 300.0, 350.0);
  std::printf(
      "HOLD at 600 s %.4f deg, max 300-600 s %.4f, RMS %.4f, bound %.4f (EKF LOS sigma %.4f deg, "
      "bias residual RMS %.2f deg/h), growth 300 -> 600 s %.5f deg; STABILIZE at 600 s %.4f "
      "deg, growth %.5f deg\n",
      hold_600, hold.max_over(hold.err_0_deg, 300.0, 600.0),
      hold.rms_over(hold.err_0_deg, 300.0, 600.0), bound, sigma,
      hold.rms_over(hold.bias_err_deg_s, 300.0, 600.0) * 3600.0, growth, stab_600,
      stab.mean_over(stab.err_0_deg, 550.0, 600.0) - stab.mean_over(stab.err_0_deg, 300.0, 350.0));
  EXPECT_LT(hold_600, bound);
  EXPECT_LT(hold_600, stab_600);
  EXPECT_LT(hold.max_over(hold.err_0_deg, 300.0, 600.0), bound);
  EXPECT_LT(growth, noise);
}

// Issue 17, deliverable 3: HOLD with a real INS, whose attitude errors are correlated (first-
// order Gauss-Markov at the paper's RMS). The hold follows the estimated attitude, and with it
// whatever part of the INS's error the estimator keeps. With the paper's six-state filter, which
// takes the INS's error for white, HOLD ends worse than STABILIZE (docs/results.md, "HOLD with a
// correlated INS"; filter = kWhite below gives those figures); with the nine-state filter told
// the INS's model it is better at 600 s in every run, and its largest error over the run is
// smaller in RMS over the seeds. Not in every run: with 30-s errors, seed 8's STABILIZE stays
// within 0.58 deg by chance while HOLD follows the estimator's 0.19-deg RMS error to 0.73 deg.
void hold_against_stabilize(est::InsErrorModel filter, std::initializer_list<std::uint64_t> seeds,
                            bool check_hold_better = true) {
  const bool nine = filter == est::InsErrorModel::kGaussMarkov;
  for (const double tau_s : {30.0, 300.0}) {
    double stab_max_sq = 0.0;
    double hold_max_sq = 0.0;
    for (const std::uint64_t seed : seeds) {
      sim::SimConfig c = paper(seed, 600.0);
      c.sensors.ins.rate_hz = 100.0;
      c.sensors.ins.euler_error_model = InsEulerErrorModel::kGaussMarkov;
      c.sensors.ins.euler_tau_s = tau_s;
      c.estimator.ins_error_model = filter;
      c.estimator.ins_error_tau_s = Vec3::Constant(tau_s);
      const LosRunFigures stab = run_stabilize(c, false, false);
      const LosRunFigures hold = run_stabilize(c, true, false);
      std::printf(
          "%s states, GM %.0f s, seed %llu: LOS vs engage at 60 / 120 / 300 / 600 s: STABILIZE "
          "%.4f / %.4f / %.4f / %.4f deg, HOLD %.4f / %.4f / %.4f / %.4f deg; max over 1-600 "
          "s: STABILIZE %.4f, HOLD %.4f deg; HOLD RMS 300-600 s %.4f deg, estimator LOS error "
          "RMS %.4f deg\n",
          nine ? "nine" : "six", tau_s, static_cast<unsigned long long>(seed), stab.err_0_at(60.0),
          stab.err_0_at(120.0), stab.err_0_at(300.0), stab.err_0_at(600.0), hold.err_0_at(60.0),
          hold.err_0_at(120.0), hold.err_0_at(300.0), hold.err_0_at(600.0),
          stab.max_over(stab.err_0_deg, 1.0, 600.0), hold.max_over(hold.err_0_deg, 1.0, 600.0),
          hold.rms_over(hold.err_0_deg, 300.0, 600.0), hold.est_err_rms_deg);
      EXPECT_EQ(hold.final_mode, fw::Mode::kStabilize);
      if (check_hold_better) {
        EXPECT_LT(hold.err_0_at(600.0), stab.err_0_at(600.0)) << "GM " << tau_s << " s, " << seed;
      }
      stab_max_sq += std::pow(stab.max_over(stab.err_0_deg, 1.0, 600.0), 2);
      hold_max_sq += std::pow(hold.max_over(hold.err_0_deg, 1.0, 600.0), 2);
    }
    const double n = static_cast<double>(seeds.size());
    std::printf(
        "GM %.0f s: RMS over the seeds of the largest error: STABILIZE %.4f, HOLD %.4f deg\n",
        tau_s, std::sqrt(stab_max_sq / n), std::sqrt(hold_max_sq / n));
    if (check_hold_better) {
      EXPECT_LT(hold_max_sq, stab_max_sq) << "GM " << tau_s << " s";
    }
  }
}

TEST(FirmwareHold, WithACorrelatedInsAndTheNineStateFilterHoldIsNoWorseThanStabilize) {
  SKIP_IF_REDUCED("eight 600-s runs");
  hold_against_stabilize(est::InsErrorModel::kGaussMarkov, {4U, 5U});
}

// The same on four more seeds (about 1.5 min); run it with --gtest_also_run_disabled_tests
// --gtest_filter='FirmwareHold.*Correlated*'.
TEST(FirmwareHold, DISABLED_WithACorrelatedInsAndTheNineStateFilterOnMoreSeeds) {
  hold_against_stabilize(est::InsErrorModel::kGaussMarkov, {6U, 7U, 8U, 9U});
}

// The paper's six-state filter on the same runs, for docs/results.md's first table: HOLD ends
// worse than STABILIZE with 30-s errors, so only the mode is checked (about 40 s).
TEST(FirmwareHold, DISABLED_WithACorrelatedInsAndTheSixStateFilter) {
  hold_against_stabilize(est::InsErrorModel::kWhite, {4U, 5U}, false);
}

TEST(FirmwareEarthFixed, StaysOnTheGroundWhileInertialTurnsAtTheEarthRate) {
  SKIP_IF_REDUCED("four 600-s runs");
  constexpr double kEnd = 600.0;
  sim::SimConfig c = paper(2, kEnd);
  c.scenario.earth_rate_enabled = true;
  c.scenario.latitude_rad = 40.0 * kDeg;
  sim::apply_derived(c);
  const LosRunFigures inertial = run_stabilize(c, false, false);
  const LosRunFigures ground = run_stabilize(c, false, true);
  const LosRunFigures inertial_hold = run_stabilize(c, true, false);
  const LosRunFigures ground_hold = run_stabilize(c, true, true);
  print("STABILIZE inertial", inertial, kEnd);
  print("STABILIZE earth-fixed", ground, kEnd);
  print("HOLD inertial", inertial_hold, kEnd);
  print("HOLD earth-fixed", ground_hold, kEnd);
  for (const LosRunFigures* f : {&inertial, &ground, &inertial_hold, &ground_hold}) {
    ASSERT_GE(f->engage_s, 1.0);
    ASSERT_LT(f->engage_s, 1.01);
    EXPECT_EQ(f->final_mode, fw::Mode::kStabilize);
    EXPECT_EQ(f->rejected, 0U);
  }
  // The sight starts level and north-looking (joints 0, the paper's heading within 2.5 deg of
  // north): inertially fixed, it turns in n at -w_n_0_n x l, Omega_e sin L = 9.64 deg/h at
  // 40 deg, towards the east. The exact figure for the sight's own direction at engage:
  const Vec3 w_n_0_n = est::earth_rate_n(c.scenario.latitude_rad);
  const double dt = kEnd - inertial_hold.engage_s;
  const Vec3 l0 = inertial_hold.ref_n;
  const Vec3 predicted_n = est::exp_so3(-w_n_0_n * dt) * l0;
  const double earth_deg = angle_between(predicted_n, l0) / kDeg;
  std::printf("earth-rate part for the sight at engage: %.4f deg in %.1f s (%.3f deg/h)\n",
              earth_deg, dt, earth_deg / dt * 3600.0);
  EXPECT_NEAR(earth_deg / dt * 3600.0,
              kEarthRate_rad_s * std::sin(c.scenario.latitude_rad) / kDeg * 3600.0, 0.05);

  // HOLD earth-fixed: on the ground within the estimator's bound; HOLD inertial: fixed in
  // inertial space within the same bound, so on the ground it moves by the earth-rate part,
  // eastwards.
  const double bound_g = hold_bound_deg(ground_hold, 300.0, kEnd);
  const double bound_i = hold_bound_deg(inertial_hold, 300.0, kEnd);
  std::printf(
      "HOLD earth-fixed on the ground: %.4f deg at %.0f s (max 300-600 s %.4f), bound %.4f; "
      "HOLD inertial: inertial %.4f deg, on the ground %.4f deg (earth part %.4f), bound %.4f\n",
      ground_hold.err_n_at(kEnd), kEnd, ground_hold.max_over(ground_hold.err_n_deg, 300.0, kEnd),
      bound_g, inertial_hold.err_0_at(kEnd), inertial_hold.err_n_at(kEnd), earth_deg, bound_i);
  EXPECT_LT(ground_hold.err_n_at(kEnd), bound_g);
  EXPECT_LT(ground_hold.max_over(ground_hold.err_n_deg, 300.0, kEnd), bound_g);
  EXPECT_LT(inertial_hold.err_0_at(kEnd), bound_i);
  EXPECT_NEAR(inertial_hold.err_n_at(kEnd), earth_deg, bound_i);
  EXPECT_LT(angle_between(inertial_hold.end_n, predicted_n) / kDeg, bound_i);
  EXPECT_GT((inertial_hold.end_n - l0).y(), 0.9 * std::sin(earth_deg * kDeg));  // east
  // The earth-fixed hold against the inertial one: the earth-rate part apart.
  EXPECT_NEAR(angle_between(ground_hold.end_n, inertial_hold.end_n) / kDeg, earth_deg,
              bound_g + bound_i);

  // STABILIZE without the hold: both drift with the bias residual the inner loop does not
  // see; the two runs share the seed (the same DTG bias and INS noise), so the residual is the
  // same and the difference of their ground LOS is the earth-rate part alone: earth-fixed
  // STABILIZE's ground drift equals inertial STABILIZE's inertial drift, and their sight lines
  // end the earth-rate part apart. The tolerance: 3 EKF LOS sigma of each (the bias estimates
  // of the two runs see slightly different sight motions).
  const double tol = 3.0 * (ground.max_over(ground.est_sigma_deg, 300.0, kEnd) +
                            inertial.max_over(inertial.est_sigma_deg, 300.0, kEnd));
  const double apart = angle_between(ground.end_n, inertial.end_n) / kDeg;
  std::printf(
      "STABILIZE: earth-fixed ground drift %.4f deg, inertial inertial drift %.4f deg, "
      "inertial ground %.4f deg; the two sight lines end %.4f deg apart (earth part %.4f, tol "
      "%.4f)\n",
      ground.err_n_at(kEnd), inertial.err_0_at(kEnd), inertial.err_n_at(kEnd), apart, earth_deg,
      tol);
  EXPECT_NEAR(apart, earth_deg, tol);
  EXPECT_NEAR(ground.err_n_at(kEnd), inertial.err_0_at(kEnd), tol);
  // And the bias-drift part is small against the earth-rate part: below a quarter of it.
  EXPECT_LT(ground.err_n_at(kEnd), 0.25 * earth_deg);
}

// ---- 3: SLEW and CAGE over CAN ----------------------------------------------------------------

TEST(FirmwareSlewCage, SlewMovesTheSightTenDegreesCageHoldsTheJointsBadCrcChangesNothing) {
  // STABILIZE until the bias estimate has converged (< 10 s, docs/results.md), then SLEW, then
  // STABILIZE, then CAGE.
  constexpr double kSlewFrom = 30.0;
  constexpr double kSlewTo = 35.0;  // 5 s at 2 deg/s
  constexpr double kCageFrom = 38.0;
  constexpr double kBadSlewFrame = 32.525;  // between two 20-Hz frames
  constexpr double kBadCageFrame = 43.025;
  constexpr double kEnd = 48.0;
  const double slew_rate = 2.0 * kDeg;
  const double cage_az = 10.0 * kDeg;
  const double cage_el = 5.0 * kDeg;
  // Converged: each joint within its residual on this base. The paper's turret vibrates 0.1 deg
  // at 60 rad/s (9.5 Hz, 6 deg/s); CAGE feeds the turret rate forward from the encoder through
  // the firmware's 20-Hz first-order joint-rate low-pass, which at 9.5 Hz leaves
  // |1 - H| = 0.478 / sqrt(1 + 0.478^2) = 0.43 of it: 2.6 deg/s, 0.043 deg at 60 rad/s (the cage
  // loop's K_c = 5 /s is far below). The structural 0.01 deg at 101 rad/s through the same
  // filter: 0.006 deg; one encoder count: 0.009 deg; the DTG bias, not corrected in CAGE,
  // b / K_c = 100 deg/h / 5 /s: 0.006 deg. Azimuth: their sum, 0.064, so 0.07 deg; elevation
  // (no turret term): 0.006 + 0.009 + 0.006 (pitch structural through the INS rates), 0.02 deg.
  const double cage_tol_az = 0.07 * kDeg;
  const double cage_tol_el = 0.02 * kDeg;
  const sim::SimConfig c = paper(3, kEnd);
  Host host(c.scenario.inner_rate_hz);

  Vec3 los_start = Vec3::UnitX();
  Vec3 los_stop = Vec3::UnitX();
  Vec3 los_settled = Vec3::UnitX();
  bool slew_all_along = true;
  std::uint64_t rejected_before = 0;
  bool bad_slew_checked = false;
  bool bad_cage_checked = false;
  double cage_converged_s = -1.0;
  double cage_az_before = 0.0;
  double cage_el_before = 0.0;
  double bias_err_angle_rad = 0.0;
  double cage_max_az_deg = 0.0;
  double cage_max_el_deg = 0.0;
  double cage_sq_az = 0.0;
  std::uint64_t cage_n = 0;
  auto hook = [&](double t, const fw::Firmware& f, SimBoard& b) {
    const auto near = [t](double at) { return std::abs(t - at) < 1e-7; };
    if (near(kSlewFrom)) {
      los_start = true_los_0(b);
    }
    if (near(kSlewTo)) {
      los_stop = true_los_0(b);
    }
    if (near(kCageFrom)) {
      los_settled = true_los_0(b);
    }
    if (t > kSlewFrom + 0.002 && t <= kSlewTo + 1e-9 && f.mode() != fw::Mode::kSlew) {
      slew_all_along = false;
    }
    // The frames a host sends: SLEW with the rate, then STABILIZE, then the cage position and
    // CAGE, each at 20 Hz.
    if (host.due(t) && t >= kSlewFrom - 1e-9) {
      if (t < kSlewTo - 1e-9) {
        host.send(b, can::CmdMode{.mode_req = static_cast<std::uint32_t>(can::Mode::kSlew),
                                  .slew_r_rad_s = slew_rate});
      } else if (t < kCageFrom - 1e-9) {
        host.send(b, can::CmdMode{.mode_req = static_cast<std::uint32_t>(can::Mode::kStabilize)});
      } else {
        host.send(b, can::CmdCage{.az_rad = cage_az, .el_rad = cage_el});
        host.send(b, can::CmdMode{.mode_req = static_cast<std::uint32_t>(can::Mode::kCage)});
      }
    }
    // In the middle of the slew: a CAGE request with a bad CRC; of the cage: another position.
    if (t > kSlewFrom && t <= kSlewTo + 1e-9) {
      // What the inner loop does not see over the slew: the bias estimate's error on z.
      const double b_err = b.dtg_bias_rad_s().y() - f.estimator().ekf().bias_rad_s().z();
      bias_err_angle_rad += b_err / c.scenario.inner_rate_hz;
    }
    if (near(kBadSlewFrame)) {
      rejected_before = f.counters().commands_rejected;
      host.send_with_bad_crc(
          b, can::CmdMode{.mode_req = static_cast<std::uint32_t>(can::Mode::kCage)});
    }
    if (near(kBadSlewFrame + 0.0005)) {
      EXPECT_EQ(f.counters().commands_rejected, rejected_before + 1);
      EXPECT_EQ(f.last_command_result(), can::CmdResult::kRejectedE2e);
      EXPECT_EQ(f.mode(), fw::Mode::kSlew);
      EXPECT_DOUBLE_EQ(f.modes().slew_r_rad_s(), slew_rate);
      bad_slew_checked = true;
    }
    if (near(kBadCageFrame)) {
      rejected_before = f.counters().commands_rejected;
      cage_az_before = f.modes().cage_psi_m_rad();
      cage_el_before = f.modes().cage_theta_m_rad();
      host.send_with_bad_crc(b, can::CmdCage{.az_rad = -30.0 * kDeg, .el_rad = 20.0 * kDeg});
    }
    if (near(kBadCageFrame + 0.0005)) {
      EXPECT_EQ(f.counters().commands_rejected, rejected_before + 1);
      EXPECT_EQ(f.last_command_result(), can::CmdResult::kRejectedE2e);
      EXPECT_EQ(f.mode(), fw::Mode::kCage);
      EXPECT_EQ(f.modes().cage_psi_m_rad(), cage_az_before);
      EXPECT_EQ(f.modes().cage_theta_m_rad(), cage_el_before);
      // The command as the CAN signal carries it: 16 bits over 360 deg, half an LSB.
      EXPECT_NEAR(cage_az_before, cage_az, 0.5 * 2.0 * std::numbers::pi / 65536.0);
      bad_cage_checked = true;
    }
    if (t > kCageFrom) {
      const est::JointAngles& j = b.joints_true();
      const double err_az = std::abs(j.psi_m_rad - cage_az);
      const double err_el = std::abs(j.theta_m_rad - cage_el);
      if (err_az > cage_tol_az || err_el > cage_tol_el) {
        cage_converged_s = -1.0;
      } else if (cage_converged_s < 0.0) {
        cage_converged_s = t;
      }
      if (t > kCageFrom + 2.0) {
        cage_max_az_deg = std::max(cage_max_az_deg, err_az / kDeg);
        cage_max_el_deg = std::max(cage_max_el_deg, err_el / kDeg);
        cage_sq_az += err_az * err_az;
        ++cage_n;
      }
    }
  };
  auto r = run_closed_loop_through_firmware(c, {}, {}, hook);
  ASSERT_TRUE(r.has_value()) << r.error();
  EXPECT_EQ(host.send_failures, 0);
  EXPECT_TRUE(bad_slew_checked);
  EXPECT_TRUE(bad_cage_checked);
  EXPECT_TRUE(slew_all_along);
  EXPECT_EQ(r->final_mode, fw::Mode::kCage);
  EXPECT_EQ(r->can_rx.bad_crc, 2U);
  EXPECT_EQ(r->scheduler.overruns, 0U);

  // SLEW: 2 deg/s for 5.000 s (the first SLEW tick is the one after the first frame, the
  // first STABILIZE tick the one after the first Stabilize frame), measured at the last SLEW
  // tick. Less the ramp at 10 rad/s^2 (3.5 ms, 0.0035 deg), the rate loop's lag while moving
  // (2 xi / wn x 2 deg/s = 1.6 / 628 rad/s x 2 deg/s = 0.005 deg; the PI's zero makes it
  // integrate back to zero after the stop), and the bias residual over the 5 s (10 deg/h RMS:
  // 0.014 deg): 10 deg within 0.03 deg. The sight's roll about x_m (the base's) tilts the
  // motion off the horizontal a little; the azimuth takes nearly all of it. After the stop, 3 s
  // of STABILIZE: the lag recovered (0.005 deg) and 3 s of bias residual (0.008 deg).
  const double slewed = angle_between(los_start, los_stop) / kDeg;
  const double after_stop = angle_between(los_stop, los_settled) / kDeg;
  const double daz =
      (std::atan2(los_stop.y(), los_stop.x()) - std::atan2(los_start.y(), los_start.x())) / kDeg;
  std::printf(
      "SLEW 2 deg/s x 5 s: the sight moved %.4f deg (azimuth %+.4f deg), then %.4f deg in the "
      "3 s of STABILIZE; bias-estimate error integrated over the slew %+.4f deg; CAGE (10, 5) deg: "
      "converged %.4f s after the command; after 2 s, "
      "azimuth error max %.4f deg (RMS %.4f), elevation max %.4f deg\n",
      slewed, daz, after_stop, bias_err_angle_rad / kDeg, cage_converged_s - kCageFrom,
      cage_max_az_deg,
      cage_n > 0 ? std::sqrt(cage_sq_az / static_cast<double>(cage_n)) / kDeg : 0.0,
      cage_max_el_deg);
  EXPECT_NEAR(slewed, 10.0, 0.03);
  EXPECT_NEAR(daz, 10.0, 0.2);
  EXPECT_LT(after_stop, 0.02);  // stopped: the bias residual over 3 s
  // CAGE: the joint loop's time constant is 1 / K_c = 0.2 s; from the 5 deg the elevation has
  // to go, 0.02 deg takes ln(5 / 0.02) / 5 = 1.1 s. Within 2 s, and staying there.
  ASSERT_GT(cage_converged_s, kCageFrom);
  EXPECT_LT(cage_converged_s - kCageFrom, 2.0);
  EXPECT_LT(cage_max_az_deg, cage_tol_az / kDeg);
  EXPECT_LT(cage_max_el_deg, cage_tol_el / kDeg);
}

// ---- 4: the inner loop at 8 kHz ----------------------------------------------------------------

sim::SimConfig at_inner_rate(double inner_hz, std::uint64_t seed, double duration_s) {
  sim::SimConfig c = paper(seed, duration_s);
  c.scenario.inner_rate_hz = inner_hz;
  sim::apply_derived(c);
  return c;
}

TEST(SimBoardRates, DtgRunsAtTheHighestOdrWhosePeriodIsAWholeNumberOfInnerPeriods) {
  struct Case {
    double inner_hz;
    drivers::dtg::Odr odr;
    std::uint32_t divider;
  };
  for (const Case& k :
       {Case{500.0, drivers::dtg::Odr::k500Hz, 1}, Case{1000.0, drivers::dtg::Odr::k1000Hz, 1},
        Case{2000.0, drivers::dtg::Odr::k2000Hz, 1}, Case{4000.0, drivers::dtg::Odr::k4000Hz, 1},
        Case{8000.0, drivers::dtg::Odr::k4000Hz, 2},
        Case{16000.0, drivers::dtg::Odr::k4000Hz, 4}}) {
    sim::SimConfig c = at_inner_rate(k.inner_hz, 1, 1.0);
    c.scenario.estimator_rate_hz = 100.0;
    c.controller.wn_hz = 50.0;  // the stabilizer needs 2 pi wn / inner rate < 1 (at 500 Hz)
    sim::apply_derived(c);
    auto b = SimBoard::create(c);
    ASSERT_TRUE(b.has_value()) << k.inner_hz << " Hz: " << b.error();
    EXPECT_EQ((*b)->dtg_driver_config().odr, k.odr) << k.inner_hz << " Hz";
    EXPECT_EQ((*b)->dtg_spi().period_ns(), drivers::dtg::odr_period_ns(k.odr)) << k.inner_hz;
    const fw::FirmwareConfig fc = firmware_config_for(c, **b);
    EXPECT_EQ(fc.dtg.odr, k.odr);
    EXPECT_EQ(fw::dtg_poll_divider(fc), k.divider) << k.inner_hz << " Hz";
  }
  // No ODR period is a whole number of these inner periods: refused, saying why.
  for (double inner_hz : {3000.0, 6000.0, 12000.0}) {
    const sim::SimConfig c = at_inner_rate(inner_hz, 1, 1.0);
    ASSERT_TRUE(sim::validate_config(c).has_value()) << inner_hz;
    auto b = SimBoard::create(c);
    ASSERT_FALSE(b.has_value()) << inner_hz << " Hz";
    EXPECT_NE(b.error().find("DTG output data rate"), std::string::npos) << b.error();
  }
}

/// The bias estimate's error over the last half of a run (the first half converges), RMS per
/// axis, deg/h, from the hook.
struct BiasTail {
  double from_s;
  double sq_y = 0.0, sq_z = 0.0;
  std::uint64_t n = 0;
  void observe(double t, const fw::Firmware& f, const SimBoard& b) {
    if (t < from_s) {
      return;
    }
    const Vec3 b_hat = f.estimator().ekf().bias_rad_s();
    const double ey = (b_hat.y() - b.dtg_bias_rad_s().x()) / est::units::kDegPerHour;
    const double ez = (b_hat.z() - b.dtg_bias_rad_s().y()) / est::units::kDegPerHour;
    sq_y += ey * ey;
    sq_z += ez * ez;
    ++n;
  }
  [[nodiscard]] double rms_y() const {
    return n > 0 ? std::sqrt(sq_y / static_cast<double>(n)) : 0.0;
  }
  [[nodiscard]] double rms_z() const {
    return n > 0 ? std::sqrt(sq_z / static_cast<double>(n)) : 0.0;
  }
};

TEST(FirmwareInner8kHz, PaperScenarioReachesStabilizeWithTheFiguresOf2kHz) {
  // 20 s at 8 kHz and at 2 kHz on three seeds; under the sanitizers one seed of 4 s, without
  // the figure comparison (which needs the estimator converged).
  const bool quick = reduced();
  const double d = quick ? 4.0 : 20.0;
  const std::vector<std::uint64_t> seeds =
      quick ? std::vector<std::uint64_t>{1} : std::vector<std::uint64_t>{1, 2, 3};
  std::vector<double> drift8, drift2, y8, y2, z8, z2, jit8, jit2;
  for (std::uint64_t seed : seeds) {
    const sim::SimConfig c8 = at_inner_rate(8000.0, seed, d);
    // 8 kHz passes the scenario's checks: wn T = 2 pi 100 Hz / 8 kHz = 0.08 < 1, 40 inner
    // steps per estimator step.
    ASSERT_TRUE(sim::validate_config(c8).has_value());
    std::uint32_t good = 0, repeated = 0, skipped = 0;
    std::uint64_t held_at_start = 0;
    std::uint32_t divider = 0;
    bool first = true;
    BiasTail tail8{d / 2};
    auto r8 = run_closed_loop_through_firmware(
        c8, {}, {}, [&](double t, const fw::Firmware& f, SimBoard& b) {
          if (first) {
            held_at_start = f.counters().dtg_held_ticks;  // the DTG's start-up, world held
            divider = fw::dtg_poll_divider(f.config());
            first = false;
          }
          if (const drivers::dtg::DtgDriver* dtg = f.dtg(); dtg != nullptr) {
            good = dtg->health().good_samples;
            repeated = dtg->health().repeated_samples;
            skipped = dtg->health().skipped_samples;
          }
          tail8.observe(t, f, b);
        });
    ASSERT_TRUE(r8.has_value()) << r8.error();
    EXPECT_EQ(divider, 2U);
    EXPECT_EQ(r8->final_mode, fw::Mode::kStabilize) << seed;
    EXPECT_GE(r8->aligned_at_s, 0.0);
    EXPECT_LT(r8->aligned_at_s, 0.02);
    EXPECT_EQ(r8->scheduler.overruns, 0U);
    EXPECT_EQ(r8->counters.dtg_held_ticks, held_at_start);
    EXPECT_EQ(r8->health.dtg_fatal_events, 0U);
    // Read every 2nd tick at 4 kHz: every sample once, none repeated or lost.
    EXPECT_EQ(repeated, 0U);
    EXPECT_EQ(skipped, 0U);
    EXPECT_NEAR(static_cast<double>(good), 4000.0 * d, 4000.0 * 0.05);
    // The inner task ran on every 125-us tick: the boot ticks, then t = 0 .. d.
    EXPECT_EQ(r8->counters.inner_runs,
              r8->boot_ticks + static_cast<std::uint64_t>(std::llround(8000.0 * d)) + 1U);
    if (quick) {
      continue;
    }
    BiasTail tail2{d / 2};
    auto r2 = run_closed_loop_through_firmware(
        at_inner_rate(2000.0, seed, d), {}, {},
        [&](double t, const fw::Firmware& f, SimBoard& b) { tail2.observe(t, f, b); });
    ASSERT_TRUE(r2.has_value()) << r2.error();
    const sim::closed_loop::RunSummary& s8 = r8->run.summary;
    const sim::closed_loop::RunSummary& s2 = r2->run.summary;
    drift8.push_back(s8.los_drift_total_deg);
    drift2.push_back(s2.los_drift_total_deg);
    y8.push_back(tail8.rms_y());
    y2.push_back(tail2.rms_y());
    z8.push_back(tail8.rms_z());
    z2.push_back(tail2.rms_z());
    jit8.push_back(s8.los_jitter_rms_urad);
    jit2.push_back(s2.los_jitter_rms_urad);
    std::printf(
        "seed %llu, %.0f s: 8 kHz drift %.4f deg, bias error RMS 10-20 s y %.2f z %.2f deg/h, "
        "jitter %.2f urad; 2 kHz drift %.4f deg, y %.2f z %.2f deg/h, jitter %.2f urad\n",
        static_cast<unsigned long long>(seed), d, s8.los_drift_total_deg, tail8.rms_y(),
        tail8.rms_z(), s8.los_jitter_rms_urad, s2.los_drift_total_deg, tail2.rms_y(), tail2.rms_z(),
        s2.los_jitter_rms_urad);
  }
  if (quick) {
    return;
  }
  std::printf(
      "medians: drift 8 kHz %.4f / 2 kHz %.4f deg, bias y %.2f / %.2f, z %.2f / %.2f deg/h, jitter "
      "%.2f / %.2f urad\n",
      median(drift8), median(drift2), median(y8), median(y2), median(z8), median(z2), median(jit8),
      median(jit2));
  // Comparable: the estimator runs at 200 Hz on the same integrated increments and the DTG's
  // noise density does not depend on its ODR, so the bias and drift figures are those of 2 kHz
  // up to the realisation (the 4-kHz DTG draws other samples): the medians within 1.5x of the
  // 2-kHz ones (the seed-to-seed spread of a 10-s tail RMS is about +-50 %, 4.5-11.7 deg/h
  // above), and the closed-loop issue's limits (bias RMS <= 10 (y), 12 (z) deg/h; drift <= 0.25
  // deg per seed). The jitter is set by the base tones and the loop's wn = 100 Hz, the same at
  // both rates: within 10 %.
  EXPECT_LE(median(y8), 1.5 * median(y2));
  EXPECT_LE(median(z8), 1.5 * median(z2));
  EXPECT_LE(median(drift8), 1.5 * median(drift2));
  EXPECT_LE(median(y8), 10.0);
  EXPECT_LE(median(z8), 12.0);
  for (double dr : drift8) {
    EXPECT_LT(dr, 0.25);
  }
  EXPECT_NEAR(median(jit8), median(jit2), 0.1 * median(jit2));
}

// ---- 5: INS latency compensation through the firmware -----------------------------------------

TEST(FirmwareLatency, UncompensatedPitchBiasErrorRisesAndCompensatedComesBackWithin10Pct) {
  SKIP_IF_REDUCED("18 runs of 120 s");
  const std::vector<std::uint64_t> seeds = {1, 2, 3, 4, 5, 6};
  auto median_y = [&](double latency_s, bool compensation) {
    std::vector<double> y;
    for (std::uint64_t seed : seeds) {
      sim::SimConfig c = paper(seed, 120.0);
      c.sensors.ins.latency_s = latency_s;
      c.fusion.latency_compensation = compensation;
      // The history must reach back to the validity time (32 steps of 5 ms: 160 ms).
      EXPECT_TRUE(sim::validate_config(c).has_value());
      auto r = run_closed_loop_through_firmware(c);
      EXPECT_TRUE(r.has_value()) << r.error();
      if (!r) {
        return 0.0;
      }
      EXPECT_EQ(r->final_mode, fw::Mode::kStabilize);
      y.push_back(r->run.summary.bias_error_rms_y_deg_h);
    }
    return median(y);
  };
  const double none = median_y(0.0, true);
  const double uncompensated = median_y(0.020, false);
  const double compensated = median_y(0.020, true);
  std::printf(
      "through the firmware, pitch-bias error RMS over the last 60 s, median of %zu seeds: no "
      "latency %.3f, 20 ms uncompensated %.3f, 20 ms compensated %.3f deg/h\n",
      seeds.size(), none, uncompensated, compensated);
  ASSERT_GT(none, 0.0);
  EXPECT_GT(uncompensated, 1.3 * none);
  EXPECT_LE(compensated, 1.1 * none);
  EXPECT_GE(compensated, 0.9 * none);
}

// Tuning runs commanded over CAN as a host does: accepted in STABILIZE, where each runs its
// excitation on the elevation torque for its duration and goes back to STABILIZE; refused while
// a run is going and above the amplitude limit. (The modes that refuse a run are the mode
// machine's tests, ModeTune.*.)
TEST(FirmwareTune, ARunCommandedOverCanRunsItsSweepAndReturnsToStabilize) {
  constexpr double kFirst = 0.5;      // aligned by then: a first run, 0.5 .. 4.5 s
  constexpr double kBusy = 1.0;       // during it: refused
  constexpr double kTooStrong = 8.0;  // 5 N m > the 2 N m limit: refused
  constexpr double kStart = 9.0;
  constexpr double kDuration = 4.0;
  const sim::SimConfig c = paper(5, 16.0);
  Host host(c.scenario.inner_rate_hz);
  const can::CmdTune sweep{.axis = 1,
                           .kind = 0,
                           .start = true,
                           .amplitude_N_m = 0.3,
                           .f_start_hz = 2.0,
                           .f_end_hz = 100.0,
                           .duration_s = kDuration};
  can::CmdResult first = can::CmdResult::kNone;
  can::CmdResult busy = can::CmdResult::kNone;
  bool first_ended = false;
  can::CmdResult too_strong = can::CmdResult::kNone;
  bool in_tune_throughout = true;
  bool back_in_stabilize = false;
  double tau_e_min = 1e9;
  double tau_e_max = -1e9;
  auto hook = [&](double t, const fw::Firmware& f, SimBoard& b) {
    const auto near = [t](double at) { return std::abs(t - at) < 1e-7; };
    if (near(kFirst) || near(kBusy)) {
      host.send(b, sweep);
    }
    if (near(kFirst + 0.005)) {
      first = f.last_command_result();
    }
    if (near(kBusy + 0.005)) {
      busy = f.last_command_result();
    }
    if (near(kFirst + kDuration + 0.05)) {
      first_ended = f.mode() == fw::Mode::kStabilize;
    }
    if (near(kTooStrong)) {
      can::CmdTune strong = sweep;
      strong.amplitude_N_m = 5.0;
      host.send(b, strong);
    }
    if (near(kTooStrong + 0.005)) {
      too_strong = f.last_command_result();
      EXPECT_EQ(f.mode(), fw::Mode::kStabilize);
    }
    if (near(kStart)) {
      host.send(b, sweep);
    }
    if (t > kStart + 0.01 && t < kStart + kDuration - 0.01) {
      in_tune_throughout = in_tune_throughout && f.mode() == fw::Mode::kTune;
      tau_e_min = std::min(tau_e_min, b.torque().applied().tau_e_N_m);
      tau_e_max = std::max(tau_e_max, b.torque().applied().tau_e_N_m);
    }
    if (near(kStart + kDuration + 0.05)) {
      back_in_stabilize = f.mode() == fw::Mode::kStabilize;
    }
  };
  auto r = run_closed_loop_through_firmware(c, {}, {}, hook);
  ASSERT_TRUE(r.has_value()) << r.error();
  EXPECT_EQ(first, can::CmdResult::kAccepted);
  EXPECT_EQ(busy, can::CmdResult::kRejectedTransition);
  EXPECT_TRUE(first_ended);
  EXPECT_EQ(too_strong, can::CmdResult::kRejectedRange);
  EXPECT_TRUE(in_tune_throughout);
  EXPECT_TRUE(back_in_stabilize);
  EXPECT_EQ(r->counters.tune_runs, 2U);
  EXPECT_EQ(r->counters.tune_aborts, 0U);
  // The sweep's +-0.3 N m on top of the loop's torque (the loop fights back at low frequency).
  EXPECT_GT(tau_e_max - tau_e_min, 0.5);
  EXPECT_EQ(host.send_failures, 0);
}

}  // namespace
}  // namespace gimbal::sim::lockstep
