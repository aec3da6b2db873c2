#include "gimbal/platform/linux/run_program.hpp"

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <spawn.h>
#include <string_view>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

extern char**
    environ;  // NOLINT(readability-redundant-declaration): POSIX, not in <unistd.h> everywhere

namespace gimbal::platform::linux_os {

namespace {

std::unexpected<ProcessError> fail(ProcessError::Kind kind, int detail, std::string message) {
  return std::unexpected(
      ProcessError{.kind = kind, .detail = detail, .message = std::move(message)});
}

// errno for starting `path` as a program: 0, ENOENT (nothing there), EACCES (not a regular
// file, or no execute permission for this process).
int startable(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    return errno == ENOENT || errno == ENOTDIR ? ENOENT : errno;
  }
  if (!S_ISREG(st.st_mode) || ::access(path.c_str(), X_OK) != 0) {
    return EACCES;
  }
  return 0;
}

// The program's path, resolved before the spawn: a name without '/' searched in $PATH as
// execvp(3) searches it (an empty entry is the working directory; no PATH is confstr's
// default, /bin:/usr/bin), the first executable regular file winning. posix_spawnp would do it,
// but where the spawn's child is a real fork (qemu user mode runs CLONE_VFORK so) its exec
// error never reaches the parent, and a missing program would look like a child exiting 127.
std::expected<std::string, ProcessError> resolve(const std::string& program) {
  using Kind = ProcessError::Kind;
  auto refuse = [&](int err) {
    return fail(err == ENOENT ? Kind::kNotFound : Kind::kCannotStart, err,
                "cannot start " + program + ": " + std::strerror(err));
  };
  if (program.find('/') != std::string::npos) {
    const int err = startable(program);
    if (err != 0) {
      return refuse(err);
    }
    return program;
  }
  const char* env_path = std::getenv("PATH");
  const std::string_view search = env_path != nullptr ? env_path : "/bin:/usr/bin";
  int seen = ENOENT;
  std::size_t begin = 0;
  while (begin <= search.size()) {
    const std::size_t end = std::min(search.find(':', begin), search.size());
    const std::string_view dir = search.substr(begin, end - begin);
    const std::string candidate =
        dir.empty() ? program : std::string(dir) + (dir.back() == '/' ? "" : "/") + program;
    const int err = startable(candidate);
    if (err == 0) {
      return candidate;
    }
    if (err == EACCES) {
      seen = EACCES;  // as execvp: a later match may still run; EACCES if none does
    }
    begin = end + 1;
  }
  return refuse(seen);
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

  const auto path = resolve(program);
  if (!path) {
    return std::unexpected(path.error());
  }
  pid_t pid = 0;
  // glibc's posix_spawn reports the exec's own errno (ENOEXEC, a race with a file removed since
  // resolve) as its return value where the child shares the parent's memory.
  const int rc = posix_spawn(&pid, path->c_str(), nullptr, nullptr, argv.data(), environ);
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
