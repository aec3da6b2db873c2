// The project's result of a fallible call: std::expected, marked [[nodiscard]] on the type.
//
// libstdc++ 12's std::expected is not [[nodiscard]], so a call that returns one can be made
// and its error dropped without a word (the scheduler's configure() and add_task() were). A
// function returning gimbal::Result warns (-Werror: fails) when its result is discarded; say
// `(void)` where dropping it is meant. Everything else is std::expected's: has_value(),
// error(), value(), std::unexpected(e) to return an error, `return {};` for Result<void, E>.
// Pure header: it builds for the board, the host and a bare-metal MCU.
#pragma once

#include <expected>
#include <utility>

namespace gimbal {

template <class T, class E>
class [[nodiscard]] Result : public std::expected<T, E> {
 public:
  using std::expected<T, E>::expected;
  Result() = default;
  // NOLINTNEXTLINE(google-explicit-constructor): a std::expected converts, as it is one
  Result(const std::expected<T, E>& e) : std::expected<T, E>(e) {}
  // NOLINTNEXTLINE(google-explicit-constructor)
  Result(std::expected<T, E>&& e) : std::expected<T, E>(std::move(e)) {}
};

}  // namespace gimbal
