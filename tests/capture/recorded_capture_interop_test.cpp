// The project's own recordings open in the common readers: python-can 4.1
// (Debian's python3-can under /usr/bin/python3: can.CanutilsLogReader) and can-utils' log2asc
// read the committed captures frame for frame, now that their metadata is in a sidecar
// (capture/metadata.hpp), and a capture the recorder writes with its sidecar. The legacy form
// (`# gimbal:` comment lines in the capture) is checked to fail in python-can, so these tests
// can fail. canplayer (the same parser as log2asc, lib.c) needs a CAN socket: it plays the
// committed capture in tools/vcan/fw-replay.sh. A missing tool skips its test with the reason.
#include <gtest/gtest.h>

#include <array>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gimbal/capture/metadata.hpp"
#include "gimbal/capture/reader.hpp"
#include "gimbal/capture/recorder.hpp"
#include "interop_support.hpp"
#include "python_can_output.hpp"

namespace gimbal::capture {
namespace {

using namespace test;  // NOLINT(google-build-using-namespace): interop_support.hpp
const std::string kData = GIMBAL_TEST_DATA;

std::vector<CaptureFrame> project_frames(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  CaptureReader reader(in);
  std::vector<CaptureFrame> out;
  while (auto line = reader.next()) {
    EXPECT_TRUE(carries_frame(line->kind)) << path << " line " << line->line;
    if (carries_frame(line->kind)) {
      out.push_back(line->frame);
    }
  }
  return out;
}

/// python-can reads `path` (tests/capture/python_can_interop.py read): every frame the same as
/// the project's reader gives, time, id, data and direction.
void expect_python_can_reads(const std::string& path, const std::string& tag) {
  const std::string out = kWork + "/" + tag + ".python.txt";
  ASSERT_EQ(run({kPython, kScript, "read", path, out}), 0) << path;
  const std::vector<CaptureFrame> frames = project_frames(path);
  const std::vector<std::string> got = lines_of(out);
  ASSERT_EQ(got.size(), frames.size()) << path;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto m = test::parse_python_can_line(got[i]);
    ASSERT_TRUE(m) << got[i];
    test::expect_same(*m, frames[i], path + " frame " + std::to_string(i));
  }
}

constexpr std::array kCommitted = {"paper_seed1_10s.log", "rough_ins_seed3_20s.log"};

TEST(RecordedCaptureInterop, PythonCanReadsTheCommittedCapturesFrameForFrame) {
  if (!python_can_available()) {
    GTEST_SKIP() << kPython << " cannot import can (Debian package python3-can)";
  }
  for (const char* name : kCommitted) {
    expect_python_can_reads(kData + "/" + name, name);
    // Their metadata is in the sidecar.
    std::ifstream meta(metadata_path(kData + "/" + name));
    const CaptureMetadata m = read_metadata(meta);
    EXPECT_EQ(m.bad_lines, 0U) << name;
    EXPECT_EQ(m.values.count("scenario_epoch_us"), 1U) << name;
  }
}

/// A 3-frame recording with two metadata comments; `sidecar` nullptr: the legacy form.
std::string record(std::ostream* sidecar) {
  static fw::RecordQueue queue;
  std::ostringstream capture;
  CaptureRecorder rec(capture, "can0", queue, sidecar);
  rec.comment("gimbal: source=test seed=3 clock=monotonic_us");
  for (std::uint32_t i = 0; i < 3; ++i) {
    hal::CanFrame f;
    f.id = 0x100 + i;
    f.dlc = 8;
    f.data[0] = static_cast<std::uint8_t>(i);
    EXPECT_TRUE(
        queue.push({.frame = f,
                    .time_ns = 5'000'000'000ULL + i * 1'000'000ULL,
                    .direction = i == 1 ? fw::FrameDirection::kTx : fw::FrameDirection::kRx}));
  }
  rec.comment("gimbal: scenario_epoch_us=5000000");
  (void)rec.drain();
  rec.stop();
  return capture.str();
}

TEST(RecordedCaptureInterop, PythonCanReadsWhatTheRecorderWritesAndNotTheLegacyForm) {
  if (!python_can_available()) {
    GTEST_SKIP() << kPython << " cannot import can (Debian package python3-can)";
  }
  const std::string path = kWork + "/recorded.log";
  std::ostringstream sidecar;
  std::ofstream(path, std::ios::binary) << record(&sidecar);
  expect_python_can_reads(path, "recorded");
  std::istringstream meta(sidecar.str());
  EXPECT_EQ(read_metadata(meta).values.at("scenario_epoch_us"), "5000000");

  // The legacy form: python-can 4.1 stops on the first comment line (ValueError).
  const std::string legacy = kWork + "/recorded_legacy.log";
  std::ofstream(legacy, std::ios::binary) << record(nullptr);
  EXPECT_NE(run({kPython, kScript, "read", legacy, kWork + "/recorded_legacy.python.txt"}), 0);
}

TEST(RecordedCaptureInterop, CanUtilsLog2ascReadsTheCommittedCaptures) {
  if (kLog2asc.empty()) {
    GTEST_SKIP() << "log2asc not found (Debian package can-utils)";
  }
  for (const char* name : kCommitted) {
    const std::string asc = kWork + "/" + name + ".asc";
    ASSERT_EQ(run({kLog2asc, "-I", kData + "/" + name, "-O", asc, "can0"}), 0) << name;
    // One ASC event line per frame: "<time> 1  <id>  Rx|Tx  d <dlc> <bytes>".
    std::size_t events = 0;
    for (const std::string& l : lines_of(asc)) {
      events +=
          (l.find(" Rx ") != std::string::npos || l.find(" Tx ") != std::string::npos) ? 1U : 0U;
    }
    EXPECT_EQ(events, project_frames(kData + "/" + name).size()) << name;
  }
}

}  // namespace
}  // namespace gimbal::capture
