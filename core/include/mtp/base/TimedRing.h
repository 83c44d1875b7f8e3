#pragma once
// TimedRing<T, N>: the last N values of a signal, each with the monotonic time (ns) from which it
// holds; at(t) is the value in force at time t (the newest entry stamped at or before t). Fixed
// storage, no allocation after construction, O(log N) lookup. Times must be pushed in
// non-decreasing order (a push at an earlier time than the newest entry replaces nothing and is
// refused). Not thread-safe: guard it when two threads share one.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

namespace mtp {

/// Time-stamped ring buffer of a piecewise-constant signal.
template <typename T, std::size_t N>
class TimedRing {
  static_assert(N >= 2, "TimedRing needs room for at least two entries");

 public:
  /// Records that `value` holds from `tNs` on; false (nothing stored) when tNs is before the newest.
  bool push(std::int64_t tNs, const T& value) {
    if (size_ > 0 && tNs < timeAt(size_ - 1)) return false;
    if (size_ > 0 && tNs == timeAt(size_ - 1)) {
      slot(size_ - 1) = {tNs, value};
      return true;
    }
    if (size_ == N) {
      head_ = (head_ + 1) % N;
      --size_;
    }
    slot(size_) = {tNs, value};
    ++size_;
    return true;
  }
  /// The value in force at tNs; nullopt when empty or tNs is before the oldest entry kept.
  std::optional<T> at(std::int64_t tNs) const {
    if (size_ == 0 || tNs < timeAt(0)) return std::nullopt;
    std::size_t lo = 0, hi = size_;  // invariant: time(lo) <= tNs, answer in [lo, hi)
    while (hi - lo > 1) {
      const std::size_t mid = (lo + hi) / 2;
      if (timeAt(mid) <= tNs)
        lo = mid;
      else
        hi = mid;
    }
    return slotC(lo).value;
  }
  /// The newest value (nullopt when empty).
  std::optional<T> latest() const {
    if (size_ == 0) return std::nullopt;
    return slotC(size_ - 1).value;
  }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  void clear() { head_ = size_ = 0; }

 private:
  struct Entry {
    std::int64_t tNs = 0;
    T value{};
  };
  Entry& slot(std::size_t i) { return data_[(head_ + i) % N]; }
  const Entry& slotC(std::size_t i) const { return data_[(head_ + i) % N]; }
  std::int64_t timeAt(std::size_t i) const { return slotC(i).tNs; }

  std::array<Entry, N> data_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace mtp
