#include "gimbal/firmware/app/param_service.hpp"

#include "gimbal/firmware/params/gimbal_rules.hpp"

namespace gimbal::fw {

using drivers::can::Mode;
using params::ParamError;

bool param_change_allowed(bool any_mode, Mode mode) {
  return any_mode || mode == Mode::kCage || mode == Mode::kSafe;
}

const char* ParamService::rules_problem(const FirmwareConfig& c, std::uint64_t min_period_ns) {
  if (const char* key = config::gimbal_rule_problem(c.model, c.controller); key != nullptr) {
    return key;
  }
  if (auto ok = validate(c, min_period_ns); !ok) {
    return ok.error().field;
  }
  return nullptr;
}

void ParamService::start(const FirmwareConfig& defaults, const FirmwareConfig& running,
                         std::uint64_t min_period_ns) {
  defaults_ = defaults;
  staged_ = running;
  running_ = running;
  min_period_ns_ = min_period_ns;
  committed_ = false;
  params::any_mode_marks(any_mode_);
}

gimbal::Result<params::ParamInfo, ParamError> ParamService::describe(std::uint16_t id) const {
  return params::describe(staged_, id);
}

gimbal::Result<double, ParamError> ParamService::get(std::uint16_t id) const {
  return params::get(staged_, id);
}

gimbal::Result<double, ParamError> ParamService::default_value(std::uint16_t id) const {
  return params::get(defaults_, id);
}

void ParamService::count_refusal(ParamError e) {
  switch (e) {
    case ParamError::kUnknownId:
      ++counters_.refused_unknown_id;
      return;
    case ParamError::kWrongType:
      ++counters_.refused_wrong_type;
      return;
    case ParamError::kOutOfRange:
      ++counters_.refused_out_of_range;
      return;
    case ParamError::kUnsafeMode:
      ++counters_.refused_unsafe_mode;
      return;
    case ParamError::kRefused:
    case ParamError::kBadRequest:
    case ParamError::kStoreFailed:
      ++counters_.refused_by_rules;
      return;
  }
}

gimbal::Result<void, ParamError> ParamService::set(std::uint16_t id, double value, Mode mode,
                                                   bool commit) {
  const auto info = describe(id);
  if (!info) {
    count_refusal(info.error());
    return std::unexpected(info.error());
  }
  // A set that changes nothing, staged or running, is safe in any mode (a whole dump loaded
  // back in STABILIZE). A value staged in CAGE and not yet applied is a change.
  const auto staged = params::get(staged_, id);
  const auto running = params::get(running_, id);
  if (staged && running && *staged == value && *running == value) {
    committed_ = committed_ || commit;
    ++counters_.sets_accepted;
    return {};
  }
  if (!param_change_allowed(info->live || info->restart, mode)) {
    count_refusal(ParamError::kUnsafeMode);
    return std::unexpected(ParamError::kUnsafeMode);
  }
  candidate_ = staged_;
  if (const auto r = params::set(candidate_, id, value); !r) {
    count_refusal(r.error());
    return r;
  }
  // The copies a key feeds (health.dtg_fatal_consecutive -> dtg.max_consecutive_faults, ...),
  // as the file's config gets them: validate() checks they agree.
  apply_derived(candidate_);
  if (rules_problem(candidate_, min_period_ns_) != nullptr) {
    count_refusal(ParamError::kRefused);
    return std::unexpected(ParamError::kRefused);
  }
  staged_ = candidate_;
  committed_ = committed_ || commit;
  ++counters_.sets_accepted;
  return {};
}

gimbal::Result<void, ParamError> ParamService::revert(Mode mode) {
  if (!param_change_allowed(only_any_mode_differ(defaults_, staged_), mode)) {
    count_refusal(ParamError::kUnsafeMode);
    return std::unexpected(ParamError::kUnsafeMode);
  }
  staged_ = defaults_;
  committed_ = true;
  return {};
}

bool ParamService::only_any_mode_differ(const FirmwareConfig& a, const FirmwareConfig& b) {
  params::read_all(a, values_a_);
  params::read_all(b, values_b_);
  const std::uint16_t n = params::param_count();
  for (std::uint16_t id = 0; id < n && id < values_a_.size(); ++id) {
    // A NaN cannot be staged; -0.0 against 0.0 is no change.
    if (values_a_[id] != values_b_[id] && !any_mode_[id]) {
      return false;
    }
  }
  return true;
}

ParamChange ParamService::take(const FirmwareConfig& running, Mode mode) {
  if (!committed_) {
    return {};
  }
  committed_ = false;
  const bool only_any_mode = only_any_mode_differ(running, staged_);
  if (!param_change_allowed(only_any_mode, mode)) {
    ++counters_.dropped_at_apply;
    staged_ = running;
    running_ = running;
    return {};
  }
  ++counters_.applied;
  running_ = staged_;
  return {.config = &staged_, .only_any_mode = only_any_mode};
}

}  // namespace gimbal::fw
