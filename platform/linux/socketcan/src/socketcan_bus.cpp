// SocketCAN adapter: CAN_RAW socket, kernel receive timestamps, error-frame decoding.
#include "gimbal/platform/linux/socketcan_bus.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>
#include <utility>

#include "gimbal/platform/linux/monotonic_clock.hpp"

namespace gimbal::platform::linux_os {
namespace {

constexpr std::uint8_t kPassiveLevel = 128;  // TEC/REC at or above: error-passive

bool all_below_passive(const CanErrorTracking& t) {
  return t.tx_error_counter < kPassiveLevel && t.rx_error_counter < kPassiveLevel;
}

}  // namespace

void apply_error_frame(std::uint32_t can_id, std::span<const std::uint8_t, 8> data,
                       CanErrorTracking& t) {
  ++t.error_frames;
  const bool counters_valid = (can_id & CAN_ERR_CNT) != 0U;
  if (counters_valid) {
    t.tx_error_counter = data[6];
    t.rx_error_counter = data[7];
  }
  if ((can_id & CAN_ERR_BUSOFF) != 0U) {
    if (t.state != hal::BusState::kBusOff) {
      ++t.bus_off_events;
    }
    t.state = hal::BusState::kBusOff;
    return;
  }
  if ((can_id & CAN_ERR_RESTARTED) != 0U) {
    t.state = hal::BusState::kErrorActive;
  }
  if ((can_id & CAN_ERR_CRTL) != 0U) {
    const std::uint8_t crtl = data[1];
    if ((crtl & CAN_ERR_CRTL_RX_OVERFLOW) != 0U) {
      ++t.controller_rx_overflows;
    }
    if ((crtl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0U) {
      t.state = hal::BusState::kErrorPassive;
      return;
    }
    if ((crtl & CAN_ERR_CRTL_ACTIVE) != 0U && t.state == hal::BusState::kErrorPassive) {
      t.state = hal::BusState::kErrorActive;
      return;
    }
  }
  if (counters_valid && t.state == hal::BusState::kErrorPassive && all_below_passive(t)) {
    t.state = hal::BusState::kErrorActive;
  }
}

void note_data_frame(CanErrorTracking& t) {
  if (t.state == hal::BusState::kBusOff) {
    t.state = hal::BusState::kErrorActive;
  }
}

SocketCanBus::SocketCanBus(SocketCanConfig config) : config_(std::move(config)) {}

SocketCanBus::~SocketCanBus() { close(); }

void SocketCanBus::close() {
  if (fd_ >= 0) {
    (void)::close(fd_);
    fd_ = -1;
  }
}

hal::Status SocketCanBus::fail(hal::Error error, const char* what, int err) {
  error_message_ = "socketcan '" + config_.interface + "': " + what;
  if (err != 0) {
    error_message_ += ": ";
    error_message_ += std::strerror(err);
  }
  return std::unexpected(error);
}

hal::Status SocketCanBus::open() {
  close();
  error_message_.clear();
  const std::string& name = config_.interface;
  if (name.empty() || name.size() >= IFNAMSIZ) {
    return fail(hal::Error::kInvalidArgument, "interface name empty or too long", 0);
  }
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    const int err = errno;
    return fail(hal::Error::kUnavailable,
                err == EAFNOSUPPORT ? "socket(PF_CAN, CAN_RAW) failed (this kernel has no CAN)"
                                    : "socket(PF_CAN, CAN_RAW) failed",
                err);
  }
  fd_ = fd;
  const unsigned index = if_nametoindex(name.c_str());
  if (index == 0U) {
    const int err = errno;
    close();
    return fail(hal::Error::kUnavailable, "no such network interface", err);
  }
  const int on = 1;
  // Every class of error frame: the bus state is only known through them.
  const can_err_mask_t err_mask = CAN_ERR_MASK;
  if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask)) != 0 ||
      setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on)) != 0 ||
      setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof(on)) != 0) {
    const int err = errno;
    close();
    return fail(hal::Error::kIo, "setsockopt (error filter, timestamps, overflow count)", err);
  }
  const int rcvbuf = static_cast<int>(config_.rx_buffer_bytes);
  if (rcvbuf > 0 && setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof(rcvbuf)) != 0) {
    const int err = errno;
    close();
    return fail(hal::Error::kIo, "setsockopt(SO_RCVBUF)", err);
  }
  const int sndbuf = static_cast<int>(config_.tx_buffer_bytes);
  if (sndbuf > 0 && setsockopt(fd_, SOL_SOCKET, SO_SNDBUF, &sndbuf, sizeof(sndbuf)) != 0) {
    const int err = errno;
    close();
    return fail(hal::Error::kIo, "setsockopt(SO_SNDBUF)", err);
  }
  // The hal frame has no RTR flag: receive data frames only (empty filter list semantics).
  if (hal::Status s = DoSetFilters({}); !s) {
    close();
    return s;
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-reinterpret-cast): the sockets API
  if (bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0) {
    const int err = errno;
    close();
    return fail(hal::Error::kUnavailable, "bind failed (not a CAN interface?)", err);
  }
  errors_ = {};
  return {};
}

