// A test disk: drives one QuadratureChannel along the quadrature cycle as a disk would, one
// edge every kEdgeNs, with index pulses; and the small channel config the decoder tests use.
#pragma once

#include <array>
#include <cstdint>

#include "gimbal/drivers/encoder/quadrature.hpp"
#include "gimbal/drivers/encoder/quadrature_channel.hpp"

namespace gimbal::drivers::encoder::test {

inline constexpr std::uint64_t kEdgeNs = 20'000;  // 50k edges/s: below the default max speed

inline EncoderConfig test_config() {
  EncoderConfig c;
  c.lines_per_rev = 100;  // 400 counts per revolution
  c.index_ab_state = 2;
  return c;
}

// Drives a channel along the quadrature cycle like a disk would, one edge each kEdgeNs.
class Disk {
 public:
  explicit Disk(QuadratureChannel& ch, std::uint8_t state = 0) : ch_(ch), state_(state) {
    ch_.start(state);
  }
  // One count forward (+1) or backward (-1): the line that changes is determined by the state.
  void step(int dir) {
    static constexpr std::array<std::uint8_t, 4> kCycle = {0b00, 0b10, 0b11, 0b01};
    std::size_t i = 0;
    while (kCycle[i] != state_) {
      ++i;
    }
    const std::uint8_t next = kCycle[(i + (dir > 0 ? 1U : 3U)) % 4];
    const std::uint8_t changed = state_ ^ next;
    const bool is_a = changed == kBitA;
    edge(is_a ? LineRole::kA : LineRole::kB, (next & changed) != 0);
    state_ = next;
  }
  void edge(LineRole role, bool level) {
    t_ += kEdgeNs;
    ch_.on_edge(LineEdge{t_, role, level});
  }
  void index_pulse() {
    edge(LineRole::kIndex, true);
    edge(LineRole::kIndex, false);
  }
  void finish() { ch_.finish_poll(t_ + kEdgeNs); }
  std::uint64_t t_ = 1'000'000;

 private:
  QuadratureChannel& ch_;
  std::uint8_t state_;
};

}  // namespace gimbal::drivers::encoder::test
