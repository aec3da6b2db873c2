// The capture format: can-utils candump log files, as `candump -l` writes and `canplayer`
// reads (docs/protocols/capture.md). One frame per line:
//
//   (1436509052.249713) vcan0 123#DEADBEEF
//
// CaptureFrame is one such line; format_frame() writes it in exactly candump -l's form, the
// reader (reader.hpp) parses it back. Host-only: std::string is fine here.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace gimbal::capture {

/// Flags of the SocketCAN identifier word, as they appear in an 8-digit log identifier.
inline constexpr std::uint32_t kCanEffFlag = 0x8000'0000U;  ///< extended frame
inline constexpr std::uint32_t kCanRtrFlag = 0x4000'0000U;  ///< remote request
inline constexpr std::uint32_t kCanErrFlag = 0x2000'0000U;  ///< error frame
inline constexpr std::uint32_t kCanSffMask = 0x0000'07FFU;
inline constexpr std::uint32_t kCanEffMask = 0x1FFF'FFFFU;
inline constexpr std::size_t kMaxIfaceLength = 15;  ///< IFNAMSIZ - 1, as canplayer checks

/// The optional trailing direction field (`candump -x`, asc2log, python-can): ` R` or ` T`.
enum class Direction : std::uint8_t { kNone, kRx, kTx };

struct CaptureFrame {
  std::uint64_t time_us = 0;  ///< the line's (seconds.micros), in microseconds
  std::string iface;          ///< interface name as logged, e.g. "can0"
  std::uint32_t id = 0;       ///< 11- or 29-bit identifier; for an error frame its error class
  bool extended = false;      ///< 8-digit identifier (not set for error frames)
  bool remote = false;        ///< `ID#R`: remote request; dlc is the requested length
  bool error = false;         ///< CAN_ERR_FLAG set in an 8-digit identifier
  bool fd = false;            ///< `ID##<flags><data>`: a CAN FD frame
  std::uint8_t fd_flags = 0;  ///< CAN FD flags nibble (1 BRS, 2 ESI); 0 unless fd
  std::uint8_t dlc = 0;       ///< data length in bytes: 0..8 (0..64 for CAN FD)
  std::uint8_t len8_dlc = 0;  ///< raw DLC 9..15 of a classic 8-byte frame (`_X` suffix), else 0
  Direction direction = Direction::kNone;
  std::array<std::uint8_t, 64> data{};
};

/// Compares everything the log line carries (time, interface, identifier, flags, dlc, the
/// first dlc data bytes, direction). Data bytes past dlc are ignored.
[[nodiscard]] bool same_frame(const CaptureFrame& a, const CaptureFrame& b);

/// Why a frame cannot be written (the line would not read back as the same frame).
enum class FormatError : std::uint8_t {
  kNone,
  kBadIface,      ///< empty, longer than 15 characters, or with a byte that is not printable
  kBadId,         ///< above 0x7FF (standard), 0x1FFFFFFF (extended, error class)
  kBadDlc,        ///< above 8 (64 for CAN FD), len8_dlc not 0 or 9..15 with dlc 8, ...
  kBadFlags,      ///< inconsistent: remote + error, fd + remote, fd_flags > 15, ...
  kTimeTooLarge,  ///< seconds need more than 12 digits
};

/// Checks that `f` has a log form that reads back as `f`.
[[nodiscard]] FormatError check_frame(const CaptureFrame& f);

/// The frame as candump -l writes it, without the newline:
/// `(%010llu.%06llu) iface ID#DATA` (3 hex digits standard, 8 extended, uppercase hex;
/// `ID#R` or `ID#R<dlc>` remote; error frames `%08X` of id | CAN_ERR_FLAG; CAN FD
/// `ID##<flags><data>`; `_<len8_dlc>` after 8 data bytes; ` R`/` T` when direction is set).
/// Call check_frame() first: an invalid frame is formatted with its fields clamped.
[[nodiscard]] std::string format_frame(const CaptureFrame& f);

[[nodiscard]] std::string_view to_string(FormatError e);

}  // namespace gimbal::capture