hal::Status SocketCanBus::DoSend(const hal::CanFrame& frame) {
  if (fd_ < 0) {
    return std::unexpected(hal::Error::kUnavailable);
  }
  if (errors_.state == hal::BusState::kBusOff) {
    return std::unexpected(hal::Error::kBusOff);
  }
  can_frame out{};
  out.can_id = frame.extended ? (frame.id | CAN_EFF_FLAG) : frame.id;
  out.len = frame.dlc;
  std::copy_n(frame.data.begin(), frame.dlc, std::begin(out.data));
  const ssize_t n = ::write(fd_, &out, sizeof(out));
  if (n == static_cast<ssize_t>(sizeof(out))) {
    ++tx_frames_;
    return {};
  }
  const int err = n < 0 ? errno : EIO;
  if (err == ENOBUFS || err == EAGAIN) {
    ++tx_dropped_;
    return std::unexpected(hal::Error::kWouldBlock);
  }
  return fail(err == ENETDOWN ? hal::Error::kUnavailable : hal::Error::kIo, "write", err);
}

gimbal::Result<hal::CanFrame, hal::Error> SocketCanBus::DoReceive() {
  if (fd_ < 0) {
    return std::unexpected(hal::Error::kUnavailable);
  }
  for (;;) {  // error frames are consumed here; the loop ends on a data frame or an empty queue
    can_frame in{};
    iovec iov{&in, sizeof(in)};
    alignas(cmsghdr)
        std::array<char, CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))>
            control{};
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control.data();
    msg.msg_controllen = control.size();
    const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (n < 0) {
      const int err = errno;
      if (err == EAGAIN || err == EINTR) {
        return std::unexpected(hal::Error::kWouldBlock);
      }
      return std::unexpected(fail(hal::Error::kIo, "recvmsg", err).error());
    }
    if (n != static_cast<ssize_t>(sizeof(in))) {
      continue;  // not a classic frame (CAN FD is not enabled): ignore
    }
    std::uint64_t rx_real_ns = 0;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level != SOL_SOCKET) {
        continue;
      }
      if (c->cmsg_type == SCM_TIMESTAMPNS) {
        timespec ts{};
        std::memcpy(&ts, CMSG_DATA(c), sizeof(ts));
        rx_real_ns = ns_of(ts);
      } else if (c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t dropped = 0;
        std::memcpy(&dropped, CMSG_DATA(c), sizeof(dropped));
        socket_rx_dropped_ += dropped - last_rxq_ovfl_;  // unsigned: wraps correctly
        last_rxq_ovfl_ = dropped;
      }
    }
    if ((in.can_id & CAN_ERR_FLAG) != 0U) {
      apply_error_frame(in.can_id, std::span<const std::uint8_t, 8>(in.data), errors_);
      continue;
    }
    if ((in.can_id & CAN_RTR_FLAG) != 0U) {
      continue;  // excluded by the filters; a race with set_filters() may let one through
    }
    hal::CanFrame out{};
    out.extended = (in.can_id & CAN_EFF_FLAG) != 0U;
    out.id = in.can_id & (out.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
    out.dlc = std::min<std::uint8_t>(in.len, 8);
    std::copy_n(std::begin(in.data), out.dlc, out.data.begin());
    const std::uint64_t now_ns = monotonic_ns();
    if (rx_real_ns == 0U) {
      out.rx_time_ns = now_ns;  // no timestamp delivered: the read time is the best bound
    } else {
      const std::int64_t mono =
          static_cast<std::int64_t>(rx_real_ns) - realtime_minus_monotonic_ns();
      out.rx_time_ns = std::min(now_ns, mono > 0 ? static_cast<std::uint64_t>(mono) : 0U);
    }
    ++rx_frames_;
    note_data_frame(errors_);
    return out;
  }
}

hal::Status SocketCanBus::DoSetFilters(std::span<const hal::CanFilter> filters) {
  if (fd_ < 0) {
    return std::unexpected(hal::Error::kUnavailable);
  }
  std::array<can_filter, kMaxFilters> raw{};
  std::size_t count = 0;
  for (const hal::CanFilter& f : filters) {
    // EFF and RTR in the mask: a filter matches data frames of its own format only.
    const canid_t id_mask = f.extended ? CAN_EFF_MASK : CAN_SFF_MASK;
    raw[count].can_id = (f.id & id_mask) | (f.extended ? CAN_EFF_FLAG : 0U);
    raw[count].can_mask = (f.mask & id_mask) | CAN_EFF_FLAG | CAN_RTR_FLAG;
    ++count;
  }
  if (count == 0) {
    raw[0].can_id = 0;
    raw[0].can_mask = CAN_RTR_FLAG;  // every data frame, both formats
    count = 1;
  }
  const auto bytes = static_cast<socklen_t>(count * sizeof(can_filter));
  if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, raw.data(), bytes) != 0) {
    return fail(hal::Error::kIo, "setsockopt(CAN_RAW_FILTER)", errno);
  }
  return {};
}

hal::BusState SocketCanBus::DoState() const { return errors_.state; }

hal::CanCounters SocketCanBus::DoCounters() const {
  hal::CanCounters c{};
  c.tx_frames = tx_frames_;
  c.rx_frames = rx_frames_;
  c.tx_dropped = tx_dropped_;
  c.rx_dropped = socket_rx_dropped_ + errors_.controller_rx_overflows;
  c.error_frames = errors_.error_frames;
  c.bus_off_events = errors_.bus_off_events;
  c.tx_error_counter = errors_.tx_error_counter;
  c.rx_error_counter = errors_.rx_error_counter;
  return c;
}

hal::Status SocketCanBus::DoRecover() {
  if (fd_ < 0) {
    return std::unexpected(hal::Error::kUnavailable);
  }
  if (errors_.state == hal::BusState::kBusOff) {
    return std::unexpected(hal::Error::kBusOff);  // the kernel restarts it (restart-ms / ip)
  }
  return {};
}

}  // namespace gimbal::platform::linux_os
