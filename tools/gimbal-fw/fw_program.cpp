#include "fw_program.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <fmt/format.h>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include "gimbal/platform/linux/command_line.hpp"
#include "gimbal/platform/linux/monotonic_clock.hpp"
#include "gimbal/platform/linux/number_checks.hpp"
#include "gimbal/platform/linux/realtime.hpp"

namespace gimbal::app {

namespace {

namespace lx = platform::linux_os;

constexpr double kMaxDurationS = 366.0 * 86400.0;

std::atomic<bool> g_stop{false};
/// CLOCK_MONOTONIC when the stop was asked for (a signal, or the duration's end), for the
/// report's stop latency. clock_gettime is async-signal-safe.
std::atomic<std::uint64_t> g_stop_asked_ns{0};
void on_signal(int /*sig*/) {
  if (!g_stop.exchange(true)) {
    g_stop_asked_ns.store(lx::monotonic_ns());
  }
}

/// The stop's latency: from the request (or the duration's end) to the loop's exit, in s.
double stop_latency_s(std::uint64_t exit_ns) {
  const std::uint64_t asked = g_stop_asked_ns.load();
  return asked != 0 && exit_ns >= asked ? static_cast<double>(exit_ns - asked) * 1e-9 : 0.0;
}

double us(double ns) { return ns * 1e-3; }

nlohmann::json timing_json(const fw::TimingStats& t) {
  return {{"count", t.count},
          {"min_us", us(static_cast<double>(t.count > 0 ? t.min_ns : 0))},
          {"mean_us", us(t.mean_ns())},
          {"p50_us", us(static_cast<double>(t.percentile_ns(50.0)))},
          {"p99_us", us(static_cast<double>(t.percentile_ns(99.0)))},
          {"max_us", us(static_cast<double>(t.max_ns))}};
}

/// What the process reports at the end.
nlohmann::json report(const fw::Firmware& f, std::uint64_t ticks) {
  const fw::Scheduler& s = f.scheduler();
  const est::AttitudeBiasEkf& ekf = f.estimator().ekf();
  const fw::FirmwareCounters& c = f.counters();
  const fw::HealthCounters& h = f.health().counters();
  nlohmann::json j;
  j["ticks"] = ticks;
  j["mode"] = fw::to_string(f.mode());
  j["aligned"] = f.aligned();
  j["last_transition"] = fw::to_string(f.modes().last_reason());
  const char* fatal = f.health().reactions().fatal_reason;
  j["fatal_reason"] = fatal != nullptr ? fatal : "";
  j["timing"] = {{"lateness", timing_json(s.lateness())},
                 {"inner_exec", timing_json(s.task_exec(fw::Firmware::kInnerTask))},
                 {"estimator_exec", timing_json(s.task_exec(fw::Firmware::kEstimatorTask))},
                 {"telemetry_exec", timing_json(s.task_exec(fw::Firmware::kTelemetryTask))},
                 {"health_exec", timing_json(s.task_exec(fw::Firmware::kHealthTask))},
                 {"overruns", s.counters().overruns},
                 {"skipped_ticks", s.counters().skipped_ticks},
                 {"max_consecutive_overruns", s.counters().max_consecutive_overruns},
                 {"stalls", s.counters().stalls},
                 {"late_task_runs", s.counters().late_task_runs},
                 {"fatal_overrun", s.fatal_overrun()}};
  const est::Vec3 b = ekf.bias_rad_s() / est::units::kDegPerHour;
  const est::Vec3 bs = ekf.bias_sigma_rad_s() / est::units::kDegPerHour;
  j["estimator"] = {
      {"bias_deg_h", {b.x(), b.y(), b.z()}},         {"bias_sigma_deg_h", {bs.x(), bs.y(), bs.z()}},
      {"fused", f.estimator().counters().fused},     {"gated", f.estimator().counters().gated},
      {"too_old", f.estimator().counters().too_old}, {"aligns", c.aligns}};
  const drivers::can::RxCounters& rx = f.receiver().counters();
  j["can"] = {{"frames_read", c.can_frames_read}, {"tx_frames", c.tx_frames},
              {"tx_failures", c.tx_failures},     {"ins_samples", c.ins_samples},
              {"rx_rejected", rx.rejected()},     {"rx_stale", rx.stale},
              {"rx_future", rx.future},           {"rx_counter_jumps", rx.counter_jump},
              {"rx_frames_lost", rx.frames_lost}, {"ins_unusable", c.ins_unusable}};
  nlohmann::json health = nlohmann::json::object();
  fw::for_each_counter(h, [&](const char* name, std::uint32_t v) { health[name] = v; });
  j["health"] = health;
  j["firmware"] = {{"inner_runs", c.inner_runs},
                   {"estimator_runs", c.estimator_runs},
                   {"telemetry_runs", c.telemetry_runs},
                   {"health_runs", c.health_runs},
                   {"can_budget_exhausted", c.can_budget_exhausted},
                   {"ins_queue_overflows", c.ins_queue_overflows},
                   {"commands_accepted", c.commands_accepted},
                   {"commands_rejected", c.commands_rejected},
                   {"bias_resets", c.bias_resets},
                   {"driver_restarts", c.driver_restarts},
                   {"can_recoveries", c.can_recoveries},
                   {"torque_failures", c.torque_failures},
                   {"dtg_held_ticks", c.dtg_held_ticks},
                   {"encoder_held_ticks", c.encoder_held_ticks},
                   {"stabilizer_bad_input", c.stabilizer_bad_input},
                   {"tune_runs", c.tune_runs},
                   {"tune_aborts", c.tune_aborts},
                   {"last_tune_abort", fw::to_string(f.tuning().last_abort())},
                   {"param_apply_failures", c.param_apply_failures}};
  const fw::ParamServiceCounters& pc = f.params().counters();
  j["params"] = {
      {"store", fw::to_string(f.store_status())},
      {"store_key", std::string(f.store_key())},
      {"store_keys_loaded", f.store_keys_loaded()},
      {"sets_accepted", pc.sets_accepted},
      {"applied", pc.applied},
      {"refused", pc.refused_unknown_id + pc.refused_wrong_type + pc.refused_out_of_range +
                      pc.refused_unsafe_mode + pc.refused_by_rules},
      {"dropped_at_apply", pc.dropped_at_apply}};
  const fw::ParamLinkCounters& lc = f.param_link().counters();
  j["param_requests"] = {{"requests", lc.requests},
                         {"refused_frames", lc.refused_frames},
                         {"dropped", lc.dropped},
                         {"bad_requests", lc.bad_requests},
                         {"answered", lc.answered},
                         {"saves", lc.saves},
                         {"refusals_unanswered", lc.refusals_unanswered}};
  const fw::WarmStartCounters& wc = f.warm_start();
  const est::Vec3 bias_sigma = f.estimator().ekf().bias_sigma_rad_s() / est::units::kDegPerHour;
  j["warm_start"] = {{"bias_store", fw::to_string(f.bias_store_status())},
                     {"prior_used", wc.prior_used},
                     {"warm_axes", wc.warm_axes},
                     {"prior_rejected", f.estimator().counters().warm_prior_rejected},
                     {"no_time", wc.no_time},
                     {"missed", wc.missed},
                     {"saves", wc.saves},
                     {"save_failures", wc.save_failures},
                     {"bias_sigma_deg_h", {bias_sigma.x(), bias_sigma.y(), bias_sigma.z()}}};
  const fw::TemperatureFit& tf = f.temperature_model().current_fit();
  j["temperature_model"] = {{"applied", tf.active},
                            {"slope_deg_h_per_k",
                             {tf.slope_rad_s_per_k.x() / est::units::kDegPerHour,
                              tf.slope_rad_s_per_k.y() / est::units::kDegPerHour}},
                            {"span_k", tf.span_k},
                            {"bins_used", tf.bins_used},
                            {"observations", wc.model_observations}};
  return j;
}

void print_report(const nlohmann::json& j) {
  const auto& t = j["timing"];
  auto line = [](const char* name, const nlohmann::json& x) {
    std::printf("  %-15s mean %8.2f us  p99 %8.2f us  max %8.2f us\n", name,
                x["mean_us"].get<double>(), x["p99_us"].get<double>(), x["max_us"].get<double>());
  };
  std::printf("gimbal-fw: %llu ticks, mode %s (%s), aligned %s\n",
              j["ticks"].get<unsigned long long>(), j["mode"].get<std::string>().c_str(),
              j["last_transition"].get<std::string>().c_str(),
              j["aligned"].get<bool>() ? "yes" : "no");
  if (!j["fatal_reason"].get<std::string>().empty()) {
    std::printf("  fatal: %s\n", j["fatal_reason"].get<std::string>().c_str());
  }
  line("wake lateness", t["lateness"]);
  line("inner task", t["inner_exec"]);
  line("estimator task", t["estimator_exec"]);
  std::printf("  overruns %llu, skipped ticks %llu\n", t["overruns"].get<unsigned long long>(),
              t["skipped_ticks"].get<unsigned long long>());
  const auto& e = j["estimator"];
  std::printf("  bias estimate [deg/h] x %.2f y %.2f z %.2f (sigma y %.2f z %.2f)\n",
              e["bias_deg_h"][0].get<double>(), e["bias_deg_h"][1].get<double>(),
              e["bias_deg_h"][2].get<double>(), e["bias_sigma_deg_h"][1].get<double>(),
              e["bias_sigma_deg_h"][2].get<double>());
  std::printf("  INS fused %llu, gated %llu, too old %llu; alignments %llu; INS samples %llu\n",
              e["fused"].get<unsigned long long>(), e["gated"].get<unsigned long long>(),
              e["too_old"].get<unsigned long long>(), e["aligns"].get<unsigned long long>(),
              j["can"]["ins_samples"].get<unsigned long long>());
  const auto& fj = j["firmware"];
  std::printf(
      "  commands accepted %llu, rejected %llu; tuning runs %llu, aborted %llu (last: %s)\n",
      fj["commands_accepted"].get<unsigned long long>(),
      fj["commands_rejected"].get<unsigned long long>(), fj["tune_runs"].get<unsigned long long>(),
      fj["tune_aborts"].get<unsigned long long>(),
      fj["last_tune_abort"].get<std::string>().c_str());
  const auto& pj = j["params"];
  std::printf(
      "  parameters: store %s%s%s, %llu keys loaded; sets accepted %llu, applied %llu, "
      "refused %llu\n",
      pj["store"].get<std::string>().c_str(),
      pj["store_key"].get<std::string>().empty() ? "" : " at ",
      pj["store_key"].get<std::string>().c_str(), pj["store_keys_loaded"].get<unsigned long long>(),
      pj["sets_accepted"].get<unsigned long long>(), pj["applied"].get<unsigned long long>(),
      pj["refused"].get<unsigned long long>());
  const auto& rj = j["param_requests"];
  std::printf(
      "  GMB_ParamReq: %llu requests, %llu answered; refused frames %llu (%llu not answered), "
      "dropped %llu, bad requests %llu\n",
      rj["requests"].get<unsigned long long>(), rj["answered"].get<unsigned long long>(),
      rj["refused_frames"].get<unsigned long long>(),
      rj["refusals_unanswered"].get<unsigned long long>(), rj["dropped"].get<unsigned long long>(),
      rj["bad_requests"].get<unsigned long long>());
  const auto& wj = j["warm_start"];
  std::printf(
      "  warm start: bias store %s; prior %s (%u axes, rejected %llu); bias records saved %llu, "
      "failed %llu\n",
      wj["bias_store"].get<std::string>().c_str(),
      wj["prior_used"].get<bool>() ? "used"
      : wj["no_time"].get<bool>()  ? "not used (no wall-clock time)"
      : wj["missed"].get<bool>()   ? "not used (aligned before a DTG sample)"
                                   : "none",
      wj["warm_axes"].get<unsigned>(), wj["prior_rejected"].get<unsigned long long>(),
      wj["saves"].get<unsigned long long>(), wj["save_failures"].get<unsigned long long>());
  const auto& tj = j["temperature_model"];
  std::printf(
      "  DTG temperature model: %s (slope y %.2f z %.2f deg/h/K over %.1f K, %u bins); %llu "
      "observations this run\n",
      tj["applied"].get<bool>() ? "applied" : "not applied",
      tj["slope_deg_h_per_k"][0].get<double>(), tj["slope_deg_h_per_k"][1].get<double>(),
      tj["span_k"].get<double>(), tj["bins_used"].get<unsigned>(),
      tj["observations"].get<unsigned long long>());
  const auto& cj = j["can"];
  std::printf(
      "  CAN rx: %.0f frames, rejected %.0f (stale %.0f, future %.0f, counter jumps %.0f), "
      "lost %.0f\n",
      cj["frames_read"].get<double>(), cj["rx_rejected"].get<double>(),
      cj["rx_stale"].get<double>(), cj["rx_future"].get<double>(),
      cj["rx_counter_jumps"].get<double>(), cj["rx_frames_lost"].get<double>());
  // Every health counter that is not zero, on as few lines as fit.
  std::string health;
  for (const auto& [name, value] : j["health"].items()) {
    if (value.get<unsigned long long>() == 0) {
      continue;
    }
    const std::string item = fmt::format("{} {}", name, value.get<unsigned long long>());
    if (!health.empty() && health.size() - health.rfind('\n') + item.size() > 90) {
      health += "\n   ";
    }
    health += " " + item;
  }
  std::printf("  health counters:%s\n", health.empty() ? " all zero" : health.c_str());
  std::printf("  stop: %.1f ms after it was asked for\n", j["stop_latency_s"].get<double>() * 1e3);
  if (j.contains("truth")) {
    std::printf("  true DTG bias [deg/h] y %.2f z %.2f: error y %.2f z %.2f\n",
                j["truth"]["dtg_bias_deg_h"][0].get<double>(),
                j["truth"]["dtg_bias_deg_h"][1].get<double>(),
                j["truth"]["bias_error_deg_h"][0].get<double>(),
                j["truth"]["bias_error_deg_h"][1].get<double>());
  }
}

}  // namespace

bool RunEnd::reached(std::uint64_t now_ns) const {
  if (g_stop.load()) {
    return true;
  }
  if (stop_at_ns != 0 && now_ns >= stop_at_ns) {
    std::uint64_t none = 0;
    (void)g_stop_asked_ns.compare_exchange_strong(none, stop_at_ns);
    return true;
  }
  return false;
}

std::optional<lx::FileSlots> open_param_store(const Options& o) {
  if (o.param_store.empty()) {
    return std::nullopt;
  }
  return std::optional<lx::FileSlots>(std::in_place, o.param_store, fw::Firmware::kStoreSlotBytes);
}

std::optional<lx::FileSlots> open_bias_store(const Options& o) {
  if (o.param_store.empty()) {
    return std::nullopt;
  }
  return std::optional<lx::FileSlots>(std::in_place, o.param_store, fw::Firmware::kStoreSlotBytes,
                                      "bias");
}

StoreWriter::StoreWriter(fw::Firmware& f) : f_(f), thread_([this] { loop(); }) {}

StoreWriter::~StoreWriter() { stop(); }

void StoreWriter::loop() {
  // Every 10 ms: a Save on CAN is answered within a health period (100 ms) plus the write.
  constexpr timespec kPeriod{0, 10'000'000};
  while (!stop_.load(std::memory_order_acquire)) {
    f_.service_store();
    (void)nanosleep(&kPeriod, nullptr);
  }
}

void StoreWriter::stop() {
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) {
    thread_.join();
  }
  f_.service_store();  // what the last tick asked for
}

