// The loop design of one gimbal from the plant fits of its axes (issue 15, deliverable 4: the
// math behind `gimbal-tune design`): the dynamic-inversion inertia, the PI target (wn_hz, xi),
// notches on the identified resonances, the margins of the designed discrete loop, and the
// config overlay that gimbal-sim and gimbal-fw load.
//
// The loop of one axis (stabilizer.hpp, pole_matching.hpp, notch_filter.hpp), at fs = the fit's
// sample_rate_hz (the tuning run's, which is the inner rate the stabilizer steps at):
//
//   L(z) = C(z) J_model N(z) G(z),   z = exp(j 2 pi f / fs),
//   C(z) = kp_d + ki_d T z / (z - 1)   the pole-matched PI (ctl::pole_matched_pi_gains at
//                                      2 pi wn_hz, xi, T = 1 / fs) with the backward-Euler sum
//                                      I[k] = I[k-1] + T e[k] of Stabilizer::step();
//   J_model                            the dynamic inversion's gain on the axis, (B')^-1 =
//                                      M0, its diagonal element M0(i, i) (the cross term M0(0, 1)
//                                      couples the axes and is left out of the per-axis loop);
//   N(z)                               the axis's notches, each the biquad of ctl::design_notch()
//                                      at fs, evaluated with ctl::biquad_response() on the unit
//                                      circle;
//   G(z)                               the fitted plant through its zero-order hold and sampler,
//                                      as evaluate_sampled() gives it (the torque computed from
//                                      the rate sample at kT is held over [kT, kT + T]: no extra
//                                      sample of delay, the stabilizer's timing, and delay_s the
//                                      fit's delay beyond it).
// The error is e = set-point - rate, so the closed loop is 1 + L = 0; with G = T / (J (z - 1))
// and J_model = J its poles are exactly the pole-matched exp(s_i T). Left out: the A' x term of
// eq. (30) (the friction and gravity-stiffness feedforward from the encoders' joint-rate
// estimate, another sensor's path) and the torque clamp (a linear loop).
//
// L is evaluated on a grid (frequency_grid()): log-spaced from grid_min_hz to the Nyquist
// frequency fs / 2 (grid_points_per_decade), plus 65 points across each resonance below it
// (f_r (1 +- max(8 zeta, 0.002))), so that a lightly damped peak is not missed between points.
//
// Figures of a loop (LoopResponse):
//   margins            loop_margins() of margins.hpp on the grid;
//   worst_*            the same interpolation over *every* crossover, with the phase phi
//                      unwrapped along the grid from its lowest frequency, where it is taken in
//                      (-270, 90] deg (the PI's integrator and the rigid body give -90 to -180
//                      deg there): the smallest gain margin -20 log10 |L| over all phase
//                      crossovers (phi = -180 deg mod 360; +inf when none), and the smallest
//                      phase margin min(180 + phi, 180 - phi) over all gain crossovers (the
//                      distance to the nearer of -180 and +180 deg, negative outside (-180, 180);
//                      NaN when none). loop_margins() reports the crossover of the smallest
//                      |margin|, which can hide one where |L| > 1 at -180 deg (a conditionally
//                      stable loop, which the torque clamp would destabilize), and wraps a
//                      crossover's phase, so that one at phi = +56 deg (a collocated mode's,
//                      lifted by its antiresonance) reads -124 deg although it is 124 deg from
//                      +180: the check uses these. With every phase crossover at |L| < 1 the
//                      Nyquist curve never crosses the negative real axis left of -1, so with
//                      the lowest frequency on the nominal branch (checked by the phase
//                      margin's sign) the closed loop is as stable as the nominal design.
//   natural_frequency  the closed loop's natural frequency as a measurement gives it: the lowest
//                      frequency at which the phase of the sensitivity S = 1 / (1 + L) falls
//                      through +90 deg, i.e. Re(1 + L) crosses 0 upwards while Im L < 0 (linear
//                      in log f between grid points; 0 when the grid has none). For the
//                      continuous design L = (2 xi wn s + wn^2) / s^2, S = s^2 / (s^2 + 2 xi wn
//                      s + wn^2) and arg S(j wn) = +90 deg exactly, whatever xi. S is the input
//                      sensitivity that estimate_from_excitation() measures on the gimbal in a
//                      closed-loop tuning run, so the same figure can be read off a measurement.
// A loop meets the options when worst_gain_margin_db >= min_gain_margin_db and a gain crossover
// exists with worst_phase_margin_deg >= min_phase_margin_deg (margins_met()).
//
// Design rules (design_loop()):
//   1. Inertia. J_model = the fit's J on each axis. The stabilizer inverts M0 of
//      ctl::linearize_at_paper_point() (linear_model.hpp), always at the paper's point
//      (elevation 0), from [plant]:
//        elevation  M0(1, 1) = J_Gm_yy + m_m (x_Gm^2 + z_Gm^2)          (J_Gm_m_kg_m2[1][1])
//        azimuth    M0(0, 0) = J_Ga_zz + m_a (x_Ga^2 + y_Ga^2) + J_Gm_zz + m_m (rho_x^2 + rho_y^2)
//                   rho = r_m_a_a + r_Gm_m_m: the yoke's and the elevation gimbal's inertias
//                   about the azimuth axis, which at elevation theta would hold the payload
//                   tensor turned by theta. The azimuth is designed for its elevation-0 value
//                   (tune the azimuth with the elevation at 0: the fit is then M0(0, 0)).
//      The overlay moves one principal element to make M0(i, i) equal the fit and keeps every
//      other [plant] key of the base config: J_Gm_m_kg_m2[1][1] = J_el - m_m (x_Gm^2 + z_Gm^2),
//      and J_Ga_a_kg_m2[2][2] = J_az - (M0(0, 0) - J_Ga_zz) of the base (the rest of the
//      azimuth joint's inertia: the elevation gimbal's J_Gm_zz and the mass offsets). Both
//      matrices are written whole (a matrix key has 3 rows of 3). The two elements are
//      independent: J_Gm_yy is not in M0(0, 0) and J_Ga_zz is not in M0(1, 1).
//   2. PI target. Each candidate below is a target for the closed loop's natural frequency
//      (LoopResponse::natural_frequency_hz): the PI's wn is moved by fixed-point steps until the
//      fastest designed axis has that natural frequency (the fit's delay and the notches' lag
//      move it off wn: a rigid axis with 0.3 ms of delay, at wn 70 Hz, closes at 77 Hz), and the
//      margins are judged there. LoopDesign::wn_hz is that wn, natural_frequency_hz the target.
//      Each axis has its own PI ([controller] wn_azimuth_hz, wn_elevation_hz; xi is one for
//      both), so with both fits each axis is designed on its own and the two are merged: an
//      axis with a mode does not slow the other. (On one axis the candidates are searched as
//      below; LoopDesign's top-level wn_hz, natural_frequency_hz and gains are then the slower
//      axis's, and lowered_reason names each lowered axis.) Candidates: wn_k = wn_hz
//      (1 - wn_step_fraction)^k while above wn_floor_hz, then wn_floor_hz itself; xi is kept.
//      The target must be finite, > 0 and meet the stabilizer's own rule 2 pi wn_hz / fs < 1
//      (318 Hz at 2 kHz, below the Nyquist frequency); past the floor the design is refused,
//      naming the axis and its margins there.
//   3. Notches, per axis and per candidate wn, from the loop without notches:
//        - a resonance with zeta >= 1/sqrt(2) has no peak: none (kNoPeak);
//        - one at or above 0.45 fs cannot be notched (ctl::design_notch refuses it): none
//          (kTooHigh), the margins then decide;
//        - one where the loop's gain |L(f_r)| is at most -(min_gain_margin_db +
//          notch_harm_allowance_db) (-12 dB by default) cannot reduce the margins even if the
//          fit's peak is 6 dB too low: none (kHarmless). This is what "far above the loop's
//          crossover" means here, since a peak's harm is its height, not its distance;
//        - otherwise it is notched, at most max_notches_per_axis (4, the config's limit) per
//          axis, the ones with the highest |L(f_r)| first (the others kOverLimit).
//      A notch on a resonance (f_r, zeta_r) has center_hz = f_r, the pole damping zeta_p =
//      min(0.99, max(notch_pole_damping, 2 zeta_r)) (bandwidth_hz = fs / pi atan(zeta_p sin(2 pi
//      f_r / fs)), the band notch_filter.hpp gives exactly that zeta_p) and depth_db = 20
//      log10(zeta_p / zeta_r) (80 dB at most): its zeros have the resonance's damping and
//      cancel its poles, leaving a pair of damping zeta_p. With the default 0.2, a 150-Hz mode
//      of damping 0.02 at 2 kHz gets 57.7 Hz and 20 dB (docs/tuning.md's 60 Hz / 20 dB).
//      Why 0.2: on that mode (J 0.2 kg m^2) the best wn that meets 6 dB / 45 deg is 17.4 Hz with
//      zeta_p 0.2, 24.6 Hz with 0.3 and 30.3 Hz with 0.5, and the wider notch's phase lag below
//      its band moves the closed loop's natural frequency 3 %, 10 % and 22 % above wn (rule 2's
//      best targets, in 0.1 % steps: 18.1, 27.0 and 37.0 Hz). 0.2 was chosen when rule 2 made
//      wn_hz the target itself, to keep the natural frequency at the figure the config stated;
//      now that rule 2 designs the natural frequency, the wider notches reach the higher
//      targets. (docs/tuning.md's wn 30 Hz with 150 / 60 / 20 has a gain margin of 1.7 dB in
//      this model: it held in simulation, but with little to spare.)
//      The fit's model has the non-collocated form of a two-mass mode (the payload's rate: the
//      gyro is on the payload); the design made from it also holds the collocated form (the
//      rotor's rate, an antiresonance before the mode), whose crossovers stay far from -180 deg
//      (tests/tune/design_test.cpp).
//
// Refusals are values (never exceptions): no axis; a fit (check_plant_fit(), "elevation fit:
// ...") with J not finite or <= 0, a sample rate not finite or <= 0, b not finite (a negative b
// is designed for as 0; check_plant_fit() and evaluate_loop() refuse one so negative that its
// unstable pole -b / J is at or above the grid's lowest frequency), a delay not finite or below
// -1 sample (a fit can return a small negative delay: a two-mass mode's damping zero is a little
// phase lead), a resonance with
// a frequency not finite or <= 0 or a damping not finite or < 0; a fit whose rms_log_error is
// above max_fit_rms_log_error (its model does not describe the data: fit_plant on a collocated
// axis, whose antiresonance the model has no zero for, misses by 1.6); the two fits at different
// sample rates; options not finite or out of their range (each named); the target above; no
// candidate meeting both margins. The overlay (apply_design(), overlay_toml()) is refused, the
// message naming the key, when the base config's inner rate is not the design's sample rate
// (scenario.inner_rate_hz), an axis has more than 4 notches, a fitted inertia is not above the
// rest of M0(i, i) that [plant] holds (no element > 0 gives it), or the config with the overlay
// fails config::validate_gimbal_config() (every key's range, the inertias symmetric and positive
// definite with principal moments in [1e-6, 1e4] kg m^2, the notches as the stabilizer designs
// them, wn_hz as the stabilizer accepts it).
// Host-only.
#pragma once

