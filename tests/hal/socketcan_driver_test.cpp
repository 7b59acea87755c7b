// The SocketCAN driver over a socketpair that carries can_frame records
// (socketcan_test_support.hpp): frames from the "module" become fresh
// inputs in engineering units, missing frames go stale then fault by the
// base class's timeout, outputs arrive packed in their frames, a full queue
// or a closed peer is a counted error and never blocks, and activation
// failures say why. Also the real CAN_RAW open path on this machine.
#include "hal/socketcan/socketcan_driver.hpp"

#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "hal/config_error.hpp"
#include "hal/socketcan/can_open.hpp"
#include "tests/hal/socketcan_test_support.hpp"

namespace cmracd::hal::socketcan {
namespace {

using test::brake_module;
using test::FakeBus;

constexpr double kDt = 1e-3;

TEST(SocketCanDriver, FramesBecomeFreshInputsInEngineeringUnits) {
  FakeBus bus;
  SocketCanDriver d(brake_module(), bus.opener());
  ASSERT_EQ(d.activate(), HalStatus::ok);
  // torque 0x1388 = 5000 counts = 5.000 V = 2500 Nm (0-10 V = 0-5000 Nm);
  // speed big endian 0x05DC = 1500 rpm.
  bus.send(0x181, {0x88, 0x13, 0x05, 0xDC});
  EXPECT_EQ(d.read(0.0, kDt), HalStatus::ok);
  EXPECT_EQ(d.input(0).status, ChannelStatus::fresh);
  EXPECT_DOUBLE_EQ(d.input(0).raw, 5.0);
  EXPECT_DOUBLE_EQ(d.input(0).value, 2500.0);
  EXPECT_EQ(d.input(1).status, ChannelStatus::fresh);
  EXPECT_DOUBLE_EQ(d.input(1).value, 1500.0);
  EXPECT_EQ(d.can_counters().frames_received, 1u);
}

TEST(SocketCanDriver, TheLastFrameOfATickWinsAndOtherIdsAreIgnored) {
  FakeBus bus;
  SocketCanDriver d(brake_module(), bus.opener());
  ASSERT_EQ(d.activate(), HalStatus::ok);
  bus.send(0x181, {0xE8, 0x03, 0x00, 0x10});  // 1000 mV = 500 Nm; 0x0010 = 16 rpm
  bus.send(0x182, {0xFF, 0xFF, 0xFF, 0xFF});  // not ours
  bus.send(0x181 | CAN_EFF_FLAG, {0xFF, 0xFF, 0xFF, 0xFF});  // 29-bit 0x181: a different id
  bus.send(0x181, {0xD0, 0x07, 0x00, 0x20});  // 2000 mV = 1000 Nm; 0x0020 = 32 rpm
  EXPECT_EQ(d.read(0.0, kDt), HalStatus::ok);
  EXPECT_DOUBLE_EQ(d.input(0).value, 1000.0);
  EXPECT_DOUBLE_EQ(d.input(1).value, 32.0);
  EXPECT_EQ(d.can_counters().frames_received, 4u);
  EXPECT_EQ(d.can_counters().frames_ignored, 2u);
}

TEST(SocketCanDriver, NoFrameIsStaleThenAFaultAfterTheTimeout) {
  FakeBus bus;
  SocketCanDriver d(brake_module(), bus.opener());  // stale_timeout_s 0.005
  ASSERT_EQ(d.activate(), HalStatus::ok);
  // Before the first frame: never sampled = fault (the base class's rule).
  EXPECT_EQ(d.read(0.0, kDt), HalStatus::fault);
  EXPECT_EQ(d.input(0).status, ChannelStatus::fault);
  bus.send(0x181, {0x88, 0x13, 0x00, 0x00});
  EXPECT_EQ(d.read(0.001, kDt), HalStatus::ok);
  // 4 ms without a frame: held as stale, value kept.
  EXPECT_EQ(d.read(0.005, kDt), HalStatus::degraded);
  EXPECT_EQ(d.input(0).status, ChannelStatus::stale);
  EXPECT_DOUBLE_EQ(d.input(0).value, 2500.0);
  EXPECT_DOUBLE_EQ(d.input(0).age_s, 0.004);
  // 6 ms > 5 ms: fault, NaN.
  EXPECT_EQ(d.read(0.007, kDt), HalStatus::fault);
  EXPECT_EQ(d.input(0).status, ChannelStatus::fault);
  EXPECT_TRUE(std::isnan(d.input(0).value));
  // A frame again: fresh again.
  bus.send(0x181, {0x10, 0x27, 0x00, 0x00});  // 10000 mV = 5000 Nm
  EXPECT_EQ(d.read(0.008, kDt), HalStatus::ok);
  EXPECT_DOUBLE_EQ(d.input(0).value, 5000.0);
}

TEST(SocketCanDriver, AFrameWhoseLengthIsNotItsDlcIsRefusedAndCounted) {
  FakeBus bus;
  SocketCanDriver d(brake_module(), bus.opener());  // 0x181: dlc 4
  ASSERT_EQ(d.activate(), HalStatus::ok);
  bus.send(0x181, {0x88, 0x13, 0x05, 0xDC});
  ASSERT_EQ(d.read(0.0, kDt), HalStatus::ok);
  // Two bytes: torque's bytes 0..1 are there, but the frame is not the
  // configured 4-byte frame: both its signals are error samples, counted once.
  bus.send(0x181, {0x10, 0x27});
  EXPECT_EQ(d.read(0.001, kDt), HalStatus::fault);
  EXPECT_EQ(d.input(0).status, ChannelStatus::fault);
  EXPECT_EQ(d.input(1).status, ChannelStatus::fault);
  EXPECT_EQ(d.can_counters().dlc_mismatches, 1u);
  // Eight bytes (every signal fits): refused just the same.
  bus.send(0x181, {0x10, 0x27, 0x05, 0xDC, 0, 0, 0, 0});
  EXPECT_EQ(d.read(0.002, kDt), HalStatus::fault);
  EXPECT_EQ(d.input(0).status, ChannelStatus::fault);
  EXPECT_EQ(d.can_counters().dlc_mismatches, 2u);
  // The configured length again: fresh (10000 mV = 5000 Nm, not the refused frames' value held).
  bus.send(0x181, {0x10, 0x27, 0x05, 0xDC});
  EXPECT_EQ(d.read(0.003, kDt), HalStatus::ok);
  EXPECT_DOUBLE_EQ(d.input(0).value, 5000.0);
  EXPECT_EQ(d.can_counters().frames_received, 4u);
}

TEST(SocketCanDriver, OutputsArrivePackedInTheirFrameOncePerWrite) {
  FakeBus bus;
  SocketCanDriver d(brake_module(), bus.opener());
  ASSERT_EQ(d.activate(), HalStatus::ok);
  d.set_output(0, 4.2);   // 4200 mV = 0x1068, little endian: 68 10
  d.set_output(1, -1.5);  // -150 * 10 mV = 0xFF6A, big endian: FF 6A
  EXPECT_EQ(d.write(0.0, kDt), HalStatus::ok);
  const auto f = bus.receive();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->can_id, 0x201u);
  EXPECT_EQ(f->len, 4);
  EXPECT_EQ(f->data[0], 0x68);
  EXPECT_EQ(f->data[1], 0x10);
  EXPECT_EQ(f->data[2], 0xFF);
  EXPECT_EQ(f->data[3], 0x6A);
  EXPECT_FALSE(bus.receive());  // both outputs in one frame, sent once
  EXPECT_EQ(d.output(0).status, ChannelStatus::fresh);
  EXPECT_EQ(d.can_counters().frames_sent, 1u);
}

TEST(SocketCanDriver, SafeStateSendsTheSafeValuesFrame) {
  FakeBus bus;
  SocketCanDriver d(brake_module(), bus.opener());
  ASSERT_EQ(d.activate(), HalStatus::ok);
  d.set_output(0, 8.0);
  d.set_output(1, 3.0);
  (void)d.write(0.0, kDt);
  ASSERT_TRUE(bus.receive());
  EXPECT_EQ(d.safe_state(), HalStatus::ok);
  // valve safe 0 V = 0 counts; aux safe 1 V = 100 counts = 0x0064, big endian 00 64.
  const auto f = bus.receive();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->data[0], 0x00);
  EXPECT_EQ(f->data[1], 0x00);
  EXPECT_EQ(f->data[2], 0x00);
  EXPECT_EQ(f->data[3], 0x64);
  // Latched: the next write sends them again whatever was commanded.
  d.set_output(0, 9.0);
  (void)d.write(0.001, kDt);
  const auto g = bus.receive();
  ASSERT_TRUE(g);
  EXPECT_EQ(g->data[0], 0x00);
  EXPECT_EQ(g->data[3], 0x64);
  // Deactivating sends them once more, then closes the descriptor.
  d.deactivate();
  EXPECT_TRUE(bus.receive());
  EXPECT_FALSE(d.active());
}

