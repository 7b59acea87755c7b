// Receive timestamps: the kernel stamps each frame when it is queued
// (SO_TIMESTAMPNS, CLOCK_REALTIME; on the socketpair when the peer sends
// it), and a frame older than its input's stale_timeout_s + dt at the read
// is not fresh: after a stall, the backlog reads as stale (the held value,
// then a fault by the timeout), never as new measurements.
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "hal/socketcan/socketcan_driver.hpp"
#include "tests/hal/socketcan_test_support.hpp"

namespace cmracd::hal::socketcan {
namespace {

using namespace std::chrono_literals;
using test::brake_module;
using test::FakeBus;

constexpr double kDt = 1e-3;

// Inputs held 50 ms: a frame is too old at 51 ms (timeout + one tick).
SocketCanDriverConfig slow_module() {
  SocketCanDriverConfig c = brake_module();
  for (auto& in : c.inputs) in.channel.stale_timeout_s = 0.05;
  return c;
}

TEST(SocketCanTimestamps, AStaleBacklogIsNotReportedFresh) {
  FakeBus bus;
  SocketCanDriver d(slow_module(), bus.opener());
  ASSERT_EQ(d.activate(), HalStatus::ok);
  bus.send(0x181, {0xE8, 0x03, 0x00, 0x10});  // 1000 mV = 500 Nm
  ASSERT_EQ(d.read(0.000, kDt), HalStatus::ok);
  ASSERT_DOUBLE_EQ(d.input(0).value, 500.0);

  // The module keeps sending; the loop stalls for 200 ms.
  bus.send(0x181, {0xD0, 0x07, 0x00, 0x20});  // 2000 mV = 1000 Nm
  bus.send(0x181, {0xB8, 0x0B, 0x00, 0x30});  // 3000 mV = 1500 Nm
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(d.read(0.001, kDt), HalStatus::degraded);
  EXPECT_EQ(d.input(0).status, ChannelStatus::stale);
  EXPECT_DOUBLE_EQ(d.input(0).value, 500.0);  // held, not the backlog's 1500
  EXPECT_EQ(d.can_counters().stale_frames, 2u);
  EXPECT_EQ(d.can_counters().frames_received, 3u);
  EXPECT_EQ(d.can_counters().untimed_frames, 0u);  // the socketpair carries the kernel's time
  // Nothing fresh since: a fault once the timeout has passed in loop time.
  EXPECT_EQ(d.read(0.051, kDt), HalStatus::fault);
  // A frame sent now is fresh.
  bus.send(0x181, {0xA0, 0x0F, 0x00, 0x40});  // 4000 mV = 2000 Nm
  EXPECT_EQ(d.read(0.052, kDt), HalStatus::ok);
  EXPECT_DOUBLE_EQ(d.input(0).value, 2000.0);
  EXPECT_EQ(d.can_counters().stale_frames, 2u);
}

TEST(SocketCanTimestamps, AFrameWithinTheLimitIsFresh) {
  FakeBus bus;
  SocketCanDriver d(slow_module(), bus.opener());
  ASSERT_EQ(d.activate(), HalStatus::ok);
  bus.send(0x181, {0xE8, 0x03, 0x00, 0x10});
  std::this_thread::sleep_for(10ms);  // 10 ms old: well within 51 ms
  EXPECT_EQ(d.read(0.0, kDt), HalStatus::ok);
  EXPECT_EQ(d.input(0).status, ChannelStatus::fresh);
  EXPECT_EQ(d.can_counters().stale_frames, 0u);
}

TEST(SocketCanTimestamps, EachInputHasItsOwnLimit) {
  // Torque held 50 ms, speed 1 s: a 200 ms old frame is stale for the one and fresh for the other.
  FakeBus bus;
  SocketCanDriverConfig c = slow_module();
  c.inputs[1].channel.stale_timeout_s = 1.0;
  SocketCanDriver d(c, bus.opener());
  ASSERT_EQ(d.activate(), HalStatus::ok);
  bus.send(0x181, {0xE8, 0x03, 0x05, 0xDC});
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(d.read(0.0, kDt), HalStatus::fault);  // torque never sampled
  EXPECT_EQ(d.input(0).status, ChannelStatus::fault);
  EXPECT_EQ(d.input(1).status, ChannelStatus::fresh);
  EXPECT_DOUBLE_EQ(d.input(1).value, 1500.0);
  EXPECT_EQ(d.can_counters().stale_frames, 1u);  // one frame, too old for one of its signals
}

}  // namespace
}  // namespace cmracd::hal::socketcan
