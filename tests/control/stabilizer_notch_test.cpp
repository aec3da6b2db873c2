// The stabilizer's notches on its torque commands: none changes nothing, one takes its band out
// of the command, and a notch the stabilizer cannot run is refused at configure().
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "gimbal/control/stabilizer.hpp"

namespace gimbal::ctl {
namespace {

LinearModel paper_model() { return linearize_at_paper_point(GimbalParams{}); }

StabilizerConfig with_elevation_notch(double center_hz, double depth_db) {
  StabilizerConfig c;
  c.notch_e[0] = {.center_hz = center_hz, .bandwidth_hz = 30.0, .depth_db = depth_db};
  c.notch_count_e = 1;
  return c;
}

/// The elevation torque's peak over the last 0.5 s of 3 s of a sine rate error at f.
double elevation_torque_peak(Stabilizer& s, double f_hz, double amplitude_rad_s) {
  double peak = 0.0;
  double mean = 0.0;
  const int n = 6000;
  std::array<double, 1000> tail{};
  for (int i = 0; i < n; ++i) {
    StabilizerInput in;
    in.q_m_rad_s = amplitude_rad_s * std::sin(2.0 * std::numbers::pi * f_hz * i / 2000.0);
    const StabilizerOutput out = s.step(in);
    EXPECT_FALSE(out.saturated_e);
    if (i >= n - 1000) {
      tail[static_cast<std::size_t>(i - (n - 1000))] = out.tau_e_N_m;
      mean += out.tau_e_N_m / 1000.0;
    }
  }
  for (const double t : tail) {
    peak = std::max(peak, std::abs(t - mean));
  }
  return peak;
}

TEST(StabilizerNotch, NotchesLeftUncountedChangeNothing) {
  StabilizerConfig c = with_elevation_notch(150.0, 40.0);
  c.notch_count_e = 0;  // written but not enabled
  Stabilizer plain;
  Stabilizer unused;
  ASSERT_EQ(plain.configure(StabilizerConfig{}, paper_model()), StabilizerStatus::kOk);
  ASSERT_EQ(unused.configure(c, paper_model()), StabilizerStatus::kOk);
  for (int i = 0; i < 500; ++i) {
    StabilizerInput in;
    in.q_m_rad_s = 1e-3 * std::sin(0.05 * i);
    in.r_m_rad_s = 2e-3 * std::cos(0.03 * i);
    const StabilizerOutput a = plain.step(in);
    const StabilizerOutput b = unused.step(in);
    ASSERT_EQ(a.tau_a_N_m, b.tau_a_N_m) << i;  // bit for bit
    ASSERT_EQ(a.tau_e_N_m, b.tau_e_N_m) << i;
  }
}

TEST(StabilizerNotch, TheNotchTakesItsBandOutOfTheTorqueAndPassesTheRest) {
  Stabilizer plain;
  Stabilizer notched;
  ASSERT_EQ(plain.configure(StabilizerConfig{}, paper_model()), StabilizerStatus::kOk);
  ASSERT_EQ(notched.configure(with_elevation_notch(150.0, 40.0), paper_model()),
            StabilizerStatus::kOk);
  const double at_center =
      elevation_torque_peak(notched, 150.0, 1e-3) / elevation_torque_peak(plain, 150.0, 1e-3);
  EXPECT_NEAR(20.0 * std::log10(at_center), -40.0, 0.5);
  plain.reset();
  notched.reset();
  const double at_10_hz =
      elevation_torque_peak(notched, 10.0, 1e-3) / elevation_torque_peak(plain, 10.0, 1e-3);
  EXPECT_NEAR(at_10_hz, 1.0, 0.01);
}

TEST(StabilizerNotch, AtRestTheTrimPassesTheNotch) {
  Stabilizer plain;
  Stabilizer notched;
  ASSERT_EQ(plain.configure(StabilizerConfig{}, paper_model()), StabilizerStatus::kOk);
  ASSERT_EQ(notched.configure(with_elevation_notch(150.0, 40.0), paper_model()),
            StabilizerStatus::kOk);
  StabilizerOutput a;
  StabilizerOutput b;
  for (int i = 0; i < 4000; ++i) {
    a = plain.step({});
    b = notched.step({});
  }
  EXPECT_NEAR(b.tau_e_N_m, a.tau_e_N_m, 1e-12);
  EXPECT_NE(a.tau_e_N_m, 0.0);  // the paper's elevation trim
}

TEST(StabilizerNotch, ANotchItCannotRunIsRefused) {
  Stabilizer s;
  EXPECT_EQ(s.configure(with_elevation_notch(950.0, 20.0), paper_model()),  // > 0.45 x 2 kHz
            StabilizerStatus::kBadNotch);
  StabilizerConfig too_many = with_elevation_notch(150.0, 20.0);
  too_many.notch_count_a = kMaxNotchesPerAxis + 1;
  EXPECT_EQ(s.configure(too_many, paper_model()), StabilizerStatus::kBadNotch);
  EXPECT_EQ(s.step({}).status, StabilizerStatus::kNotConfigured);  // refused: no torque
}

}  // namespace
}  // namespace gimbal::ctl