TEST(SocketCanDriver, AFullQueueIsACountedErrorAndNeverBlocks) {
  FakeBus bus;
  SocketCanDriver d(brake_module(), bus.opener());
  ASSERT_EQ(d.activate(), HalStatus::ok);
  // Nobody reads the peer: the socket's send buffer fills. Each write must
  // return at once; a blocking send would hang this test (ctest's timeout).
  const auto start = std::chrono::steady_clock::now();
  int k = 0;
  for (; k < 100000 && d.can_counters().send_would_block == 0; ++k) {
    d.set_output(0, 1.0);
    (void)d.write(k * kDt, kDt);
  }
  ASSERT_GT(d.can_counters().send_would_block, 0u) << "the buffer never filled in " << k << " writes";
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  EXPECT_EQ(d.output(0).status, ChannelStatus::fault);
  EXPECT_EQ(d.output(1).status, ChannelStatus::fault);  // same frame, same fate
  EXPECT_GT(d.output_counters(0).faults, 0u);
  EXPECT_EQ(d.can_counters().send_errors, 0u);  // would-block is not a broken bus
  // Drained, the next write goes through.
  while (bus.receive()) {
  }
  d.set_output(0, 1.0);
  d.set_output(1, 0.0);  // both commanded: a held command would be "stale" (degraded)
  EXPECT_EQ(d.write(k * kDt, kDt), HalStatus::ok);
  EXPECT_EQ(d.output(0).status, ChannelStatus::fresh);
}

