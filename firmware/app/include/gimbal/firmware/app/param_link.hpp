#pragma once
// The parameter service's CAN side (GMB_ParamReq -> GMB_ParamRsp; docs/firmware/parameters.md,
// "On CAN"): a queue of the requests the receiver passed, one answered per inner tick through
// the ParamService's rules.
//
// - Every GMB_ParamReq frame the receiver saw is queued: a good one as it is, one that failed
//   the CRC, counter or range checks as a refusal (answered RspOp Refused, BadRequest). The
//   queue holds kQueueDepth; a frame beyond it is dropped and counted, and the next response
//   says so (RspDropped), so a flood costs the loop one drain and one answer per tick at most.
//   A refusal's answer carries the refused frame's E2E counter (RspWord), so a sender knows
//   its own; refusals are answered at most once per kRefusedAnswerTicks (the rest are counted
//   and said by RspDropped), so a babbling node does not get the bus back at the tick rate.
// - A value is two frames: SetLow holds the low word for its id, SetHigh completes it; a
//   SetHigh without its SetLow (another id, or none) is a BadRequest.
// - Save is not answered here: save_requested() hands it to the firmware's health task, which
//   answers it when the store has written.
// Portable: no heap, no clock.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "gimbal/drivers/can/param_messages.hpp"
#include "gimbal/drivers/can/receiver.hpp"
#include "gimbal/firmware/app/param_service.hpp"
#include "gimbal/hal/can_bus.hpp"

namespace gimbal::fw {

struct ParamLinkCounters {
  std::uint64_t requests = 0;             ///< good frames queued
  std::uint64_t refused_frames = 0;       ///< failed the receiver's checks (CRC, counter, range)
  std::uint64_t dropped = 0;              ///< beyond the queue (a flood)
  std::uint64_t bad_requests = 0;         ///< well-formed frames with a malformed request
  std::uint64_t answered = 0;             ///< requests answered (a Get's two frames count once)
  std::uint64_t saves = 0;                ///< Save requests handed to the health task
  std::uint64_t refusals_unanswered = 0;  ///< refusals within kRefusedAnswerTicks of another
};

class ParamLink {
 public:
  static constexpr std::size_t kQueueDepth = 8;
  /// Frames one answer may take (a Get's two halves).
  static constexpr std::size_t kMaxFramesPerAnswer = 2;
  /// Inner ticks between two answered refusals (20: 10 ms at 2 kHz, 100 a second at most).
  static constexpr std::uint32_t kRefusedAnswerTicks = 20;
  /// RspWord of a refusal whose frame had no counter (shorter than 2 bytes).
  static constexpr std::uint32_t kNoCounter = 0xFFFFFFFFU;

  /// A GMB_ParamReq frame the receiver judged v; req is the receiver's latest good value.
  void on_frame(drivers::can::RxVerdict v, const drivers::can::ParamReq& req,
                const hal::CanFrame& frame);
  /// Answers the oldest request: the frames to send in out, how many (0 when the queue is empty
  /// or the request was a Save).
  [[nodiscard]] std::size_t answer(ParamService& service, drivers::can::Mode mode,
                                   std::span<drivers::can::ParamRsp, kMaxFramesPerAnswer> out);
  /// A Save waits for the health task (which answers each with save_response()).
  [[nodiscard]] bool save_requested() const { return saves_pending_ != 0; }
  [[nodiscard]] std::uint32_t saves_pending() const { return saves_pending_; }
  [[nodiscard]] drivers::can::ParamRsp save_response(bool saved);

  [[nodiscard]] const ParamLinkCounters& counters() const { return counters_; }
  [[nodiscard]] std::size_t queued() const { return size_; }

 private:
  struct Entry {
    drivers::can::ParamReq req{};
    bool refused = false;
    std::uint32_t counter = kNoCounter;  ///< a refused frame's E2E counter
  };
  void push(const Entry& e);
  [[nodiscard]] drivers::can::ParamRsp response(drivers::can::ParamOp op, std::uint32_t id);
  [[nodiscard]] std::size_t describe(const ParamService& service, const drivers::can::ParamReq& r,
                                     drivers::can::ParamRsp& out);
  [[nodiscard]] std::size_t get(const ParamService& service, const drivers::can::ParamReq& r,
                                std::span<drivers::can::ParamRsp, kMaxFramesPerAnswer> out);
  [[nodiscard]] std::uint32_t set_high(ParamService& service, drivers::can::Mode mode,
                                       const drivers::can::ParamReq& r);

  std::array<Entry, kQueueDepth> queue_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  bool dropped_since_answer_ = false;
  std::uint32_t saves_pending_ = 0;
  std::uint32_t ticks_since_refusal_answer_ = kRefusedAnswerTicks;
  bool have_low_ = false;
  std::uint32_t low_id_ = 0;
  std::uint32_t low_word_ = 0;
  bool have_info_ = false;
  std::uint16_t count_ = 0;
  std::uint32_t hash_ = 0;
  ParamLinkCounters counters_{};
};

}  // namespace gimbal::fw
