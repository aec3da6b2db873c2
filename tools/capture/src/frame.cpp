#include "gimbal/capture/frame.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace gimbal::capture {

namespace {

constexpr std::array<char, 16> kHex = {'0', '1', '2', '3', '4', '5', '6', '7',
                                       '8', '9', 'A', 'B', 'C', 'D', 'E', 'F'};
constexpr std::uint64_t kMaxSeconds = 999'999'999'999ULL;  // 12 digits, as the reader takes

void put_hex(std::string& s, std::uint32_t value, int digits) {
  for (int i = digits - 1; i >= 0; --i) {
    s.push_back(kHex[(value >> (4 * i)) & 0xFU]);
  }
}

void put_decimal(std::string& s, std::uint64_t value, int min_digits) {
  std::array<char, 24> buf{};
  int n = 0;
  do {
    buf[static_cast<std::size_t>(n++)] = static_cast<char>('0' + value % 10U);
    value /= 10U;
  } while (value != 0U);
  while (n < min_digits) {
    buf[static_cast<std::size_t>(n++)] = '0';
  }
  while (n > 0) {
    s.push_back(buf[static_cast<std::size_t>(--n)]);
  }
}

bool printable_iface(std::string_view s) {
  return !s.empty() && s.size() <= kMaxIfaceLength &&
         std::all_of(s.begin(), s.end(), [](char c) { return c > ' ' && c < 0x7F; });
}

}  // namespace

bool same_frame(const CaptureFrame& a, const CaptureFrame& b) {
  if (a.time_us != b.time_us || a.iface != b.iface || a.id != b.id || a.extended != b.extended ||
      a.remote != b.remote || a.error != b.error || a.fd != b.fd || a.fd_flags != b.fd_flags ||
      a.dlc != b.dlc || a.len8_dlc != b.len8_dlc || a.direction != b.direction) {
    return false;
  }
  if (a.remote) {
    return true;  // a remote request carries no data bytes
  }
  const std::size_t n = std::min<std::size_t>(a.dlc, a.data.size());
  return std::equal(a.data.begin(), a.data.begin() + static_cast<std::ptrdiff_t>(n),
                    b.data.begin());
}

FormatError check_frame(const CaptureFrame& f) {
  if (!printable_iface(f.iface)) {
    return FormatError::kBadIface;
  }
  if (f.time_us / 1'000'000U > kMaxSeconds) {
    return FormatError::kTimeTooLarge;
  }
  if ((f.remote && (f.error || f.fd)) || (f.error && (f.fd || f.extended)) ||
      (!f.fd && f.fd_flags != 0) || f.fd_flags > 0xF) {
    return FormatError::kBadFlags;
  }
  if (f.error ? f.id > kCanEffMask : f.id > (f.extended ? kCanEffMask : kCanSffMask)) {
    return FormatError::kBadId;
  }
  if (f.dlc > (f.fd ? 64 : 8)) {
    return FormatError::kBadDlc;
  }
  if (f.len8_dlc != 0 && (f.fd || f.dlc != 8 || f.len8_dlc < 9 || f.len8_dlc > 15)) {
    return FormatError::kBadDlc;
  }
  return FormatError::kNone;
}

std::string format_frame(const CaptureFrame& f) {
  std::string s;
  s.reserve(40U + f.iface.size() + (std::size_t{2} * f.dlc));
  s.push_back('(');
  put_decimal(s, f.time_us / 1'000'000U, 10);
  s.push_back('.');
  put_decimal(s, f.time_us % 1'000'000U, 6);
  s += ") ";
  s += f.iface;
  s.push_back(' ');
  if (f.error) {
    put_hex(s, (f.id & kCanEffMask) | kCanErrFlag, 8);
  } else if (f.extended) {
    put_hex(s, f.id & kCanEffMask, 8);
  } else {
    put_hex(s, f.id & kCanSffMask, 3);
  }
  s.push_back('#');
  const std::size_t len = std::min<std::size_t>(f.dlc, f.fd ? 64U : 8U);
  if (f.remote && !f.fd) {
    s.push_back('R');
    if (len != 0U) {  // candump prints a non-zero requested length
      s.push_back(kHex[len & 0xFU]);
      if (len == 8U && f.len8_dlc > 8 && f.len8_dlc <= 15) {
        s.push_back('_');
        s.push_back(kHex[f.len8_dlc & 0xFU]);
      }
    }
  } else {
    if (f.fd) {
      s.push_back('#');
      s.push_back(kHex[f.fd_flags & 0xFU]);
    }
    for (std::size_t i = 0; i < len; ++i) {
      put_hex(s, f.data[i], 2);
    }
    if (!f.fd && len == 8U && f.len8_dlc > 8 && f.len8_dlc <= 15) {
      s.push_back('_');
      s.push_back(kHex[f.len8_dlc & 0xFU]);
    }
  }
  if (f.direction == Direction::kRx) {
    s += " R";
  } else if (f.direction == Direction::kTx) {
    s += " T";
  }
  return s;
}

std::string_view to_string(FormatError e) {
  switch (e) {
    case FormatError::kNone:
      return "ok";
    case FormatError::kBadIface:
      return "bad interface name";
    case FormatError::kBadId:
      return "identifier out of range";
    case FormatError::kBadDlc:
      return "bad length";
    case FormatError::kBadFlags:
      return "inconsistent flags";
    case FormatError::kTimeTooLarge:
      return "timestamp too large";
  }
  return "?";
}

}  // namespace gimbal::capture