TEST(SocketCanDriver, AClosedPeerIsAFaultNotACrashAndTheLinkIsDown) {
  FakeBus bus;
  SocketCanDriver d(brake_module(), bus.opener());
  ASSERT_EQ(d.activate(), HalStatus::ok);
  bus.close_peer();
  // send(): EPIPE, and no SIGPIPE (MSG_NOSIGNAL), or this test would die here.
  d.set_output(0, 1.0);
  EXPECT_EQ(d.write(0.0, kDt), HalStatus::fault);
  EXPECT_EQ(d.output(0).status, ChannelStatus::fault);
  EXPECT_EQ(d.can_counters().send_errors, 1u);
  EXPECT_EQ(d.counters().transfer_failures, 1u);
  EXPECT_EQ(d.link_state(), LinkState::down);
  EXPECT_EQ(d.can_counters().link_down, 1u);
  // Down: the read has nothing to receive on (the reopen is not due yet).
  EXPECT_EQ(d.read(0.0, kDt), HalStatus::fault);
  EXPECT_EQ(d.counters().transfer_failures, 2u);
  EXPECT_EQ(d.can_counters().receive_errors, 0u);
}

TEST(SocketCanDriver, APeerClosingUnderAReadIsAReceiveErrorAndTheLinkIsDown) {
  FakeBus bus;
  SocketCanDriver d(brake_module(), bus.opener());
  ASSERT_EQ(d.activate(), HalStatus::ok);
  bus.send(0x181, {0x88, 0x13, 0x05, 0xDC});
  bus.close_peer();
  // The frame queued before the close is still read; then recvmsg() gives 0 bytes.
  EXPECT_EQ(d.read(0.0, kDt), HalStatus::fault);
  EXPECT_EQ(d.input(0).status, ChannelStatus::fresh);
  EXPECT_EQ(d.can_counters().receive_errors, 1u);
  EXPECT_EQ(d.link_state(), LinkState::down);
  EXPECT_EQ(d.counters().transfer_failures, 1u);
}

TEST(SocketCanDriver, ARecordThatIsNotACanFrameIsAReceiveError) {
  FakeBus bus;
  SocketCanDriver d(brake_module(), bus.opener());
  ASSERT_EQ(d.activate(), HalStatus::ok);
  const char junk[3] = {1, 2, 3};
  ASSERT_EQ(::send(bus.peer_fd(), junk, sizeof junk, 0), 3);
  EXPECT_EQ(d.read(0.0, kDt), HalStatus::fault);
  EXPECT_EQ(d.can_counters().receive_errors, 1u);
  // A record longer than a can_frame (a CAN FD frame's 72 bytes) too.
  char fd_frame[72] = {};
  ASSERT_EQ(::send(bus.peer_fd(), fd_frame, sizeof fd_frame, 0), 72);
  EXPECT_EQ(d.read(0.001, kDt), HalStatus::fault);
  EXPECT_EQ(d.can_counters().receive_errors, 2u);
  // A bad record is not a dead socket: the link stays up and the next frame is read.
  EXPECT_EQ(d.link_state(), LinkState::ok);
  EXPECT_EQ(d.can_counters().link_down, 0u);
  bus.send(0x181, {0x88, 0x13, 0x05, 0xDC});
  EXPECT_EQ(d.read(0.002, kDt), HalStatus::ok);
}

