#include "gimbal/platform/linux/command_line.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

namespace {

using gimbal::platform::linux_os::kExitBadCommandLine;
using gimbal::platform::linux_os::parse_command_line;

struct Outcome {
  std::optional<int> status;
  std::string out;
  std::string err;
};

/// An App with one option of each kind CLI11 can refuse, parsed from `args`.
Outcome parse(const std::vector<const char*>& rest) {
  CLI::App app{"test program"};
  app.set_version_flag("--version", "test 1.0");
  int count = 0;
  double ratio = 0.0;
  std::string required;
  bool a = false;
  bool b = false;
  app.add_option("--count", count, "an int");
  app.add_option("--ratio", ratio, "a ratio")->check(CLI::Range(0.0, 1.0));
  app.add_option("--name", required, "required")->required();
  auto* fa = app.add_flag("--a", a, "a");
  app.add_flag("--b", b, "b")->excludes(fa);
  std::vector<const char*> args{"prog"};
  args.insert(args.end(), rest.begin(), rest.end());
  std::ostringstream out;
  std::ostringstream err;
  const auto status = parse_command_line(app, static_cast<int>(args.size()), args.data(), out, err);
  return {status, out.str(), err.str()};
}

TEST(ParseCommandLine, AGoodCommandLineContinues) {
  const auto o = parse({"--name", "x", "--count", "3", "--ratio", "0.5"});
  EXPECT_FALSE(o.status.has_value());
  EXPECT_EQ(o.err, "");
}

TEST(ParseCommandLine, HelpAndVersionAreASuccessPrintedOnOut) {
  const auto help = parse({"--help"});
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("--ratio"), std::string::npos) << help.out;
  EXPECT_EQ(help.err, "");
  const auto version = parse({"--version"});
  EXPECT_EQ(version.status, 0);
  EXPECT_NE(version.out.find("test 1.0"), std::string::npos) << version.out;
}

TEST(ParseCommandLine, EveryKindOfParseErrorIsStatusTwoWithCliMessage) {
  struct Case {
    std::vector<const char*> args;
    const char* message;  // a part of CLI11's message
  };
  const std::vector<Case> cases{
      {{"--name", "x", "--bogus"}, "not expected"},              // Extras 109
      {{"--count", "1"}, "--name is required"},                  // Required 106
      {{"--name", "x", "--count", "abc"}, "Could not convert"},  // Conversion 104
      {{"--name", "x", "--ratio", "2"}, "not in range"},         // Validation 105
      {{"--name", "x", "--a", "--b"}, "excludes"},               // Excludes 108
      {{"--name"}, "--name"},                                    // Mismatch 114
  };
  for (const Case& c : cases) {
    const auto o = parse(c.args);
    ASSERT_TRUE(o.status.has_value()) << c.message;
    EXPECT_EQ(*o.status, kExitBadCommandLine) << c.message;
    EXPECT_EQ(kExitBadCommandLine, 2);
    EXPECT_NE(o.err.find(c.message), std::string::npos) << o.err;
    EXPECT_EQ(o.out, "") << c.message;
  }
}

TEST(ParseCommandLine, ARuntimeErrorFromACallbackIsStatusTwoAndSaysWhy) {
  CLI::App app{"test"};
  app.add_option_function<int>(
      "--n", [](int) { throw CLI::RuntimeError("n refused by its callback", 5); }, "n");
  const std::vector<const char*> args{"prog", "--n", "1"};
  std::ostringstream out;
  std::ostringstream err;
  EXPECT_EQ(parse_command_line(app, 3, args.data(), out, err), kExitBadCommandLine);
  EXPECT_NE(err.str().find("n refused by its callback"), std::string::npos) << err.str();
}

}  // namespace
