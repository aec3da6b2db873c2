#include "gimbal/platform/linux/run_program.hpp"

#include <cerrno>
#include <csignal>
#include <cstring>
#include <spawn.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <vector>

extern char**
    environ;  // NOLINT(readability-redundant-declaration): POSIX, not in <unistd.h> everywhere

namespace gimbal::platform::linux_os {

namespace {

std::unexpected<ProcessError> fail(ProcessError::Kind kind, int detail, std::string message) {
  return std::unexpected(
      ProcessError{.kind = kind, .detail = detail, .message = std::move(message)});
}

}  // namespace

std::expected<int, ProcessError> run_program(std::span<const std::string> args) {
  using Kind = ProcessError::Kind;
  if (args.empty() || args.front().empty()) {
    return fail(Kind::kInvalidArgument, EINVAL, "no program to run");
  }
  const std::string& program = args.front();
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (const std::string& a : args) {
    if (a.find('\0') != std::string::npos) {
      return fail(Kind::kInvalidArgument, EINVAL,
                  "cannot start " + program + ": an argument holds a NUL byte");
    }
    argv.push_back(const_cast<char*>(
        a.c_str()));  // NOLINT(cppcoreguidelines-pro-type-const-cast): execve's type
  }
  argv.push_back(nullptr);

  pid_t pid = 0;
  // glibc's posix_spawnp reports the exec's own errno (ENOENT, EACCES) as its return value.
  const int rc = posix_spawnp(&pid, program.c_str(), nullptr, nullptr, argv.data(), environ);
  if (rc != 0) {
    return fail(rc == ENOENT ? Kind::kNotFound : Kind::kCannotStart, rc,
                "cannot start " + program + ": " + std::strerror(rc));
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      const int err = errno;
      return fail(Kind::kWaitFailed, err, "cannot wait for " + program + ": " + std::strerror(err));
    }
  }
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    return fail(
        Kind::kKilled, sig,
        program + " was killed by signal " + std::to_string(sig) + " (" + strsignal(sig) + ")");
  }
  return WEXITSTATUS(status);
}

}  // namespace gimbal::platform::linux_os
