// The libgpiod 1.6 adapter without GPIO hardware: the errors it must give.
#include "gimbal/platform/linux/gpiod_edge_source.hpp"

#include <gtest/gtest.h>

#include <array>

namespace gimbal::platform::gpiod {
namespace {

TEST(GpiodEdgeSource, MissingChipIsUnavailableAndNamed) {
  GpiodEdgeSource s(GpiodConfig{.lines = {{"gimbal-no-such-chip", 3}, {"gimbal-no-such-chip", 4}}});
  const hal::Status st = s.open();
  ASSERT_FALSE(st.has_value());
  EXPECT_EQ(st.error(), hal::Error::kUnavailable);
  EXPECT_NE(s.message().find("gimbal-no-such-chip"), std::string::npos) << s.message();
  EXPECT_FALSE(s.is_open());
  EXPECT_EQ(s.line_count(), 2);
}

TEST(GpiodEdgeSource, NotOpenReadsAreNotConfigured) {
  GpiodEdgeSource s(GpiodConfig{.lines = {{"gimbal-no-such-chip", 0}}});
  std::array<hal::EdgeEvent, 4> buf{};
  EXPECT_EQ(s.read_events(buf).error(), hal::Error::kNotConfigured);
  EXPECT_EQ(s.read_line(0).error(), hal::Error::kNotConfigured);
  EXPECT_EQ(s.read_line(1).error(), hal::Error::kInvalidArgument);
  EXPECT_EQ(s.overflows(), 0U);
}

TEST(GpiodEdgeSource, NoLinesIsInvalid) {
  GpiodEdgeSource s(GpiodConfig{});
  EXPECT_EQ(s.open().error(), hal::Error::kInvalidArgument);
  EXPECT_FALSE(s.message().empty());
}

}  // namespace
}  // namespace gimbal::platform::gpiod
