// The SocketCAN tick path allocates nothing: read() draining frames,
// write() packing and sending, safe_state(), and the error paths (a full
// queue, a frame of the wrong length, error frames, a stale backlog, a dead
// link reopened after failed attempts, the safe-state retry on a full
// queue, the quiet real open path). DESIGN.md: "Everything in that line is
// preallocated".
#include <linux/can/error.h>

#include <chrono>
#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include "hal/socketcan/socketcan_driver.hpp"
#include "tests/hal/socketcan_test_support.hpp"
#include "tests/support/allocation_counter.hpp"

namespace cmracd::hal::socketcan {
namespace {

TEST(SocketCanAllocation, TheTickAllocatesNothing) {
  test::FakeBus bus;
  SocketCanDriver d(test::brake_module(), bus.opener());
  ASSERT_EQ(d.activate(), HalStatus::ok);
  // A burst of 200 frames first (more than the 64 a read takes), then one a
  // tick, a short frame at tick 500; nobody reads the peer, so the driver's
  // send queue fills too. The test's own send() does not allocate.
  for (int k = 0; k < 200; ++k) bus.send(0x181, {static_cast<std::uint8_t>(k), 0x13, 0x05, 0xDC});
  std::uint64_t allocations = 0;
  double acc = 0.0;
  {
    cmracd::test::AllocationScope scope;
    for (int k = 0; k < 3000; ++k) {
      if (k < 1000) bus.send(0x181, {static_cast<std::uint8_t>(k), 0x13, 0x05, 0xDC});
      if (k == 500) bus.send(0x181, {0x88});
      const double t = k * 1e-3;
      (void)d.read(t, 1e-3);
      acc += d.input(0).value;
      d.set_output(0, 5.0 + 4.0 * std::sin(0.01 * k));
      (void)d.write(t, 1e-3);
    }
    (void)d.safe_state();
    (void)d.write(3.0, 1e-3);
    allocations = scope.allocations();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(d.can_counters().frames_received, 1201u);
  EXPECT_GT(d.can_counters().budget_exhausted, 0u);
  EXPECT_EQ(d.can_counters().dlc_mismatches, 1u);  // 1 byte, not the configured 4: refused once
  EXPECT_GT(d.can_counters().send_would_block, 0u);  // the error path was exercised too
  EXPECT_FALSE(acc == 12345.0);
}

TEST(SocketCanAllocation, ErrorFramesStaleFramesAndReopeningAllocateNothing) {
  test::FlakyOpener bus;
  SocketCanDriverConfig c = test::brake_module();
  c.reopen = {10, 0.01, 0.02};
  c.safe_state.tick_budget_s = 0.001;
  SocketCanDriver d(c, bus.opener());
  ASSERT_EQ(d.activate(), HalStatus::ok);
  std::uint64_t allocations = 0;
  {
    cmracd::test::AllocationScope scope;
    double t = 0.0;
    for (int round = 0; round < 3; ++round) {
      bus.send(0x181, {0x88, 0x13, 0x05, 0xDC});
      bus.send(0x181, {0x88, 0x13});  // wrong length
      can_frame e{};
      e.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL | CAN_ERR_ACK;
      e.len = CAN_ERR_DLC;
      e.data[1] = CAN_ERR_CRTL_TX_PASSIVE | CAN_ERR_CRTL_RX_OVERFLOW;
      bus.send_frame(e);
      bus.send(0x181, {0x88, 0x13, 0x05, 0xDC});
      (void)d.read(t += 0.001, 1e-3);
      // A backlog older than 6 ms.
      bus.send(0x181, {0x88, 0x13, 0x05, 0xDC});
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      (void)d.read(t += 0.001, 1e-3);
      // The link dies; two attempts fail, the third opens.
      bus.close_peer();
      bus.fail_next(2);
      for (int k = 0; k < 200 && d.link_state() != LinkState::ok; ++k) {
        (void)d.read(t += 0.001, 1e-3);
        d.set_output(0, 2.0);
        (void)d.write(t, 1e-3);
      }
    }
    // A full queue, and the safe state's bounded retry on the tick.
    for (int k = 0; k < 200000 && d.can_counters().send_would_block == 0; ++k) {
      d.set_output(0, 3.0);
      (void)d.write(t, 1e-3);
    }
    (void)d.safe_state();
    // The real opener's quiet failure (no CAN here; or no such interface).
    const OpenResult r = open_can_raw("cmracd_nx0", {}, false);
    EXPECT_LT(r.fd, 0);
    EXPECT_TRUE(r.error.empty());
    EXPECT_NE(r.err, 0);
    allocations = scope.allocations();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(d.can_counters().reopens, 3u);
  EXPECT_EQ(d.can_counters().reopen_attempts, 9u);
  EXPECT_EQ(d.can_counters().dlc_mismatches, 3u);
  EXPECT_EQ(d.can_counters().stale_frames, 3u);
  EXPECT_EQ(d.can_counters().error_frames, 3u);
  EXPECT_EQ(d.can_counters().error_passive, 3u);
  EXPECT_GT(d.can_counters().send_would_block, 0u);
  EXPECT_GT(d.can_counters().safe_retries, 0u);
  EXPECT_FALSE(d.safe_state_confirmed());
}

}  // namespace
}  // namespace cmracd::hal::socketcan
