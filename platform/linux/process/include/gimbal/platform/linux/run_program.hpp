// run_program: start a program with an argument vector, no shell, and wait for it.
//
// Contract:
// - args[0] is the program: a path when it holds a '/', otherwise a name searched in $PATH as
//   execvp(3) searches it. The path is resolved and checked (exists, a regular file, executable)
//   before posix_spawn, so a missing program is an error even where the spawn's child cannot
//   report its exec's errno (qemu user mode). args (args[0] included) are the new program's argv,
//   byte for byte: no shell ever sees them, so quotes, ';', '$' or spaces in an argument reach
//   the program literally. The child inherits this process's environment, working directory
//   and standard streams.
// - The call blocks until the child ends (waitpid, retried on EINTR) and returns its exit
//   status, 0..255. A status other than 0 is a value, not an error: the caller decides.
// - Errors (ProcessError::kind, with message naming the program and the cause):
//     kInvalidArgument  args empty, an empty program name, or an argument holding a NUL byte
//                       (it would be cut short silently); nothing is started;
//     kNotFound         the program does not exist, or no $PATH entry holds it (ENOENT);
//     kCannotStart      any other failure: not an executable file (EACCES), ENOEXEC, no memory
//                       or processes (detail = errno);
//     kKilled           the child ended on a signal (detail = the signal number);
//     kWaitFailed       waitpid failed, e.g. ECHILD when SIGCHLD is ignored (detail = errno).
// - Thread-safe (no shared state); async-signal handlers are not touched.
// Host Linux only (POSIX spawn.h / sys/wait.h).
#pragma once

#include <expected>
#include <span>
#include <string>

namespace gimbal::platform::linux_os {

struct ProcessError {
  enum class Kind { kInvalidArgument, kNotFound, kCannotStart, kKilled, kWaitFailed };
  Kind kind = Kind::kInvalidArgument;
  int detail = 0;       ///< errno, or the signal number for kKilled
  std::string message;  ///< "cannot start /usr/bin/python3: No such file or directory"
};

/// Runs args[0] with argv = args and waits; the child's exit status or why there is none.
[[nodiscard]] std::expected<int, ProcessError> run_program(std::span<const std::string> args);

}  // namespace gimbal::platform::linux_os
