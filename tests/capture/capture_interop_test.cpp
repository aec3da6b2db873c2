// Interop of the capture format, frame for frame:
// - python-can (Debian's python3-can, /usr/bin/python3) reads what the project writes, and
//   the project reads what python-can writes (can.io.CanutilsLogReader / CanutilsLogWriter);
// - the project reads what can-utils writes: candump cannot run without a CAN-capable
//   kernel, so a Vector ASC file written here goes through can-utils' asc2log, which prints
//   candump log lines with the same lib.c code as candump; and can-utils' log2asc reads what
//   the project writes (through asc2log back into the project's reader).
// A missing tool skips its test with the reason.
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gimbal/capture/frame.hpp"
#include "gimbal/capture/reader.hpp"
#include "gimbal/capture/writer.hpp"
#include "interop_support.hpp"
#include "python_can_output.hpp"

namespace gimbal::capture {
namespace {

using namespace test;  // NOLINT(google-build-using-namespace): interop_support.hpp

/// A classic-CAN test set: every length, standard and extended ids at their limits, remote
/// requests, directions, a bus error frame; timestamps in the present with odd micros.
std::vector<CaptureFrame> classic_frames() {
  std::vector<CaptureFrame> frames;
  std::uint64_t t = 1'797'073'318'000'001ULL;
  std::uint32_t seed = 7;
  auto next = [&seed] {
    seed = seed * 1103515245U + 12345U;
    return seed >> 8;
  };
  for (int i = 0; i < 120; ++i) {
    CaptureFrame f;
    t += 1 + next() % 5000U;
    f.time_us = t;
    f.iface = "vcan0";
    f.extended = (i % 3) == 1;
    f.id = f.extended ? next() & kCanEffMask : next() & kCanSffMask;
    if (i == 0) {
      f.id = 0x7FF;
      f.extended = false;
    } else if (i == 1) {
      f.id = 0x1FFFFFFF;
    } else if (i == 2) {
      f.id = 0;
    }
    f.dlc = static_cast<std::uint8_t>(i % 9);
    f.remote = (i % 10) == 5;
    for (std::size_t b = 0; b < f.dlc && !f.remote; ++b) {
      f.data[b] = static_cast<std::uint8_t>(next());
    }
    f.direction = (i % 4) == 3 ? Direction::kTx : (i % 4) == 2 ? Direction::kRx : Direction::kNone;
    frames.push_back(f);
  }
  CaptureFrame err;  // error class CAN_ERR_BUSERROR: the one python-can recognises
  err.time_us = t + 10;
  err.iface = "vcan0";
  err.error = true;
  err.id = 0x80;
  err.dlc = 8;
  frames.push_back(err);
  return frames;
}

TEST(CaptureInterop, PythonCanReadsWhatTheProjectWrites) {
  if (!python_can_available()) {
    GTEST_SKIP() << kPython << " cannot import can (Debian package python3-can)";
  }
  const auto frames = classic_frames();
  const std::string log = kWork + "/project_written.log";
  const std::string out = kWork + "/project_written.python.txt";
  {
    std::ofstream f(log);
    CaptureWriter writer(f);
    for (const auto& fr : frames) {
      ASSERT_TRUE(writer.write(fr));
    }
  }
  ASSERT_EQ(run({kPython, kScript, "read", log, out}), 0);
  const auto got = lines_of(out);
  ASSERT_EQ(got.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto m = test::parse_python_can_line(got[i]);
    ASSERT_TRUE(m) << got[i];
    test::expect_same(*m, frames[i], "frame " + std::to_string(i) + ": " + format_frame(frames[i]));
  }
}

TEST(CaptureInterop, ProjectReadsWhatPythonCanWrites) {
  if (!python_can_available()) {
    GTEST_SKIP() << kPython << " cannot import can (Debian package python3-can)";
  }
  const auto frames = classic_frames();
  const std::string spec = kWork + "/python_spec.txt";
  const std::string log = kWork + "/python_written.log";
  {
    std::ofstream s(spec);
    for (const auto& f : frames) {
      s << f.time_us << ' ' << f.id << ' ' << (f.extended ? 1 : 0) << ' ' << (f.remote ? 1 : 0)
        << ' ' << (f.error ? 1 : 0) << ' ' << int{f.dlc} << ' ' << test::data_hex(f) << ' '
        << (f.direction == Direction::kTx ? "T" : "R") << '\n';
    }
  }
  ASSERT_EQ(run({kPython, kScript, "write", spec, log}), 0);
  std::ifstream in(log);
  ASSERT_TRUE(in.good());
  CaptureReader reader(in);
  std::size_t i = 0;
  while (auto l = reader.next()) {
    ASSERT_LT(i, frames.size());
    ASSERT_TRUE(carries_frame(l->kind)) << "line " << l->line << ": " << to_string(l->kind);
    CaptureFrame want = frames[i];
    // What python-can's writer keeps: "%f" seconds, channel, " R"/" T" on every non-error
    // line; a remote request without its length; an error frame as 20000080#<data>.
    want.direction = want.error                         ? Direction::kNone
                     : want.direction == Direction::kTx ? Direction::kTx
                                                        : Direction::kRx;
    if (want.remote) {
      want.dlc = 0;
    }
    EXPECT_TRUE(same_frame(l->frame, want))
        << "line " << l->line << ": read " << format_frame(l->frame) << ", want "
        << format_frame(want);
    ++i;
  }
  EXPECT_EQ(i, frames.size());
  EXPECT_EQ(reader.stats().rejected(), 0U) << reader.stats().report();
}

struct AscFrame {
  std::string asc;        // the ASC event line
  CaptureFrame expected;  // time_us relative to the first frame
};

CaptureFrame expect(std::uint64_t rel_us, const char* iface, std::uint32_t id, bool ext,
                    std::vector<std::uint8_t> data, Direction dir) {
  CaptureFrame f;
  f.time_us = rel_us;
  f.iface = iface;
  f.id = id;
  f.extended = ext;
  f.dlc = static_cast<std::uint8_t>(data.size());
  for (std::size_t i = 0; i < data.size(); ++i) {
    f.data[i] = data[i];
  }
  f.direction = dir;
  return f;
}

/// The ASC events of data/handmade.asc and the frames asc2log makes of them.
std::vector<AscFrame> asc_frames() {
  std::vector<AscFrame> frames;
  frames.push_back(
      {"   0.002367 1  390x            Rx   d 8 17 00 14 00 C0 00 08 00",
       expect(0, "can0", 0x390, true, {0x17, 0, 0x14, 0, 0xC0, 0, 0x08, 0}, Direction::kRx)});
  frames.push_back({"   0.010000 1  123             Tx   d 3 DE AD BE",
                    expect(7633, "can0", 0x123, false, {0xDE, 0xAD, 0xBE}, Direction::kTx)});
  CaptureFrame rtr = expect(17633, "can1", 0x7FF, false, {}, Direction::kRx);
  rtr.remote = true;
  rtr.dlc = 4;
  frames.push_back({"   0.020000 2  7FF             Rx   r 4", rtr});
  CaptureFrame err = expect(27633, "can0", 0x80, false, {0, 0, 0, 0, 0, 0, 0, 0}, Direction::kNone);
  err.error = true;
  frames.push_back({"   0.030000 1  ErrorFrame", err});
  frames.push_back({"   0.040000 1  100             Rx   d 0",
                    expect(37633, "can0", 0x100, false, {}, Direction::kRx)});
  frames.push_back(
      {"   1.500001 1  1FFFFFFFx       Rx   d 8 01 02 03 04 05 06 07 08",
       expect(1497634, "can0", 0x1FFFFFFF, true, {1, 2, 3, 4, 5, 6, 7, 8}, Direction::kRx)});
  // the gimbal's own frames: INS_Attitude1 and a telemetry frame
  frames.push_back({"   1.505000 1  100             Rx   d 8 5A 03 10 27 00 F0 FF 7F",
                    expect(1502633, "can0", 0x100, false,
                           {0x5A, 0x03, 0x10, 0x27, 0x00, 0xF0, 0xFF, 0x7F}, Direction::kRx)});
  frames.push_back(
      {"   1.520000 1  301             Tx   d 8 C4 01 00 00 00 00 00 00",
       expect(1517633, "can0", 0x301, false, {0xC4, 0x01, 0, 0, 0, 0, 0, 0}, Direction::kTx)});
  return frames;
}

/// Reads `log` and compares it frame for frame with `frames`, times relative to the first.
void expect_asc2log_output(const std::string& log, const std::vector<AscFrame>& frames) {
  std::ifstream in(log);
  ASSERT_TRUE(in.good()) << log;
  CaptureReader reader(in);
  std::size_t i = 0;
  std::uint64_t t0 = 0;
  while (auto l = reader.next()) {
    ASSERT_LT(i, frames.size()) << "extra line " << l->line;
    ASSERT_TRUE(carries_frame(l->kind)) << "line " << l->line << ": " << to_string(l->kind);
    if (i == 0) {
      t0 = l->frame.time_us;  // asc2log adds the file's date (or, unparsed, the current time)
    }
    CaptureFrame got = l->frame;
    got.time_us -= t0;
    EXPECT_TRUE(same_frame(got, frames[i].expected))
        << "line " << l->line << ": read " << format_frame(got) << ", want "
        << format_frame(frames[i].expected);
    ++i;
  }
  EXPECT_EQ(i, frames.size());
  EXPECT_EQ(reader.stats().rejected(), 0U) << reader.stats().report();
}

TEST(CaptureInterop, ProjectReadsWhatCanUtilsAsc2logWrites) {
  if (kAsc2log.empty()) {
    GTEST_SKIP() << "asc2log (can-utils) not found at configure time";
  }
  const std::vector<AscFrame> frames = asc_frames();
  const std::string asc = kWork + "/handmade.asc";
  const std::string log = kWork + "/handmade.asc2log.log";
  {
    std::ofstream a(asc);
    a << "date Fri Jul 10 06:17:32 2015\nbase hex  timestamps absolute\n"
         "no internal events logged\n";
    for (const auto& f : frames) {
      a << f.asc << '\n';
    }
  }
  ASSERT_EQ(run({kAsc2log, "-I", asc, "-O", log}), 0);
  expect_asc2log_output(log, frames);
}

// The same conversion, committed (data/handmade.asc2log.log, written by Debian 12's can-utils
// 2020.11 asc2log from data/handmade.asc): checked on machines without can-utils too.
TEST(CaptureInterop, CommittedAsc2logOutputReadsFrameForFrame) {
  expect_asc2log_output(std::string(GIMBAL_CAPTURE_TEST_DIR) + "/data/handmade.asc2log.log",
                        asc_frames());
}

// The ASC text of the test is the committed one: the two tests check the same conversion.
TEST(CaptureInterop, CommittedAscMatchesTheTestFrames) {
  const auto lines = lines_of(std::string(GIMBAL_CAPTURE_TEST_DIR) + "/data/handmade.asc");
  const auto frames = asc_frames();
  ASSERT_EQ(lines.size(), frames.size() + 3U);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(lines[i + 3], frames[i].asc) << "line " << i + 4;
  }
}

TEST(CaptureInterop, CanUtilsLog2ascReadsWhatTheProjectWrites) {
  if (kAsc2log.empty() || kLog2asc.empty()) {
    GTEST_SKIP() << "asc2log/log2asc (can-utils) not found at configure time";
  }
  // log2asc parses each project line with can-utils' own parse_canframe; asc2log turns the
  // ASC back into log lines; the project reads them: the same frames, times relative.
  std::vector<CaptureFrame> frames = classic_frames();
  frames.pop_back();  // log2asc writes an error frame as "ErrorFrame" only (checked above)
  for (auto& f : frames) {
    f.iface = "can0";
  }
  const std::string log = kWork + "/project_for_log2asc.log";
  const std::string asc = kWork + "/project_for_log2asc.asc";
  const std::string back = kWork + "/project_for_log2asc.back.log";
  {
    std::ofstream f(log);
    CaptureWriter writer(f);
    for (const auto& fr : frames) {
      ASSERT_TRUE(writer.write(fr));
    }
  }
  ASSERT_EQ(run({kLog2asc, "-I", log, "-O", asc, "can0"}), 0);
  ASSERT_EQ(run({kAsc2log, "-I", asc, "-O", back}), 0);
  std::ifstream in(back);
  CaptureReader reader(in);
  std::size_t i = 0;
  std::uint64_t t0 = 0;
  while (auto l = reader.next()) {
    ASSERT_LT(i, frames.size());
    ASSERT_TRUE(carries_frame(l->kind)) << "line " << l->line << ": " << to_string(l->kind);
    if (i == 0) {
      t0 = l->frame.time_us;
    }
    CaptureFrame want = frames[i];
    want.time_us -= frames[0].time_us;
    if (want.direction == Direction::kNone) {
      want.direction = Direction::kRx;  // log2asc writes "Rx" for a line without direction
    }
    CaptureFrame got = l->frame;
    got.time_us -= t0;
    EXPECT_EQ(got.time_us, want.time_us) << "line " << l->line;
    EXPECT_EQ(got.id, want.id) << "line " << l->line;
    EXPECT_EQ(got.extended, want.extended) << "line " << l->line;
    EXPECT_EQ(got.remote, want.remote) << "line " << l->line;
    EXPECT_EQ(got.dlc, want.dlc) << "line " << l->line;
    EXPECT_EQ(test::data_hex(got), test::data_hex(want)) << "line " << l->line;
    EXPECT_EQ(got.direction, want.direction) << "line " << l->line;
    ++i;
  }
  EXPECT_EQ(i, frames.size());
  EXPECT_EQ(reader.stats().rejected(), 0U) << reader.stats().report();
}

}  // namespace
}  // namespace gimbal::capture
