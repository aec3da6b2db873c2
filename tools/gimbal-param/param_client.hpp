#pragma once
// The host's side of the parameter service (GMB_ParamReq -> GMB_ParamRsp;
// docs/firmware/parameters.md, "On CAN"; docs/tools/gimbal-param.md): one request at a time,
// each answered or asked again, over any ParamTransport (SocketCAN in gimbal-param, the
// simulated board in the tests).
//
// - A request is sent with the next E2E counter and waits for its answer (the same operation
//   and id) up to the transport's timeout. A Refused answer with that counter (the firmware's
//   receiver refused this frame: the first frame of a new sender can be a counter jump) or no
//   answer is asked again, at most `attempts` times in all; a Refused answer with another
//   counter is someone else's and is passed over.
// - A set is SetLow then SetHigh; a SetHigh refused as BadRequest (its SetLow lost) is sent
//   again from its SetLow.
#include <cstdint>
#include <expected>
#include <optional>
#include <string>
#include <vector>

#include "gimbal/drivers/can/param_messages.hpp"

namespace gimbal::tools::param {

/// What carries the frames: send one request, wait for the next response.
class ParamTransport {
 public:
  virtual ~ParamTransport() = default;
  /// Sends the request (the transport adds the E2E counter and CRC): the counter it used, or
  /// nothing when the bus refused the frame.
  [[nodiscard]] virtual std::optional<std::uint8_t> send(const drivers::can::ParamReq& r) = 0;
  /// The next GMB_ParamRsp that passed the receiver's checks, or nothing within the timeout.
  [[nodiscard]] virtual std::optional<drivers::can::ParamRsp> receive() = 0;
};

enum class ClientError : std::uint8_t {
  kNoAnswer,     ///< no answer after every attempt
  kRefused,      ///< the firmware answered with a status (see status())
  kBadResponse,  ///< an answer that does not fit the request
};

struct ParamDescription {
  std::uint16_t id = 0;
  std::string name;
  std::uint8_t type = 0;  ///< 0 real, 1 bool, 2 integer
  bool live = false;      ///< in effect at the next task boundary, set in any mode
  bool restart = false;   ///< in effect at the next start, set in any mode
  float min = 0.0F;
  float max = 0.0F;
  float default_value = 0.0F;
};

struct ParamInfo {
  std::uint16_t count = 0;
  std::uint32_t schema_hash = 0;
};

[[nodiscard]] const char* to_string(ClientError e);
/// The firmware's status code as a word (RspStatus: "unknown id", "out of range", ...).
[[nodiscard]] const char* status_name(std::uint32_t status);

class ParamClient {
 public:
  explicit ParamClient(ParamTransport& transport, int attempts = 4)
      : transport_(transport), attempts_(attempts) {}

  [[nodiscard]] std::expected<ParamInfo, ClientError> info();
  /// The name only (parts until the NUL): what finding a name by id needs.
  [[nodiscard]] std::expected<std::string, ClientError> name(std::uint16_t id);
  [[nodiscard]] std::expected<ParamDescription, ClientError> describe(std::uint16_t id);
  [[nodiscard]] std::expected<double, ClientError> get(std::uint16_t id);
  [[nodiscard]] std::expected<void, ClientError> set(std::uint16_t id, double value, bool commit);
  [[nodiscard]] std::expected<void, ClientError> commit();
  [[nodiscard]] std::expected<void, ClientError> revert();
  [[nodiscard]] std::expected<void, ClientError> save();
  /// The id of a name: every id's name until it is found (nullopt: no such name).
  [[nodiscard]] std::expected<std::optional<std::uint16_t>, ClientError> find(
      const std::string& name);

  /// The status of the last kRefused (RspStatus).
  [[nodiscard]] std::uint32_t status() const { return status_; }
  /// Requests sent, attempts included.
  [[nodiscard]] std::uint64_t sent() const { return sent_; }

 private:
  /// Sends r until an answer to it comes (its op and, where it has one, its id); a status other
  /// than 0 is kRefused with status_ set.
  [[nodiscard]] std::expected<drivers::can::ParamRsp, ClientError> ask(
      const drivers::can::ParamReq& r, bool has_id, bool second_half = false);
  [[nodiscard]] std::expected<std::uint32_t, ClientError> describe_word(std::uint16_t id,
                                                                        std::uint32_t part);

  ParamTransport& transport_;
  int attempts_;
  std::uint32_t status_ = 0;
  std::uint64_t sent_ = 0;
};

}  // namespace gimbal::tools::param