TEST(SocketCanDriver, AReadTakesAtMostMaxFramesPerTick) {
  FakeBus bus;
  SocketCanDriverConfig c = brake_module();
  c.max_frames_per_tick = 2;
  SocketCanDriver d(c, bus.opener());
  ASSERT_EQ(d.activate(), HalStatus::ok);
  // Frame k carries k * 100 mV (little endian u16) = k * 50 Nm.
  for (int k = 1; k <= 5; ++k)
    bus.send(0x181, {static_cast<std::uint8_t>(k * 100 % 256), static_cast<std::uint8_t>(k * 100 / 256), 0, 0});
  // Tick 1 takes frames 1, 2 (200 mV = 100 Nm); tick 2 frames 3, 4 (400 mV = 200 Nm); tick 3 frame 5.
  (void)d.read(0.0, kDt);
  EXPECT_DOUBLE_EQ(d.input(0).value, 100.0);
  EXPECT_EQ(d.can_counters().budget_exhausted, 1u);
  (void)d.read(0.001, kDt);
  EXPECT_DOUBLE_EQ(d.input(0).value, 200.0);
  (void)d.read(0.002, kDt);
  EXPECT_DOUBLE_EQ(d.input(0).value, 250.0);
  EXPECT_EQ(d.can_counters().frames_received, 5u);
  EXPECT_EQ(d.can_counters().budget_exhausted, 2u);
}

TEST(SocketCanDriver, AnOutputBeyondItsCountsIsClampedAndCounted) {
  FakeBus bus;
  SocketCanDriverConfig c = brake_module();
  c.outputs[0].frame.length = 1;  // u8 at 1 mV/count: only 0..0.255 V fits
  c.outputs[1].frame.start_byte = 1;
  SocketCanDriver d(c, bus.opener());
  ASSERT_EQ(d.activate(), HalStatus::ok);
  d.set_output(0, 2.0);  // 2000 counts > 255
  (void)d.write(0.0, kDt);
  const auto f = bus.receive();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->data[0], 0xFF);
  EXPECT_EQ(d.can_counters().encode_clamps, 1u);
}

TEST(SocketCanDriver, AFailingOpenerLeavesItInactiveWithTheReason) {
  SocketCanDriver d(brake_module(), [] { return OpenResult{-1, "SocketCAN: bind to can0 failed: test"}; });
  EXPECT_EQ(d.activate(), HalStatus::fault);
  EXPECT_FALSE(d.active());
  EXPECT_EQ(d.activation_error(), "SocketCAN: bind to can0 failed: test");
  EXPECT_EQ(d.read(0.0, kDt), HalStatus::inactive);
  EXPECT_EQ(d.write(0.0, kDt), HalStatus::inactive);
  // An opener without a reason still yields one.
  SocketCanDriver quiet(brake_module(), [] { return OpenResult{}; });
  EXPECT_EQ(quiet.activate(), HalStatus::fault);
  EXPECT_NE(quiet.activation_error().find("can0"), std::string::npos) << quiet.activation_error();
}

TEST(SocketCanDriver, TheFilterHoldsEachInputIdOnce) {
  SocketCanDriverConfig c = brake_module();
  c.inputs.push_back({{"temp", LinearScaling::volts(0.0, 10.0), 0.0}, test::signal(0x10000, 0, 2, Endian::little, false, 1.0)});
  c.inputs.back().frame.extended = true;
  SocketCanDriver d(c);
  ASSERT_EQ(d.filter().size(), 2u);  // 0x181 (two signals) and 0x10000
  EXPECT_EQ(d.filter()[0].can_id, 0x181u);
  EXPECT_EQ(d.filter()[0].can_mask, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG);
  EXPECT_EQ(d.filter()[1].can_id, 0x10000u | CAN_EFF_FLAG);
  EXPECT_EQ(d.filter()[1].can_mask, CAN_EFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG);
}

std::string rejected(const SocketCanDriverConfig& c) {
  try {
    SocketCanDriver d(c, [] { return OpenResult{}; });
  } catch (const ConfigurationError& e) {
    return e.field() + ": " + e.rule();
  }
  return "accepted";
}

