#include "gimbal/sim/can/sim_can_bus.hpp"

namespace gimbal::sim::can {

// ---- SimCanWire ----

hal::Status SimCanWire::add_fault(const FaultRule& rule) {
  if (rule_count_ >= kMaxFaultRules) {
    return std::unexpected(hal::Error::kInvalidArgument);
  }
  rules_[rule_count_++] = rule;
  return {};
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
  for (std::size_t i = 0; i < rule_count_; ++i) {
    FaultRule& r = rules_[i];
    if (r.count == 0 || (frame.id & r.id_mask) != (r.id & r.id_mask)) {
      continue;
    }
    --r.count;
    switch (r.kind) {
      case FaultKind::kDrop:
        ++counters_.dropped;
        return true;  // the sender saw it go out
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
  (void)push_in_flight(f);
  if (duplicate) {
    (void)push_in_flight(f);
  }
  return true;
}

void SimCanWire::deliver_due() {
  const std::uint64_t now = clock_.now_ns();
  // Deliver in order of due time (stable for equal times): the in-flight list is short.
  while (true) {
    std::size_t best = in_flight_count_;
    for (std::size_t i = 0; i < in_flight_count_; ++i) {
      if (in_flight_[i].due_ns <= now &&
          (best == in_flight_count_ || in_flight_[i].due_ns < in_flight_[best].due_ns)) {
        best = i;
      }
    }
    if (best == in_flight_count_) {
      return;
    }
    InFlight f = in_flight_[best];
    for (std::size_t i = best + 1; i < in_flight_count_; ++i) {
      in_flight_[i - 1] = in_flight_[i];
    }
    --in_flight_count_;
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

void SimCanNode::force_bus_off() {
  if (state_ != hal::BusState::kBusOff) {
    state_ = hal::BusState::kBusOff;
    ++counters_.bus_off_events;
    counters_.tx_error_counter = 255;
  }
  recovering_ = false;
}

void SimCanNode::update_recovery() {
  if (state_ == hal::BusState::kBusOff && recovering_ && wire_.now_ns() >= recover_at_ns_) {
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

std::expected<hal::CanFrame, hal::Error> SimCanNode::DoReceive() {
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
