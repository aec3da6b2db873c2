// FixedRing<T, N>: the firmware's one bounded FIFO, in place (no heap), oldest first.
//
// It holds the INS attitudes waiting for the estimator step (fw::InsInput, drop-oldest), the
// fusion's history of estimator steps (fw::FusionEstimator, a runtime capacity up to N) and
// its deferred measurements. ETL's etl::circular_buffer would do; Debian 12 does not package
// ETL, so this is the project's own, with the few operations those three use.
//
//   push_back(x)            false (and nothing changed) when full
//   push_back_dropping(x)   when full, drops the oldest first; true when it dropped one
//   slot_back_dropping()    the same, handing out the new back slot to fill in place (a big
//                           element: the fusion's history steps hold a filter snapshot)
//   pop_front(), erase(i)   the oldest, or the i-th from the oldest (the rest keep their order)
//   operator[](i)           the i-th from the oldest; front(), back()
//   contiguous()            the contents as one span, oldest first (rotates the storage in
//                           place when they wrap, O(N); the elements are unchanged)
//
// capacity() is N or less (set_capacity: the history's configured depth); indexing out of
// range is the caller's error, as for std::array.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <span>

namespace gimbal::fw {

template <class T, std::size_t N>
class FixedRing {
  static_assert(N > 0, "a ring holds at least one element");

 public:
  static constexpr std::size_t kMaxCapacity = N;

  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] bool empty() const { return size_ == 0; }
  [[nodiscard]] bool full() const { return size_ == capacity_; }
  [[nodiscard]] std::size_t capacity() const { return capacity_; }
  /// Clears and sets the capacity (1 .. N; anything else is clamped).
  void set_capacity(std::size_t c) {
    capacity_ = std::clamp<std::size_t>(c, 1, N);
    clear();
  }
  void clear() {
    head_ = 0;
    size_ = 0;
  }

  [[nodiscard]] bool push_back(const T& x) {
    if (full()) {
      return false;
    }
    slot(size_) = x;
    ++size_;
    return true;
  }
  /// Appends x; when full, drops the oldest first (true then).
  bool push_back_dropping(const T& x) {
    const bool dropped = full();
    if (dropped) {
      pop_front();
    }
    slot(size_) = x;
    ++size_;
    return dropped;
  }
  /// A slot appended at the back (the oldest dropped when full), holding whatever it held:
  /// the caller sets every field.
  [[nodiscard]] T& slot_back_dropping() {
    if (full()) {
      pop_front();
    }
    ++size_;
    return slot(size_ - 1);
  }
  void pop_front() {
    if (size_ > 0) {
      head_ = (head_ + 1) % N;
      --size_;
    }
  }
  /// Removes the i-th from the oldest; the others keep their order.
  void erase(std::size_t i) {
    for (std::size_t k = i; k + 1 < size_; ++k) {
      slot(k) = slot(k + 1);
    }
    --size_;
  }

  [[nodiscard]] T& operator[](std::size_t i) { return slot(i); }
  [[nodiscard]] const T& operator[](std::size_t i) const { return data_[(head_ + i) % N]; }
  [[nodiscard]] T& front() { return slot(0); }
  [[nodiscard]] T& back() { return slot(size_ - 1); }
  [[nodiscard]] const T& back() const { return (*this)[size_ - 1]; }

  /// The contents as one span, oldest first.
  [[nodiscard]] std::span<const T> contiguous() {
    if (head_ + size_ > N) {
      std::rotate(data_.begin(), data_.begin() + static_cast<std::ptrdiff_t>(head_), data_.end());
      head_ = 0;
    }
    return {data_.data() + head_, size_};
  }

 private:
  [[nodiscard]] T& slot(std::size_t i) { return data_[(head_ + i) % N]; }

  std::array<T, N> data_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  std::size_t capacity_ = N;
};

}  // namespace gimbal::fw