TEST(SocketCanDriverConfig, LayoutRulesNameTheirField) {
  EXPECT_EQ(rejected(brake_module()), "accepted");
  SocketCanDriverConfig c = brake_module();
  c.outputs[1].frame.start_byte = 1;  // bytes 1..2 overlap valve's 0..1
  EXPECT_EQ(rejected(c), "socketcan.outputs[1].frame.start_byte: bytes 1..2 overlap outputs[0] (bytes 0..1) in the same frame");
  c = brake_module();
  c.outputs[1].frame.dlc = 8;
  EXPECT_EQ(rejected(c), "socketcan.outputs[1].frame.dlc: must equal the dlc of outputs[0], which shares its frame (4), got 8");
  c = brake_module();
  c.outputs[0].frame.id = 0x181;
  c.outputs[1].frame.id = 0x181;
  EXPECT_EQ(rejected(c), "socketcan.outputs[0].frame.id: must differ from every input frame's id (a CAN id has one sender), inputs[0] uses it too");
  c = brake_module();
  c.inputs[1].frame.id = 0x900;
  EXPECT_EQ(rejected(c), "socketcan.inputs[1].frame.id: must be <= 0x7FF for an 11-bit identifier (set extended: true for 29 bits), got 0x900");
  c = brake_module();
  c.interface = "";
  EXPECT_EQ(rejected(c), "socketcan.interface: must be a network interface name of 1 to 15 characters, got ''");
  c.interface = "a_very_long_interface_name";
  EXPECT_NE(rejected(c).find("socketcan.interface"), std::string::npos);
  c = brake_module();
  c.max_frames_per_tick = 0;
  EXPECT_EQ(rejected(c), "socketcan.max_frames_per_tick: must be in [1, 4096], got 0");
  c = brake_module();
  c.safe_state.tick_budget_s = 0.2;
  EXPECT_EQ(rejected(c), "socketcan.safe_state.tick_budget_s: must be in [0, 0.1], got 0.2");
  c = brake_module();
  c.safe_state.exit_budget_s = -1.0;
  EXPECT_EQ(rejected(c), "socketcan.safe_state.exit_budget_s: must be in [0, 10], got -1");
  c.safe_state.exit_budget_s = std::nan("");
  EXPECT_EQ(rejected(c), "socketcan.safe_state.exit_budget_s: must be in [0, 10], got nan");
  c = brake_module();
  c.reopen.max_attempts = -1;
  EXPECT_EQ(rejected(c), "socketcan.reopen.max_attempts: must be in [0, 1000000], got -1");
  c = brake_module();
  c.reopen.initial_backoff_s = 0.0;
  EXPECT_EQ(rejected(c), "socketcan.reopen.initial_backoff_s: must be in (0, 3600], got 0");
  c = brake_module();
  c.reopen.max_backoff_s = 0.05;  // below the initial 0.1
  EXPECT_EQ(rejected(c), "socketcan.reopen.max_backoff_s: must be in [initial_backoff_s, 3600] = [0.1, 3600], got 0.05");
  c = brake_module();
  c.outputs[0].channel.safe_value = 11.0;  // the base class's channel rules still apply
  EXPECT_EQ(rejected(c), "socketcan.outputs[0].safe_value: must lie in the engineering range [0, 10], got 11");
}

// The real path on this machine. CI runs on a kernel without CAN (like the
// one this was written on), where socket(AF_CAN) fails with EAFNOSUPPORT;
// that message is what a user on such a machine sees.
bool kernel_has_can() {
  const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd >= 0) ::close(fd);
  return fd >= 0;
}

TEST(SocketCanOpen, WithoutCanInTheKernelTheMessageSaysSo) {
  if (kernel_has_can())
    GTEST_SKIP() << "this kernel has CAN: socket(AF_CAN) succeeded, so the no-CAN message cannot be observed here";
  const OpenResult r = open_can_raw("can0", {});
  EXPECT_LT(r.fd, 0);
  EXPECT_EQ(r.error,
            "SocketCAN: socket(AF_CAN, SOCK_RAW, CAN_RAW) failed: Address family not supported by protocol (errno 97): "
            "this kernel has no CAN support (load can and can_raw, check 'ip link show can0')");
  // Through the driver's default opener: inactive, the same reason.
  SocketCanDriver d(brake_module());
  EXPECT_EQ(d.activate(), HalStatus::fault);
  EXPECT_FALSE(d.active());
  EXPECT_EQ(d.activation_error(), r.error);
}

TEST(SocketCanOpen, WithCanInTheKernelAMissingInterfaceIsNamed) {
  if (!kernel_has_can()) GTEST_SKIP() << "this kernel has no CAN: socket(AF_CAN) fails before the interface is looked up";
  const OpenResult r = open_can_raw("cmracd_nx0", {});
  EXPECT_LT(r.fd, 0);
  EXPECT_NE(r.error.find("if_nametoindex(\"cmracd_nx0\") failed"), std::string::npos) << r.error;
}

}  // namespace
}  // namespace cmracd::hal::socketcan
