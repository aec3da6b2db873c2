// FuzzInput: the fuzz targets' reader of their input bytes, front to back. Reads past the end
// give zeros and set exhausted(), so a target decodes any input without bounds checks of its
// own and stops its loop once the input is used up; check() aborts with a message naming the
// broken property (libFuzzer reports the abort as a crash and keeps the input).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace gimbal::fuzz {

class FuzzInput {
 public:
  FuzzInput(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  [[nodiscard]] bool exhausted() const { return at_ >= size_; }
  [[nodiscard]] std::size_t remaining() const { return exhausted() ? 0 : size_ - at_; }

  std::uint8_t u8() {
    if (at_ >= size_) {
      at_ = size_ + 1;  // a read past the end: exhausted() from now on
      return 0;
    }
    return data_[at_++];
  }
  std::uint16_t u16() {
    const auto hi = static_cast<unsigned>(u8());
    return static_cast<std::uint16_t>((hi << 8U) | u8());
  }
  std::uint32_t u32() {
    const std::uint32_t hi = u16();
    return (hi << 16U) | u16();
  }
  template <std::size_t N>
  std::array<std::uint8_t, N> bytes() {
    std::array<std::uint8_t, N> out{};
    for (std::uint8_t& b : out) {
      b = u8();
    }
    return out;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

/// Aborts (a libFuzzer finding) when a property does not hold, naming it on stderr. With
/// GIMBAL_FUZZ_ONLY=<text> set, only a property whose name contains <text> aborts (the others
/// are reported and pass): libFuzzer's -minimize_crash keeps an input that breaks any property,
/// this keeps it on one finding.
inline void check(bool ok, const char* property) {
  if (ok) {
    return;
  }
  static const char* const only = std::getenv("GIMBAL_FUZZ_ONLY");
  std::fprintf(stderr, "fuzz property broken: %s\n", property);
  if (only == nullptr || std::strstr(property, only) != nullptr) {
    std::abort();
  }
}

}  // namespace gimbal::fuzz
