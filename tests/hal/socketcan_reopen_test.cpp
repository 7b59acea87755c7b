// Reopening a dead link: the driver notices the descriptor died (the peer
// closed: recvmsg() 0 bytes or send() EPIPE), reports the link down and
// every read a fault, and reopens through its opener on later reads, one
// non-blocking open per attempt, with exponential back-off on the tick's
// time, at most max_attempts in a row, starting afresh once a reopened
// link has carried a frame.
#include <gtest/gtest.h>

#include "hal/socketcan/socketcan_driver.hpp"
#include "tests/hal/socketcan_test_support.hpp"

namespace cmracd::hal::socketcan {
namespace {

using test::brake_module;
using test::FlakyOpener;

constexpr double kDt = 1e-3;

SocketCanDriverConfig with_reopen(int max_attempts, double initial_s, double max_s) {
  SocketCanDriverConfig c = brake_module();
  c.reopen = {max_attempts, initial_s, max_s};
  return c;
}

TEST(SocketCanReopen, ADeadLinkReopensWithExponentialBackOff) {
  FlakyOpener bus;
  SocketCanDriver d(with_reopen(10, 0.1, 0.4), bus.opener());
  ASSERT_EQ(d.activate(), HalStatus::ok);
  ASSERT_EQ(bus.calls(), 1);
  bus.send(0x181, {0x88, 0x13, 0x05, 0xDC});
  ASSERT_EQ(d.read(0.000, kDt), HalStatus::ok);  // the link has carried a frame

  bus.close_peer();
  bus.fail_next(3);
  EXPECT_EQ(d.read(0.010, kDt), HalStatus::fault);  // recvmsg() 0 bytes: down
  EXPECT_EQ(d.link_state(), LinkState::down);
  EXPECT_EQ(d.can_counters().link_down, 1u);
  // Waits, by the back-off: lost at 0.010, so attempt 1 at 0.010 + 0.1,
  // attempt 2 at that + 0.2, attempt 3 at that + 0.4, attempt 4 at that +
  // 0.4 (the cap). Reads between them open nothing.
  const struct {
    double t;
    std::uint64_t attempts;
  } schedule[] = {{0.050, 0}, {0.109, 0}, {0.111, 1}, {0.200, 1}, {0.310, 1}, {0.312, 2},
                  {0.711, 2}, {0.713, 3}, {1.112, 3}};
  for (const auto& s : schedule) {
    EXPECT_EQ(d.read(s.t, kDt), HalStatus::fault) << "t = " << s.t;
    EXPECT_EQ(d.can_counters().reopen_attempts, s.attempts) << "t = " << s.t;
    EXPECT_EQ(d.link_state(), LinkState::down) << "t = " << s.t;
  }
  EXPECT_EQ(bus.calls(), 4);  // the activation and three failed attempts
  // Attempt 4 (due at 1.113) opens: the link is up; no frame has come yet.
  EXPECT_EQ(d.read(1.114, kDt), HalStatus::fault);
  EXPECT_EQ(d.can_counters().reopen_attempts, 4u);
  EXPECT_EQ(d.can_counters().reopens, 1u);
  EXPECT_EQ(d.link_state(), LinkState::ok);
  EXPECT_EQ(bus.calls(), 5);
}

TEST(SocketCanReopen, TheReopenedLinkCarriesFramesBothWays) {
  FlakyOpener bus;
  SocketCanDriver d(with_reopen(10, 0.1, 0.4), bus.opener());
  ASSERT_EQ(d.activate(), HalStatus::ok);
  bus.close_peer();
  bus.fail_next(1);
  EXPECT_EQ(d.read(0.000, kDt), HalStatus::fault);  // down
  EXPECT_EQ(d.read(0.101, kDt), HalStatus::fault);  // attempt 1 fails; next at 0.101 + 0.2
  EXPECT_EQ(d.can_counters().reopen_attempts, 1u);
  EXPECT_EQ(d.last_reopen_errno(), ENETDOWN);
  // Attempt 2 opens: the link is up at once; the inputs have no frame yet (fault by never sampled).
  EXPECT_EQ(d.read(0.302, kDt), HalStatus::fault);
  EXPECT_EQ(d.can_counters().reopen_attempts, 2u);
  EXPECT_EQ(d.can_counters().reopens, 1u);
  EXPECT_EQ(d.link_state(), LinkState::ok);
  bus.send(0x181, {0x10, 0x27, 0x05, 0xDC});  // 10000 mV = 5000 Nm
  EXPECT_EQ(d.read(0.303, kDt), HalStatus::ok);
  EXPECT_DOUBLE_EQ(d.input(0).value, 5000.0);
  d.set_output(0, 4.2);
  d.set_output(1, 0.0);
  EXPECT_EQ(d.write(0.303, kDt), HalStatus::ok);
  const auto f = bus.receive();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->data[0], 0x68);  // 4200 mV little endian
  EXPECT_EQ(f->data[1], 0x10);
}

TEST(SocketCanReopen, ALinkThatDiesBeforeCarryingAFrameKeepsBackingOff) {
  // The interface is still down: the open succeeds, the socket dies at once
  // (CAN_RAW gives ENETDOWN on the first recv). The back-off must not start
  // afresh on every such open, or the retries would never slow down.
  FlakyOpener bus;
  SocketCanDriver d(with_reopen(10, 0.1, 10.0), bus.opener());
  ASSERT_EQ(d.activate(), HalStatus::ok);
  bus.send(0x181, {0x88, 0x13, 0x05, 0xDC});
  ASSERT_EQ(d.read(0.0, kDt), HalStatus::ok);
  bus.close_peer();
  EXPECT_EQ(d.read(0.0, kDt), HalStatus::fault);  // down at 0; attempt 1 due at 0.1
  EXPECT_EQ(d.read(0.101, kDt), HalStatus::fault);  // opens (the new peer is alive)
  EXPECT_EQ(d.can_counters().reopens, 1u);
  bus.close_peer();  // ... and dies before any frame
  EXPECT_EQ(d.read(0.102, kDt), HalStatus::fault);
  EXPECT_EQ(d.can_counters().link_down, 2u);
  // Not reset: the next wait is 0.2 (the second of the series), not 0.1 again.
  EXPECT_EQ(d.read(0.250, kDt), HalStatus::fault);
  EXPECT_EQ(d.can_counters().reopen_attempts, 1u);
  EXPECT_EQ(d.read(0.303, kDt), HalStatus::fault);
  EXPECT_EQ(d.can_counters().reopen_attempts, 2u);
  EXPECT_EQ(d.can_counters().reopens, 2u);
  // This one carries a frame: a later death starts again at 0.1.
  bus.send(0x181, {0x88, 0x13, 0x05, 0xDC});
  EXPECT_EQ(d.read(0.304, kDt), HalStatus::ok);
  bus.close_peer();
  EXPECT_EQ(d.read(0.305, kDt), HalStatus::fault);
  EXPECT_EQ(d.read(0.404, kDt), HalStatus::fault);
  EXPECT_EQ(d.can_counters().reopen_attempts, 2u);
  EXPECT_EQ(d.read(0.406, kDt), HalStatus::fault);  // 0.305 + 0.1: attempt 3
  EXPECT_EQ(d.can_counters().reopen_attempts, 3u);
}

TEST(SocketCanReopen, AfterMaxAttemptsItGivesUpAndStaysDown) {
  FlakyOpener bus;
  SocketCanDriver d(with_reopen(2, 0.1, 0.1), bus.opener());
  ASSERT_EQ(d.activate(), HalStatus::ok);
  bus.close_peer();
  bus.fail_next(1000);
  EXPECT_EQ(d.read(0.0, kDt), HalStatus::fault);
  for (int k = 1; k <= 100; ++k) EXPECT_EQ(d.read(0.101 * k, kDt), HalStatus::fault);
  EXPECT_EQ(d.can_counters().reopen_attempts, 2u);
  EXPECT_EQ(d.can_counters().reopen_gave_up, 1u);
  EXPECT_EQ(d.link_state(), LinkState::down);
  EXPECT_EQ(bus.calls(), 3);
  // At exit one more attempt, whatever the count: the safe frame is worth it.
  // It fails too, so the safe values are not confirmed, and deactivate says so.
  EXPECT_FALSE(d.deactivate());
  EXPECT_EQ(d.can_counters().reopen_attempts, 3u);
  EXPECT_EQ(d.counters().safe_state_unconfirmed, 1u);
}

TEST(SocketCanReopen, DeactivateOnADeadLinkReopensToDeliverTheSafeFrame) {
  FlakyOpener bus;
  SocketCanDriver d(with_reopen(10, 100.0, 100.0), bus.opener());  // no reopen would be due for 100 s
  ASSERT_EQ(d.activate(), HalStatus::ok);
  bus.close_peer();
  EXPECT_EQ(d.read(0.0, kDt), HalStatus::fault);
  EXPECT_EQ(d.link_state(), LinkState::down);
  EXPECT_TRUE(d.deactivate());
  EXPECT_TRUE(d.safe_state_confirmed());
  const auto f = bus.receive();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->data[3], 0x64);  // aux safe 1 V = 100 counts
}

TEST(SocketCanReopen, ZeroAttemptsNeverReopens) {
  FlakyOpener bus;
  SocketCanDriver d(with_reopen(0, 0.1, 0.1), bus.opener());
  ASSERT_EQ(d.activate(), HalStatus::ok);
  bus.close_peer();
  for (int k = 0; k < 10; ++k) EXPECT_EQ(d.read(k * 1.0, kDt), HalStatus::fault);
  EXPECT_EQ(d.can_counters().reopen_attempts, 0u);
  EXPECT_EQ(bus.calls(), 1);
}

}  // namespace
}  // namespace cmracd::hal::socketcan
