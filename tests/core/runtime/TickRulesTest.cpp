// Tick rules of the loop (issue: "tick() never allocates, never throws"): 10⁵ ticks under a
// counting global allocator, and controller updates that are refused rather than thrown.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>

#include "SimulatedLoop.h"
#include "mtp/command/PathGenerators.h"

namespace {
std::atomic<bool> gCounting{false};
std::atomic<std::uint64_t> gAllocations{0};
}  // namespace

// Counting replacements of the global allocation functions (this test binary only).
void* operator new(std::size_t n) {
  if (gCounting.load(std::memory_order_relaxed)) gAllocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace mtp {
namespace {

using testing_support::SimulatedLoop;

std::uint64_t allocationsOver(SimulatedLoop& loop, int ticks) {
  gAllocations = 0;
  gCounting = true;
  for (int i = 0; i < ticks && !loop.done(); ++i) loop.tick();
  gCounting = false;
  return gAllocations.load();
}

TEST(TickRules, HundredThousandTicksDoNotAllocate) {
  for (CommandProtocol protocol : {CommandProtocol::Hybrid, CommandProtocol::DigitalCode}) {
    RunConfig c;
    c.path = circlePath(1000, 60);  // ≈ 105 s
    c.protocol = protocol;
    c.vision = VisionMode::Model;
    c.settleS = 200;
    c.maxDurationS = 200;
    auto loop = SimulatedLoop::create(defaultSetup(), c);
    ASSERT_TRUE(loop.ok()) << loop.error().message;
    std::uint64_t seen = 0;
    loop->core->onTick([&](const TickSample&) { ++seen; });
    for (int i = 0; i < 10; ++i) loop->tick();  // first ticks outside the count
    const std::uint64_t n = allocationsOver(*loop, 100000);
    EXPECT_EQ(n, 0u) << "allocations in 10^5 ticks (" << toString(protocol) << ")";
    EXPECT_GE(seen, 100000u);
  }
}

TEST(TickRules, BadGainsAreRefusedAndIntegratorsKept) {
  RunConfig c;
  c.path = linePath(600, 0, 600);
  c.vision = VisionMode::Model;
  auto loop = SimulatedLoop::create(defaultSetup(), c);
  ASSERT_TRUE(loop.ok());
  for (int i = 0; i < 600; ++i) loop->tick();
  ControllerParams bad = c.controller;
  bad.x.kp = std::numeric_limits<double>::quiet_NaN();
  Status s = loop->core->setController(bad);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("controller.x"), std::string::npos) << s.error().message;
  bad = c.controller;
  bad.y.leadS = -1;
  EXPECT_FALSE(loop->core->setController(bad).ok());
  bad = c.controller;
  bad.saturationV = 0;
  EXPECT_FALSE(loop->core->setController(bad).ok());
  // A good change is applied at the next tick and the run goes on to completion.
  ControllerParams good = c.controller;
  good.x.kp *= 1.5;
  ASSERT_TRUE(loop->core->setController(good).ok());
  while (!loop->done()) loop->tick();
  EXPECT_TRUE(loop->core->summary().completed);
  EXPECT_TRUE(loop->core->summary().faults.empty());
}

TEST(TickRules, ConstructionRefusesBadGainsWithTheirName) {
  RunConfig c;
  c.path = linePath(100, 0, 600);
  c.controller.theta.tdS = std::numeric_limits<double>::infinity();
  auto loop = SimulatedLoop::create(defaultSetup(), c);
  ASSERT_FALSE(loop.ok());
  EXPECT_NE(loop.error().message.find("controller.theta"), std::string::npos) << loop.error().message;
}

}  // namespace
}  // namespace mtp
