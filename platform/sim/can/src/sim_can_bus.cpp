#include "gimbal/sim/can/sim_can_bus.hpp"

#include "gimbal/drivers/can/crc8.hpp"

namespace gimbal::sim::can {

// ---- SimCanWire ----

hal::Status SimCanWire::add_fault(const FaultRule& rule) {
  if (rule_count_ >= kMaxFaultRules || rule.count == 0) {
    return std::unexpected(hal::Error::kInvalidArgument);
  }
  rules_[rule_count_++] = rule;
  return {};
}

hal::Status SimCanWire::start_flood(const Flood& flood) {
  const std::uint64_t now = clock_.now_ns();
  deliver_due();  // frames of floods that are over go out first; their places free up
  if (flood_count_ >= kMaxFloods || flood.period_ns == 0 || flood.dlc > 8) {
    return std::unexpected(hal::Error::kInvalidArgument);
  }
  floods_[flood_count_++] = FloodState{flood, flood.start_ns > now ? flood.start_ns : now};
  return {};
}

std::size_t SimCanWire::floods_active() {
  const std::uint64_t now = clock_.now_ns();
  std::size_t n = 0;
  for (std::size_t i = 0; i < flood_count_; ++i) {
    const FloodState& fs = floods_[i];
    n += fs.next_ns < fs.flood.until_ns && fs.flood.until_ns > now ? 1U : 0U;
  }
  return n;
}

bool SimCanWire::attach(SimCanNode* node) {
  for (auto& slot : nodes_) {
    if (slot == nullptr) {
      slot = node;
      return true;
    }
  }
  return false;
}

void SimCanWire::detach(SimCanNode* node) {
  for (auto& slot : nodes_) {
    if (slot == node) {
      slot = nullptr;
    }
  }
}

bool SimCanWire::push_in_flight(const InFlight& f) {
  if (in_flight_count_ >= kMaxInFlight) {
    ++counters_.in_flight_full;
    return false;
  }
  in_flight_[in_flight_count_++] = f;
  return true;
}

bool SimCanWire::transmit(const SimCanNode* sender, const hal::CanFrame& frame) {
  if (in_flight_count_ >= kMaxInFlight) {
    ++counters_.in_flight_full;
    return false;
  }
  ++counters_.frames;
  InFlight f{frame, clock_.now_ns(), sender};
  bool duplicate = false;
  bool dropped = false;
  for (std::size_t i = 0; i < rule_count_ && !dropped; ++i) {
    FaultRule& r = rules_[i];
    if (r.count == 0 || (frame.id & r.id_mask) != (r.id & r.id_mask)) {
      continue;
    }
    --r.count;
    switch (r.kind) {
      case FaultKind::kDrop:
        ++counters_.dropped;
        dropped = true;  // the sender saw it go out
        break;
      case FaultKind::kDelay:
        f.due_ns += r.delay_ns;
        ++counters_.delayed;
        break;
      case FaultKind::kCorrupt:
        if (r.byte_index < f.frame.data.size()) {
          f.frame.data[r.byte_index] =
              static_cast<std::uint8_t>(f.frame.data[r.byte_index] ^ r.xor_mask);
        }
        ++counters_.corrupted;
        break;
      case FaultKind::kDuplicate:
        duplicate = true;
        ++counters_.duplicated;
        break;
    }
  }
  // Spent rules free their places (kept in order: the earlier rule applies first).
  std::size_t kept = 0;
  for (std::size_t i = 0; i < rule_count_; ++i) {
    if (rules_[i].count > 0) {
      rules_[kept++] = rules_[i];
    }
  }
  rule_count_ = kept;
  if (dropped) {
    return true;
  }
  (void)push_in_flight(f);
  if (duplicate) {
    (void)push_in_flight(f);
  }
  return true;
}

bool SimCanWire::next_due(std::uint64_t now, InFlight& out) {
  // In order of due time (stable for equal times): the in-flight list is short.
  std::size_t best = in_flight_count_;
  for (std::size_t i = 0; i < in_flight_count_; ++i) {
    if (in_flight_[i].due_ns <= now &&
        (best == in_flight_count_ || in_flight_[i].due_ns < in_flight_[best].due_ns)) {
      best = i;
    }
  }
  std::size_t flood = flood_count_;
  for (std::size_t i = 0; i < flood_count_; ++i) {
    const FloodState& fs = floods_[i];
    if (fs.next_ns <= now && fs.next_ns < fs.flood.until_ns &&
        (flood == flood_count_ || fs.next_ns < floods_[flood].next_ns)) {
      flood = i;
    }
  }
  const bool take_flood =
      flood < flood_count_ &&
      (best == in_flight_count_ || floods_[flood].next_ns < in_flight_[best].due_ns);
  if (take_flood) {
    FloodState& fs = floods_[flood];
    out = InFlight{hal::CanFrame{.id = fs.flood.id,
                                 .extended = fs.flood.extended,
                                 .dlc = fs.flood.dlc,
                                 .data = fs.flood.data},
                   fs.next_ns, nullptr};
    if (fs.flood.e2e) {
      drivers::can::e2e_p11_protect(static_cast<std::uint16_t>(fs.flood.id), fs.counter,
                                    out.frame.data);
      fs.counter = static_cast<std::uint8_t>((fs.counter + 1U) % drivers::can::kCounterModulo);
    }
    fs.next_ns += fs.flood.period_ns;
    ++counters_.flood_frames;
    return true;
  }
  // Floods that are over free their places.
  std::size_t kept = 0;
  for (std::size_t i = 0; i < flood_count_; ++i) {
    if (floods_[i].next_ns < floods_[i].flood.until_ns) {
      floods_[kept++] = floods_[i];
    }
  }
  flood_count_ = kept;
  if (best == in_flight_count_) {
    return false;
  }
  out = in_flight_[best];
  for (std::size_t i = best + 1; i < in_flight_count_; ++i) {
    in_flight_[i - 1] = in_flight_[i];
  }
  --in_flight_count_;
  return true;
}

void SimCanWire::deliver_due() {
  const std::uint64_t now = clock_.now_ns();
  InFlight f{};
  while (next_due(now, f)) {
    f.frame.rx_time_ns = f.due_ns;
    for (SimCanNode* n : nodes_) {
      if (n != nullptr && n != f.sender) {
        n->deliver(f.frame);
      }
    }
  }
}

// ---- SimCanNode ----

SimCanNode::SimCanNode(SimCanWire& wire, std::size_t rx_capacity, std::uint64_t recovery_ns)
    : wire_(wire),
      rx_capacity_(rx_capacity == 0 ? 1 : (rx_capacity > kMaxRxQueue ? kMaxRxQueue : rx_capacity)),
      recovery_ns_(recovery_ns) {
  attached_ = wire_.attach(this);
}

SimCanNode::~SimCanNode() { wire_.detach(this); }

void SimCanNode::force_bus_off(std::uint64_t hold_ns) {
  const std::uint64_t until = wire_.now_ns() + hold_ns;
  hold_until_ns_ = until > hold_until_ns_ ? until : hold_until_ns_;
  if (state_ != hal::BusState::kBusOff) {
    state_ = hal::BusState::kBusOff;
    ++counters_.bus_off_events;
    counters_.tx_error_counter = 255;
  }
  recovering_ = false;
}

void SimCanNode::update_recovery() {
  const std::uint64_t now = wire_.now_ns();
  if (state_ == hal::BusState::kBusOff && recovering_ && now >= recover_at_ns_ &&
      now >= hold_until_ns_) {
    state_ = hal::BusState::kErrorActive;
    recovering_ = false;
    counters_.tx_error_counter = 0;
    counters_.rx_error_counter = 0;
  }
}

hal::Status SimCanNode::DoSend(const hal::CanFrame& frame) {
  update_recovery();
  if (state_ == hal::BusState::kBusOff) {
    return std::unexpected(hal::Error::kBusOff);
  }
  if (!attached_ || !wire_.transmit(this, frame)) {
    ++counters_.tx_dropped;
    return std::unexpected(hal::Error::kWouldBlock);
  }
  ++counters_.tx_frames;
  return {};
}

gimbal::Result<hal::CanFrame, hal::Error> SimCanNode::DoReceive() {
  update_recovery();
  wire_.deliver_due();
  if (rx_count_ == 0) {
    return std::unexpected(hal::Error::kWouldBlock);
  }
  hal::CanFrame f = rx_[rx_head_];
  rx_head_ = (rx_head_ + 1) % rx_capacity_;
  --rx_count_;
  return f;
}

hal::Status SimCanNode::DoSetFilters(std::span<const hal::CanFilter> filters) {
  filter_count_ = 0;
  for (const auto& f : filters) {
    filters_[filter_count_++] = f;
  }
  return {};
}

hal::BusState SimCanNode::DoState() const { return state_; }

hal::CanCounters SimCanNode::DoCounters() const { return counters_; }

hal::Status SimCanNode::DoRecover() {
  if (state_ != hal::BusState::kBusOff) {
    return {};
  }
  recovering_ = true;
  recover_at_ns_ = wire_.now_ns() + recovery_ns_;
  update_recovery();
  return {};
}

bool SimCanNode::passes_filters(const hal::CanFrame& frame) const {
  if (filter_count_ == 0) {
    return true;
  }
  for (std::size_t i = 0; i < filter_count_; ++i) {
    const auto& f = filters_[i];
    if (f.extended == frame.extended && (frame.id & f.mask) == (f.id & f.mask)) {
      return true;
    }
  }
  return false;
}

void SimCanNode::deliver(const hal::CanFrame& frame) {
  update_recovery();
  if (state_ == hal::BusState::kBusOff || !passes_filters(frame)) {
    return;
  }
  if (rx_count_ >= rx_capacity_) {
    ++counters_.rx_dropped;
    return;
  }
  rx_[(rx_head_ + rx_count_) % rx_capacity_] = frame;
  ++rx_count_;
  ++counters_.rx_frames;
}

}  // namespace gimbal::sim::can