void save_bias_at_end(const Options& o, fw::Firmware& f) {
  if (o.param_store.empty()) {
    return;
  }
  const auto saved = f.save_bias();
  if (!o.quiet) {
    if (saved) {
      std::printf("gimbal-fw: bias estimate saved in %s (record %u)\n", o.param_store.c_str(),
                  *saved);
    } else {
      std::printf("gimbal-fw: bias estimate not saved: %s\n", fw::to_string(saved.error()));
    }
  }
}

int save_params_at_end(const Options& o, fw::Firmware& f) {
  if (!o.save_params) {
    return 0;
  }
  const auto saved = f.save_params();
  if (!saved) {
    std::fprintf(stderr, "gimbal-fw: --save-params: the parameters were not saved in %s (%s)\n",
                 o.param_store.c_str(),
                 saved.error() == fw::SaveError::kTooLarge ? "the changed keys do not fit a slot"
                                                           : "the store refused the write");
    return 1;
  }
  if (!o.quiet) {
    std::printf("gimbal-fw: parameters saved in %s (record %u)\n", o.param_store.c_str(), *saved);
  }
  return 0;
}

int finish(const Options& o, const fw::Firmware& f, std::uint64_t ticks, std::uint64_t exit_ns,
           capture::FileRecording& rec, const std::optional<nlohmann::json>& truth) {
  const bool recorded = rec.close();
  nlohmann::json j = report(f, ticks);
  if (truth) {
    j["truth"] = *truth;
  }
  j["stop_latency_s"] = stop_latency_s(exit_ns);
  if (rec.active()) {
    const capture::RecorderStats c = rec.stats();
    j["capture"] = {{"path", rec.path()},
                    {"written", c.written},
                    {"dropped", c.overflows},
                    {"refused", c.refused},
                    {"clamped", c.clamped},
                    {"max_queued", c.max_queued},
                    {"capacity", fw::RecordQueue::kCapacity}};
  }
  if (!o.quiet) {
    print_report(j);
    if (rec.active()) {
      const auto& c = j["capture"];
      std::printf("  capture %s: %llu frames, %llu dropped (queue full), %llu refused\n",
                  c["path"].get<std::string>().c_str(), c["written"].get<unsigned long long>(),
                  c["dropped"].get<unsigned long long>(), c["refused"].get<unsigned long long>());
    }
  }
  if (!recorded) {
    std::fprintf(stderr, "gimbal-fw: the capture file could not be written in full\n");
  }
  if (!o.stats_json.empty()) {
    std::ofstream out(o.stats_json);
    out << j.dump(2) << "\n";
    if (!out) {
      std::fprintf(stderr, "gimbal-fw: cannot write %s\n", o.stats_json.c_str());
      return 1;
    }
  }
  return 0;
}

