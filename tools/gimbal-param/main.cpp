// gimbal-param: the parameters of a running gimbal over CAN (docs/tools/gimbal-param.md).
//   gimbal-param [--can IFACE] [--timeout-ms MS] [--attempts N] COMMAND
//     info                     the count and the schema hash
//     list [--values]          every parameter: id, name, type, live/restart, range, default
//                              (value)
//     get NAME...              NAME = value, in the file's unit
//     set NAME=VALUE... [--stage]   checked by the firmware, applied together (Commit) unless
//                              --stage
//     commit | revert | save
//     dump FILE                every value as TOML ("-": standard output)
//     load FILE [--stage]      a dump's [params] set and applied together
// Exit status: 0 done, 1 the gimbal refused (its reason printed), 2 bad input (command line,
// file, unknown name, nan), 3 no answer or no such interface.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "gimbal/config/toml_reader.hpp"
#include "gimbal/platform/linux/command_line.hpp"
#include "gimbal/platform/linux/number_checks.hpp"
#include "param_client.hpp"
#include "param_file.hpp"
#include "socketcan_transport.hpp"

namespace {

namespace param = gimbal::tools::param;
namespace lx = gimbal::platform::linux_os;

constexpr int kExitRefused = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitNoAnswer = 3;

int fail(const param::ParamClient& c, param::ClientError e, const std::string& what) {
  if (e == param::ClientError::kRefused) {
    std::fprintf(stderr, "gimbal-param: %s: refused: %s\n", what.c_str(),
                 param::status_name(c.status()));
    return kExitRefused;
  }
  std::fprintf(stderr, "gimbal-param: %s: %s\n", what.c_str(), param::to_string(e));
  return kExitNoAnswer;
}

/// A number as a user writes it: the whole text, finite or +-inf (a key that allows it), never
/// nan; "true" / "false" for a bool.
std::optional<double> parse_number(const std::string& text) {
  if (text == "true" || text == "false") {
    return text == "true" ? 1.0 : 0.0;
  }
  double v = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || ptr != end || std::isnan(v)) {
    return std::nullopt;
  }
  return v;
}

const char* type_name(std::uint8_t t) { return t == 1 ? "bool" : t == 2 ? "integer" : "real"; }

/// Every id's description (the names a get, set or load needs).
struct Catalogue {
  std::vector<param::ParamDescription> params;
  std::map<std::string, std::size_t> by_name;
  std::uint32_t schema_hash = 0;
};

std::expected<Catalogue, param::ClientError> catalogue(param::ParamClient& c, bool full) {
  const auto info = c.info();
  if (!info) {
    return std::unexpected(info.error());
  }
  Catalogue cat;
  cat.schema_hash = info->schema_hash;
  for (std::uint16_t id = 0; id < info->count; ++id) {
    param::ParamDescription d;
    if (full) {
      auto got = c.describe(id);
      if (!got) {
        return std::unexpected(got.error());
      }
      d = std::move(*got);
    } else {
      auto n = c.name(id);
      if (!n) {
        return std::unexpected(n.error());
      }
      d.id = id;
      d.name = std::move(*n);
    }
    cat.by_name[d.name] = cat.params.size();
    cat.params.push_back(std::move(d));
  }
  return cat;
}

struct Args {
  std::string can = "can0";
  double timeout_ms = 250.0;
  int attempts = 4;
  bool values = false;
  bool stage = false;
  std::vector<std::string> names;
  std::vector<std::string> assignments;
  std::string file;
};

