#include "gimbal/firmware/app/param_link.hpp"

#include <bit>
#include <limits>

namespace gimbal::fw {

namespace can = drivers::can;
using params::ParamError;

static_assert(params::kMaxParams <= 255, "GMB_ParamRsp's InfoCount and the ids are 8 bits");

namespace {

constexpr std::uint32_t status_of(ParamError e) { return static_cast<std::uint32_t>(e); }

/// A double as float32 bits; beyond float's range it is +-inf (a cast would be undefined).
std::uint32_t float_bits(double v) {
  constexpr double kMax = std::numeric_limits<float>::max();
  const float f = v > kMax    ? std::numeric_limits<float>::infinity()
                  : v < -kMax ? -std::numeric_limits<float>::infinity()
                              : static_cast<float>(v);
  return std::bit_cast<std::uint32_t>(f);
}

}  // namespace

void ParamLink::push(const Entry& e) {
  if (size_ == kQueueDepth) {
    ++counters_.dropped;
    dropped_since_answer_ = true;
    return;
  }
  queue_[(head_ + size_) % kQueueDepth] = e;
  ++size_;
}

void ParamLink::on_frame(can::RxVerdict v, const can::ParamReq& req, const hal::CanFrame& frame) {
  if (can::is_accepted(v)) {
    ++counters_.requests;
    push({.req = req, .refused = false});
  } else {
    ++counters_.refused_frames;
    const std::uint32_t counter =
        frame.dlc >= 2 ? static_cast<std::uint32_t>(frame.data[1] & 0x0FU) : kNoCounter;
    push({.req = {}, .refused = true, .counter = counter});
  }
}

can::ParamRsp ParamLink::response(can::ParamOp op, std::uint32_t id) {
  can::ParamRsp r;
  r.op = static_cast<std::uint32_t>(op);
  r.id = id;
  r.dropped = dropped_since_answer_;
  dropped_since_answer_ = false;
  return r;
}

std::size_t ParamLink::describe(const ParamService& service, const can::ParamReq& r,
                                can::ParamRsp& out) {
  const auto id = static_cast<std::uint16_t>(r.id);
  const auto info = service.describe(id);
  if (!info) {
    out.status = status_of(info.error());
    return 1;
  }
  out.arg = r.arg;
  const auto part = static_cast<can::ParamDescPart>(r.arg);
  if (r.arg <= static_cast<std::uint32_t>(can::ParamDescPart::kNameLast)) {
    std::uint32_t w = 0;
    for (std::uint32_t k = 0; k < can::kParamNameCharsPerPart; ++k) {
      const std::size_t at = r.arg * can::kParamNameCharsPerPart + k;
      const auto c = static_cast<unsigned char>(at < info->name.size() ? info->name[at] : '\0');
      w |= static_cast<std::uint32_t>(c) << (8U * k);
    }
    out.word = w;
  } else if (part == can::ParamDescPart::kMeta) {
    out.word = static_cast<std::uint32_t>(info->type) | (info->live ? 1U << 8U : 0U) |
               (info->restart ? 1U << 9U : 0U);
  } else if (part == can::ParamDescPart::kMin) {
    out.word = float_bits(info->range.lo);
  } else if (part == can::ParamDescPart::kMax) {
    out.word = float_bits(info->range.hi);
  } else {
    const auto d = service.default_value(id);
    out.word = d ? float_bits(*d) : 0U;
    out.status = d ? 0U : status_of(d.error());
  }
  return 1;
}

std::size_t ParamLink::get(const ParamService& service, const can::ParamReq& r,
                           std::span<can::ParamRsp, kMaxFramesPerAnswer> out) {
  const auto v = service.get(static_cast<std::uint16_t>(r.id));
  if (!v) {
    out[0].status = status_of(v.error());
    return 1;
  }
  const auto bits = std::bit_cast<std::uint64_t>(*v);
  out[1] = out[0];
  out[1].dropped = false;
  out[0].word = static_cast<std::uint32_t>(bits);
  out[1].word = static_cast<std::uint32_t>(bits >> 32U);
  out[1].arg = 1;
  return 2;
}

std::uint32_t ParamLink::set_high(ParamService& service, can::Mode mode, const can::ParamReq& r) {
  const bool paired = have_low_ && low_id_ == r.id;
  have_low_ = false;
  if (!paired || r.arg > 1U) {
    ++counters_.bad_requests;
    return status_of(ParamError::kBadRequest);
  }
  const double value = can::param_value(low_word_, r.word);
  const auto ok = service.set(static_cast<std::uint16_t>(r.id), value, mode, r.arg == 1U);
  return ok ? 0U : status_of(ok.error());
}

std::size_t ParamLink::answer(ParamService& service, can::Mode mode,
                              std::span<can::ParamRsp, kMaxFramesPerAnswer> out) {
  if (ticks_since_refusal_answer_ < kRefusedAnswerTicks) {
    ++ticks_since_refusal_answer_;
  }
  if (size_ == 0) {
    return 0;
  }
  const Entry e = queue_[head_];
  head_ = (head_ + 1) % kQueueDepth;
  --size_;
  const can::ParamReq& r = e.req;
  if (e.refused) {
    if (ticks_since_refusal_answer_ < kRefusedAnswerTicks) {
      ++counters_.refusals_unanswered;
      dropped_since_answer_ = true;  // said by the next answer
      return 0;
    }
    ticks_since_refusal_answer_ = 0;
    ++counters_.answered;
    out[0] = response(can::ParamOp::kRefused, 0);
    out[0].status = status_of(ParamError::kBadRequest);
    out[0].word = e.counter;
    return 1;
  }
  ++counters_.answered;
  const auto op = static_cast<can::ParamOp>(r.op);
  out[0] = response(op, r.id);
  switch (op) {
    case can::ParamOp::kInfo:
      if (!have_info_) {  // two walks of the schema, once
        count_ = ParamService::count();
        hash_ = params::schema_hash();
        have_info_ = true;
      }
      out[0].id = count_;
      out[0].word = hash_;
      return 1;
    case can::ParamOp::kDescribe:
      return describe(service, r, out[0]);
    case can::ParamOp::kGet:
      return get(service, r, out);
    case can::ParamOp::kSetLow:
      have_low_ = true;
      low_id_ = r.id;
      low_word_ = r.word;
      return 1;
    case can::ParamOp::kSetHigh:
      out[0].status = set_high(service, mode, r);
      return 1;
    case can::ParamOp::kCommit:
      service.commit();
      return 1;
    case can::ParamOp::kRevert: {
      const auto ok = service.revert(mode);
      out[0].status = ok ? 0U : status_of(ok.error());
      return 1;
    }
    case can::ParamOp::kSave:
      ++counters_.saves;
      ++saves_pending_;
      dropped_since_answer_ = dropped_since_answer_ || out[0].dropped;  // said by its answer
      --counters_.answered;  // answered by save_response()
      return 0;
    case can::ParamOp::kRefused:
      break;
  }
  ++counters_.bad_requests;  // the receiver's range check keeps ReqOp <= 7: not reached
  out[0].status = status_of(ParamError::kBadRequest);
  return 1;
}

can::ParamRsp ParamLink::save_response(bool saved) {
  saves_pending_ = saves_pending_ > 0 ? saves_pending_ - 1 : 0;
  ++counters_.answered;
  can::ParamRsp r = response(can::ParamOp::kSave, 0);
  r.status = saved ? 0U : status_of(ParamError::kStoreFailed);
  return r;
}

}  // namespace gimbal::fw