RunEnd run_end(const Options& o, hal::MonotonicClock& clock) {
  RunEnd e;
  if (o.duration_s > 0.0) {
    e.stop_at_ns = clock.now_ns() + static_cast<std::uint64_t>(std::llround(o.duration_s * 1e9));
  }
  return e;
}

void stop() { g_stop.store(true); }

const std::atomic<bool>* stop_flag() { return &g_stop; }

int start_firmware(fw::Firmware& f, const fw::FirmwareConfig& c, std::uint64_t min_period_ns) {
  if (auto ok = f.start(c, min_period_ns); !ok) {
    const fw::ConfigProblem& p = f.problem();
    std::fprintf(stderr, "gimbal-fw: start refused: %s%s%s%s%s\n", fw::to_string(ok.error()),
                 *p.field != '\0' ? " (" : "", p.field, *p.field != '\0' ? ": " : "",
                 *p.field != '\0' ? (std::string(p.message) + ")").c_str() : "");
    // A config the firmware refuses is bad input; a device that refused its set-up is not.
    return ok.error() == fw::StartError::kBadConfig ? lx::kExitBadCommandLine : 1;
  }
  return 0;
}

std::string Platform::config_toml(const hostcfg::HostConfig& hc) const {
  return "# gimbal-fw configuration: every key, as the run uses it (docs/config.md).\n" +
         config::gimbal_to_toml(hc.gimbal);
}

