// The parameter service on CAN (drivers/can/gimbal.dbc, docs/firmware/parameters.md,
// "On CAN"): GMB_ParamReq (host -> gimbal) and GMB_ParamRsp (gimbal -> host), each
// multiplexed by its operation (the DBC's multiplexor, bits 12..15).
//
// The codec knows each as one envelope, the union of its multiplexed layouts: the operation,
// a 4-bit argument (bits 20..23), an 8-bit parameter id (24..31) and a 32-bit word (32..63), so
// the receiver checks the CRC, the counter and the ranges once per frame. kMuxSignals names
// what the DBC calls those bits under each operation; tests/drivers/can/dbc_crosscheck.py
// decodes every operation with canmatrix by those names.
//
// A value (get, set) is the file's double, sent as two 32-bit halves: the low word first, then
// the high word (a set stages the value at its high half). Describe's range and default are
// float32 (for display; the value is the exact double).
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <tuple>

#include "gimbal/drivers/can/signal_specs.hpp"

namespace gimbal::drivers::can {

enum class ParamOp : std::uint8_t {
  kInfo = 0,      ///< count and schema hash
  kDescribe = 1,  ///< one part of a parameter's description (ParamDescPart)
  kGet = 2,       ///< the value: answered by two frames, low half then high half
  kSetLow = 3,    ///< the low half of a value, held until its high half
  kSetHigh = 4,   ///< the high half: the value is checked and staged (commit: applied)
  kCommit = 5,    ///< what is staged is applied together at the next inner tick
  kRevert = 6,    ///< every parameter back to the config the firmware started with
  kSave = 7,      ///< the running set into the store (outside the loop's thread)
  kRefused = 15,  ///< response only: a request that failed the CRC, counter or range checks
};
inline constexpr std::uint8_t kMaxRequestOp = 7;

/// Describe's parts: the name 4 characters a part (NUL-padded), then the rest.
enum class ParamDescPart : std::uint8_t {
  kNameFirst = 0,
  kNameLast = 11,  ///< 12 parts: 48 characters (params::kNameCapacity)
  kMeta = 12,      ///< byte 0 type (0 real, 1 bool, 2 integer), byte 1 bit 0 live, bit 1 restart
  kMin = 13,       ///< float32 bits
  kMax = 14,
  kDefault = 15,
};
inline constexpr std::uint8_t kParamNameCharsPerPart = 4;

/// A DBC multiplexed signal: its name, the operation it belongs to and its bits.
struct MuxSignal {
  const char* name;
  std::uint8_t op;
  std::uint8_t start_bit;
  std::uint8_t length;
};

struct ParamReq {
  static constexpr std::uint16_t kId = 0x124;
  static constexpr const char* kName = "GMB_ParamReq";
  static constexpr std::uint32_t kPeriodMs = 0;  ///< event: sent when the host asks
  static constexpr bool kHasTimeTag = false;
  static constexpr std::array kSignals{
      spec::integer("ReqOp", 12, 4, kMaxRequestOp), spec::integer("ReqArg", 20, 4, 15.0),
      spec::integer("ReqId", 24, 8, 255.0), spec::integer("ReqWord", 32, 32, 4294967295.0)};
  /// kSignals' first kCommonSignals are the DBC's own (the multiplexor first); the rest are the
  /// envelope's, which the DBC names per operation (kMuxSignals).
  static constexpr std::size_t kCommonSignals = 1;
  static constexpr std::array kMuxSignals{
      MuxSignal{"ReqDescPart", 1, 20, 4},   MuxSignal{"ReqDescId", 1, 24, 8},
      MuxSignal{"ReqGetId", 2, 24, 8},      MuxSignal{"ReqSetLoId", 3, 24, 8},
      MuxSignal{"ReqSetLoWord", 3, 32, 32}, MuxSignal{"ReqSetHiCommit", 4, 20, 1},
      MuxSignal{"ReqSetHiId", 4, 24, 8},    MuxSignal{"ReqSetHiWord", 4, 32, 32}};
  std::uint32_t op = 0;  ///< ParamOp
  std::uint32_t arg = 0;
  std::uint32_t id = 0;
  std::uint32_t word = 0;
  auto fields() { return std::tie(op, arg, id, word); }
};

struct ParamRsp {
  static constexpr std::uint16_t kId = 0x1A0;
  static constexpr const char* kName = "GMB_ParamRsp";
  static constexpr std::uint32_t kPeriodMs = 0;  ///< event: one or two per request
  static constexpr bool kHasTimeTag = false;
  static constexpr std::array kSignals{
      spec::integer("RspOp", 12, 4, 15.0),  spec::integer("RspStatus", 16, 3, 7.0),
      spec::flag("RspDropped", 19),         spec::integer("RspArg", 20, 4, 15.0),
      spec::integer("RspId", 24, 8, 255.0), spec::integer("RspWord", 32, 32, 4294967295.0)};
  static constexpr std::size_t kCommonSignals = 3;
  static constexpr std::array kMuxSignals{
      MuxSignal{"InfoCount", 0, 24, 8},       MuxSignal{"InfoHash", 0, 32, 32},
      MuxSignal{"DescPart", 1, 20, 4},        MuxSignal{"DescId", 1, 24, 8},
      MuxSignal{"DescWord", 1, 32, 32},       MuxSignal{"GetHalf", 2, 20, 1},
      MuxSignal{"GetId", 2, 24, 8},           MuxSignal{"GetWord", 2, 32, 32},
      MuxSignal{"SetLoId", 3, 24, 8},         MuxSignal{"SetHiId", 4, 24, 8},
      MuxSignal{"RefusedCounter", 15, 32, 32}};
  std::uint32_t op = 0;      ///< ParamOp: the request's (kRefused for a refused frame)
  std::uint32_t status = 0;  ///< 0 done, else params::ParamError
  bool dropped = false;      ///< requests were dropped (a flood) since the last response
  std::uint32_t arg = 0;
  std::uint32_t id = 0;
  std::uint32_t word = 0;
  auto fields() { return std::tie(op, status, dropped, arg, id, word); }
};

/// A request (the host's side: gimbal-param, the tests).
[[nodiscard]] constexpr ParamReq param_request(ParamOp op, std::uint32_t id = 0,
                                               std::uint32_t arg = 0, std::uint32_t word = 0) {
  return {.op = static_cast<std::uint32_t>(op), .arg = arg, .id = id, .word = word};
}

/// The two requests that set id to value (commit: apply with everything staged).
[[nodiscard]] constexpr std::array<ParamReq, 2> param_set_requests(std::uint32_t id, double value,
                                                                   bool commit) {
  const auto bits = std::bit_cast<std::uint64_t>(value);
  return {param_request(ParamOp::kSetLow, id, 0, static_cast<std::uint32_t>(bits)),
          param_request(ParamOp::kSetHigh, id, commit ? 1U : 0U,
                        static_cast<std::uint32_t>(bits >> 32U))};
}

/// A value from its two halves (a Get's GetHalf 0 and 1 words).
[[nodiscard]] constexpr double param_value(std::uint32_t low, std::uint32_t high) {
  return std::bit_cast<double>(static_cast<std::uint64_t>(high) << 32U | low);
}

/// A float32 of a describe part (its range and default).
[[nodiscard]] constexpr float param_float(std::uint32_t word) { return std::bit_cast<float>(word); }

}  // namespace gimbal::drivers::can
