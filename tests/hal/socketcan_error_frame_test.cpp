// CAN error frames through the transport: decoded by class, mapped to the
// driver's link state, and from there to every read() and write() status
// (warning and error-passive degraded, bus-off fault until the controller
// restarts), counted; no-ACK, overflow and tx timeout degrade only the read
// they arrive in. Also the generic counter list the daemon prints.
#include "hal/socketcan/can_error_frame.hpp"

#include <linux/can/error.h>

#include <set>
#include <string>

#include <gtest/gtest.h>

#include "hal/socketcan/socketcan_driver.hpp"
#include "tests/hal/socketcan_test_support.hpp"

namespace cmracd::hal::socketcan {
namespace {

using test::brake_module;
using test::FakeBus;

constexpr double kDt = 1e-3;

can_frame error_frame(canid_t classes, std::uint8_t controller = 0) {
  can_frame f{};
  f.can_id = CAN_ERR_FLAG | classes;
  f.len = CAN_ERR_DLC;
  f.data[1] = controller;
  return f;
}

TEST(CanErrorFrame, EachClassIsDecoded) {
  EXPECT_TRUE(is_error_frame(error_frame(CAN_ERR_BUSOFF)));
  can_frame data{};
  data.can_id = 0x181;
  EXPECT_FALSE(is_error_frame(data));

  EXPECT_TRUE(decode_error_frame(error_frame(CAN_ERR_BUSOFF)).bus_off);
  EXPECT_TRUE(decode_error_frame(error_frame(CAN_ERR_RESTARTED)).restarted);
  EXPECT_TRUE(decode_error_frame(error_frame(CAN_ERR_ACK)).no_ack);
  EXPECT_TRUE(decode_error_frame(error_frame(CAN_ERR_TX_TIMEOUT)).tx_timeout);
  EXPECT_TRUE(decode_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW)).controller_overflow);
  EXPECT_TRUE(decode_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_OVERFLOW)).controller_overflow);
  EXPECT_TRUE(decode_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING)).error_warning);
  EXPECT_TRUE(decode_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE)).error_passive);
  EXPECT_TRUE(decode_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_ACTIVE)).error_active);
  // Passive over warning when a frame reports both (rx passive, tx warning).
  const ErrorFrameInfo both = decode_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_WARNING));
  EXPECT_TRUE(both.error_passive);
  EXPECT_FALSE(both.error_warning);
  // data[1] means nothing without CAN_ERR_CRTL; other classes give no flag.
  const ErrorFrameInfo none = decode_error_frame(error_frame(CAN_ERR_PROT | CAN_ERR_LOSTARB, CAN_ERR_CRTL_TX_PASSIVE));
  EXPECT_FALSE(none.error_passive || none.error_warning || none.bus_off || none.no_ack || none.restarted ||
               none.controller_overflow || none.tx_timeout || none.error_active);
}

TEST(CanErrorFrame, TheRealSocketSubscribesToTheClassesTheDriverMaps) {
  EXPECT_EQ(kErrorFrameMask, CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_ACK | CAN_ERR_BUSOFF | CAN_ERR_RESTARTED);
}

class SocketCanErrorFrames : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(d.activate(), HalStatus::ok); }
  // A data frame for both inputs, so that the inputs alone would read ok.
  HalStatus read_with_data(double t) {
    bus.send(0x181, {0x88, 0x13, 0x05, 0xDC});
    return d.read(t, kDt);
  }
  FakeBus bus;
  SocketCanDriver d{brake_module(), bus.opener()};
};

TEST_F(SocketCanErrorFrames, ControllerStatesHoldUntilTheControllerReportsAnother) {
  EXPECT_EQ(read_with_data(0.000), HalStatus::ok);
  EXPECT_EQ(d.link_state(), LinkState::ok);

  bus.send_error(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING);
  EXPECT_EQ(read_with_data(0.001), HalStatus::degraded);
  EXPECT_EQ(d.link_state(), LinkState::warning);
  EXPECT_EQ(d.input(0).status, ChannelStatus::fresh);  // the inputs are fine; the bus is not
  EXPECT_EQ(read_with_data(0.002), HalStatus::degraded);  // held: no new report

  bus.send_error(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE);
  EXPECT_EQ(read_with_data(0.003), HalStatus::degraded);
  EXPECT_EQ(d.link_state(), LinkState::error_passive);

  // Back to error-active.
  bus.send_error(CAN_ERR_CRTL, CAN_ERR_CRTL_ACTIVE);
  EXPECT_EQ(read_with_data(0.004), HalStatus::ok);
  EXPECT_EQ(d.link_state(), LinkState::ok);

  EXPECT_EQ(d.can_counters().error_frames, 3u);
  EXPECT_EQ(d.can_counters().error_warning, 1u);
  EXPECT_EQ(d.can_counters().error_passive, 1u);
  EXPECT_EQ(d.can_counters().frames_received, 5u);  // data frames only
  EXPECT_EQ(d.can_counters().frames_ignored, 0u);   // an error frame is not an unknown id
}