int run_set(param::ParamClient& c, const Catalogue& cat,
            const std::vector<std::pair<std::string, double>>& sets, bool stage) {
  for (const auto& [name, value] : sets) {
    const auto it = cat.by_name.find(name);
    if (it == cat.by_name.end()) {
      std::fprintf(stderr, "gimbal-param: %s: no such parameter (gimbal-param list)\n",
                   name.c_str());
      return kExitBadInput;
    }
  }
  for (const auto& [name, value] : sets) {
    const auto id = cat.params[cat.by_name.at(name)].id;
    if (auto ok = c.set(id, value, false); !ok) {
      const int status = fail(c, ok.error(), name);
      std::fprintf(stderr,
                   "gimbal-param: nothing applied; what was staged before it waits for a "
                   "commit or a revert\n");
      return status;
    }
  }
  if (stage) {
    std::printf("%zu staged (gimbal-param commit applies them)\n", sets.size());
    return 0;
  }
  if (auto ok = c.commit(); !ok) {
    return fail(c, ok.error(), "commit");
  }
  std::printf("%zu applied\n", sets.size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "gimbal-param: the parameters of a running gimbal over CAN "
      "(docs/tools/gimbal-param.md)"};
  Args a;
  app.add_option("--can", a.can, "the SocketCAN interface (default can0)");
  app.add_option("--timeout-ms", a.timeout_ms, "how long an answer may take (default 250)")
      ->check(lx::finite_in(1.0, 60'000.0));
  app.add_option("--attempts", a.attempts,
                 "how often a request is sent without an answer "
                 "(default 4)")
      ->check(CLI::Range(1, 100));
  app.require_subcommand(1);
  app.add_subcommand("info", "the count and the schema hash");
  CLI::App* list = app.add_subcommand("list", "every parameter with its description");
  list->add_flag("--values", a.values, "with each one's value");
  CLI::App* get = app.add_subcommand("get", "values by name");
  get->add_option("NAME", a.names, "parameter names")->required();
  CLI::App* set = app.add_subcommand("set", "NAME=VALUE..., applied together");
  set->add_option("ASSIGNMENT", a.assignments, "NAME=VALUE")->required();
  set->add_flag("--stage", a.stage, "stage only: a later commit applies them");
  app.add_subcommand("commit", "apply what is staged");
  app.add_subcommand("revert", "every parameter back to the config the gimbal started with");
  app.add_subcommand("save", "the running set into the gimbal's store");
  CLI::App* dump = app.add_subcommand("dump", "every value as TOML");
  dump->add_option("FILE", a.file, "where (\"-\": standard output)")->required();
  CLI::App* load = app.add_subcommand("load", "a dump's values, applied together");
  load->add_option("FILE", a.file, "a gimbal-param dump")->required()->check(CLI::ExistingFile);
  load->add_flag("--stage", a.stage, "stage only: a later commit applies them");
  if (auto status = lx::parse_command_line(app, argc, argv)) {
    return *status;
  }

  // Everything a user typed is checked before the bus is opened.
  std::vector<std::pair<std::string, double>> sets;
  for (const std::string& s : a.assignments) {
    const auto eq = s.find('=');
    const auto number = eq == std::string::npos ? std::nullopt : parse_number(s.substr(eq + 1));
    if (eq == std::string::npos || eq == 0 || !number) {
      std::fprintf(stderr, "gimbal-param: set: \"%s\" is not NAME=NUMBER\n", s.c_str());
      return kExitBadInput;
    }
    sets.emplace_back(s.substr(0, eq), *number);
  }
  param::ParamFile file;
  if (app.got_subcommand("load")) {
    auto text = gimbal::config::read_config_text(a.file);
    auto parsed = text
                      ? param::parse_params(*text, a.file)
                      : std::expected<param::ParamFile, std::string>(std::unexpected(text.error()));
    if (!parsed) {
      std::fprintf(stderr, "gimbal-param: %s\n", parsed.error().c_str());
      return kExitBadInput;
    }
    file = std::move(*parsed);
  }

  param::SocketCanTransport transport(a.can,
                                      static_cast<std::uint64_t>(std::llround(a.timeout_ms * 1e6)));
  if (auto err = transport.open()) {
    std::fprintf(stderr, "gimbal-param: %s\n", err->c_str());
    return kExitNoAnswer;
  }
  param::ParamClient c(transport, a.attempts);

  if (app.got_subcommand("info")) {
    const auto i = c.info();
    if (!i) {
      return fail(c, i.error(), "info");
    }
    std::printf("%u parameters, schema %08x\n", i->count, i->schema_hash);
    return 0;
  }
  if (app.got_subcommand("commit") || app.got_subcommand("revert") || app.got_subcommand("save")) {
    const std::string what = app.got_subcommand("commit")   ? "commit"
                             : app.got_subcommand("revert") ? "revert"
                                                            : "save";
    const auto ok = what == "commit" ? c.commit() : what == "revert" ? c.revert() : c.save();
    if (!ok) {
      return fail(c, ok.error(), what);
    }
    std::printf("%s: done\n", what.c_str());
    return 0;
  }
  const bool full = app.got_subcommand("list") || app.got_subcommand("dump");
  auto cat = catalogue(c, full);
  if (!cat) {
    return fail(c, cat.error(), "reading the parameter names");
  }
  if (app.got_subcommand("list")) {
    for (const param::ParamDescription& d : cat->params) {
      std::string line = fmt::format(
          "{:3} {:46} {:7} {:7} [{}, {}] default {}", d.id, d.name, type_name(d.type),
          d.live ? "live" : (d.restart ? "restart" : "-"), d.min, d.max, d.default_value);
      if (a.values) {
        const auto v = c.get(d.id);
        if (!v) {
          return fail(c, v.error(), d.name);
        }
        line += " value " + param::format_value(d.type, *v);
      }
      std::printf("%s\n", line.c_str());
    }
    return 0;
  }
  if (app.got_subcommand("get")) {
    for (const std::string& n : a.names) {
      const auto it = cat->by_name.find(n);
      if (it == cat->by_name.end()) {
        std::fprintf(stderr, "gimbal-param: %s: no such parameter (gimbal-param list)\n",
                     n.c_str());
        return kExitBadInput;
      }
    }
    for (const std::string& n : a.names) {
      const auto v = c.get(cat->params[cat->by_name.at(n)].id);
      if (!v) {
        return fail(c, v.error(), n);
      }
      std::printf("%s = %s\n", n.c_str(), param::format_value(0, *v).c_str());
    }
    return 0;
  }
  if (app.got_subcommand("set")) {
    return run_set(c, *cat, sets, a.stage);
  }
  if (app.got_subcommand("dump")) {
    std::vector<param::ParamValue> values;
    for (const param::ParamDescription& d : cat->params) {
      const auto v = c.get(d.id);
      if (!v) {
        return fail(c, v.error(), d.name);
      }
      values.push_back({d.name, d.type, *v});
    }
    const std::string text = param::dump_params(cat->schema_hash, values);
    if (a.file == "-") {
      std::fputs(text.c_str(), stdout);
      return 0;
    }
    std::FILE* f = std::fopen(a.file.c_str(), "w");
    if (f == nullptr || std::fputs(text.c_str(), f) < 0 || std::fclose(f) != 0) {
      std::fprintf(stderr, "gimbal-param: cannot write %s\n", a.file.c_str());
      return kExitBadInput;
    }
    std::printf("%zu parameters to %s\n", values.size(), a.file.c_str());
    return 0;
  }
  // load
  if (file.has_schema && file.schema_hash != cat->schema_hash) {
    std::fprintf(stderr,
                 "gimbal-param: %s was dumped by schema %08x, the gimbal has %08x: "
                 "loaded by name\n",
                 a.file.c_str(), file.schema_hash, cat->schema_hash);
  }
  std::vector<std::pair<std::string, double>> from_file;
  for (const param::ParamValue& v : file.values) {
    from_file.emplace_back(v.name, v.value);
  }
  return run_set(c, *cat, from_file, a.stage);
}
