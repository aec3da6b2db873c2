// gimbal-param's dump format (tools/gimbal-param/param_file.hpp): values read back bit for bit,
// and every malformed file refused with its line.
#include "param_file.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <limits>
#include <string>

#include "same_values.hpp"

namespace gimbal::tools::param {
namespace {

TEST(ParamFile, EveryKindOfValueReadsBackBitForBit) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<ParamValue> values = {
      {"a.real", 0, 0.1}, {"a.tiny", 0, 1e-300}, {"a.whole", 0, 40.0}, {"a.inf", 0, inf},
      {"a.neg", 0, -inf}, {"a.bool", 1, 1.0},    {"a.count", 2, 3.0},  {"b.arr[1]", 0, -2.5e-7}};
  const auto f = parse_params(dump_params(0x4777b5b8U, values), "t.toml");
  ASSERT_TRUE(f.has_value()) << f.error();
  EXPECT_EQ(f->schema_hash, 0x4777b5b8U);
  test::expect_same_values(f->values, values);
  EXPECT_EQ(format_value(0, 40.0), "40.0");
  EXPECT_EQ(format_value(1, 0.0), "false");
  EXPECT_EQ(format_value(2, 3.0), "3");
}

TEST(ParamFile, AMalformedFileIsRefusedNamingWhere) {
  const auto error = [](const char* text) {
    const auto f = parse_params(text, "bad.toml");
    return f ? std::string("accepted") : f.error();
  };
  EXPECT_NE(error("[params]\n\"a\" = \"fast\"\n").find("bad.toml:2: \"a\" must be a number"),
            std::string::npos);
  EXPECT_NE(error("[params]\n\"a\" = nan\n").find("bad.toml:2: \"a\" is nan"), std::string::npos);
  EXPECT_NE(error("speed = 3\n[params]\n").find("bad.toml:1: unknown key \"speed\""),
            std::string::npos);
  EXPECT_NE(error("schema = \"xyz\"\n[params]\n").find("schema must be 8 hex digits"),
            std::string::npos);
  EXPECT_NE(error("schema = \"4777b5b8\"\n").find("no [params] table"), std::string::npos);
  EXPECT_NE(error("[params\n").find("bad.toml"), std::string::npos);
  EXPECT_NE(error("[params]\n\"a\" = [1, 2]\n").find("must be a number or a bool"),
            std::string::npos);
}

}  // namespace
}  // namespace gimbal::tools::param
