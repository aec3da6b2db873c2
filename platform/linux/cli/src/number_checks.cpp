#include "gimbal/platform/linux/number_checks.hpp"

#include <cmath>
#include <fmt/format.h>
#include <optional>
#include <string>

namespace gimbal::platform::linux_os {

namespace {

/// The double CLI11 itself would read from `text`, or nullopt when it reads none.
std::optional<double> as_cli11_reads(const std::string& text) {
  double v = 0.0;
  if (!CLI::detail::lexical_cast(text, v)) {
    return std::nullopt;
  }
  return v;
}

}  // namespace

CLI::Validator finite_in(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        const auto v = as_cli11_reads(text);
        if (!v) {
          return fmt::format("{} is not a number", text);
        }
        if (!std::isfinite(*v)) {
          return fmt::format("{} is not a finite number", text);
        }
        if (*v < lo || *v > hi) {
          return fmt::format("{} is not in [{}, {}]", text, lo, hi);
        }
        return {};
      },
      fmt::format("FINITE in [{}, {}]", lo, hi));
}

CLI::Validator finite_positive(double hi) {
  return CLI::Validator(
      [hi](std::string& text) -> std::string {
        const auto v = as_cli11_reads(text);
        if (!v) {
          return fmt::format("{} is not a number", text);
        }
        if (!std::isfinite(*v)) {
          return fmt::format("{} is not a finite number", text);
        }
        if (!(*v > 0.0) || *v > hi) {
          return fmt::format("{} is not in (0, {}]", text, hi);
        }
        return {};
      },
      fmt::format("FINITE in (0, {}]", hi));
}

CLI::Validator decimal_in(std::uint64_t lo, std::uint64_t hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        const bool digits_only =
            !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
        if (!digits_only || (text.size() > 1 && text.front() == '0')) {
          return fmt::format("{} is not an unsigned decimal integer", text);
        }
        std::uint64_t v = 0;
        for (const char c : text) {
          const auto d = static_cast<std::uint64_t>(c - '0');
          if (v > (std::numeric_limits<std::uint64_t>::max() - d) / 10) {
            return fmt::format("{} does not fit in 64 bits", text);
          }
          v = v * 10 + d;
        }
        if (v < lo || v > hi) {
          return fmt::format("{} is not in [{}, {}]", text, lo, hi);
        }
        return {};
      },
      fmt::format("UINT in [{}, {}]", lo, hi));
}

}  // namespace gimbal::platform::linux_os
