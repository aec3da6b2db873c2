// The capture reader: every line kind with its line number, the forms can-utils accepts, the
// time checks, bounded lines and non-text input, and the end-of-run report.
#include <gtest/gtest.h>

#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "gimbal/capture/reader.hpp"

namespace gimbal::capture {
namespace {

struct Seen {
  std::uint64_t line;
  LineKind kind;
};

std::vector<CaptureLine> read_all(const std::string& text, ReaderOptions options = {},
                                  ReaderStats* stats = nullptr) {
  std::istringstream in(text);
  CaptureReader reader(in, options);
  std::vector<CaptureLine> out;
  while (auto l = reader.next()) {
    out.push_back(*l);
  }
  if (stats != nullptr) {
    *stats = reader.stats();
  }
  return out;
}

LineKind kind_of(const std::string& line) {
  CaptureFrame f;
  return parse_line(line, f);
}

TEST(CaptureReader, ReadsCandumpLineFieldByField) {
  const auto lines = read_all("(1436509052.249713) vcan0 123#DEADBEEF\n");
  ASSERT_EQ(lines.size(), 1U);
  const CaptureLine& l = lines[0];
  EXPECT_EQ(l.line, 1U);
  EXPECT_EQ(l.kind, LineKind::kDataFrame);
  EXPECT_EQ(l.frame.time_us, 1436509052249713ULL);
  EXPECT_EQ(l.frame.iface, "vcan0");
  EXPECT_EQ(l.frame.id, 0x123U);
  EXPECT_FALSE(l.frame.extended);
  EXPECT_FALSE(l.frame.remote);
  EXPECT_FALSE(l.frame.error);
  EXPECT_FALSE(l.frame.fd);
  EXPECT_EQ(l.frame.dlc, 4U);
  EXPECT_EQ(l.frame.data[0], 0xDEU);
  EXPECT_EQ(l.frame.data[1], 0xADU);
  EXPECT_EQ(l.frame.data[2], 0xBEU);
  EXPECT_EQ(l.frame.data[3], 0xEFU);
  EXPECT_EQ(l.frame.direction, Direction::kNone);
}

TEST(CaptureReader, EveryRejectionKindWithItsLineNumber) {
  ReaderOptions options;
  options.max_line_length = 80;
  options.max_jump_us = 5'000'000;
  const std::string text =
      "(0000000100.000000) can0 100#0011223344556677\n"  // 1 data
      "\n"                                               // 2 empty
      "# a comment\n"                                    // 3 comment
      "(0000000100.000001) can0 " +
      std::string(100, 'A') +
      "\n"                                                    // 4 over-long
      "(0000000100.000002) can0 100#00\x01\n"                 // 5 not text
      "(0000000100.000003) can0\n"                            // 6 not a capture line
      "(100.5) can0 100#00\n"                                 // 7 bad timestamp
      "(0000000100.000004) averyveryverylongname 100#00\n"    // 8 bad interface
      "(0000000100.000005) can0 1234#00\n"                    // 9 bad identifier
      "(0000000100.000006) can0 100#0G\n"                     // 10 bad hex
      "(0000000100.000007) can0 100#001\n"                    // 11 odd digits
      "(0000000100.000008) can0 100#001122334455667788\n"     // 12 data too long
      "(0000000100.000009) can0 100#R9\n"                     // 13 bad DLC
      "(0000000099.000000) can0 100#00\n"                     // 14 backwards
      "(0000000106.000000) can0 100#00\n"                     // 15 jump over 5 s
      "(0000000100.000010) can0 12345678#R\n"                 // 16 remote (valid)
      "(0000000100.000011) can0 20000004#0004000000000000\n"  // 17 error frame (valid)
      "(0000000100.000012) can0 123##1DEAD\n"                 // 18 CAN FD (valid)
      "(0000000100.000013) can0 100#00";                      // 19 truncated (no newline)
  ReaderStats stats;
  const auto lines = read_all(text, options, &stats);
  const std::vector<LineKind> expected = {LineKind::kDataFrame,     LineKind::kEmpty,
                                          LineKind::kComment,       LineKind::kOverlongLine,
                                          LineKind::kNotText,       LineKind::kNotCaptureLine,
                                          LineKind::kBadTimestamp,  LineKind::kBadInterface,
                                          LineKind::kBadId,         LineKind::kBadHex,
                                          LineKind::kOddDataDigits, LineKind::kDataTooLong,
                                          LineKind::kBadDlc,        LineKind::kTimestampBackwards,
                                          LineKind::kTimestampJump, LineKind::kRemoteFrame,
                                          LineKind::kErrorFrame,    LineKind::kCanFdFrame,
                                          LineKind::kTruncatedLine};
  ASSERT_EQ(lines.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(lines[i].line, i + 1) << "entry " << i;
    EXPECT_EQ(lines[i].kind, expected[i])
        << "line " << i + 1 << ": got " << to_string(lines[i].kind) << ", want "
        << to_string(expected[i]);
    const auto k = static_cast<std::size_t>(expected[i]);
    EXPECT_EQ(stats.count[k], 1U) << to_string(expected[i]);
    EXPECT_EQ(stats.first_line[k], i + 1) << to_string(expected[i]);
  }
  EXPECT_EQ(stats.lines, expected.size());
  EXPECT_EQ(stats.frames(), 4U);
  EXPECT_EQ(stats.rejected(), 13U);
  // A rejected line carries no frame.
  EXPECT_EQ(lines[13].frame.time_us, 0U);
  EXPECT_TRUE(lines[13].frame.iface.empty());
}

TEST(CaptureReader, ReportCountsEachKindWithItsFirstLine) {
  ReaderStats stats;
  read_all(
      "(0000000001.000000) can0 100#00\n"
      "(0000000001.000001) can0 100#0Z\n"
      "(0000000001.000002) can0 100#00\n"
      "(0000000001.000003) can0 100#Z0\n",
      {}, &stats);
  const std::string report = stats.report();
  EXPECT_NE(report.find("4 lines, 2 frames, 2 rejected"), std::string::npos) << report;
  EXPECT_NE(report.find("bad hex: 2 (first at line 2)"), std::string::npos) << report;
  EXPECT_NE(report.find("data frame: 2 (first at line 1)"), std::string::npos) << report;
}

TEST(CaptureReader, AcceptsWhatCanUtilsParseCanframeAccepts) {
  CaptureFrame f;
  // lower-case hex, '.' separators (cansend style), as lib.c's parse_canframe reads them
  ASSERT_EQ(parse_line("(0000000001.000000) can0 1ab#de.ad.be.ef", f), LineKind::kDataFrame);
  EXPECT_EQ(f.id, 0x1ABU);
  EXPECT_EQ(f.dlc, 4U);
  EXPECT_EQ(f.data[3], 0xEFU);
  // zero-length data frame, as asc2log writes it ("100#")
  ASSERT_EQ(parse_line("(0000000001.000000) can0 100#", f), LineKind::kDataFrame);
  EXPECT_EQ(f.dlc, 0U);
  // remote request with a requested length, and with len8_dlc
  ASSERT_EQ(parse_line("(0000000001.000000) can0 123#R5", f), LineKind::kRemoteFrame);
  EXPECT_TRUE(f.remote);
  EXPECT_EQ(f.dlc, 5U);
  ASSERT_EQ(parse_line("(0000000001.000000) can0 123#r8_C", f), LineKind::kRemoteFrame);
  EXPECT_EQ(f.len8_dlc, 0xCU);
  // extended identifier: 8 digits
  ASSERT_EQ(parse_line("(0000000001.000000) can0 1FFFFFFF#01", f), LineKind::kDataFrame);
  EXPECT_TRUE(f.extended);
  EXPECT_EQ(f.id, 0x1FFFFFFFU);
  ASSERT_EQ(parse_line("(0000000001.000000) can0 00000123#01", f), LineKind::kDataFrame);
  EXPECT_TRUE(f.extended);
  EXPECT_EQ(f.id, 0x123U);
  // error frame: CAN_ERR_FLAG in the 8 digits; id is the error class
  ASSERT_EQ(parse_line("(0000000001.000000) can0 20000080#0000000000000000", f),
            LineKind::kErrorFrame);
  EXPECT_TRUE(f.error);
  EXPECT_FALSE(f.extended);
  EXPECT_EQ(f.id, 0x80U);
  EXPECT_EQ(f.dlc, 8U);
  // len8_dlc after 8 data bytes
  ASSERT_EQ(parse_line("(0000000001.000000) can0 100#0102030405060708_F", f), LineKind::kDataFrame);
  EXPECT_EQ(f.dlc, 8U);
  EXPECT_EQ(f.len8_dlc, 0xFU);
  // CAN FD: flags nibble, then up to 64 bytes
  ASSERT_EQ(parse_line("(0000000001.000000) can0 123##3" + std::string(128, 'A'), f),
            LineKind::kCanFdFrame);
  EXPECT_TRUE(f.fd);
  EXPECT_EQ(f.fd_flags, 3U);
  EXPECT_EQ(f.dlc, 64U);
  // direction suffix (candump -x, asc2log, python-can), python-can's unpadded seconds, runs
  // of blanks (candump pads interface names to the longest one), CR LF line ends
  ASSERT_EQ(parse_line("(0.000001)   can1  7FF#00 T\r", f), LineKind::kDataFrame);
  EXPECT_EQ(f.time_us, 1U);
  EXPECT_EQ(f.iface, "can1");
  EXPECT_EQ(f.direction, Direction::kTx);
  ASSERT_EQ(parse_line("(0000000001.000000) can0 7FF#00 R", f), LineKind::kDataFrame);
  EXPECT_EQ(f.direction, Direction::kRx);
}

TEST(CaptureReader, RejectsMalformedFrameFields) {
  EXPECT_EQ(kind_of("(0000000001.000000) can0 800#00"), LineKind::kBadId);  // above 0x7FF
  EXPECT_EQ(kind_of("(0000000001.000000) can0 12#00"), LineKind::kBadId);
  EXPECT_EQ(kind_of("(0000000001.000000) can0 1G3#00"), LineKind::kBadId);
  EXPECT_EQ(kind_of("(0000000001.000000) can0 80000123#00"), LineKind::kBadId);  // EFF bit
  EXPECT_EQ(kind_of("(0000000001.000000) can0 40000123#00"), LineKind::kBadId);  // RTR bit
  EXPECT_EQ(kind_of("(0000000001.000000) can0 123"), LineKind::kNotCaptureLine);
  EXPECT_EQ(kind_of("(0000000001.000000) can0 123#00 X"), LineKind::kNotCaptureLine);
  EXPECT_EQ(kind_of("(0000000001.000000) can0 123#00 R extra"), LineKind::kNotCaptureLine);
  EXPECT_EQ(kind_of("(0000000001.000000) can0 20000080#R"), LineKind::kNotCaptureLine);
  EXPECT_EQ(kind_of("(1.00000) can0 123#00"), LineKind::kBadTimestamp);    // 5 digits
  EXPECT_EQ(kind_of("(1.0000000) can0 123#00"), LineKind::kBadTimestamp);  // 7 digits
  EXPECT_EQ(kind_of("(-1.000000) can0 123#00"), LineKind::kBadTimestamp);
  EXPECT_EQ(kind_of("(1234567890123.000000) can0 123#00"), LineKind::kBadTimestamp);
  EXPECT_EQ(kind_of("(1.000000 can0 123#00"), LineKind::kBadTimestamp);
  EXPECT_EQ(kind_of("(.000000) can0 123#00"), LineKind::kBadTimestamp);
  EXPECT_EQ(kind_of("(0000000001.000000) can0 123#0011_9"), LineKind::kBadDlc);  // not 8 bytes
  EXPECT_EQ(kind_of("(0000000001.000000) can0 123#0011223344556677_8"), LineKind::kBadDlc);
  EXPECT_EQ(kind_of("(0000000001.000000) can0 123#0011223344556677_9X"), LineKind::kBadDlc);
  EXPECT_EQ(kind_of("(0000000001.000000) can0 123#R7_9"), LineKind::kBadDlc);
  EXPECT_EQ(kind_of("(0000000001.000000) can0 123#RX"), LineKind::kBadDlc);
  EXPECT_EQ(kind_of("(0000000001.000000) can0 123##"), LineKind::kBadHex);  // no FD flags
  EXPECT_EQ(kind_of("(0000000001.000000) can0 123##1" + std::string(130, '0')),
            LineKind::kDataTooLong);
  EXPECT_EQ(kind_of("(0000000001.000000) can0 123#0."), LineKind::kOddDataDigits);
  EXPECT_EQ(kind_of("(0000000001.000000) can0 123#.."), LineKind::kBadHex);
  EXPECT_EQ(kind_of(" (0000000001.000000) can0 123#00"), LineKind::kComment);  // as canplayer
  EXPECT_EQ(kind_of("DROPCOUNT: dropped 3 CAN frames on 'can0' socket (total drops 3)"),
            LineKind::kComment);
  EXPECT_EQ(kind_of(" \t \r"), LineKind::kEmpty);
  EXPECT_EQ(kind_of(std::string("(0000000001.000000) can0 123#00\0", 32)), LineKind::kNotText);
  EXPECT_EQ(kind_of("(0000000001.000000) can0 123#00\xC3\xA9"), LineKind::kNotText);
}

TEST(CaptureReader, TimeChecksUseTheLastAcceptedFrame) {
  ReaderOptions options;
  options.max_jump_us = 1000;
  const auto lines = read_all(
      "(0000000010.000000) can0 100#00\n"      // 1 accepted
      "(0000000010.000000) can0 100#01\n"      // 2 equal time: accepted
      "(0000000009.999999) can0 100#02\n"      // 3 backwards
      "(0000000010.001000) can0 100#03\n"      // 4 +1000 us: accepted (limit inclusive)
      "(0000000010.002001) can0 100#04\n"      // 5 +1001 us: jump
      "(0000000010.002000) can0 100#05\n"      // 6 +1000 us from line 4: accepted
      "(0000000010.001999) can0 12345678#R\n"  // 7 remote frames are timed too
      "(0000000010.001999) can0 1x0#00\n",     // 8 bad line: no time check
      options);
  ASSERT_EQ(lines.size(), 8U);
  EXPECT_EQ(lines[0].kind, LineKind::kDataFrame);
  EXPECT_EQ(lines[1].kind, LineKind::kDataFrame);
  EXPECT_EQ(lines[2].kind, LineKind::kTimestampBackwards);
  EXPECT_EQ(lines[3].kind, LineKind::kDataFrame);
  EXPECT_EQ(lines[4].kind, LineKind::kTimestampJump);
  EXPECT_EQ(lines[5].kind, LineKind::kDataFrame);
  EXPECT_EQ(lines[6].kind, LineKind::kTimestampBackwards);
  EXPECT_EQ(lines[7].kind, LineKind::kBadId);
}

TEST(CaptureReader, JumpCheckOffWithZero) {
  ReaderOptions options;
  options.max_jump_us = 0;
  const auto lines = read_all(
      "(0000000010.000000) can0 100#00\n"
      "(0000100010.000000) can0 100#00\n",
      options);
  ASSERT_EQ(lines.size(), 2U);
  EXPECT_EQ(lines[1].kind, LineKind::kDataFrame);
}

TEST(CaptureReader, OverlongLineIsSkippedToItsNewlineAndReadingResumes) {
  ReaderOptions options;
  options.max_line_length = 64;
  const std::string text = "(0000000001.000000) can0 100#" + std::string(100000, '0') +
                           "\n(0000000001.000001) can0 101#01\n";
  const auto lines = read_all(text, options);
  ASSERT_EQ(lines.size(), 2U);
  EXPECT_EQ(lines[0].kind, LineKind::kOverlongLine);
  EXPECT_EQ(lines[1].line, 2U);
  EXPECT_EQ(lines[1].kind, LineKind::kDataFrame);
  EXPECT_EQ(lines[1].frame.id, 0x101U);
  // exactly max_line_length characters is not over-long
  const std::string exact = "(0000000001.000000) can0 100#" + std::string(34, '0') + "\n";
  ASSERT_EQ(exact.size() - 1, 63U);
  EXPECT_EQ(read_all(exact, options)[0].kind, LineKind::kDataTooLong);
}

TEST(CaptureReader, BinaryInputIsClassifiedNotParsed) {
  std::string bytes;
  for (int i = 0; i < 4096; ++i) {
    bytes.push_back(static_cast<char>((i * 131 + 7) & 0xFF));
  }
  ReaderStats stats;
  const auto lines = read_all(bytes, {}, &stats);
  EXPECT_FALSE(lines.empty());
  EXPECT_EQ(stats.frames(), 0U);
  EXPECT_EQ(stats.lines, lines.size());
  EXPECT_GT(stats.of(LineKind::kNotText), 0U);
}

TEST(CaptureReader, NextDataFrameSkipsAndCountsTheRest) {
  std::istringstream in(
      "# header\n"
      "(0000000001.000000) can0 123#R\n"
      "(0000000001.000001) can0 100#0102\n"
      "bad\n");
  CaptureReader reader(in);
  const auto f = reader.next_data_frame();
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->line, 3U);
  EXPECT_EQ(f->frame.id, 0x100U);
  EXPECT_FALSE(reader.next_data_frame().has_value());
  EXPECT_EQ(reader.stats().of(LineKind::kComment), 2U);
  EXPECT_EQ(reader.stats().of(LineKind::kRemoteFrame), 1U);
  EXPECT_EQ(reader.stats().lines, 4U);
}

TEST(CaptureReader, EmptyInputHasNoLines) {
  ReaderStats stats;
  EXPECT_TRUE(read_all("", {}, &stats).empty());
  EXPECT_EQ(stats.lines, 0U);
}

}  // namespace
}  // namespace gimbal::capture
