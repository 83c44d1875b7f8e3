#pragma once
// Lock-free single-producer / single-consumer ring buffer for value types crossing threads
// (control → GUI, vision → control). One thread calls tryPush, one other thread calls tryPop /
// drain; neither blocks. When full, tryPush drops the new element and counts it.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace mtp {

/// Bounded SPSC queue; capacity rounded up to a power of two. Not copyable.
template <typename T>
class SpscQueue {
 public:
  explicit SpscQueue(std::size_t capacity = 1024) {
    std::size_t n = 2;
    while (n < capacity) n <<= 1;
    buf_.resize(n);
    mask_ = n - 1;
  }
  SpscQueue(const SpscQueue&) = delete;
  SpscQueue& operator=(const SpscQueue&) = delete;

  /// Producer: appends a copy; false (and counted in dropped()) when full.
  bool tryPush(const T& v) {
    const std::size_t h = head_.load(std::memory_order_relaxed);
    const std::size_t t = tail_.load(std::memory_order_acquire);
    if (h - t > mask_) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    buf_[h & mask_] = v;
    head_.store(h + 1, std::memory_order_release);
    return true;
  }
  /// Consumer: pops the oldest element into `out`; false when empty.
  bool tryPop(T& out) {
    const std::size_t t = tail_.load(std::memory_order_relaxed);
    const std::size_t h = head_.load(std::memory_order_acquire);
    if (t == h) return false;
    out = buf_[t & mask_];
    tail_.store(t + 1, std::memory_order_release);
    return true;
  }
  /// Consumer: appends up to `max` elements to `out`, returns how many.
  std::size_t drain(std::vector<T>& out, std::size_t max = SIZE_MAX) {
    std::size_t n = 0;
    T v;
    while (n < max && tryPop(v)) {
      out.push_back(std::move(v));
      ++n;
    }
    return n;
  }
  /// Approximate number of queued elements (exact when called by either side while the other is idle).
  std::size_t size() const { return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire); }
  std::size_t capacity() const { return mask_ + 1; }
  /// Elements rejected because the queue was full.
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  std::vector<T> buf_;
  std::size_t mask_ = 0;
  alignas(64) std::atomic<std::size_t> head_{0};
  alignas(64) std::atomic<std::size_t> tail_{0};
  alignas(64) std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace mtp
