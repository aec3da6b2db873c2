// gimbal-replay's library on the committed captures (tests/data/README.md): the estimator
// replay agrees with what the firmware reported, survives every kind of bad line, does not
// depend on the capture's clock, and is deterministic; the golden comparison names the first
// time and signal that differ; retiming moves frames and time tags together; a lock-step
// recording replays step for step.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "gimbal/capture/recorder.hpp"
#include "gimbal/fw_config/host_config.hpp"
#include "gimbal/lockstep/firmware_loop.hpp"
#include "gimbal/replay/capture_input.hpp"
#include "gimbal/replay/estimator_replay.hpp"
#include "gimbal/replay/motion_replay.hpp"
#include "gimbal/replay/retime.hpp"
#include "gimbal/replay/state_history.hpp"
#include "gimbal/replay/telemetry.hpp"
#include "gimbal/scenario/config.hpp"

namespace gimbal::replay {
namespace {

const std::string kData = GIMBAL_TEST_DATA;

LoadedCapture load_file(const std::string& name) {
  auto c = load_capture_file(kData + "/" + name);  // with its metadata sidecar
  EXPECT_TRUE(c) << c.error();
  find_clock_offset(*c);
  return std::move(*c);
}

LoadedCapture load_text(const std::string& text) {
  std::istringstream in(text);
  LoadedCapture c = load_capture(in);
  find_clock_offset(c);
  return c;
}

fw::FirmwareConfig default_firmware_config() {
  fw::FirmwareConfig fc = hostcfg::firmware_config_for_board(hostcfg::default_host_config());
  fw::apply_derived(fc);
  return fc;
}

TEST(EstimatorReplay, PaperCaptureAgreesWithWhatTheFirmwareReported) {
  LoadedCapture c = load_file("paper_seed1_10s.log");
  auto r = replay_estimator(c, default_firmware_config());
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(c.report.lines.rejected(), 0U);
  EXPECT_EQ(c.report.clock_source, "GMB_EstTime");
  EXPECT_EQ(c.report.clock_offset_us, 0);
  EXPECT_GE(r->steps, 2000U);  // 10 s at 200 Hz
  EXPECT_EQ(r->incomplete_steps, 0U);
  EXPECT_EQ(r->step_time_gaps, 0U);
  EXPECT_EQ(r->aligns, 1U);
  EXPECT_EQ(r->gated, 0U);
  // The same decision as the firmware, fused or not, at every step.
  EXPECT_EQ(r->fused_disagree, 0U);
  // Against the firmware's own GMB_TlmBias: the replay's roll channel uses the 0.0055 deg
  // encoder LSB of GMB_EstEncoders (the firmware integrates eq. 4 at 2 kHz unquantized); on
  // the DTG axes measured 0.90 / 0.44 deg/h RMS over this capture (limits 1.1 and 0.6).
  ASSERT_GT(r->vs_recorded_count, 400U);
  EXPECT_LT(r->vs_recorded_rms_deg_h[1], 1.1);
  EXPECT_LT(r->vs_recorded_rms_deg_h[2], 0.6);
  ASSERT_FALSE(r->states.empty());
  EXPECT_TRUE(r->states.back().aligned);
}

TEST(EstimatorReplay, IsDeterministicAndIndependentOfTheCapturesClock) {
  LoadedCapture a = load_file("paper_seed1_10s.log");
  LoadedCapture b = load_file("paper_seed1_10s.log");
  // candump stamps with the wall clock: the same frames 1.7e9 s later replay the same.
  for (LoadedCapture::Frame& f : b.frames) {
    f.time_us += 1'700'000'000'000'000ULL;
  }
  find_clock_offset(b);
  // The step times are 32-bit: the offset is found modulo 2^32 us (71.6 min), which is all the
  // replay needs (the INS time tags are 20-bit).
  EXPECT_EQ((1'700'000'000'000'000LL - b.report.clock_offset_us) % (1LL << 32), 0);
  const fw::FirmwareConfig fc = default_firmware_config();
  auto ra = replay_estimator(a, fc);
  auto ra2 = replay_estimator(a, fc);
  auto rb = replay_estimator(b, fc);
  ASSERT_TRUE(ra && ra2 && rb);
  EXPECT_EQ(states_csv(ra->states), states_csv(ra2->states));
  EXPECT_EQ(history_csv(ra->states, 0.1), history_csv(rb->states, 0.1));
}

TEST(EstimatorReplay, AnOffsetClockIsFoundFromTheStepTimes) {
  LoadedCapture b = load_file("paper_seed1_10s.log");
  for (LoadedCapture::Frame& f : b.frames) {
    f.time_us += 123'456'789ULL;
  }
  find_clock_offset(b);
  EXPECT_EQ(b.report.clock_offset_us, 123'456'789);
  LoadedCapture a = load_file("paper_seed1_10s.log");
  const fw::FirmwareConfig fc = default_firmware_config();
  auto ra = replay_estimator(a, fc);
  auto rb = replay_estimator(b, fc);
  ASSERT_TRUE(ra && rb);
  EXPECT_EQ(history_csv(ra->states, 0.1), history_csv(rb->states, 0.1));
}

TEST(EstimatorReplay, DamagedCaptureReportsEachBadLineWithItsNumberAndStillConverges) {
  LoadedCapture c = load_file("damaged_paper_4s.log");
  auto r = replay_estimator(c, default_firmware_config());
  ASSERT_TRUE(r) << r.error();
  using capture::LineKind;
  const capture::ReaderStats& s = c.report.lines;
  for (LineKind k : {LineKind::kOverlongLine, LineKind::kTruncatedLine, LineKind::kNotText,
                     LineKind::kBadTimestamp, LineKind::kBadInterface, LineKind::kBadId,
                     LineKind::kBadHex, LineKind::kOddDataDigits, LineKind::kDataTooLong,
                     LineKind::kTimestampBackwards, LineKind::kTimestampJump,
                     LineKind::kRemoteFrame, LineKind::kErrorFrame, LineKind::kCanFdFrame}) {
    EXPECT_EQ(s.of(k), 1U) << capture::to_string(k);
    EXPECT_GT(s.first_line[static_cast<std::size_t>(k)], 0U) << capture::to_string(k);
  }
  EXPECT_EQ(s.first_line[static_cast<std::size_t>(LineKind::kBadHex)], 1006U);
  EXPECT_EQ(c.report.unknown_ids, 2U);  // 0x555 and a 29-bit identifier
  EXPECT_EQ(r->input.ins_rx.bad_crc, 2U);
  EXPECT_EQ(r->input.host_rx.bad_crc, 2U);
  EXPECT_GE(r->incomplete_steps, 1U);  // a step whose GMB_EstIns failed its CRC
  EXPECT_TRUE(r->states.back().aligned);
  EXPECT_LT(r->states.back().bias_sigma_deg_h[1], 15.0);
  // The report names every kind.
  EXPECT_NE(c.report.text().find("bad hex: 1 (first at line 1006)"), std::string::npos)
      << c.report.text();
}

TEST(EstimatorReplay, SomethingThatIsNotACaptureIsAnErrorNotACrash) {
  std::string junk = "this is not a capture\n";
  for (int i = 0; i < 256; ++i) {
    junk.push_back(static_cast<char>(i));
  }
  junk += "\n(1.5) x 1#2\n(0000000001.000000) can0 100#0011223344556677\n";
  LoadedCapture c = load_text(junk);
  auto r = replay_estimator(c, default_firmware_config());
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("no complete estimator step"), std::string::npos) << r.error();
  EXPECT_GT(c.report.lines.rejected(), 0U);
}

TEST(StateHistory, TheFirstDifferenceNamesItsTimeAndSignal) {
  LoadedCapture c = load_file("paper_seed1_10s.log");
  auto r = replay_estimator(c, default_firmware_config());
  ASSERT_TRUE(r);
  const std::string golden = history_csv(r->states, 0.1);
  EXPECT_TRUE(compare_history(golden, golden).same);

  std::vector<StateRecord> changed = r->states;
  // A bias change of 0.01 deg/h from t = 5 s on: more than the 1e-3 deg/h tolerance.
  for (StateRecord& s : changed) {
    if (s.t_s >= 5.0) {
      s.bias_deg_h[2] += 0.01;
    }
  }
  const HistoryDiff d = compare_history(golden, history_csv(changed, 0.1));
  EXPECT_FALSE(d.same);
  EXPECT_NE(d.message.find("t = 5.000 s"), std::string::npos) << d.message;
  EXPECT_NE(d.message.find("bias_z_deg_h"), std::string::npos) << d.message;

  // Below the tolerance: the same.
  for (StateRecord& s : changed) {
    s.bias_deg_h[2] = 0.0;
  }
  std::vector<StateRecord> tiny = r->states;
  for (StateRecord& s : tiny) {
    s.roll_deg += 2e-6;
  }
  EXPECT_TRUE(compare_history(golden, history_csv(tiny, 0.1)).same);

  // A shorter history, a foreign file.
  std::vector<StateRecord> shorter(r->states.begin(), r->states.begin() + 1000);
  const HistoryDiff ds = compare_history(golden, history_csv(shorter, 0.1));
  EXPECT_FALSE(ds.same);
  EXPECT_NE(ds.message.find("rows"), std::string::npos) << ds.message;
  EXPECT_FALSE(compare_history("a,b\n1,2\n", golden).same);
}

TEST(Telemetry, ConvergenceCheckPassesAndFailsOnItsThreshold) {
  LoadedCapture c = load_file("paper_seed1_10s.log");
  const TelemetryResult t = decode_telemetry(c);
  ASSERT_GT(t.rows.size(), 400U);  // 50 Hz for 10 s
  EXPECT_TRUE(check_converged(t, {.max_sigma_deg_h = 15.0}).empty());
  // The sigma of z at 10 s is about 10.4 deg/h: below 15, not below 5.
  const std::vector<std::string> f = check_converged(t, {.max_sigma_deg_h = 5.0});
  ASSERT_FALSE(f.empty());
  EXPECT_NE(f.front().find("bias sigma"), std::string::npos) << f.front();
  EXPECT_FALSE(check_converged(decode_telemetry(load_text("")), {}).empty());
  // The reduction from the prior is checked too: 100x is more than 10 s give.
  const std::vector<std::string> slow =
      check_converged(t, {.max_sigma_deg_h = 1000.0, .min_reduction = 100.0});
  ASSERT_EQ(slow.size(), 2U);
  EXPECT_NE(slow.front().find("100x smaller"), std::string::npos) << slow.front();
  EXPECT_TRUE(check_converged(t, {.max_sigma_deg_h = 120.0, .min_reduction = 1.25}).empty());
  EXPECT_TRUE(check_running(t).empty());
  EXPECT_FALSE(check_running(decode_telemetry(load_text(""))).empty());
  // Cut before alignment (the first second of the capture): not running yet.
  LoadedCapture early = load_file("paper_seed1_10s.log");
  std::erase_if(early.frames,
                [](const LoadedCapture::Frame& fr) { return fr.time_us > 1'000'000; });
  EXPECT_FALSE(check_running(decode_telemetry(early)).empty());
}

TEST(Retime, MovesFrameTimesAndInsTimeTagsTogether) {
  LoadedCapture c = load_file("paper_seed1_10s.log");
  const auto epoch = c.header.number("scenario_epoch_us");
  ASSERT_TRUE(epoch);
  RetimeOptions o;
  o.old_epoch_us = static_cast<std::uint64_t>(*epoch);
  o.new_epoch_us = 987'654'321'000ULL;  // a monotonic clock that has run for 11 days
  o.lead_in_us = o.new_epoch_us - 2'000'000;
  const RetimeResult r = retime(c, o);
  EXPECT_EQ(r.refused, 0U);
  EXPECT_GT(r.dropped, 0U);         // the gimbal's own frames
  EXPECT_EQ(r.retagged, r.frames);  // only INS frames in this capture's gimbal-bound traffic
  LoadedCapture moved = load_text(r.log);
  EXPECT_EQ(moved.report.lines.rejected(), 0U);
  ASSERT_EQ(moved.frames.size(), r.frames);  // the lead-in is an unknown identifier
  EXPECT_EQ(moved.report.unknown_ids, 1U);
  // Through the firmware's receiver: every INS frame accepted, with its validity moved too.
  drivers::can::GimbalReceiver rx_old;
  drivers::can::GimbalReceiver rx_new;
  drivers::can::InsSampleAssembler a_old;
  drivers::can::InsSampleAssembler a_new;
  std::size_t j = 0;
  std::uint64_t samples = 0;
  for (const LoadedCapture::Frame& f : c.frames) {
    if (!is_gimbal_rx_id(f.id)) {
      continue;
    }
    const LoadedCapture::Frame& g = moved.frames[j++];
    ASSERT_EQ(g.id, f.id);
    ASSERT_EQ(g.time_us - f.time_us, o.new_epoch_us - o.old_epoch_us);
    ASSERT_TRUE(
        drivers::can::is_accepted(rx_old.receive(f.id, false, f.data.data(), f.dlc, f.time_us)));
    ASSERT_TRUE(
        drivers::can::is_accepted(rx_new.receive(g.id, false, g.data.data(), g.dlc, g.time_us)));
    drivers::can::InsSample so;
    drivers::can::InsSample sn;
    const bool po = a_old.poll(rx_old, so);
    ASSERT_EQ(po, a_new.poll(rx_new, sn));
    if (po) {
      ++samples;
      ASSERT_EQ(sn.validity_time_us - so.validity_time_us, o.new_epoch_us - o.old_epoch_us);
      ASSERT_EQ(sn.roll_rad, so.roll_rad);
      ASSERT_EQ(sn.heading_rad, so.heading_rad);
      ASSERT_EQ(sn.q_rad_s, so.q_rad_s);
    }
  }
  EXPECT_GT(samples, 1900U);
}

TEST(Recording, ALockStepRecordingReplaysStepForStep) {
  sim::SimConfig config = sim::default_config();
  config.scenario.duration_s = 3.0;
  auto queue = std::make_unique<fw::RecordQueue>();
  std::ostringstream text;
  capture::CaptureRecorder recorder(text, "can0", *queue);
  sim::lockstep::CanRecording rec;
  rec.queue = queue.get();
  rec.after_tick = [&](const sim::lockstep::SimBoard&) { (void)recorder.drain(); };
  auto run = sim::lockstep::run_closed_loop_through_firmware(config, {}, {}, {}, rec);
  ASSERT_TRUE(run) << run.error();
  recorder.stop();
  EXPECT_EQ(recorder.stats().overflows, 0U);
  EXPECT_EQ(recorder.stats().clamped, 0U);
  LoadedCapture c = load_text(text.str());
  EXPECT_EQ(c.report.lines.rejected(), 0U);
  auto r = replay_estimator(c, default_firmware_config());
  ASSERT_TRUE(r) << r.error();
  // Every estimator run of the firmware published one step; the replay took each one.
  EXPECT_EQ(r->steps, run->counters.estimator_runs);
  EXPECT_EQ(r->incomplete_steps, 0U);
  EXPECT_EQ(r->fused_disagree, 0U);
  EXPECT_EQ(r->ins_samples, run->counters.ins_samples);
}

TEST(MotionReplay, ARecordedRoughDriveDisturbsTheLoopAsTheAnalyticMotionDoes) {
  // tests/data/rough_ins_seed3_20s.log: only the INS frames of the "rough" preset, seed 3.
  auto loaded = sim::load_config_file(kData + "/rough_seed3.toml");
  ASSERT_TRUE(loaded) << loaded.error();
  const LoadedCapture c = load_file("rough_ins_seed3_20s.log");
  // Every sample gets its r, although INS_Rates2 comes after the frame that completes it.
  const MotionInput in = motion_input(c);
  ASSERT_EQ(in.rates_rad_s.size(), 4001U);
  for (const auto& w : in.rates_rad_s) {
    ASSERT_TRUE(std::isfinite(w[2]));
  }
  auto r = replay_motion(c, *loaded, 0.0);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->samples, 4001U);
  for (const double rms : r->rate_consistency_rms_deg_s) {
    EXPECT_TRUE(std::isfinite(rms));
  }
  EXPECT_EQ(r->unusable, 0U);
  EXPECT_NEAR(r->duration_s, 20.0, 0.01);
  auto analytic_on = sim::closed_loop::run_closed_loop(*loaded);
  sim::SimConfig off = *loaded;
  off.scenario.bias_estimation = false;
  auto analytic_off = sim::closed_loop::run_closed_loop(off);
  ASSERT_TRUE(analytic_on && analytic_off);
  const sim::closed_loop::RunSummary& a_on = analytic_on->summary;
  const sim::closed_loop::RunSummary& a_off = analytic_off->summary;
  const sim::closed_loop::RunSummary& r_on = r->filter_on.summary;
  const sim::closed_loop::RunSummary& r_off = r->filter_off.summary;
  // Filter off, the drift is the gyro bias through the motion: measured 0.945 against 0.929 deg
  // analytic (1.8 %); the limit 5 %.
  EXPECT_NEAR(r_off.los_drift_total_deg, a_off.los_drift_total_deg,
              0.05 * a_off.los_drift_total_deg);
  // The filter sees the same bias: its error RMS agrees to 0.1 % (measured 0.08 %).
  EXPECT_NEAR(r_on.bias_error_rms_z_deg_h, a_on.bias_error_rms_z_deg_h,
              0.01 * a_on.bias_error_rms_z_deg_h);
  // With the filter the drift stays small (measured 0.079 against 0.055 deg analytic).
  EXPECT_LT(r_on.los_drift_total_deg, 0.2);
  EXPECT_GT(r_off.los_drift_total_deg, 5.0 * r_on.los_drift_total_deg);
}

TEST(MotionReplay, ACaptureWithoutInsIsAnError) {
  LoadedCapture c = load_text("(0000000001.000000) can0 300#0011223344556677\n");
  auto r = replay_motion(c, sim::default_config(), 0.0);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("no usable INS sample"), std::string::npos) << r.error();
}

}  // namespace
}  // namespace gimbal::replay
