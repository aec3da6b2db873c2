// design_loop, evaluate_loop and the overlay (design.hpp) at 2 kHz:
//   - a rigid axis (J 0.3 kg m^2, no delay) gets the paper's 100 Hz / 0.8 unchanged as the
//     closed loop's natural frequency (rule 2: the PI's wn_hz is the one that gives it, 101.07 Hz);
//   - a 150-Hz mode of damping 0.02 on a two-mass axis (rotor 0.02, payload 0.18 kg m^2, as
//     tune_simulation.hpp's TwoMass) in the form the fit has (J 0.2 with one resonance): the
//     paper loop fails, the design notches the mode and lowers the target natural frequency
//     until the margins are met, and
//     the same design is checked against the exact hold-and-sample response of both physical
//     forms: the payload's rate (non-collocated, what the fit's model is) and the rotor's
//     (collocated: an antiresonance before the mode, which the fit's model cannot represent;
//     fit_plant on it misses by far, and the design refuses that fit);
//   - a 2-ms delay forces a lower target and the design says why;
//   - a 40 % lighter and a 60 % heavier axis than the nominal get their fitted inertia;
//   - the overlay reads back through the config's own reader with the designed values;
//   - every refusal.
#include "gimbal/tune/design.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "gimbal/config/gimbal_config.hpp"
#include "gimbal/config/toml_reader.hpp"
#include "gimbal/control/linear_model.hpp"
#include "gimbal/control/stabilizer.hpp"
#include "gimbal/tune/frequency_response.hpp"
#include "gimbal/tune/plant_fit.hpp"

namespace gimbal::tune {
namespace {

constexpr double kDesignFs = 2000.0;
constexpr double kDesignNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDesignInf = std::numeric_limits<double>::infinity();
// The two-mass axis of tune_simulation.hpp: w^2 = k / J_e, zeta = c / (2 w J_e).
constexpr double kDesignRotor = 0.02;
constexpr double kDesignPayload = 0.18;
constexpr double kDesignFriction = 0.3;
constexpr double kDesignModeHz = 150.0;
constexpr double kDesignModeDamping = 0.02;

PlantFit design_fit(double inertia, double friction, double delay_s,
                    std::vector<Resonance> resonances = {}) {
  PlantFit f;
  f.inertia_kg_m2 = inertia;
  f.friction_N_m_s_rad = friction;
  f.delay_s = delay_s;
  f.resonances = std::move(resonances);
  f.sample_rate_hz = kDesignFs;
  return f;
}

/// The two-mass axis as the fit represents it: one body of J_r + J_p with the mode.
PlantFit design_two_mass_fit() {
  return design_fit(kDesignRotor + kDesignPayload, kDesignFriction, 0.0,
                    {{kDesignModeHz, kDesignModeDamping}});
}

/// The exact zero-order-hold equivalent of a strictly proper N(s) / D(s) with distinct poles
/// (coefficients highest power first): sum_i r_i (exp(p_i T) - 1) / p_i / (z - exp(p_i T)),
/// r_i = N(p_i) / D'(p_i). The rate sample at n sees the torque held from n - 1.
class DesignZohModel {
 public:
  DesignZohModel(const std::vector<double>& num, const std::vector<double>& den) {
    const auto n = static_cast<Eigen::Index>(den.size() - 1);
    Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
    for (Eigen::Index j = 0; j < n; ++j) {
      companion(0, j) = -den[static_cast<std::size_t>(j + 1)] / den[0];
    }
    for (Eigen::Index i = 1; i < n; ++i) {
      companion(i, i - 1) = 1.0;
    }
    const Eigen::EigenSolver<Eigen::MatrixXd> es(companion);
    std::vector<double> dden;
    for (std::size_t i = 0; i + 1 < den.size(); ++i) {
      dden.push_back(den[i] * static_cast<double>(den.size() - 1 - i));
    }
    const double t = 1.0 / kDesignFs;
    for (Eigen::Index i = 0; i < n; ++i) {
      const std::complex<double> p = es.eigenvalues()[i];
      const std::complex<double> hold =
          std::abs(p * t) < 1e-9 ? std::complex<double>(t) : (std::exp(p * t) - 1.0) / p;
      residues_.push_back(polyval(num, p) / polyval(dden, p) * hold);
      poles_z_.push_back(std::exp(p * t));
    }
  }
  [[nodiscard]] std::complex<double> at(double f_hz) const {
    const std::complex<double> z = std::polar(1.0, 2.0 * std::numbers::pi * f_hz / kDesignFs);
    std::complex<double> h = 0.0;
    for (std::size_t i = 0; i < residues_.size(); ++i) {
      h += residues_[i] / (z - poles_z_[i]);
    }
    return h;
  }
  [[nodiscard]] std::vector<std::complex<double>> on(const std::vector<double>& f) const {
    std::vector<std::complex<double>> h;
    for (const double fi : f) {
      h.push_back(at(fi));
    }
    return h;
  }