#include <complex>
#include <cstddef>
#include <expected>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "gimbal/config/gimbal_config.hpp"
#include "gimbal/control/notch_filter.hpp"
#include "gimbal/tune/margins.hpp"
#include "gimbal/tune/plant_fit.hpp"

namespace gimbal::tune {

enum class Axis { kAzimuth, kElevation };

/// "azimuth", "elevation".
[[nodiscard]] const char* to_string(Axis a);

struct DesignOptions {
  double wn_hz = 100.0;  ///< target natural frequency (the paper's)
  double xi = 0.8;       ///< target damping, in (0, 100] (the config's range); kept when lowering
  double min_gain_margin_db = 6.0;       ///< finite, >= 0
  double min_phase_margin_deg = 45.0;    ///< finite, in [0, 180)
  double wn_floor_hz = 5.0;              ///< the lowest candidate; finite, in (0, wn_hz]
  double wn_step_fraction = 0.05;        ///< each candidate this much below the last; [0.001, 0.5]
  double notch_pole_damping = 0.2;       ///< zeta_p of a notch (its width); in (0, 0.99]
  double notch_harm_allowance_db = 6.0;  ///< finite, >= 0: see rule 3
  std::size_t max_notches_per_axis = ctl::kMaxNotchesPerAxis;  ///< at most the config's 4
  /// A fit that misses its data by more than this (PlantFit::rms_log_error, nepers and radians)
  /// is refused; >= 0, inf for no check. A hand-made fit has 0.
  double max_fit_rms_log_error = 0.3;
  double grid_min_hz = 0.1;                  ///< finite, > 0, at most wn_floor_hz / 10
  std::size_t grid_points_per_decade = 400;  ///< in [10, 10000]
};

/// What the controller of one axis holds.
struct LoopSettings {
  double sample_rate_hz = 0.0;  ///< fs, the stabilizer's rate
  double inertia_kg_m2 = 0.0;   ///< J_model, M0(i, i)
  double wn_hz = 0.0;
  double xi = 0.0;
  std::vector<ctl::NotchConfig> notches;  ///< at most ctl::kMaxNotchesPerAxis
};

struct LoopResponse {
  std::vector<double> frequency_hz;
  std::vector<std::complex<double>> open_loop;  ///< L
  LoopMargins margins{};                        ///< loop_margins(frequency_hz, open_loop)
  double worst_gain_margin_db = 0.0;            ///< +inf when no phase crossover
  double worst_phase_margin_deg = 0.0;          ///< NaN when no gain crossover
  double natural_frequency_hz = 0.0;            ///< arg S = +90 deg; 0 when none on the grid
  double kp_discrete_1_s = 0.0;                 ///< kp_d, as Stabilizer::kp_discrete()
  double ki_discrete_1_s2 = 0.0;                ///< ki_d, as Stabilizer::ki_discrete()
};

/// The grid of the header: log-spaced from o.grid_min_hz to sample_rate_hz / 2 (both included)
/// and 65 points across each resonance below sample_rate_hz / 2; increasing, no duplicates.
/// Empty when sample_rate_hz is not finite and > 2 o.grid_min_hz.
[[nodiscard]] std::vector<double> frequency_grid(double sample_rate_hz,
                                                 std::span<const Resonance> resonances,
                                                 const DesignOptions& o = {});

/// The loop of `s` with any sampled plant given on a grid (a fit, a measured response, a truth
/// model): f_hz positive, increasing, at most s.sample_rate_hz / 2, at least 2 points, plant
/// finite. Refused: sizes, grid, plant, or settings (fs, J finite and > 0; wn finite, > 0 with
/// 2 pi wn / fs < 1; xi finite and > 0; each notch accepted by ctl::design_notch at fs).
[[nodiscard]] std::expected<LoopResponse, std::string> evaluate_loop_on(
    std::span<const double> f_hz, std::span<const std::complex<double>> plant_sampled,
    const LoopSettings& s);

/// The loop of `s` with the fitted plant (evaluate_sampled()) on frequency_grid(s.sample_rate_hz,
/// plant.resonances, grid). The plant is refused as check_plant_fit() refuses it; its
/// sample_rate_hz must be s.sample_rate_hz.
[[nodiscard]] std::expected<LoopResponse, std::string> evaluate_loop(
    const PlantFit& plant, const LoopSettings& s, const DesignOptions& grid = {});

/// Both margins met (the rule above).
[[nodiscard]] bool margins_met(const LoopResponse& r, const DesignOptions& o);

/// A fit as design_loop() accepts it (the refusals below, except rms_log_error, which only
/// design_loop() checks, and with b < 0, which design_loop() takes as 0), or why not (without
/// the axis's name). o.grid_min_hz bounds b < 0.
[[nodiscard]] std::expected<void, std::string> check_plant_fit(const PlantFit& f,
                                                               const DesignOptions& o = {});

enum class NotchDecision {
  kNotched,    ///< a notch was designed on it
  kHarmless,   ///< |L(f_r)| <= -(min_gain_margin_db + notch_harm_allowance_db)
  kNoPeak,     ///< zeta >= 1/sqrt(2)
  kTooHigh,    ///< f_r >= 0.45 fs: ctl::design_notch cannot place a notch there
  kOverLimit,  ///< harmful, but max_notches_per_axis others were worse
};

[[nodiscard]] const char* to_string(NotchDecision d);

struct ResonanceNotch {
  Resonance resonance{};
  NotchDecision decision = NotchDecision::kHarmless;
  double loop_gain_db = 0.0;              ///< 20 log10 |L(f_r)|, the loop without notches
  std::optional<ctl::NotchConfig> notch;  ///< with kNotched
};

struct AxisDesign {
  Axis axis = Axis::kElevation;
  double inertia_kg_m2 = 0.0;  ///< J_model: the fit's J (M0(i, i) at elevation 0)
  /// The first candidate (target natural frequency) this axis meets on its own (>= the
  /// design's natural_frequency_hz).
  double own_wn_hz = 0.0;
  /// This axis's closed-loop natural frequency designed for, and the PI's wn that gives it:
  /// what [controller] wn_azimuth_hz / wn_elevation_hz get.
  double natural_frequency_hz = 0.0;
  double wn_hz = 0.0;
  std::vector<ctl::NotchConfig> notches;   ///< at the design's wn_hz, by center frequency
  std::vector<ResonanceNotch> resonances;  ///< one per fitted resonance, in the fit's order
  LoopResponse loop;                       ///< the designed loop (wn_hz, xi, the notches)
  /// The loop at the requested target (the PI's wn that gives it, with the notches rule 3 gives
  /// there): why it was lowered.
  LoopResponse requested_loop;
};

struct LoopDesign {
  double sample_rate_hz = 0.0;
  double requested_wn_hz = 0.0;
  double xi = 0.0;
  /// The closed loop's natural frequency designed for (LoopResponse::natural_frequency_hz of
  /// the fastest axis): the requested wn_hz, or the lowered one.
  double natural_frequency_hz = 0.0;
  double wn_hz = 0.0;  ///< the PI's wn that gives it (AxisDesign::wn_hz: per axis)
  bool lowered = false;
  /// Empty when not lowered; else from what to what, and which margin of which axis failed at
  /// the requested target, e.g. "lowered the natural frequency from 100 to 17.4825 Hz (5 %
  /// steps, the first that every axis meets): at 100 Hz the elevation loop's gain margin is
  /// -8.79 dB (< 6 dB) and phase margin is -83.3 deg (< 45 deg)".
  std::string lowered_reason;
  double kp_discrete_1_s = 0.0;  ///< at wn_hz, xi, fs (both axes)
  double ki_discrete_1_s2 = 0.0;
  std::optional<AxisDesign> azimuth;
  std::optional<AxisDesign> elevation;
};

/// The design of the axes given (at least one; an axis left out keeps its config). Every fit
/// must have the same sample_rate_hz. A fit's negative friction is designed for as 0 (a joint's
/// friction is passive; the fit's b is noise there).
[[nodiscard]] std::expected<LoopDesign, std::string> design_loop(
    const std::optional<PlantFit>& azimuth, const std::optional<PlantFit>& elevation,
    const DesignOptions& o = {});

/// `base` with the design applied ([plant] J_Ga_a_kg_m2[2][2] and/or J_Gm_m_kg_m2[1][1] as
/// rule 1 says, [controller] xi and the designed axes' wn_azimuth_hz / wn_elevation_hz and
/// notch tables, replacing theirs; an axis not designed keeps its wn),
/// derived fields applied and validated (see the refusals above).
[[nodiscard]] std::expected<config::GimbalConfig, std::string> apply_design(
    const LoopDesign& d, const config::GimbalConfig& base);

/// The overlay's TOML text: only the keys apply_design() sets ([plant] J_Ga_a_kg_m2 when the
/// azimuth is designed, J_Gm_m_kg_m2 when the elevation is; [controller] xi, and
/// wn_azimuth_hz / wn_elevation_hz and notch_azimuth / notch_elevation for the designed axes,
/// [] when an axis needs no notch), each
/// number in the shortest form that reads back as the same double (config::format_double), and
/// comments with the figures. Read over `base` with config::read_gimbal() (what gimbal-fw and
/// gimbal-sim read the gimbal's sections with) it gives apply_design(d, base) exactly. gimbal-sim
/// and gimbal-fw take one --config file, laid over the built-in paper config: when the base is
/// another file, the overlay's lines replace that file's keys (or the file is the paper's).
[[nodiscard]] std::expected<std::string, std::string> overlay_toml(
    const LoopDesign& d, const config::GimbalConfig& base);

}  // namespace gimbal::tune
