// The firmware's two stores (docs/firmware/store.md): the saved parameters, loaded at start()
// and saved on a Save (CAN) or at an orderly end; and the bias record of the warm start, loaded
// at start(), offered to the first alignment, and saved once converged, periodically, on a Save
// and at an orderly end. A task never writes a medium when the platform has a writer
// (FirmwareDevices::store_writer): it fills a PendingWrite, and service_store() writes it.
#include <algorithm>
#include <cmath>

#include "gimbal/firmware/app/firmware.hpp"
#include "gimbal/firmware/params/param_blob.hpp"
#include "gimbal/firmware/store/param_store.hpp"

namespace gimbal::fw {

namespace {

/// A load's verdict when no record was found: nothing written, or bytes that are no record.
StoreStatus status_without_record(const StoreLoad& loaded) {
  const bool all_empty = std::all_of(loaded.slots.begin(), loaded.slots.end(),
                                     [](SlotState s) { return s == SlotState::kEmpty; });
  return all_empty ? StoreStatus::kEmpty : StoreStatus::kCorrupt;
}

}  // namespace

const char* to_string(SaveError e) {
  switch (e) {
    case SaveError::kNoStore:
      return "no store";
    case SaveError::kTooLarge:
      return "the changed keys do not fit a slot";
    case SaveError::kMedium:
      return "the medium refused the write";
    case SaveError::kNotConverged:
      return "the bias estimate has not converged";
    case SaveError::kNoTime:
      return "no wall-clock time or DTG temperature";
  }
  return "?";
}

void Firmware::load_saved_params(FirmwareConfig& config, std::uint64_t min_period_ns) {
  store_key_.fill('\0');
  store_keys_loaded_ = 0;
  if (dev_.store == nullptr) {
    store_status_ = StoreStatus::kNoStore;
    return;
  }
  ParamStore store(*dev_.store);
  const auto loaded = store.load(store_scratch_, store_payload_);
  if (!loaded) {
    store_status_ = StoreStatus::kUnreadable;
    return;
  }
  if (!loaded->loaded) {
    store_status_ = status_without_record(*loaded);
    return;
  }
  FirmwareConfig merged = config;
  const auto applied = params::apply_blob(
      std::span<const std::uint8_t>(store_payload_).first(loaded->length), merged);
  const char* key = nullptr;
  if (!applied) {
    key = applied.error().key.data();
  } else {
    apply_derived(merged);  // as a set over CAN does (ParamService::set)
    key = ParamService::rules_problem(merged, min_period_ns);
  }
  if (!applied || key != nullptr) {
    store_status_ = StoreStatus::kRefused;
    std::string_view k(key != nullptr ? key : "");
    std::copy_n(k.begin(), std::min(k.size(), store_key_.size() - 1), store_key_.begin());
    return;
  }
  config = merged;
  store_status_ = StoreStatus::kLoaded;
  store_keys_loaded_ = *applied;
}

std::uint16_t Firmware::param_schema_version() const {
  const std::uint32_t hash = params::schema_hash();
  return static_cast<std::uint16_t>(hash ^ (hash >> 16U));
}

gimbal::Result<std::size_t, SaveError> Firmware::encode_params(std::span<std::uint8_t> out) {
  if (dev_.store == nullptr) {
    return std::unexpected(SaveError::kNoStore);
  }
  const auto n = params::encode_changes(config_, params_.defaults(), out);
  if (!n || *n + kStoreHeaderBytes > dev_.store->capacity()) {
    return std::unexpected(SaveError::kTooLarge);
  }
  return *n;
}

gimbal::Result<std::uint32_t, SaveError> Firmware::save_params() {
  const auto n = encode_params(store_payload_);
  if (!n) {
    return std::unexpected(n.error());
  }
  ParamStore store(*dev_.store);
  const auto saved =
      store.save(param_schema_version(), std::span<const std::uint8_t>(store_payload_).first(*n),
                 store_scratch_);
  if (!saved) {
    return std::unexpected(SaveError::kMedium);
  }
  return *saved;
}

// ---------------------------------------------------------------------------------------------
// The bias warm start.

gimbal::Result<double, hal::Error> Firmware::wall_time_s() {
  if (dev_.wall_clock == nullptr) {
    return std::unexpected(hal::Error::kUnavailable);
  }
  const auto t = dev_.wall_clock->unix_time_s();
  if (t && !std::isfinite(*t)) {
    return std::unexpected(hal::Error::kInvalidArgument);
  }
  return t;
}

void Firmware::load_saved_bias() {
  saved_bias_.reset();
  warm_ = WarmStartCounters{};
  temp_model_.clear();
  dtg_feed_forward_rad_s_.setZero();
  observed_once_ = false;
  last_observation_ns_ = 0;
  warm_prior_decided_ = false;
  bias_saved_once_ = false;
  last_bias_save_ns_ = 0;
  dtg_temperature_known_ = false;
  // A restart key (firmware_schema.hpp): this run learns or not as it started.
  compensate_temperature_ = config_.temperature.compensate;
  if (dev_.bias_store == nullptr) {
    bias_store_status_ = StoreStatus::kNoStore;
    return;
  }
  ParamStore store(*dev_.bias_store);
  const auto loaded = store.load(store_scratch_, store_payload_);
  if (!loaded) {
    bias_store_status_ = StoreStatus::kUnreadable;
    return;
  }
  if (!loaded->loaded) {
    bias_store_status_ = status_without_record(*loaded);
    return;
  }
  const auto record = decode_bias_record(
      loaded->schema_version, std::span<const std::uint8_t>(store_payload_).first(loaded->length));
  if (!record) {
    bias_store_status_ = StoreStatus::kRefused;  // another version, or values no bias has
    return;
  }
  saved_bias_ = record->saved;
  temp_model_.set_bins(record->bins);
  if (compensate_temperature_) {
    warm_.model_active = temp_model_.fit(config_.temperature.min_span_k).active;
  }
  bias_store_status_ = StoreStatus::kLoaded;
}

void Firmware::offer_warm_prior() {
  if (warm_prior_decided_ || !saved_bias_) {
    return;
  }
  if (estimator_.fusion().aligned()) {
    warm_prior_decided_ = true;  // aligned before the DTG gave a temperature: a cold start
    warm_.missed = true;
    return;
  }
  if (!dtg_temperature_known_) {
    return;
  }
  warm_prior_decided_ = true;
  const auto now_s = wall_time_s();
  if (!now_s) {
    warm_.no_time = true;
    return;
  }
  // The record holds the DTG's whole bias at its temperature; the filter estimates what this
  // run's temperature model leaves of it, which the model says is the same at any temperature.
  est::SavedBias residual = *saved_bias_;
  const Eigen::Vector2d model_at_save = temp_model_.bias_at(saved_bias_->temperature_c);
  residual.bias_rad_s.y() -= model_at_save.x();
  residual.bias_rad_s.z() -= model_at_save.y();
  const est::BiasPrior prior =
      est::warm_start_prior(residual, *now_s, dtg_temperature_c_, config_.estimator);
  warm_.warm_axes = static_cast<std::uint8_t>(std::count(prior.warm, prior.warm + 3, true));
  if (warm_.warm_axes > 0) {
    estimator_.set_warm_prior(prior);
    warm_.prior_used = true;
  }
}

void Firmware::observe_temperature(std::uint64_t now_ns) {
  const auto period_ns =
      static_cast<std::uint64_t>(std::llround(config_.temperature.observe_period_s * 1e9));
  if (!compensate_temperature_ || !dtg_temperature_known_ || !estimator_.aligned() ||
      (observed_once_ && now_ns - last_observation_ns_ < period_ns)) {
    return;
  }
  const est::AttitudeBiasEkf& ekf = estimator_.ekf();
  const est::Vec3 sigma = ekf.bias_sigma_rad_s();
  const double limit = config_.warm_start.converged_sigma_rad_s;
  if (!(sigma.y() < limit) || !(sigma.z() < limit)) {
    return;
  }
  // The DTG's whole bias: what the filter tracks plus what the model took out before it.
  const Eigen::Vector2d total(ekf.bias_rad_s().y() + dtg_feed_forward_rad_s_.x(),
                              ekf.bias_rad_s().z() + dtg_feed_forward_rad_s_.y());
  temp_model_.add(dtg_temperature_c_, total);
  ++warm_.model_observations;
  observed_once_ = true;
  last_observation_ns_ = now_ns;
}

gimbal::Result<est::SavedBias, SaveError> Firmware::bias_to_save() {
  if (dev_.bias_store == nullptr) {
    return std::unexpected(SaveError::kNoStore);
  }
  const est::AttitudeBiasEkf& ekf = estimator_.ekf();
  const est::Vec3 sigma = ekf.bias_sigma_rad_s();
  const double limit = config_.warm_start.converged_sigma_rad_s;
  if (!estimator_.aligned() || !(sigma.y() < limit) || !(sigma.z() < limit)) {
    return std::unexpected(SaveError::kNotConverged);
  }
  const auto now_s = wall_time_s();
  if (!dtg_temperature_known_ || !now_s) {
    return std::unexpected(SaveError::kNoTime);
  }
  // The DTG's whole bias: the filter's residual plus the temperature model's feed-forward.
  const est::Vec3 total =
      ekf.bias_rad_s() + est::Vec3(0.0, dtg_feed_forward_rad_s_.x(), dtg_feed_forward_rad_s_.y());
  return est::SavedBias{.bias_rad_s = total,
                        .sigma_rad_s = sigma,
                        .temperature_c = dtg_temperature_c_,
                        .time_s = *now_s};
}

gimbal::Result<std::uint32_t, SaveError> Firmware::save_bias() {
  const auto saved = bias_to_save();
  if (!saved) {
    return std::unexpected(saved.error());
  }
  const auto record = std::span<std::uint8_t>(store_payload_).first<kBiasRecordBytes>();
  encode_bias_record(*saved, temp_model_.bins(), record);
  ParamStore store(*dev_.bias_store);
  const auto seq = store.save(kBiasRecordVersion, record, store_scratch_);
  if (!seq) {
    ++warm_.save_failures;
    return std::unexpected(SaveError::kMedium);
  }
  ++warm_.saves;
  warm_.last_sequence = *seq;
  return *seq;
}

// ---------------------------------------------------------------------------------------------
// The saves of the health task, and the writer.

void Firmware::run_saves(std::uint64_t now_ns) {
  // A Save on CAN: the changed keys, and the bias record when it may be saved. One write
  // answers every Save that waited for it; a Save that comes during a write waits for the next.
  bool bias_asked = false;
  if (param_link_.save_requested() && param_saves_in_write_ == 0 && param_write_.idle()) {
    const auto n = encode_params(param_write_.buffer());
    if (n && param_write_.request(param_schema_version(), *n)) {
      param_saves_in_write_ = param_link_.saves_pending();
    } else {
      while (param_link_.save_requested()) {
        telemetry_.publish_param_response(dev_.can, param_link_.save_response(false));
      }
    }
    bias_asked = true;
  }
  // The bias record: with a Save, and periodically once converged.
  const std::uint64_t period_ns =
      static_cast<std::uint64_t>(std::llround(config_.warm_start.save_period_s * 1e9));
  const bool due = bias_asked || !bias_saved_once_ || now_ns - last_bias_save_ns_ >= period_ns;
  if (due && bias_write_.idle()) {
    if (const auto saved = bias_to_save()) {
      encode_bias_record(*saved, temp_model_.bins(),
                         bias_write_.buffer().first<kBiasRecordBytes>());
      if (bias_write_.request(kBiasRecordVersion, kBiasRecordBytes)) {
        bias_saved_once_ = true;
        last_bias_save_ns_ = now_ns;
      }
    }
  }
  if (!dev_.store_writer) {
    service_store();
  }
  if (const auto r = param_write_.take_result()) {
    for (; param_saves_in_write_ > 0 && param_link_.save_requested(); --param_saves_in_write_) {
      telemetry_.publish_param_response(dev_.can, param_link_.save_response(r->has_value()));
    }
    param_saves_in_write_ = 0;
  }
  if (const auto r = bias_write_.take_result()) {
    if (*r) {
      ++warm_.saves;
      warm_.last_sequence = **r;
    } else {
      ++warm_.save_failures;
    }
  }
}

void Firmware::service_store() {
  if (dev_.store != nullptr) {
    ParamStore store(*dev_.store);
    (void)param_write_.service(store, writer_scratch_);
  }
  if (dev_.bias_store != nullptr) {
    ParamStore store(*dev_.bias_store);
    (void)bias_write_.service(store, writer_scratch_);
  }
}

}  // namespace gimbal::fw
