#include "param_client.hpp"

#include <iterator>

#include "gimbal/firmware/params/param_table.hpp"

namespace gimbal::tools::param {

namespace can = drivers::can;
using can::ParamOp;

namespace {
/// RspStatus BadRequest: a SetHigh whose SetLow the firmware did not hold.
constexpr std::uint32_t kStatusBadRequest = 6;
static_assert(kStatusBadRequest == static_cast<std::uint32_t>(fw::params::ParamError::kBadRequest));
}  // namespace

const char* to_string(ClientError e) {
  switch (e) {
    case ClientError::kNoAnswer:
      return "no answer from the gimbal";
    case ClientError::kRefused:
      return "refused by the gimbal";
    case ClientError::kBadResponse:
      return "an answer that does not fit the request";
  }
  return "?";
}

const char* status_name(std::uint32_t status) {
  static constexpr const char* kNames[] = {"done",         "unknown id",  "wrong type",
                                           "out of range", "unsafe mode", "refused by the rules",
                                           "bad request",  "store failed"};
  return status < std::size(kNames) ? kNames[status] : "unknown status";
}

std::expected<can::ParamRsp, ClientError> ParamClient::ask(const can::ParamReq& r, bool has_id,
                                                           bool second_half) {
  for (int attempt = 0; attempt < attempts_; ++attempt) {
    ++sent_;
    const std::optional<std::uint8_t> counter = transport_.send(r);
    if (!counter) {
      continue;
    }
    // Answers to earlier requests (a late one after a timeout) are passed over.
    for (int stale = 0; stale < 8; ++stale) {
      const auto rsp = transport_.receive();
      if (!rsp) {
        break;  // timed out: ask again
      }
      if (rsp->op == static_cast<std::uint32_t>(ParamOp::kRefused)) {
        if (rsp->word == *counter) {
          break;  // this frame was refused (CRC, counter): ask again
        }
        continue;  // another frame's refusal
      }
      if (rsp->op != r.op || (has_id && rsp->id != r.id)) {
        continue;
      }
      if (second_half && rsp->arg != 0U) {
        continue;  // the high half of an earlier Get
      }
      if (rsp->status != 0U) {
        status_ = rsp->status;
        return std::unexpected(ClientError::kRefused);
      }
      return *rsp;
    }
  }
  return std::unexpected(ClientError::kNoAnswer);
}

std::expected<ParamInfo, ClientError> ParamClient::info() {
  const auto r = ask(can::param_request(ParamOp::kInfo), false);
  if (!r) {
    return std::unexpected(r.error());
  }
  return ParamInfo{.count = static_cast<std::uint16_t>(r->id), .schema_hash = r->word};
}

std::expected<std::uint32_t, ClientError> ParamClient::describe_word(std::uint16_t id,
                                                                     std::uint32_t part) {
  for (int again = 0; again < attempts_; ++again) {
    const auto r = ask(can::param_request(ParamOp::kDescribe, id, part), true);
    if (!r) {
      return std::unexpected(r.error());
    }
    if (r->arg == part) {
      return r->word;
    }
  }
  return std::unexpected(ClientError::kBadResponse);
}

std::expected<std::string, ClientError> ParamClient::name(std::uint16_t id) {
  std::string out;
  for (std::uint32_t part = 0; part <= static_cast<std::uint32_t>(can::ParamDescPart::kNameLast);
       ++part) {
    const auto w = describe_word(id, part);
    if (!w) {
      return std::unexpected(w.error());
    }
    for (std::uint32_t k = 0; k < can::kParamNameCharsPerPart; ++k) {
      const auto c = static_cast<char>((*w >> (8U * k)) & 0xFFU);
      if (c == '\0') {
        return out;
      }
      out.push_back(c);
    }
  }
  return out;
}

std::expected<ParamDescription, ClientError> ParamClient::describe(std::uint16_t id) {
  ParamDescription d;
  d.id = id;
  auto n = name(id);
  if (!n) {
    return std::unexpected(n.error());
  }
  d.name = std::move(*n);
  std::uint32_t words[4] = {};
  for (std::uint32_t i = 0; i < 4; ++i) {
    const auto w = describe_word(id, static_cast<std::uint32_t>(can::ParamDescPart::kMeta) + i);
    if (!w) {
      return std::unexpected(w.error());
    }
    words[i] = *w;
  }
  d.type = static_cast<std::uint8_t>(words[0] & 0xFFU);
  d.live = ((words[0] >> 8U) & 1U) != 0;
  d.restart = ((words[0] >> 9U) & 1U) != 0;
  d.min = can::param_float(words[1]);
  d.max = can::param_float(words[2]);
  d.default_value = can::param_float(words[3]);
  return d;
}

std::expected<double, ClientError> ParamClient::get(std::uint16_t id) {
  for (int again = 0; again < attempts_; ++again) {
    const auto low = ask(can::param_request(ParamOp::kGet, id), true, true);
    if (!low) {
      return std::unexpected(low.error());
    }
    const auto high = transport_.receive();
    if (high && high->op == low->op && high->id == id && high->arg == 1U) {
      return can::param_value(low->word, high->word);
    }
    // The high half was lost: ask for both again.
  }
  return std::unexpected(ClientError::kNoAnswer);
}

std::expected<void, ClientError> ParamClient::set(std::uint16_t id, double value, bool commit) {
  const auto reqs = can::param_set_requests(id, value, commit);
  for (int again = 0; again < attempts_; ++again) {
    if (const auto low = ask(reqs[0], true); !low) {
      return std::unexpected(low.error());
    }
    const auto high = ask(reqs[1], true);
    if (high) {
      return {};
    }
    if (high.error() != ClientError::kRefused || status_ != kStatusBadRequest) {
      return std::unexpected(high.error());
    }
    // BadRequest: the firmware did not hold our SetLow (lost, or another sender's between).
  }
  return std::unexpected(ClientError::kNoAnswer);
}

std::expected<void, ClientError> ParamClient::commit() {
  const auto r = ask(can::param_request(ParamOp::kCommit), false);
  return r ? std::expected<void, ClientError>{} : std::unexpected(r.error());
}

std::expected<void, ClientError> ParamClient::revert() {
  const auto r = ask(can::param_request(ParamOp::kRevert), false);
  return r ? std::expected<void, ClientError>{} : std::unexpected(r.error());
}

std::expected<void, ClientError> ParamClient::save() {
  const auto r = ask(can::param_request(ParamOp::kSave), false);
  return r ? std::expected<void, ClientError>{} : std::unexpected(r.error());
}

std::expected<std::optional<std::uint16_t>, ClientError> ParamClient::find(
    const std::string& wanted) {
  const auto i = info();
  if (!i) {
    return std::unexpected(i.error());
  }
  for (std::uint16_t id = 0; id < i->count; ++id) {
    const auto n = name(id);
    if (!n) {
      return std::unexpected(n.error());
    }
    if (*n == wanted) {
      return id;
    }
  }
  return std::optional<std::uint16_t>{};
}

}  // namespace gimbal::tools::param
