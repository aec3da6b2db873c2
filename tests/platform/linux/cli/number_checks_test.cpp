#include "gimbal/platform/linux/number_checks.hpp"

#include <gtest/gtest.h>

#include <string>

namespace {

using gimbal::platform::linux_os::decimal_in;
using gimbal::platform::linux_os::finite_in;
using gimbal::platform::linux_os::finite_positive;

/// "" when the validator accepts `text`, else its message.
std::string check(const CLI::Validator& v, std::string text) { return v(text); }

TEST(NumberChecks, CliElevenOwnChecksLetNanThrough) {
  // Why these validators exist: if this starts failing, CLI11 mended it.
  EXPECT_EQ(check(CLI::PositiveNumber, "nan"), "");
  EXPECT_EQ(check(CLI::Range(1.0, 10.0), "nan"), "");
}

TEST(NumberChecks, FinitePositiveRefusesNanInfinitiesZeroNegativeAndTooLarge) {
  const CLI::Validator v = finite_positive(1e6);
  for (const char* bad : {"nan", "NaN", "-nan", "inf", "-inf", "infinity", "1e400", "0", "-0", "-1",
                          "1e-400", "1000001", "abc", "", "1x"}) {
    EXPECT_NE(check(v, bad), "") << bad;
  }
  for (const char* good : {"1", "0.5", "1e-300", "1e6", "120"}) {
    EXPECT_EQ(check(v, good), "") << good;
  }
  EXPECT_NE(check(v, "nan").find("finite"), std::string::npos);
  EXPECT_NE(check(v, "2e6").find("2e6"), std::string::npos);
}

TEST(NumberChecks, FiniteInKeepsItsClosedBounds) {
  const CLI::Validator v = finite_in(1.0, 1000.0);
  for (const char* bad : {"nan", "inf", "0.999", "1000.5", "-5"}) {
    EXPECT_NE(check(v, bad), "") << bad;
  }
  for (const char* good : {"1", "1000", "5.5"}) {
    EXPECT_EQ(check(v, good), "") << good;
  }
}

TEST(NumberChecks, DecimalInRefusesWhatStrtoullWouldBend) {
  const CLI::Validator v = decimal_in(1, 100000);
  // strtoull reads "-1" as 2^64-1, "010" as 8, "0x10" as 16, and saturates on overflow.
  for (const char* bad : {"-1", "+1", "010", "0x10", "0", "100001", "1.5", "1e3", " 1", "",
                          "18446744073709551616", "99999999999999999999999"}) {
    EXPECT_NE(check(v, bad), "") << bad;
  }
  for (const char* good : {"1", "42", "100000"}) {
    EXPECT_EQ(check(v, good), "") << good;
  }
  const CLI::Validator any = decimal_in(0, UINT64_MAX);
  EXPECT_EQ(check(any, "0"), "");
  EXPECT_EQ(check(any, "18446744073709551615"), "");
  EXPECT_NE(check(any, "18446744073709551616"), "");
}

}  // namespace
