// The capture writer: candump -l's exact line format, hal::CanFrame input, refusal of frames
// with no valid log form, and the round trip write -> read.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "gimbal/capture/frame.hpp"
#include "gimbal/capture/reader.hpp"
#include "gimbal/capture/writer.hpp"

namespace gimbal::capture {
namespace {

CaptureFrame data_frame(std::uint64_t t, std::uint32_t id, std::vector<std::uint8_t> bytes) {
  CaptureFrame f;
  f.time_us = t;
  f.iface = "vcan0";
  f.id = id;
  f.dlc = static_cast<std::uint8_t>(bytes.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    f.data[i] = bytes[i];
  }
  return f;
}

TEST(CaptureFormat, WritesCandumpLogLinesExactly) {
  EXPECT_EQ(format_frame(data_frame(1436509052249713ULL, 0x123, {0xDE, 0xAD, 0xBE, 0xEF})),
            "(1436509052.249713) vcan0 123#DEADBEEF");
  // seconds zero-padded to 10 digits (%010lu), micros to 6, standard id to 3 digits
  EXPECT_EQ(format_frame(data_frame(1'000'005, 0x7, {})), "(0000000001.000005) vcan0 007#");
  CaptureFrame ext = data_frame(0, 0x123, {0x01});
  ext.extended = true;
  EXPECT_EQ(format_frame(ext), "(0000000000.000000) vcan0 00000123#01");
  CaptureFrame rtr = data_frame(0, 0x1FFFFFFF, {});
  rtr.extended = true;
  rtr.remote = true;
  EXPECT_EQ(format_frame(rtr), "(0000000000.000000) vcan0 1FFFFFFF#R");
  rtr.dlc = 8;
  rtr.len8_dlc = 0xA;
  EXPECT_EQ(format_frame(rtr), "(0000000000.000000) vcan0 1FFFFFFF#R8_A");
  CaptureFrame err = data_frame(0, 0x80, {0, 0, 0, 0, 0, 0, 0, 0});
  err.error = true;
  EXPECT_EQ(format_frame(err), "(0000000000.000000) vcan0 20000080#0000000000000000");
  CaptureFrame fd = data_frame(0, 0x123, {0xDE, 0xAD});
  fd.fd = true;
  fd.fd_flags = 1;
  EXPECT_EQ(format_frame(fd), "(0000000000.000000) vcan0 123##1DEAD");
  CaptureFrame l8 = data_frame(0, 0x100, {1, 2, 3, 4, 5, 6, 7, 8});
  l8.len8_dlc = 0xF;
  l8.direction = Direction::kTx;
  EXPECT_EQ(format_frame(l8), "(0000000000.000000) vcan0 100#0102030405060708_F T");
}

TEST(CaptureWriter, WritesHalFramesWithTheirReceiveTime) {
  std::ostringstream out;
  CaptureWriter writer(out, "can1");
  hal::CanFrame f;
  f.id = 0x301;
  f.dlc = 8;
  f.data = {0x10, 0x21, 0x32, 0x43, 0x54, 0x65, 0x76, 0x87};
  f.rx_time_ns = 1'700'000'000'123'456'999ULL;  // truncated to the microsecond
  ASSERT_TRUE(writer.write(f));
  hal::CanFrame e;
  e.id = 0x18FEF100;
  e.extended = true;
  e.dlc = 2;
  e.data = {0xAA, 0xBB};
  e.rx_time_ns = 1'700'000'000'200'000'000ULL;
  ASSERT_TRUE(writer.write(e, Direction::kRx));
  EXPECT_EQ(out.str(),
            "(1700000000.123456) can1 301#1021324354657687\n"
            "(1700000000.200000) can1 18FEF100#AABB R\n");
  EXPECT_EQ(writer.written(), 2U);
  EXPECT_EQ(writer.refused(), 0U);
}

TEST(CaptureWriter, RefusesFramesWithNoValidLogForm) {
  std::ostringstream out;
  CaptureWriter writer(out);
  CaptureFrame f = data_frame(0, 0x800, {});  // standard id too large
  EXPECT_FALSE(writer.write(f));
  EXPECT_EQ(writer.last_error(), FormatError::kBadId);
  f = data_frame(0, 0x100, {});
  f.dlc = 9;
  EXPECT_FALSE(writer.write(f));
  EXPECT_EQ(writer.last_error(), FormatError::kBadDlc);
  f = data_frame(0, 0x100, {});
  f.iface = "can 0";
  EXPECT_FALSE(writer.write(f));
  EXPECT_EQ(writer.last_error(), FormatError::kBadIface);
  f.iface = "abcdefghijklmnop";  // 16 characters
  EXPECT_FALSE(writer.write(f));
  EXPECT_EQ(writer.last_error(), FormatError::kBadIface);
  f = data_frame(0, 0x100, {});
  f.remote = true;
  f.error = true;
  EXPECT_FALSE(writer.write(f));
  EXPECT_EQ(writer.last_error(), FormatError::kBadFlags);
  f = data_frame(1'000'000'000'000ULL * 1'000'000ULL, 0x100, {});
  EXPECT_FALSE(writer.write(f));
  EXPECT_EQ(writer.last_error(), FormatError::kTimeTooLarge);
  hal::CanFrame h;
  h.id = 0x2000'0000U;  // beyond 29 bits
  h.extended = true;
  EXPECT_FALSE(writer.write(h));
  EXPECT_EQ(writer.refused(), 7U);
  EXPECT_EQ(writer.written(), 0U);
  EXPECT_TRUE(out.str().empty());
  // a frame without an interface name takes the writer's
  f = data_frame(0, 0x100, {});
  f.iface.clear();
  EXPECT_TRUE(writer.write(f));
  EXPECT_EQ(out.str(), "(0000000000.000000) can0 100#\n");
}

std::vector<CaptureFrame> random_frames(std::uint32_t seed, std::size_t n) {
  std::mt19937 engine(seed);
  auto rng = [&engine] { return static_cast<std::uint32_t>(engine()); };
  std::vector<CaptureFrame> frames;
  std::uint64_t t = 1'797'000'000'000'000ULL;
  const std::vector<std::string> ifaces = {"can0", "vcan0", "can1", "x"};
  for (std::size_t i = 0; i < n; ++i) {
    CaptureFrame f;
    t += rng() % 20000U;
    f.time_us = t;
    f.iface = ifaces[rng() % ifaces.size()];
    const unsigned type = rng() % 10U;
    f.extended = (rng() % 3U) == 0U;
    f.id = f.extended ? rng() & kCanEffMask : rng() & kCanSffMask;
    f.direction = static_cast<Direction>(rng() % 3U);
    if (type == 0) {
      f.remote = true;
      f.dlc = static_cast<std::uint8_t>(rng() % 9U);
    } else if (type == 1) {
      f.error = true;
      f.extended = false;
      f.id = rng() & 0x1FFU;
      f.dlc = 8;
    } else if (type == 2) {
      f.fd = true;
      f.fd_flags = static_cast<std::uint8_t>(rng() % 16U);
      f.dlc = static_cast<std::uint8_t>(rng() % 65U);
    } else {
      f.dlc = static_cast<std::uint8_t>(rng() % 9U);
      if (f.dlc == 8 && (rng() % 4U) == 0U) {
        f.len8_dlc = static_cast<std::uint8_t>(9U + rng() % 7U);
      }
    }
    if (!f.remote) {
      for (std::size_t b = 0; b < f.dlc; ++b) {
        f.data[b] = static_cast<std::uint8_t>(rng());
      }
    }
    frames.push_back(f);
  }
  return frames;
}

TEST(CaptureRoundTrip, EveryFrameReadsBackAsWritten) {
  const auto frames = random_frames(42, 5000);
  std::stringstream io;
  CaptureWriter writer(io);
  for (const auto& f : frames) {
    ASSERT_TRUE(writer.write(f)) << to_string(writer.last_error());
  }
  ReaderOptions options;
  options.max_jump_us = 0;
  CaptureReader reader(io, options);
  std::size_t i = 0;
  while (auto l = reader.next()) {
    ASSERT_LT(i, frames.size());
    ASSERT_TRUE(carries_frame(l->kind)) << "line " << l->line << ": " << to_string(l->kind);
    EXPECT_TRUE(same_frame(l->frame, frames[i]))
        << "line " << l->line << ": " << format_frame(l->frame) << " vs "
        << format_frame(frames[i]);
    const LineKind want = frames[i].remote  ? LineKind::kRemoteFrame
                          : frames[i].error ? LineKind::kErrorFrame
                          : frames[i].fd    ? LineKind::kCanFdFrame
                                            : LineKind::kDataFrame;
    EXPECT_EQ(l->kind, want) << "line " << l->line;
    ++i;
  }
  EXPECT_EQ(i, frames.size());
  EXPECT_EQ(reader.stats().rejected(), 0U);
}

TEST(CaptureRoundTrip, SameFrameSeesEveryField) {
  const CaptureFrame a = data_frame(5, 0x100, {1, 2, 3});
  CaptureFrame b = a;
  EXPECT_TRUE(same_frame(a, b));
  b.data[2] = 4;
  EXPECT_FALSE(same_frame(a, b));
  b = a;
  b.data[3] = 9;  // past dlc: not part of the frame
  EXPECT_TRUE(same_frame(a, b));
  b = a;
  b.time_us = 6;
  EXPECT_FALSE(same_frame(a, b));
  b = a;
  b.direction = Direction::kRx;
  EXPECT_FALSE(same_frame(a, b));
  b = a;
  b.extended = true;
  EXPECT_FALSE(same_frame(a, b));
}

}  // namespace
}  // namespace gimbal::capture
