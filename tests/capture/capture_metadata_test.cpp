// The capture's metadata sidecar (capture/metadata.hpp): the pairs read back, bad lines
// counted with their number, legacy `# gimbal:` comment lines still read, and the recorder
// writing the sidecar, not comment lines, when it has one (so the capture is candump lines
// only; recorded_capture_interop_test.cpp has python-can read it).
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "gimbal/capture/metadata.hpp"
#include "gimbal/capture/reader.hpp"
#include "gimbal/capture/recorder.hpp"

namespace gimbal::capture {
namespace {

TEST(CaptureMetadata, TheSidecarIsTheCapturePathWithMetaAppended) {
  EXPECT_EQ(metadata_path("tests/data/paper_seed1_10s.log"), "tests/data/paper_seed1_10s.log.meta");
  EXPECT_EQ(metadata_path("run"), "run.meta");
}

TEST(CaptureMetadata, PairsReadBackAndBadLinesAreCountedWithTheirNumber) {
  std::istringstream in(
      "# a comment\n"
      "source=gimbal-sim-lockstep seed=1 clock=sim_us\n"
      "\n"
      "scenario_epoch_us=15500\r\n"
      "this is not a pair\n"
      "true_dtg_bias_deg_h=108.337228,96.848811\n"
      "=empty_key\n"
      "seed=2\n"
      "unterminated=last");
  const CaptureMetadata m = read_metadata(in);
  EXPECT_EQ(m.lines, 9U);
  EXPECT_EQ(m.bad_lines, 2U);
  EXPECT_EQ(m.first_bad_line, 5U);
  EXPECT_EQ(m.values.at("source"), "gimbal-sim-lockstep");
  EXPECT_EQ(m.values.at("scenario_epoch_us"), "15500");
  EXPECT_EQ(m.values.at("true_dtg_bias_deg_h"), "108.337228,96.848811");
  EXPECT_EQ(m.values.at("seed"), "2");  // a later key replaces an earlier one
  EXPECT_EQ(m.values.at("unterminated"), "last");
  EXPECT_EQ(m.values.count("this"), 0U);  // a bad line adds nothing, not even its good pairs
}

TEST(CaptureMetadata, AnOverlongOrBinaryLineIsABadLineAndReadingGoesOn) {
  std::string text = "a=1\n" + std::string(100'000, 'x') + "=y\n";
  text += std::string("b=\x01\x02\n", 5) + "c=3\n";
  std::istringstream in(text);
  const CaptureMetadata m = read_metadata(in);
  EXPECT_EQ(m.lines, 4U);
  EXPECT_EQ(m.bad_lines, 2U);
  EXPECT_EQ(m.first_bad_line, 2U);
  EXPECT_EQ(m.values.at("a"), "1");
  EXPECT_EQ(m.values.at("c"), "3");
  EXPECT_EQ(m.values.size(), 2U);
}

TEST(CaptureMetadata, LegacyHeaderLinesAreStillRead) {
  std::map<std::string, std::string> v;
  EXPECT_TRUE(parse_legacy_header("# gimbal: source=gimbal-fw platform=sim seed=4", v));
  EXPECT_TRUE(parse_legacy_header("#gimbal: scenario_epoch_us=15500", v));
  EXPECT_FALSE(parse_legacy_header("# DROPCOUNT: 3", v));
  EXPECT_FALSE(parse_legacy_header("# gimbal capture", v));
  EXPECT_EQ(v.at("platform"), "sim");
  EXPECT_EQ(v.at("scenario_epoch_us"), "15500");
  EXPECT_EQ(v.size(), 4U);
}

TEST(CaptureMetadata, RecorderCommentsBecomeSidecarLines) {
  EXPECT_EQ(metadata_line("gimbal: a=1 b=2"), "a=1 b=2\n");
  EXPECT_EQ(metadata_line("gimbal capture\nmade here"), "# gimbal capture made here\n");
}

TEST(CaptureMetadata, WithASidecarTheRecorderWritesOnlyFramesIntoTheCapture) {
  static fw::RecordQueue queue;
  std::ostringstream capture;
  std::ostringstream sidecar;
  CaptureRecorder rec(capture, "can0", queue, &sidecar);
  rec.comment("gimbal: source=test seed=3");
  rec.comment("gimbal: scenario_epoch_us=15500");
  hal::CanFrame f;
  f.id = 0x100;
  f.dlc = 8;
  ASSERT_TRUE(
      queue.push({.frame = f, .time_ns = 16'000'000, .direction = fw::FrameDirection::kRx}));
  EXPECT_EQ(rec.drain(), 1U);
  rec.stop();
  EXPECT_EQ(capture.str(), "(0000000000.016000) can0 100#0000000000000000 R\n");
  EXPECT_EQ(sidecar.str(),
            std::string(kMetadataBanner) + "source=test seed=3\nscenario_epoch_us=15500\n");
  std::istringstream in(sidecar.str());
  const CaptureMetadata m = read_metadata(in);
  EXPECT_EQ(m.bad_lines, 0U);
  EXPECT_EQ(m.values.at("seed"), "3");
  EXPECT_EQ(rec.stats().comments, 2U);
}

}  // namespace
}  // namespace gimbal::capture