 private:
  static std::complex<double> polyval(const std::vector<double>& c, std::complex<double> x) {
    std::complex<double> v = 0.0;
    for (const double a : c) {
      v = v * x + a;
    }
    return v;
  }
  std::vector<std::complex<double>> residues_;
  std::vector<std::complex<double>> poles_z_;
};

/// The two-mass axis (rotor driving the payload through a shaft k, c; friction on the payload):
/// torque to the payload's rate (non-collocated) or to the rotor's (collocated).
DesignZohModel design_two_mass_truth(bool collocated) {
  const double je = 1.0 / (1.0 / kDesignRotor + 1.0 / kDesignPayload);
  const double w = 2.0 * std::numbers::pi * kDesignModeHz;
  const double k = w * w * je;
  const double c = 2.0 * kDesignModeDamping * w * je;
  const double b = kDesignFriction;
  const std::vector<double> den{kDesignRotor * kDesignPayload,
                                kDesignRotor * (b + c) + c * kDesignPayload,
                                kDesignRotor * k + k * kDesignPayload + c * b, k * b};
  return collocated ? DesignZohModel({kDesignPayload, b + c, k}, den) : DesignZohModel({c, k}, den);
}

/// The truth's response on bins 1 .. 2048 of a 4096-sample segment, coherence 1.
FrequencyResponse design_response_of(const DesignZohModel& truth) {
  FrequencyResponse r;
  r.sample_rate_hz = kDesignFs;
  r.segments = 1;
  for (std::size_t i = 1; i <= 2048; ++i) {
    const double f = static_cast<double>(i) * kDesignFs / 4096.0;
    r.frequency_hz.push_back(f);
    r.h.push_back(truth.at(f));
    r.coherence.push_back(1.0);
    r.input_psd.push_back(1.0);
  }
  return r;
}

LoopSettings design_settings_of(const LoopDesign& d, const AxisDesign& a) {
  return {d.sample_rate_hz, a.inertia_kg_m2, d.wn_hz, d.xi, a.notches};
}

void design_expect_met(const LoopResponse& l, const char* what) {
  EXPECT_GE(l.margins.gain_margin_db, 6.0) << what;
  EXPECT_GE(l.margins.phase_margin_deg, 45.0) << what;
  EXPECT_GE(l.worst_gain_margin_db, 6.0) << what;
  EXPECT_GE(l.worst_phase_margin_deg, 45.0) << what;
  EXPECT_TRUE(margins_met(l, {})) << what;
}

void design_print(const char* what, const LoopResponse& l) {
  std::printf(
      "[ figures  ] %s: GM %.2f dB at %.1f Hz, PM %.2f deg at %.2f Hz (worst %.2f dB, %.2f deg), "
      "natural frequency %.2f Hz\n",
      what, l.margins.gain_margin_db, l.margins.phase_crossover_hz, l.margins.phase_margin_deg,
      l.margins.gain_crossover_hz, l.worst_gain_margin_db, l.worst_phase_margin_deg,
      l.natural_frequency_hz);
}

/// Candidate k of rule 2, as design_loop() makes it: wn_hz (1 - wn_step_fraction)^k, one
/// multiplication a step (above the floor).
double design_candidate(int k, const DesignOptions& o = {}) {
  double c = o.wn_hz;
  for (int i = 0; i < k; ++i) {
    c = c * (1.0 - o.wn_step_fraction);
  }
  return c;
}

/// The natural frequency the iteration of rule 2 reaches is the target within this (relative;
/// measured: 1.6e-7 rigid, 7.2e-7 with the notched mode, 8.6e-6 with the 2-ms delay).
constexpr double kDesignNaturalFrequencyTolerance = 1e-4;

/// The design's gains are the stabilizer's own at the design's wn_hz (the PI's setting, not the
/// target natural frequency).
void design_expect_stabilizer_gains(const LoopDesign& d) {
  ctl::StabilizerConfig sc;
  sc.rate_hz = d.sample_rate_hz;
  sc.wn_hz = d.wn_hz;
  sc.xi = d.xi;
  ctl::Stabilizer stabilizer;
  ASSERT_EQ(stabilizer.configure(sc, ctl::linearize_at_paper_point(ctl::GimbalParams{})),
            ctl::StabilizerStatus::kOk);
  EXPECT_EQ(d.kp_discrete_1_s, stabilizer.kp_discrete());
  EXPECT_EQ(d.ki_discrete_1_s2, stabilizer.ki_discrete());
}

void design_print_design(const char* what, const LoopDesign& d, const LoopResponse& l) {
  std::printf(
      "[ figures  ] %s: target natural frequency %.6g Hz, wn_hz %.4f Hz, reached %.6f Hz "
      "(relative %.2e)\n",
      what, d.natural_frequency_hz, d.wn_hz, l.natural_frequency_hz,
      l.natural_frequency_hz / d.natural_frequency_hz - 1.0);
}

template <class T>
std::string design_refusal(const std::expected<T, std::string>& e) {
  return e.has_value() ? std::string("(accepted)") : e.error();
}

bool design_contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST(Design, RigidAxisMeetsThePaperTargetAt2kHz) {
  const auto d = design_loop(std::nullopt, design_fit(0.3, 0.0, 0.0));
  ASSERT_TRUE(d.has_value()) << d.error();
  ASSERT_TRUE(d->elevation.has_value());
  EXPECT_FALSE(d->azimuth.has_value());
  EXPECT_FALSE(d->lowered);
  EXPECT_TRUE(d->lowered_reason.empty());
  EXPECT_EQ(d->natural_frequency_hz, 100.0);
  EXPECT_EQ(d->xi, 0.8);
  const AxisDesign& e = *d->elevation;
  EXPECT_EQ(e.own_wn_hz, 100.0);
  EXPECT_TRUE(e.notches.empty());
  design_print("rigid J 0.3, paper loop", e.loop);
  design_print_design("rigid J 0.3", *d, e.loop);
  design_expect_met(e.loop, "rigid");
  // The closed loop has the target natural frequency; the PI's wn that gives it is measured,
  // then pinned (at wn 100 Hz the loop closed at 98.96 Hz).
  EXPECT_NEAR(e.loop.natural_frequency_hz, d->natural_frequency_hz,
              kDesignNaturalFrequencyTolerance * d->natural_frequency_hz);
  EXPECT_NEAR(d->wn_hz, 101.07, 0.01);
  // Measured, then pinned: the phase crossover is the Nyquist frequency.
  EXPECT_NEAR(e.loop.margins.gain_margin_db, 13.20, 0.05);
  EXPECT_NEAR(e.loop.margins.phase_margin_deg, 56.04, 0.05);
  // The gains are the stabilizer's own at wn_hz.
  design_expect_stabilizer_gains(*d);
}

TEST(Design, LoopIsThePolematchedPiTheInertiaTheNotchesAndTheSampledPlant) {
  const PlantFit plant = design_fit(0.25, 0.4, 0.0007, {{180.0, 0.03}, {420.0, 0.05}});
  const LoopSettings s{kDesignFs, 0.3, 40.0, 0.7, {{180.0, 50.0, 15.0}, {420.0, 90.0, 10.0}}};
  const auto l = evaluate_loop(plant, s);
  ASSERT_TRUE(l.has_value()) << l.error();
  ctl::StabilizerConfig sc;
  sc.rate_hz = kDesignFs;
  sc.wn_hz = s.wn_hz;
  sc.xi = s.xi;
  ctl::Stabilizer stabilizer;
  ASSERT_EQ(stabilizer.configure(sc, ctl::linearize_at_paper_point(ctl::GimbalParams{})),
            ctl::StabilizerStatus::kOk);
  ctl::NotchCascade notches;
  std::array<ctl::NotchConfig, ctl::kMaxNotchesPerAxis> n{};
  n[0] = s.notches[0];
  n[1] = s.notches[1];
  ASSERT_EQ(notches.configure(n, 2, kDesignFs), ctl::NotchStatus::kOk);
  const double t = 1.0 / kDesignFs;
  ASSERT_GT(l->frequency_hz.size(), 1000U);
  EXPECT_EQ(l->frequency_hz.back(), 0.5 * kDesignFs);
  for (std::size_t i = 0; i < l->frequency_hz.size(); i += 97) {
    const double f = l->frequency_hz[i];
    const std::complex<double> z = std::polar(1.0, 2.0 * std::numbers::pi * f * t);
    const ctl::FrequencyPoint np = notches.response(f);
    const std::complex<double> expected =
        (stabilizer.kp_discrete() + stabilizer.ki_discrete() * t * z / (z - 1.0)) * 0.3 *
        std::polar(np.gain, np.phase_rad) * evaluate_sampled(plant, f);
    EXPECT_LT(std::abs(l->open_loop[i] / expected - 1.0), 1e-12) << f << " Hz";
  }
}

TEST(Design, NonCollocatedModeFailsWithoutTheDesignedNotchAndMeetsTheMarginsWithIt) {
  const PlantFit fit = design_two_mass_fit();
  const DesignZohModel truth = design_two_mass_truth(false);
  // The paper's loop on that axis.
  const auto paper = evaluate_loop(fit, {kDesignFs, fit.inertia_kg_m2, 100.0, 0.8, {}});
  ASSERT_TRUE(paper.has_value()) << paper.error();
  design_print("mode, paper loop", *paper);
  EXPECT_FALSE(margins_met(*paper, {}));

  const auto d = design_loop(std::nullopt, fit);
  ASSERT_TRUE(d.has_value()) << d.error();
  const AxisDesign& e = *d->elevation;
  std::printf("[ figures  ] %s\n", d->lowered_reason.c_str());
  ASSERT_EQ(e.notches.size(), 1U);
  ASSERT_EQ(e.resonances.size(), 1U);
  EXPECT_EQ(e.resonances[0].decision, NotchDecision::kNotched);
  // Rule 3: zeta_p 0.2, zeros at the mode's damping (20 dB), the band of zeta_p at 2 kHz.
  EXPECT_EQ(e.notches[0].center_hz, kDesignModeHz);
  EXPECT_NEAR(e.notches[0].depth_db, 20.0, 1e-12);
  EXPECT_NEAR(e.notches[0].bandwidth_hz,
              kDesignFs / std::numbers::pi *
                  std::atan(0.2 * std::sin(2.0 * std::numbers::pi * kDesignModeHz / kDesignFs)),
              1e-9);
  EXPECT_TRUE(d->lowered);
  EXPECT_EQ(d->natural_frequency_hz, design_candidate(34));  // 17.48 Hz
  design_print("mode, designed loop", e.loop);
  design_print_design("mode", *d, e.loop);
  design_expect_met(e.loop, "designed loop on the fit");
  EXPECT_NEAR(e.loop.natural_frequency_hz, d->natural_frequency_hz,
              kDesignNaturalFrequencyTolerance * d->natural_frequency_hz);
  design_expect_stabilizer_gains(*d);
  // Measured, then pinned: the gain margin sets it, at the phase crossover below the notch; the
  // notch's lag puts the natural frequency 3 % above the PI's wn.
  EXPECT_NEAR(e.loop.worst_gain_margin_db, 6.26, 0.05);
  EXPECT_NEAR(e.loop.worst_phase_margin_deg, 63.63, 0.05);
  EXPECT_NEAR(e.loop.natural_frequency_hz, 17.48, 0.05);
  EXPECT_NEAR(d->wn_hz, 16.93, 0.05);
  EXPECT_NEAR(e.loop.natural_frequency_hz, d->wn_hz, 0.1 * d->wn_hz);

  LoopSettings without = design_settings_of(*d, e);
  without.notches.clear();
  const auto bare = evaluate_loop(fit, without);
  ASSERT_TRUE(bare.has_value()) << bare.error();
  design_print("mode, designed wn without the notch", *bare);
  EXPECT_FALSE(margins_met(*bare, {}));
  EXPECT_LT(bare->worst_gain_margin_db, 0.0);

  // The physical axis the fit stands for (the payload's rate).
  const auto on_truth = evaluate_loop_on(e.loop.frequency_hz, truth.on(e.loop.frequency_hz),
                                         design_settings_of(*d, e));
  ASSERT_TRUE(on_truth.has_value()) << on_truth.error();
  design_print("mode, designed loop on the non-collocated truth", *on_truth);
  design_expect_met(*on_truth, "designed loop on the non-collocated truth");
  EXPECT_NEAR(on_truth->natural_frequency_hz, d->natural_frequency_hz,
              0.1 * d->natural_frequency_hz);
  const auto bare_truth =
      evaluate_loop_on(e.loop.frequency_hz, truth.on(e.loop.frequency_hz), without);
  ASSERT_TRUE(bare_truth.has_value()) << bare_truth.error();
  EXPECT_FALSE(margins_met(*bare_truth, {}));
}

TEST(Design, CollocatedModeFailsThePaperLoopAndMeetsTheMarginsWithTheDesign) {
  // The fit's model has no antiresonance: the design is the one made from the fit's form of the
  // axis (J_r + J_p with the mode), checked on the rotor-rate response.
  const DesignZohModel truth = design_two_mass_truth(true);
  const auto d = design_loop(std::nullopt, design_two_mass_fit());
  ASSERT_TRUE(d.has_value()) << d.error();
  const AxisDesign& e = *d->elevation;
  const std::vector<std::complex<double>> g = truth.on(e.loop.frequency_hz);
  const auto paper =
      evaluate_loop_on(e.loop.frequency_hz, g, {kDesignFs, e.inertia_kg_m2, 100.0, 0.8, {}});
  ASSERT_TRUE(paper.has_value()) << paper.error();
  design_print("collocated, paper loop", *paper);
  EXPECT_FALSE(margins_met(*paper, {}));
  const auto designed = evaluate_loop_on(e.loop.frequency_hz, g, design_settings_of(*d, e));
  ASSERT_TRUE(designed.has_value()) << designed.error();
  design_print("collocated, designed loop", *designed);
  design_expect_met(*designed, "designed loop on the collocated truth");
  EXPECT_NEAR(designed->natural_frequency_hz, d->wn_hz, 0.1 * d->wn_hz);
}

TEST(Design, FitOfACollocatedAxisIsRefused) {
  const auto fit = fit_plant(design_response_of(design_two_mass_truth(true)));
  ASSERT_TRUE(fit.has_value()) << fit.error();
  std::printf("[ figures  ] fit of the collocated axis: J %.3g, rms log error %.3f\n",
              fit->inertia_kg_m2, fit->rms_log_error);
  EXPECT_GT(fit->rms_log_error, 1.0);
  EXPECT_EQ(design_refusal(design_loop(std::nullopt, *fit)),
            "elevation fit: it misses its data by an rms log error of 1.6 (more than 0.3): the "
            "model does not describe the axis (a collocated mode's antiresonance, for one, has no "
            "zero in it)");
}

TEST(Design, FitOfTheNonCollocatedAxisGivesADesignThatMeetsTheMarginsOnTheTruth) {
  const DesignZohModel truth = design_two_mass_truth(false);
  const auto fit = fit_plant(design_response_of(truth));
  ASSERT_TRUE(fit.has_value()) << fit.error();
  ASSERT_EQ(fit->resonances.size(), 1U);
  std::printf(
      "[ figures  ] fit of the non-collocated axis: J %.4f, mode %.2f Hz / %.4f, delay %.3f "
      "samples, rms log error %.4f\n",
      fit->inertia_kg_m2, fit->resonances[0].frequency_hz, fit->resonances[0].damping,
      fit->delay_s * kDesignFs, fit->rms_log_error);
  const auto d = design_loop(std::nullopt, *fit);
  ASSERT_TRUE(d.has_value()) << d.error();
  const AxisDesign& e = *d->elevation;
  ASSERT_EQ(e.notches.size(), 1U);
  EXPECT_EQ(e.notches[0].center_hz, fit->resonances[0].frequency_hz);
  const auto on_truth = evaluate_loop_on(e.loop.frequency_hz, truth.on(e.loop.frequency_hz),
                                         design_settings_of(*d, e));
  ASSERT_TRUE(on_truth.has_value()) << on_truth.error();
  design_print("fitted design on the non-collocated truth", *on_truth);
  design_expect_met(*on_truth, "fitted design on the truth");
  EXPECT_NEAR(on_truth->natural_frequency_hz, d->wn_hz, 0.1 * d->wn_hz);
}

TEST(Design, BigDelayLowersTheTargetAndSaysWhy) {
  const auto d = design_loop(std::nullopt, design_fit(0.3, 0.3, 0.002));
  ASSERT_TRUE(d.has_value()) << d.error();
  const AxisDesign& e = *d->elevation;
  std::printf("[ figures  ] %s\n", d->lowered_reason.c_str());
  design_print("2 ms delay, requested loop", e.requested_loop);
  design_print("2 ms delay, designed loop", e.loop);
  EXPECT_TRUE(d->lowered);
  EXPECT_EQ(d->requested_wn_hz, 100.0);
  EXPECT_EQ(d->natural_frequency_hz, design_candidate(29));  // 22.59 Hz
  EXPECT_EQ(e.own_wn_hz, d->natural_frequency_hz);
  EXPECT_FALSE(margins_met(e.requested_loop, {}));
  design_print_design("2 ms delay", *d, e.loop);
  design_expect_met(e.loop, "2 ms");
  EXPECT_NEAR(e.loop.natural_frequency_hz, d->natural_frequency_hz,
              kDesignNaturalFrequencyTolerance * d->natural_frequency_hz);
  design_expect_stabilizer_gains(*d);
  // Measured, then pinned: the phase margin sets it; the delay puts the closed loop's natural
  // frequency 22 % above wn_hz.
  EXPECT_NEAR(e.loop.worst_phase_margin_deg, 45.16, 0.05);
  EXPECT_NEAR(e.loop.worst_gain_margin_db, 11.04, 0.05);
  EXPECT_NEAR(e.loop.natural_frequency_hz, 22.59, 0.05);
  EXPECT_NEAR(d->wn_hz, 18.49, 0.05);
  // The next candidate up fails on the phase margin: requested as the target, its loop (at the
  // wn that gives that natural frequency) fails, and the design lowers it to this one.
  const auto above =
      design_loop(std::nullopt, design_fit(0.3, 0.3, 0.002), {.wn_hz = design_candidate(28)});
  ASSERT_TRUE(above.has_value()) << above.error();
  const LoopResponse& above_loop = above->elevation->requested_loop;
  design_print("2 ms delay, next candidate up", above_loop);
  EXPECT_NEAR(above_loop.natural_frequency_hz, design_candidate(28),
              kDesignNaturalFrequencyTolerance * design_candidate(28));
  EXPECT_LT(above_loop.worst_phase_margin_deg, 45.0);
  EXPECT_GE(above_loop.worst_gain_margin_db, 6.0);
  EXPECT_TRUE(above->lowered);
  EXPECT_EQ(above->natural_frequency_hz, d->natural_frequency_hz);
  EXPECT_TRUE(
      design_contains(d->lowered_reason, "lowered the natural frequency from 100 to 22.5936 Hz"))
      << d->lowered_reason;
  EXPECT_TRUE(design_contains(d->lowered_reason,
                              "at 100 Hz the elevation loop's gain margin is "
                              "-11.2 dB (< 6 dB) and phase margin is -50.8 deg "
                              "(< 45 deg)"))
      << d->lowered_reason;
}

TEST(Design, ModelInertiaIsTheFittedOneForALighterAndAHeavierAxis) {
  constexpr double kNominal = 0.18;
  const config::GimbalConfig base = config::default_gimbal_config();
  for (const double scale : {0.6, 1.6}) {
    const PlantFit off = design_fit(scale * kNominal, 0.3, 0.0);
    const auto d = design_loop(std::nullopt, off);
    ASSERT_TRUE(d.has_value()) << d.error();
    EXPECT_EQ(d->elevation->inertia_kg_m2, off.inertia_kg_m2) << scale;
    EXPECT_FALSE(d->lowered) << scale;
    EXPECT_NEAR(d->elevation->loop.natural_frequency_hz, 100.0, 10.0) << scale;
    // The overlay's model holds it: M0(1, 1) of the config it makes.
    const auto c = apply_design(*d, base);
    ASSERT_TRUE(c.has_value()) << c.error();
    EXPECT_NEAR(ctl::linearize_at_paper_point(c->plant).M0_kg_m2(1, 1), off.inertia_kg_m2,
                1e-12 * off.inertia_kg_m2)
        << scale;
    // The nominal model on that axis would not land on the target.
    const auto nominal = evaluate_loop(off, {kDesignFs, kNominal, 100.0, 0.8, {}});
    ASSERT_TRUE(nominal.has_value()) << nominal.error();
    std::printf(
        "[ figures  ] J x %.1f: natural frequency %.2f Hz designed, %.2f Hz nominal model\n", scale,
        d->elevation->loop.natural_frequency_hz, nominal->natural_frequency_hz);
    EXPECT_GT(std::abs(nominal->natural_frequency_hz / 100.0 - 1.0), 0.1) << scale;
  }
}

TEST(Design, OverlayLoadsThroughTheConfigReaderWithTheDesignedValues) {
  const config::GimbalConfig base = config::default_gimbal_config();
  const auto d = design_loop(design_fit(0.55, 0.5, 0.0), design_two_mass_fit());
  ASSERT_TRUE(d.has_value()) << d.error();
  const auto text = overlay_toml(*d, base);
  ASSERT_TRUE(text.has_value()) << text.error();
  std::printf("%s", text->c_str());
  const auto expected = apply_design(*d, base);
  ASSERT_TRUE(expected.has_value()) << expected.error();

  const auto root = config::parse_document(*text, "overlay");
  ASSERT_TRUE(root.has_value()) << root.error();
  // Only the keys the design sets.
  std::vector<std::string> keys;
  for (const auto& [section, table] : *root) {
    ASSERT_TRUE(table.is_table()) << section.str();
    for (const auto& [key, value] : *table.as_table()) {
      keys.push_back(std::string(section.str()) + "." + std::string(key.str()));
    }
  }
  std::sort(keys.begin(), keys.end());
  EXPECT_EQ(keys, (std::vector<std::string>{
                      "controller.notch_azimuth", "controller.notch_elevation",
                      "controller.wn_azimuth_hz", "controller.wn_elevation_hz", "controller.xi",
                      "plant.J_Ga_a_kg_m2", "plant.J_Gm_m_kg_m2"}));

  config::GimbalConfig loaded = base;
  config::TomlReader r(*root);
  config::read_gimbal(r, loaded);
  r.finish();
  ASSERT_TRUE(r.ok()) << r.report();
  config::apply_derived(loaded);
  const auto valid = config::validate_gimbal_config(loaded);
  ASSERT_TRUE(valid.has_value()) << valid.error();

  EXPECT_EQ(loaded.plant.J_Ga_a_kg_m2, expected->plant.J_Ga_a_kg_m2);
  EXPECT_EQ(loaded.plant.J_Gm_m_kg_m2, expected->plant.J_Gm_m_kg_m2);
  EXPECT_EQ(loaded.controller, expected->controller);
  // Each axis its own PI: the rigid azimuth keeps a faster loop than the elevation's mode
  // allows, and wn_hz stays the base's.
  EXPECT_EQ(loaded.controller.wn_a_hz, d->azimuth->wn_hz);
  EXPECT_EQ(loaded.controller.wn_e_hz, d->elevation->wn_hz);
  EXPECT_GT(d->azimuth->natural_frequency_hz, d->elevation->natural_frequency_hz);
  EXPECT_EQ(loaded.controller.wn_hz, base.controller.wn_hz);
  EXPECT_EQ(loaded.controller.xi, d->xi);
  EXPECT_EQ(loaded.controller.notch_count_a, 0U);
  ASSERT_EQ(loaded.controller.notch_count_e, 1U);
  EXPECT_EQ(loaded.controller.notch_e[0], d->elevation->notches[0]);
  // Everything else of [plant] is the base's.
  config::GimbalConfig rest = loaded;
  rest.plant.J_Ga_a_kg_m2(2, 2) = base.plant.J_Ga_a_kg_m2(2, 2);
  rest.plant.J_Gm_m_kg_m2(1, 1) = base.plant.J_Gm_m_kg_m2(1, 1);
  const std::string rest_toml = config::gimbal_to_toml(rest);
  const std::string base_toml = config::gimbal_to_toml(base);
  EXPECT_EQ(rest_toml.substr(0, rest_toml.find("[estimator]")),
            base_toml.substr(0, base_toml.find("[estimator]")));
  // The dynamic inversion of the loaded config holds the fitted inertias.
  const ctl::LinearModel m = ctl::linearize_at_paper_point(loaded.plant);
  EXPECT_NEAR(m.M0_kg_m2(0, 0), d->azimuth->inertia_kg_m2, 1e-12 * d->azimuth->inertia_kg_m2);
  EXPECT_NEAR(m.M0_kg_m2(1, 1), d->elevation->inertia_kg_m2, 1e-12 * d->elevation->inertia_kg_m2);
  // And the stabilizer runs the designed gains.
  ctl::Stabilizer stabilizer;
  ASSERT_EQ(stabilizer.configure(loaded.controller, m), ctl::StabilizerStatus::kOk);
  EXPECT_EQ(stabilizer.kp_discrete(0), d->azimuth->loop.kp_discrete_1_s);
  EXPECT_EQ(stabilizer.ki_discrete(0), d->azimuth->loop.ki_discrete_1_s2);
  EXPECT_EQ(stabilizer.kp_discrete(1), d->elevation->loop.kp_discrete_1_s);
  EXPECT_EQ(stabilizer.ki_discrete(1), d->elevation->loop.ki_discrete_1_s2);
  // Each as it was designed alone.
  const auto el_alone = design_loop(std::nullopt, design_two_mass_fit());
  ASSERT_TRUE(el_alone.has_value());
  EXPECT_EQ(el_alone->elevation->wn_hz, d->elevation->wn_hz);
  EXPECT_EQ(el_alone->wn_hz, d->wn_hz);  // the top level is the slower axis's
}

TEST(Design, Refusals) {
  const PlantFit good = design_fit(0.3, 0.3, 0.0);
  const auto el = [](const PlantFit& f, const DesignOptions& o = {}) {
    return design_refusal(design_loop(std::nullopt, f, o));
  };
  EXPECT_EQ(el(good), "(accepted)");
  EXPECT_EQ(design_refusal(design_loop(std::nullopt, std::nullopt)),
            "no axis to design: give the azimuth fit, the elevation fit or both");
  // The fit.
  EXPECT_EQ(el(design_fit(0.0, 0.3, 0.0)),
            "elevation fit: inertia must be finite and > 0 (got 0 kg m^2)");
  EXPECT_EQ(el(design_fit(-0.2, 0.3, 0.0)),
            "elevation fit: inertia must be finite and > 0 (got -0.2 kg m^2)");
  EXPECT_EQ(design_refusal(design_loop(design_fit(kDesignNaN, 0.3, 0.0), std::nullopt)),
            "azimuth fit: inertia must be finite and > 0 (got nan kg m^2)");
  EXPECT_EQ(el(design_fit(0.3, kDesignInf, 0.0)),
            "elevation fit: friction must be finite (got inf N m s/rad)");
  EXPECT_EQ(el(design_fit(0.3, 0.3, kDesignNaN)),
            "elevation fit: delay must be finite and at least -1 sample (-0.0005 s) (got nan s)");
  EXPECT_EQ(
      el(design_fit(0.3, 0.3, -0.001)),
      "elevation fit: delay must be finite and at least -1 sample (-0.0005 s) (got -0.001 s)");
  // A negative friction is refused by check_plant_fit() and evaluate_loop() when its unstable
  // pole is on the grid, but design_loop() designs for it as 0 (a joint's friction is passive).
  EXPECT_EQ(design_refusal(check_plant_fit(design_fit(0.3, -0.3, 0.0))),
            "friction -0.3 N m s/rad puts an unstable pole at 0.1592 Hz, not below the grid's "
            "0.1 Hz: the margins cannot judge that loop");
  EXPECT_EQ(
      design_refusal(evaluate_loop(design_fit(0.3, -0.3, 0.0), {kDesignFs, 0.3, 50.0, 0.8, {}})),
      "plant: friction -0.3 N m s/rad puts an unstable pole at 0.1592 Hz, not below the "
      "grid's 0.1 Hz: the margins cannot judge that loop");
  {
    const auto negative = design_loop(std::nullopt, design_fit(0.3, -0.3, 0.0));
    const auto zero = design_loop(std::nullopt, design_fit(0.3, 0.0, 0.0));
    ASSERT_TRUE(negative.has_value()) << negative.error();
    ASSERT_TRUE(zero.has_value()) << zero.error();
    EXPECT_EQ(negative->wn_hz, zero->wn_hz);
    EXPECT_EQ(negative->kp_discrete_1_s, zero->kp_discrete_1_s);
    EXPECT_EQ(negative->ki_discrete_1_s2, zero->ki_discrete_1_s2);
    EXPECT_EQ(negative->elevation->loop.open_loop, zero->elevation->loop.open_loop);
  }
  EXPECT_EQ(el(design_fit(0.3, 0.3, 0.0, {{kDesignNaN, 0.02}})),
            "elevation fit: resonance 0: frequency must be finite and > 0 (got nan Hz)");
  EXPECT_EQ(el(design_fit(0.3, 0.3, 0.0, {{150.0, -0.01}})),
            "elevation fit: resonance 0: damping must be finite and >= 0 (got -0.01)");
  PlantFit missing = good;
  missing.rms_log_error = 0.5;
  EXPECT_EQ(el(missing),
            "elevation fit: it misses its data by an rms log error of 0.5 (more than 0.3): the "
            "model does not describe the axis (a collocated mode's antiresonance, for one, has no "
            "zero in it)");
  EXPECT_EQ(el(missing, {.max_fit_rms_log_error = kDesignInf}), "(accepted)");
  PlantFit no_rate = good;
  no_rate.sample_rate_hz = 0.0;
  EXPECT_EQ(el(no_rate),
            "elevation fit: sample rate must be finite and > 0 (got 0 Hz): the design models the "
            "hold and sampler");
  PlantFit other_rate = good;
  other_rate.sample_rate_hz = 1000.0;
  EXPECT_EQ(
      design_refusal(design_loop(other_rate, good)),
      "the azimuth fit is sampled at 1000 Hz and the elevation fit at 2000 Hz: one loop rate");
  // The target and the margins.
  EXPECT_EQ(el(good, {.wn_hz = kDesignNaN}),
            "target wn_hz must be finite, > 0 and below fs / (2 pi) = 318.31 Hz, the stabilizer's "
            "limit at 2000 Hz (the Nyquist frequency is 1000 Hz) (got nan Hz)");
  EXPECT_TRUE(design_contains(el(good, {.wn_hz = 1500.0}), "(got 1500 Hz)"));
  EXPECT_TRUE(design_contains(el(good, {.wn_hz = 320.0}), "(got 320 Hz)"));
  EXPECT_TRUE(design_contains(el(good, {.wn_hz = -10.0}), "(got -10 Hz)"));
  EXPECT_EQ(el(good, {.xi = kDesignNaN}), "target xi must be in (0, 100] (got nan)");
  EXPECT_EQ(el(good, {.min_gain_margin_db = kDesignNaN}),
            "min_gain_margin_db must be finite and >= 0 (got nan dB)");
  EXPECT_EQ(el(good, {.min_phase_margin_deg = kDesignInf}),
            "min_phase_margin_deg must be in [0, 180) (got inf deg)");
  EXPECT_EQ(el(good, {.wn_floor_hz = 0.0}),
            "wn_floor_hz must be finite, > 0 and at most wn_hz = 100 Hz (got 0 Hz)");
  // A plant that no target down to the floor holds (its figures: the loop whose natural
  // frequency is the 5-Hz floor).
  EXPECT_EQ(el(design_fit(0.3, 0.3, 0.02)),
            "no wn_hz from 100 Hz down to the floor 5 Hz meets a gain margin of 6 dB and a phase "
            "margin of 45 deg with xi = 0.8: at 5 Hz the elevation loop's gain margin is 5.92 dB "
            "(< 6 dB) and phase margin is 29.2 deg (< 45 deg)");
  // The loop's own.
  EXPECT_EQ(design_refusal(evaluate_loop(good, {kDesignFs, 0.3, 50.0, 0.8, {{990.0, 50.0, 20.0}}})),
            "notch 0 (center 990 Hz, bandwidth 50 Hz, depth 20 dB): the center must be > 0 and "
            "below 0.45 x the sample rate");
  const std::vector<double> f{1.0, 1001.0};
  const std::vector<std::complex<double>> g{1.0, 1.0};
  EXPECT_EQ(design_refusal(evaluate_loop_on(f, g, {kDesignFs, 0.3, 50.0, 0.8, {}})),
            "grid frequency 1 (1001 Hz) is not finite, positive, increasing and at most fs / 2 = "
            "1000 Hz");

  // The overlay: a value out of the config's range names its key.
  const config::GimbalConfig base = config::default_gimbal_config();
  const auto light_azimuth = design_loop(design_fit(0.1, 0.3, 0.0), std::nullopt);
  ASSERT_TRUE(light_azimuth.has_value()) << light_azimuth.error();
  EXPECT_TRUE(design_contains(design_refusal(overlay_toml(*light_azimuth, base)),
                              "plant.J_Ga_a_kg_m2: the fitted azimuth inertia 0.1 kg m^2 is not "
                              "above the rest of the azimuth joint's inertia"));
  const auto huge = design_loop(std::nullopt, design_fit(2e4, 0.3, 0.0));
  ASSERT_TRUE(huge.has_value()) << huge.error();
  const std::string huge_why = design_refusal(overlay_toml(*huge, base));
  EXPECT_TRUE(design_contains(huge_why,
                              "the overlay is out of range: plant.J_Gm_m_kg_m2: the "
                              "principal moments must be in [1e-06, 10000] kg m^2"))
      << huge_why;
  auto deep = design_loop(std::nullopt, design_two_mass_fit());
  ASSERT_TRUE(deep.has_value()) << deep.error();
  deep->elevation->notches[0].depth_db = 90.0;
  const std::string deep_why = design_refusal(apply_design(*deep, base));
  EXPECT_TRUE(design_contains(deep_why, "controller.notch_elevation[0].depth_db")) << deep_why;
  auto crowded = *deep;
  crowded.elevation->notches.assign(5, crowded.elevation->notches[0]);
  EXPECT_EQ(design_refusal(apply_design(crowded, base)),
            "controller.notch_elevation: at most 4 notches (got 5)");
  config::GimbalConfig slow = base;
  slow.inner_rate_hz = 1000.0;
  config::apply_derived(slow);
  EXPECT_TRUE(design_contains(design_refusal(overlay_toml(*huge, slow)),
                              "scenario.inner_rate_hz: the base config's inner rate is 1000 Hz "
                              "but the design is for the loop at 2000 Hz"));
}

}  // namespace
}  // namespace gimbal::tune
