#include "gimbal/replay/retime.hpp"

#include <algorithm>
#include <sstream>

#include "gimbal/capture/writer.hpp"
#include "gimbal/drivers/can/codec.hpp"
#include "gimbal/drivers/can/crc8.hpp"
#include "gimbal/drivers/can/messages.hpp"

namespace gimbal::replay {

namespace can = drivers::can;

namespace {

constexpr std::uint32_t kTagMask = (1U << 20) - 1U;

/// Decodes an INS frame, moves its tag by shift_us (mod 2^20) and encodes it again with its
/// own counter. False when it does not decode.
template <class Msg>
bool retag(LoadedCapture::Frame& f, std::int64_t shift_us) {
  can::Payload p{};
  std::copy_n(f.data.begin(), p.size(), p.begin());
  Msg m;
  if (f.dlc != can::kFrameDlc || !can::check_e2e_crc(Msg::kId, p) ||
      can::unpack(p, m) != can::DecodeStatus::kOk) {
    return false;
  }
  m.time_tag_us =
      static_cast<std::uint32_t>(static_cast<std::int64_t>(m.time_tag_us) + shift_us) & kTagMask;
  const can::RawFrame out = can::encode(m, can::e2e_p11_counter(p));
  std::copy_n(out.data.begin(), 8, f.data.begin());
  return true;
}

}  // namespace

RetimeResult retime(const LoadedCapture& capture, const RetimeOptions& o) {
  RetimeResult r;
  std::ostringstream out;
  capture::CaptureWriter writer(out, o.iface);
  const std::int64_t shift =
      static_cast<std::int64_t>(o.new_epoch_us) - static_cast<std::int64_t>(o.old_epoch_us);
  if (o.lead_in_us) {
    hal::CanFrame lead;
    lead.id = kLeadInId;
    lead.dlc = 0;
    lead.rx_time_ns = *o.lead_in_us * 1000U;
    (void)writer.write(lead);
  }
  for (LoadedCapture::Frame f : capture.frames) {
    if (!o.keep_all && !is_gimbal_rx_id(f.id)) {
      ++r.dropped;
      continue;
    }
    const std::int64_t t = static_cast<std::int64_t>(f.time_us) + shift;
    bool ok = t >= 0 && (!o.lead_in_us || static_cast<std::uint64_t>(t) >= *o.lead_in_us);
    bool tagged = true;
    switch (f.id) {
      case can::InsAttitude1::kId:
        ok = ok && retag<can::InsAttitude1>(f, shift);
        break;
      case can::InsAttitude2::kId:
        ok = ok && retag<can::InsAttitude2>(f, shift);
        break;
      case can::InsRates1::kId:
        ok = ok && retag<can::InsRates1>(f, shift);
        break;
      case can::InsRates2::kId:
        ok = ok && retag<can::InsRates2>(f, shift);
        break;
      default:
        tagged = false;
        break;
    }
    if (!ok) {
      ++r.refused;
      continue;
    }
    hal::CanFrame h;
    h.id = f.id;
    h.dlc = f.dlc;
    std::copy_n(f.data.begin(), 8, h.data.begin());
    h.rx_time_ns = static_cast<std::uint64_t>(t) * 1000U;
    if (writer.write(h)) {
      ++r.frames;
      r.retagged += tagged ? 1U : 0U;
    } else {
      ++r.refused;
    }
  }
  r.log = out.str();
  return r;
}

}  // namespace gimbal::replay
