#include "gimbal/platform/linux/command_line.hpp"

namespace gimbal::platform::linux_os {

std::optional<int> parse_command_line(CLI::App& app, int argc, const char* const* argv,
                                      std::ostream& out, std::ostream& err) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    // --help, --help-all, --version: CLI11 prints them (on `out`) and they are a success.
    static_cast<void>(app.exit(e, out, err));
    return 0;
  } catch (const CLI::ParseError& e) {
    // exit() prints app's failure message on `err` unless the error is a RuntimeError, which
    // CLI11 keeps silent; a silent status 2 would say nothing, so that one is printed here.
    if (e.get_name() == "RuntimeError") {
      err << e.what() << "\n";
    } else {
      static_cast<void>(app.exit(e, out, err));
    }
    return kExitBadCommandLine;
  }
  return std::nullopt;
}

}  // namespace gimbal::platform::linux_os