TEST_F(SocketCanErrorFrames, BusOffIsAFaultOfEveryReadAndWriteUntilRestarted) {
  EXPECT_EQ(read_with_data(0.000), HalStatus::ok);
  bus.send_error(CAN_ERR_BUSOFF);
  EXPECT_EQ(read_with_data(0.001), HalStatus::fault);  // fresh inputs, but the controller is off the bus
  EXPECT_EQ(d.input(0).status, ChannelStatus::fresh);
  EXPECT_EQ(d.link_state(), LinkState::bus_off);
  EXPECT_EQ(d.can_counters().bus_off, 1u);
  d.set_output(0, 1.0);
  d.set_output(1, 0.0);
  EXPECT_EQ(d.write(0.001, kDt), HalStatus::fault);
  EXPECT_EQ(read_with_data(0.002), HalStatus::fault);  // held
  // A safe value queued to a bus-off controller reaches nobody: not confirmed.
  (void)d.safe_state();
  EXPECT_FALSE(d.safe_state_confirmed());
  EXPECT_EQ(d.counters().safe_state_unconfirmed, 1u);

  bus.send_error(CAN_ERR_RESTARTED);
  EXPECT_EQ(read_with_data(0.003), HalStatus::ok);
  EXPECT_EQ(d.link_state(), LinkState::ok);
  EXPECT_EQ(d.can_counters().restarts, 1u);
  // The next latched write carries the safe values on a working bus: confirmed now.
  EXPECT_EQ(d.write(0.003, kDt), HalStatus::ok);
  EXPECT_TRUE(d.safe_state_confirmed());
}

TEST_F(SocketCanErrorFrames, NoAckOverflowAndTxTimeoutDegradeTheReadTheyArriveIn) {
  bus.send_error(CAN_ERR_ACK);
  EXPECT_EQ(read_with_data(0.000), HalStatus::degraded);
  EXPECT_EQ(d.link_state(), LinkState::warning);
  EXPECT_EQ(read_with_data(0.001), HalStatus::ok);
  EXPECT_EQ(d.link_state(), LinkState::ok);

  bus.send_error(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW);
  EXPECT_EQ(read_with_data(0.002), HalStatus::degraded);
  bus.send_error(CAN_ERR_TX_TIMEOUT);
  EXPECT_EQ(read_with_data(0.003), HalStatus::degraded);
  EXPECT_EQ(read_with_data(0.004), HalStatus::ok);

  // An event while error-passive leaves it error-passive (the worse of the two).
  bus.send_error(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE);
  bus.send_error(CAN_ERR_ACK);
  EXPECT_EQ(read_with_data(0.005), HalStatus::degraded);
  EXPECT_EQ(d.link_state(), LinkState::error_passive);

  EXPECT_EQ(d.can_counters().no_ack, 2u);
  EXPECT_EQ(d.can_counters().controller_overflow, 1u);
  EXPECT_EQ(d.can_counters().tx_timeouts, 1u);
  EXPECT_EQ(d.can_counters().error_frames, 5u);
}

TEST_F(SocketCanErrorFrames, ErrorFramesCountAgainstTheReceiveBudget) {
  // A storm of error frames must not take the tick either.
  for (int k = 0; k < 100; ++k) bus.send_error(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING);
  (void)d.read(0.0, kDt);
  EXPECT_EQ(d.can_counters().error_frames, 64u);
  EXPECT_EQ(d.can_counters().budget_exhausted, 1u);
}

TEST_F(SocketCanErrorFrames, EveryCounterIsListedOnceByName) {
  bus.send_error(CAN_ERR_BUSOFF);
  (void)read_with_data(0.0);
  CounterList list;
  d.describe_counters(list);
  std::set<std::string> names;
  for (const auto& [name, value] : list) EXPECT_TRUE(names.insert(name).second) << name << " twice";
  auto value_of = [&](const std::string& n) -> std::uint64_t {
    for (const auto& [name, value] : list)
      if (name == n) return value;
    ADD_FAILURE() << "no counter " << n;
    return 0;
  };
  EXPECT_EQ(value_of("reads"), 1u);  // the base's first
  EXPECT_EQ(list.front().first, "reads");
  EXPECT_EQ(value_of("bus_off"), 1u);
  EXPECT_EQ(value_of("error_frames"), 1u);
  EXPECT_EQ(value_of("frames_received"), 1u);
  EXPECT_EQ(value_of("dlc_mismatches"), 0u);
  EXPECT_EQ(value_of("safe_state_unconfirmed"), 0u);
  // Every SocketCanCounters field: 26 of them, after the base's 6.
  EXPECT_EQ(list.size(), 6u + sizeof(SocketCanCounters) / sizeof(std::uint64_t));
}

}  // namespace
}  // namespace cmracd::hal::socketcan
