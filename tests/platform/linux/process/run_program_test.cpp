#include "gimbal/platform/linux/run_program.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

namespace fs = std::filesystem;
using gimbal::platform::linux_os::ProcessError;
using gimbal::platform::linux_os::run_program;

fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("gimbal_process_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::vector<std::string> read_nul_separated(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream buf;
  buf << f.rdbuf();
  const std::string all = buf.str();
  std::vector<std::string> out;
  std::string cur;
  for (const char c : all) {
    if (c == '\0') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  return out;
}

TEST(RunProgram, ReturnsTheExitStatus) {
  const std::vector<std::string> t{"/bin/true"};
  const std::vector<std::string> f{"/bin/false"};
  const std::vector<std::string> seven{"/bin/sh", "-c", "exit 7"};
  ASSERT_TRUE(run_program(t).has_value());
  EXPECT_EQ(*run_program(t), 0);
  ASSERT_TRUE(run_program(f).has_value());
  EXPECT_EQ(*run_program(f), 1);
  ASSERT_TRUE(run_program(seven).has_value());
  EXPECT_EQ(*run_program(seven), 7);
}

TEST(RunProgram, SearchesPathForANameWithoutSlash) {
  const std::vector<std::string> t{"true"};
  ASSERT_TRUE(run_program(t).has_value()) << run_program(t).error().message;
  EXPECT_EQ(*run_program(t), 0);
}

TEST(RunProgram, ShellMetacharactersReachTheProgramLiterally) {
  const fs::path dir = fresh_dir("literal");
  const fs::path pwned = dir / "PWNED";
  const fs::path out = dir / "argv.bin";
  // What a shell-built command line would have run: "... 'x'; touch PWNED; echo ''".
  const std::string hostile = "x'; touch " + pwned.string() + "; echo '";
  const std::vector<std::string> odd{
      hostile, "$(touch " + pwned.string() + ")", "a b\tc\n", "", "\"q\"", "`id`"};
  std::vector<std::string> args{ARGV_ECHO, out.string()};
  args.insert(args.end(), odd.begin(), odd.end());
  const auto rc = run_program(args);
  ASSERT_TRUE(rc.has_value()) << rc.error().message;
  EXPECT_EQ(*rc, 0);
  EXPECT_FALSE(fs::exists(pwned));
  EXPECT_EQ(read_nul_separated(out), odd);
  fs::remove_all(dir);
}

TEST(RunProgram, RefusesAMissingProgram) {
  const std::vector<std::string> path{"/nonexistent/gimbal-no-such-program"};
  const std::vector<std::string> name{"gimbal-no-such-program-on-path"};
  for (const auto& args : {path, name}) {
    const auto rc = run_program(args);
    ASSERT_FALSE(rc.has_value());
    EXPECT_EQ(rc.error().kind, ProcessError::Kind::kNotFound);
    EXPECT_NE(rc.error().message.find(args.front()), std::string::npos) << rc.error().message;
  }
}

TEST(RunProgram, RefusesAFileThatIsNotExecutable) {
  const fs::path dir = fresh_dir("noexec");
  const fs::path file = dir / "plain.txt";
  std::ofstream(file) << "not a program\n";
  fs::permissions(file, fs::perms::owner_read | fs::perms::owner_write);
  const std::vector<std::string> args{file.string()};
  const auto rc = run_program(args);
  ASSERT_FALSE(rc.has_value());
  EXPECT_EQ(rc.error().kind, ProcessError::Kind::kCannotStart);
  fs::remove_all(dir);
}

TEST(RunProgram, ReportsAChildKilledByASignal) {
  const std::vector<std::string> args{"/bin/sh", "-c", "kill -TERM $$"};
  const auto rc = run_program(args);
  ASSERT_FALSE(rc.has_value());
  EXPECT_EQ(rc.error().kind, ProcessError::Kind::kKilled);
  EXPECT_EQ(rc.error().detail, SIGTERM);
  EXPECT_NE(rc.error().message.find("signal"), std::string::npos) << rc.error().message;
}

TEST(RunProgram, RefusesEmptyArgumentsAndNulBytesWithoutStartingAnything) {
  EXPECT_EQ(run_program({}).error().kind, ProcessError::Kind::kInvalidArgument);
  const std::vector<std::string> empty_name{""};
  EXPECT_EQ(run_program(empty_name).error().kind, ProcessError::Kind::kInvalidArgument);
  const fs::path dir = fresh_dir("nul");
  const fs::path out = dir / "argv.bin";
  const std::vector<std::string> nul{ARGV_ECHO, out.string(), std::string("a\0b", 3)};
  EXPECT_EQ(run_program(nul).error().kind, ProcessError::Kind::kInvalidArgument);
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

}  // namespace
