// parse_command_line: CLI11 parsing with the exit statuses the programs document.
//
// CLI11_PARSE returns CLI11's own codes (105 ValidationError, 106 RequiredError, 109
// ExtrasError, 114 ArgumentMismatch, ...); gimbal-fw, gimbal-sim and gimbal-replay promise 2
// for any bad command line. parse_command_line runs app.parse() and maps the outcome:
//   - parsed: std::nullopt (the caller goes on);
//   - --help, --help-all, --version (CLI::Success and its kin): printed on `out`, returns 0;
//   - any other CLI::ParseError (unknown option, missing value, conversion, a validator,
//     RequiredError, ExcludesError, RequiresError, ...): CLI11's message (app's
//     failure_message, by default "<what>\nRun with --help for more information.") on `err`,
//     returns kExitBadCommandLine (2). CLI::RuntimeError included: a program that wants
//     another status from a callback returns it itself.
// A CLI::ConstructionError is a programmer error thrown while the App is built, before this
// call: it is not caught here. The App is the caller's; nothing else is kept.
#pragma once

#include <iostream>
#include <optional>

#include <CLI/CLI.hpp>

namespace gimbal::platform::linux_os {

/// The documented exit status of every bad command line or config.
inline constexpr int kExitBadCommandLine = 2;

/// Parses argv (argv[0] is the program name) into app; nullopt or the status to exit with.
[[nodiscard]] std::optional<int> parse_command_line(CLI::App& app, int argc,
                                                    const char* const* argv,
                                                    std::ostream& out = std::cout,
                                                    std::ostream& err = std::cerr);

}  // namespace gimbal::platform::linux_os
