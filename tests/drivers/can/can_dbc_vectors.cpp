// Host helper for dbc_crosscheck.py: the C++ codec's side of the DBC cross-check.
//   can_dbc_vectors encode <candump.log>   writes frames of every message (values spread over
//                                          each signal's range) as a candump log, and prints
//                                          one line per frame: ID NAME Sig=value;... (DBC units)
//   can_dbc_vectors decode <candump.log>   reads a candump log and prints, per frame:
//                                          ID NAME crc_ok|crc_bad ok|out_of_range Sig=value;...
#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <string>
#include <type_traits>

#include "can_test_support.hpp"
#include "gimbal/drivers/can/codec.hpp"

namespace can = gimbal::drivers::can;

namespace {

/// A multiplexed message (GMB_ParamReq, GMB_ParamRsp) by its DBC names: the common signals,
/// then the operation's own, read from the encoded payload at the bits the C++ table gives.
template <class M>
std::string mux_values_of(const M& m) {
  can::Payload p{};
  (void)can::pack(m, p);
  std::ostringstream os;
  for (std::size_t i = 0; i < M::kCommonSignals; ++i) {
    const can::SignalSpec& s = M::kSignals[i];
    os << (i == 0 ? "" : ";") << s.name << '=' << can::read_bits(p, s.start_bit, s.length);
  }
  const std::uint64_t op = can::read_bits(p, M::kSignals[0].start_bit, M::kSignals[0].length);
  for (const can::MuxSignal& s : M::kMuxSignals) {
    if (s.op == op) {
      os << ';' << s.name << '=' << can::read_bits(p, s.start_bit, s.length);
    }
  }
  return os.str();
}

template <class M>
std::string values_of(M m) {
  if constexpr (requires { M::kMuxSignals; }) {
    return mux_values_of(m);
  }
  std::ostringstream os;
  os.precision(12);
  bool first = true;
  can::for_each_signal(m, [&](const can::SignalSpec& s, auto& field) {
    using T = std::remove_cvref_t<decltype(field)>;
    os << (first ? "" : ";") << s.name << '=';
    first = false;
    if constexpr (std::is_same_v<T, bool>) {
      os << (field ? 1 : 0);
    } else if constexpr (std::is_same_v<T, double>) {
      os << field / s.si_per_unit;
    } else {
      os << field;
    }
  });
  return os.str();
}

void write_candump(std::ostream& log, std::uint64_t t_us, const can::RawFrame& f) {
  char line[96];
  std::snprintf(line, sizeof line, "(%" PRIu64 ".%06" PRIu64 ") vcan0 %03" PRIX32 "#",
                t_us / 1000000U, t_us % 1000000U, f.id);
  log << line;
  for (std::uint8_t i = 0; i < f.dlc; ++i) {
    std::snprintf(line, sizeof line, "%02X", f.data[i]);
    log << line;
  }
  log << '\n';
}

/// A multiplexed message is encoded under each value of its multiplexor.
template <class M>
constexpr std::size_t op_count() {
  if constexpr (requires { M::kMuxSignals; }) {
    return static_cast<std::size_t>(M::kSignals[0].max) + 1;
  }
  return 1;
}

template <class... M>
void encode_all(can::MessageList<M...>, std::ostream& log) {
  std::uint64_t t_us = 1'000'000;
  std::uint8_t counter = 0;
  const double fracs[] = {0.0, 0.013, 0.25, 0.5, 0.618, 0.9, 0.999, 1.0};
  (
      [&] {
        for (std::size_t i = 0; i < std::size(fracs) * op_count<M>(); ++i) {
          const double frac = fracs[i % std::size(fracs)];
          M m = can::test::make_at<M>(frac);
          if constexpr (requires { M::kMuxSignals; }) {
            m.op = static_cast<std::uint32_t>(i / std::size(fracs));  // every operation
          }
          const can::RawFrame f = can::encode(m, counter);
          counter = static_cast<std::uint8_t>((counter + 1U) % can::kCounterModulo);
          write_candump(log, t_us, f);
          t_us += 1000;
          std::printf("%03X %s %s\n", f.id, M::kName, values_of(m).c_str());
        }
      }(),
      ...);
}

template <class... M>
bool decode_one(can::MessageList<M...>, std::uint32_t id, const can::Payload& p) {
  return ([&] {
    if (id != M::kId) {
      return false;
    }
    M m{};
    const bool crc_ok = can::check_e2e_crc(M::kId, p);
    const bool ok = can::unpack(p, m) == can::DecodeStatus::kOk;
    std::printf("%03X %s %s %s %s\n", id, M::kName, crc_ok ? "crc_ok" : "crc_bad",
                ok ? "ok" : "out_of_range", values_of(m).c_str());
    return true;
  }() || ...);
}

int decode_log(std::istream& in) {
  std::string line;
  while (std::getline(in, line)) {
    const auto hash = line.find('#');
    const auto space = line.rfind(' ', hash);
    if (hash == std::string::npos || space == std::string::npos) {
      continue;
    }
    const std::uint32_t id = static_cast<std::uint32_t>(
        std::stoul(line.substr(space + 1, hash - space - 1), nullptr, 16));
    // candump -l writes "ID#DATA"; python-can adds " R"/" T" (direction) after the data.
    const std::string rest = line.substr(hash + 1);
    const std::string hex = rest.substr(0, rest.find_first_of(" \t\r"));
    can::Payload p{};
    if (hex.size() != 16) {
      std::printf("%03X ? wrong_length\n", id);
      continue;
    }
    for (std::size_t i = 0; i < 8; ++i) {
      p[i] = static_cast<std::uint8_t>(std::stoul(hex.substr(2 * i, 2), nullptr, 16));
    }
    if (!decode_one(can::AllMessages{}, id, p)) {
      std::printf("%03X ? unknown_id\n", id);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s encode|decode <candump.log>\n", argv[0]);
    return 2;
  }
  if (std::strcmp(argv[1], "encode") == 0) {
    std::ofstream log(argv[2]);
    encode_all(can::AllMessages{}, log);
    return log.good() ? 0 : 1;
  }
  if (std::strcmp(argv[1], "decode") == 0) {
    std::ifstream in(argv[2]);
    if (!in) {
      std::fprintf(stderr, "cannot read %s\n", argv[2]);
      return 1;
    }
    return decode_log(in);
  }
  std::fprintf(stderr, "unknown mode %s\n", argv[1]);
  return 2;
}
