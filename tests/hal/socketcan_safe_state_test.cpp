// Safe-state delivery over a full transmit queue (the socketpair's send
// buffer, nobody reading): deactivate() waits within its exit budget for
// the queue to take the safe frame, and says whether it did; safe_state()
// on the tick waits at most its tick budget; a later latched write()
// confirms what the tick could not.
#include <chrono>
#include <optional>
#include <thread>

#include <gtest/gtest.h>

#include "hal/socketcan/socketcan_driver.hpp"
#include "tests/hal/socketcan_test_support.hpp"

namespace cmracd::hal::socketcan {
namespace {

using namespace std::chrono_literals;
using test::brake_module;
using test::FakeBus;
using test::fill_send_queue;
using Clock = std::chrono::steady_clock;

constexpr double kDt = 1e-3;

bool is_safe_frame(const can_frame& f) {
  // valve safe 0 V = 0 counts (00 00), aux safe 1 V = 100 counts, big endian (00 64).
  return f.can_id == 0x201 && f.len == 4 && f.data[0] == 0x00 && f.data[1] == 0x00 && f.data[2] == 0x00 &&
         f.data[3] == 0x64;
}

TEST(SocketCanSafeState, AFullQueueAtExitStillDeliversTheSafeFrameOnceTheBusDrains) {
  FakeBus bus;
  SocketCanDriverConfig c = brake_module();
  c.safe_state.exit_budget_s = 5.0;  // the drain starts after 100 ms
  SocketCanDriver d(c, bus.opener());
  ASSERT_EQ(d.activate(), HalStatus::ok);
  fill_send_queue(d, 8.0);  // the queue holds 8 V commands

  std::optional<can_frame> last;
  int frames = 0;
  std::thread reader([&] {
    std::this_thread::sleep_for(100ms);
    last = bus.read_until_eof(3000ms, &frames);
  });
  const auto start = Clock::now();
  const bool confirmed = d.deactivate();
  const auto waited = Clock::now() - start;
  reader.join();

  EXPECT_TRUE(confirmed);
  EXPECT_TRUE(d.safe_state_confirmed());
  EXPECT_EQ(d.counters().safe_state_unconfirmed, 0u);
  EXPECT_GE(waited, 90ms);  // it did wait for the reader
  EXPECT_LT(waited, 4s);
  EXPECT_GT(d.can_counters().safe_retries, 0u);
  // The module saw every queued frame, then the safe values, last.
  ASSERT_TRUE(last);
  EXPECT_TRUE(is_safe_frame(*last)) << std::hex << last->can_id << " " << int(last->data[0]) << " "
                                    << int(last->data[3]);
  EXPECT_GT(frames, 1);
}

TEST(SocketCanSafeState, WithNobodyDrainingExitReportsUnconfirmedWithinItsBudget) {
  FakeBus bus;
  SocketCanDriverConfig c = brake_module();
  c.safe_state.exit_budget_s = 0.05;
  SocketCanDriver d(c, bus.opener());
  ASSERT_EQ(d.activate(), HalStatus::ok);
  fill_send_queue(d, 8.0);

  const auto start = Clock::now();
  const bool confirmed = d.deactivate();
  const auto waited = Clock::now() - start;
  EXPECT_FALSE(confirmed);
  EXPECT_FALSE(d.safe_state_confirmed());
  EXPECT_EQ(d.counters().safe_state_unconfirmed, 1u);
  EXPECT_GE(waited, 49ms);   // the whole budget was tried
  EXPECT_LT(waited, 1000ms);  // and not much more
  EXPECT_FALSE(d.active());
  // Honest: what the module has is the 8 V commands, never the safe frame.
  int frames = 0;
  const std::optional<can_frame> last = bus.read_until_eof(200ms, &frames);
  ASSERT_TRUE(last);
  EXPECT_FALSE(is_safe_frame(*last));
  EXPECT_EQ(last->data[0], 0x40);  // 8000 mV = 0x1F40, little endian 40 1F
  EXPECT_EQ(last->data[1], 0x1F);
}

TEST(SocketCanSafeState, OnTheTickItWaitsAtMostTheTickBudgetAndALaterWriteConfirms) {
  FakeBus bus;
  SocketCanDriverConfig c = brake_module();
  c.safe_state.tick_budget_s = 0.002;
  SocketCanDriver d(c, bus.opener());
  ASSERT_EQ(d.activate(), HalStatus::ok);
  fill_send_queue(d, 8.0);

  auto start = Clock::now();
  EXPECT_EQ(d.safe_state(), HalStatus::fault);
  auto waited = Clock::now() - start;
  EXPECT_FALSE(d.safe_state_confirmed());
  EXPECT_GE(waited, 1900us);
  EXPECT_LT(waited, 100ms);
  // A caller's longer wait is capped by the tick budget; a shorter one is kept.
  start = Clock::now();
  EXPECT_EQ(d.safe_state(10.0), HalStatus::fault);
  waited = Clock::now() - start;
  EXPECT_GE(waited, 1900us);
  EXPECT_LT(waited, 100ms);
  start = Clock::now();
  EXPECT_EQ(d.safe_state(0.0), HalStatus::fault);  // one try, no wait
  EXPECT_LT(Clock::now() - start, 50ms);
  EXPECT_EQ(d.counters().safe_state_unconfirmed, 3u);
  EXPECT_EQ(d.counters().safe_state_entries, 1u);

  // The bus drains; the next latched write() gets the safe frame through.
  int frames = 0;
  while (bus.receive()) ++frames;
  EXPECT_GT(frames, 0);
  EXPECT_EQ(d.write(0.5, kDt), HalStatus::ok);
  EXPECT_TRUE(d.safe_state_confirmed());
  const auto f = bus.receive();
  ASSERT_TRUE(f);
  EXPECT_TRUE(is_safe_frame(*f));
  EXPECT_TRUE(d.deactivate());  // and exit confirms again
}

TEST(SocketCanSafeState, AnEmptyQueueConfirmsAtOnce) {
  FakeBus bus;
  SocketCanDriver d(brake_module(), bus.opener());
  ASSERT_EQ(d.activate(), HalStatus::ok);
  EXPECT_FALSE(d.safe_state_confirmed());  // nothing delivered yet
  const auto start = Clock::now();
  EXPECT_EQ(d.safe_state(), HalStatus::ok);
  EXPECT_LT(Clock::now() - start, 50ms);
  EXPECT_TRUE(d.safe_state_confirmed());
  EXPECT_EQ(d.can_counters().safe_retries, 0u);
  const auto f = bus.receive();
  ASSERT_TRUE(f);
  EXPECT_TRUE(is_safe_frame(*f));
}

}  // namespace
}  // namespace cmracd::hal::socketcan