int run_program(int argc, char** argv, Platform& p) {
  Options o;
  o.platform = p.name();
  CLI::App app{fmt::format("{}: the gimbal stabilization firmware as a Linux process ({} platform)",
                           p.program(), p.name())};
  app.add_option("--config", o.config_paths,
                 "TOML config (the gimbal's sections, [firmware], [realtime], [board]); repeat "
                 "it to overlay files in order (e.g. a gimbal-tune overlay)")
      ->check(CLI::ExistingFile)
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_option("--platform", o.platform, "sim: simulated devices and plant; linux: the board")
      ->check(CLI::IsMember({"sim", "linux"}));
  app.add_option("--can", o.can,
                 "CAN interface (sim: the INS and host bus; linux: overrides [board])");
  app.add_option("--duration", o.duration_s,
                 "seconds of CLOCK_MONOTONIC to run, from the firmware's start (0: until "
                 "SIGINT/SIGTERM); at most a year")
      ->check(lx::finite_in(0.0, kMaxDurationS));
  app.add_option("--start-at", o.start_at_unix_s,
                 "sim with --can: the scenario's t = 0 as a Unix time (as given to gimbal-sim)")
      ->check(lx::finite_positive());
  app.add_flag("--print-config", o.print_config, "print the effective config and exit");
  app.add_flag("--quiet", o.quiet, "no report on stdout");
  app.add_option("--stats-json", o.stats_json, "write the end-of-run report as JSON");
  app.add_option("--check-bias-error-deg-h", o.check_bias_error_deg_h,
                 "sim: exit 3 unless the run ends aligned in STABILIZE with the DTG bias "
                 "estimate within this of the truth")
      ->check(lx::finite_positive());
  app.add_option("--check-bias-error-sigmas", o.check_bias_error_sigmas,
                 "sim: exit 3 unless the run ends aligned in STABILIZE with each DTG axis's bias "
                 "error within this many of the filter's own sigmas (with the option above: both)")
      ->check(lx::finite_positive());
  app.add_option("--record", o.record,
                 "write every CAN frame sent and received to this capture file (candump -l "
                 "format; docs/protocols/capture.md)");
  app.add_option("--param-store", o.param_store,
                 "the parameter store's directory (two slot files): its saved parameters run "
                 "over the config at start (docs/firmware/parameters.md, \"Saved\")")
      ->check(CLI::ExistingDirectory);
  app.add_flag("--save-params", o.save_params,
               "at an orderly end, save the running parameters that differ from the config "
               "into --param-store");
  app.add_option("--trace-ins", o.trace_ins,
                 "sim: print the first N INS samples against the simulated truth")
      ->check(lx::decimal_in(0, 1'000'000));
  if (const auto rc = lx::parse_command_line(app, argc, argv)) {
    return *rc;
  }
  if (o.save_params && o.param_store.empty()) {
    std::fprintf(stderr, "gimbal-fw: --save-params needs --param-store DIR\n");
    return lx::kExitBadCommandLine;
  }
  if (o.platform != p.name()) {
    std::fprintf(stderr,
                 "%s: --platform %s is the program %s (the board's gimbal-fw links no "
                 "simulator; gimbal-fw-sim runs the firmware on the simulated platform)\n",
                 p.program(), o.platform.c_str(), p.other_program());
    return lx::kExitBadCommandLine;
  }
  if (o.platform == "linux" &&
      (o.check_bias_error_deg_h > 0.0 || o.check_bias_error_sigmas > 0.0 || o.trace_ins > 0)) {
    std::fprintf(stderr,
                 "gimbal-fw: --check-* and --trace-ins need the simulated truth "
                 "(--platform sim)\n");
    return lx::kExitBadCommandLine;
  }
  if (o.start_at_unix_s > 0.0 && (o.platform != "sim" || o.can.empty())) {
    std::fprintf(stderr,
                 "gimbal-fw: --start-at is the scenario's epoch for --platform sim with "
                 "--can: without them nothing uses it\n");
    return lx::kExitBadCommandLine;
  }
  if (o.start_at_unix_s > 0.0 && lx::monotonic_ns_of_unix_s(o.start_at_unix_s) == 0) {
    std::fprintf(stderr,
                 "gimbal-fw: --start-at %.3f has no CLOCK_MONOTONIC time here (before this "
                 "machine booted, or too far ahead)\n",
                 o.start_at_unix_s);
    return lx::kExitBadCommandLine;
  }

  std::expected<hostcfg::HostConfig, std::string> hc =
      hostcfg::load_host_config_files(o.config_paths);
  if (!hc) {
    std::fprintf(stderr, "gimbal-fw: %s\n", hc.error().c_str());
    return 2;
  }
  if (auto loaded = p.load(o); !loaded) {
    std::fprintf(stderr, "gimbal-fw: %s\n", loaded.error().c_str());
    return 2;
  }
  if (o.print_config) {
    std::printf("%s\n%s", p.config_toml(*hc).c_str(), hostcfg::host_sections_to_toml(*hc).c_str());
    return 0;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  auto rt = lx::apply_realtime(hc->realtime);
  if (!rt) {
    std::fprintf(stderr, "gimbal-fw: realtime: %s\n", rt.error().message.c_str());
    return 2;
  }
  for (const std::string& w : rt->warnings) {
    std::fprintf(stderr, "gimbal-fw: warning: %s\n", w.c_str());
  }
  if (!o.quiet) {
    std::printf("gimbal-fw: real-time set-up: %s\n", rt->summary().c_str());
  }
  return p.run(o, *hc);
}

}  // namespace gimbal::app
