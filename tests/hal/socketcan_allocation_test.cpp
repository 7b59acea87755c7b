// The SocketCAN tick path allocates nothing: read() draining frames,
// write() packing and sending, safe_state(), and the error paths (a full
// queue, a short frame). DESIGN.md: "Everything in that line is preallocated".
#include <cmath>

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
  EXPECT_EQ(d.can_counters().short_frames, 2u);  // 1 byte: short for both torque (0..1) and speed (2..3)
  EXPECT_GT(d.can_counters().send_would_block, 0u);  // the error path was exercised too
  EXPECT_FALSE(acc == 12345.0);
}

}  // namespace
}  // namespace cmracd::hal::socketcan
