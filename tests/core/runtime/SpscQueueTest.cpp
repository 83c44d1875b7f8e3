#include "mtp/runtime/SpscQueue.h"

#include <gtest/gtest.h>

#include <thread>

#include "mtp/runtime/RunSession.h"

namespace mtp {
namespace {

TEST(SpscQueue, KeepsOrderAndCountsDropsWhenFull) {
  SpscQueue<int> q(4);
  EXPECT_EQ(q.capacity(), 4u);
  for (int i = 0; i < 6; ++i) q.tryPush(i);
  EXPECT_EQ(q.dropped(), 2u);
  std::vector<int> out;
  EXPECT_EQ(q.drain(out), 4u);
  EXPECT_EQ(out, (std::vector<int>{0, 1, 2, 3}));
  int v = 0;
  EXPECT_FALSE(q.tryPop(v));
}

TEST(SpscQueue, TransfersEveryElementBetweenThreadsInOrder) {
  SpscQueue<std::uint64_t> q(64);
  constexpr std::uint64_t kN = 20000;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kN;) {
      if (q.tryPush(i)) ++i;
    }
  });
  std::uint64_t expected = 0;
  bool inOrder = true;
  while (expected < kN) {
    std::uint64_t v;
    if (q.tryPop(v)) {
      inOrder = inOrder && v == expected;
      ++expected;
    }
  }
  producer.join();
  EXPECT_TRUE(inOrder);
  EXPECT_EQ(expected, kN);
}

}  // namespace
}  // namespace mtp
