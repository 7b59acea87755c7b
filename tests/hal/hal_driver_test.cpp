// The HalDriver contract shared by every driver, through a scripted driver
// whose hooks return what the test says: status rules, stale timeouts,
// counters, output clamping, NaN commands, the safe-state latch, its
// confirmation and the wait budgets handed to deliver_safe(), the link
// state folded into every status, the generic counter list.
#include "hal/hal_driver.hpp"

#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hal/config_error.hpp"

namespace cmracd::hal {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

class ScriptedDriver final : public HalDriver {
 public:
  ScriptedDriver(const std::vector<InputChannelConfig>& in, const std::vector<OutputChannelConfig>& out)
      : HalDriver(in, out, "scripted") {}

  RawSample next_sample{0.0, SampleState::fresh};  // for every input
  SampleState next_write = SampleState::fresh;
  bool transfer_ok = true;
  bool open_ok = true;
  std::vector<double> sent;
  int emits = 0;
  std::vector<double> safe_budgets;  // what deliver_safe() was given, in order

  void budgets(double tick_s, double exit_s) { set_safe_state_budgets(tick_s, exit_s); }
  void link(LinkState s) { set_link_state(s); }

 private:
  bool on_activate() override { return open_ok; }
  void on_deactivate() override {}
  bool acquire(double, double, std::span<RawSample> s) override {
    for (auto& x : s) x = next_sample;
    return transfer_ok;
  }
  bool emit(double, double, std::span<const double> raw, std::span<SampleState> result) override {
    ++emits;
    sent.assign(raw.begin(), raw.end());
    for (auto& r : result) r = next_write;
    return transfer_ok;
  }
  bool deliver_safe(std::span<const double> raw, std::span<SampleState> result, double budget_s) override {
    safe_budgets.push_back(budget_s);
    return HalDriver::deliver_safe(raw, result, budget_s);  // the default: emit() once
  }
};

InputChannelConfig torque() { return {"torque_nm", LinearScaling::load_cell_0_10v(), 0.0025}; }
OutputChannelConfig valve() { return {"valve_pct", LinearScaling::percent_to_4_20ma(), 0.0}; }

TEST(HalDriver, ReadAndWriteDoNothingUntilActivated) {
  ScriptedDriver d({torque()}, {valve()});
  EXPECT_EQ(d.read(0.0, 1e-3), HalStatus::inactive);
  EXPECT_EQ(d.write(0.0, 1e-3), HalStatus::inactive);
  EXPECT_EQ(d.emits, 0);
  EXPECT_EQ(d.counters().inactive_calls, 2u);
  EXPECT_EQ(d.input(0).status, ChannelStatus::fault);  // never sampled
}

TEST(HalDriver, ActivationFailureLeavesTheDriverInactive) {
  ScriptedDriver d({torque()}, {valve()});
  d.open_ok = false;
  EXPECT_EQ(d.activate(), HalStatus::fault);
  EXPECT_FALSE(d.active());
}

TEST(HalDriver, FreshSampleIsScaledToEngineeringUnits) {
  ScriptedDriver d({torque()}, {valve()});
  ASSERT_EQ(d.activate(), HalStatus::ok);
  d.next_sample = {2.5, SampleState::fresh};
  EXPECT_EQ(d.read(0.0, 1e-3), HalStatus::ok);
  EXPECT_EQ(d.input(0).status, ChannelStatus::fresh);
  EXPECT_DOUBLE_EQ(d.input(0).value, 1250.0);  // 2.5 V * 500 Nm/V
  EXPECT_DOUBLE_EQ(d.input(0).raw, 2.5);
  EXPECT_DOUBLE_EQ(d.input(0).age_s, 0.0);
  EXPECT_EQ(d.input_counters(0).samples, 1u);
}

TEST(HalDriver, MissingSampleIsStaleThenFaultAfterTheTimeout) {
  // stale_timeout_s = 2.5 ms at 1 ms: ticks 1 and 2 stale (age 1, 2 ms),
  // tick 3 (age 3 ms) fault; a new sample makes it fresh again.
  ScriptedDriver d({torque()}, {valve()});
  d.activate();
  d.next_sample = {4.0, SampleState::fresh};
  ASSERT_EQ(d.read(0.000, 1e-3), HalStatus::ok);
  d.next_sample = {kNaN, SampleState::none};
  EXPECT_EQ(d.read(0.001, 1e-3), HalStatus::degraded);
  EXPECT_EQ(d.input(0).status, ChannelStatus::stale);
  EXPECT_DOUBLE_EQ(d.input(0).value, 2000.0);  // held
  EXPECT_NEAR(d.input(0).age_s, 0.001, 1e-15);
  EXPECT_EQ(d.read(0.002, 1e-3), HalStatus::degraded);
  EXPECT_EQ(d.read(0.003, 1e-3), HalStatus::fault);
  EXPECT_EQ(d.input(0).status, ChannelStatus::fault);
  EXPECT_TRUE(std::isnan(d.input(0).value));
  EXPECT_EQ(d.input_counters(0).stale, 2u);
  EXPECT_EQ(d.input_counters(0).faults, 1u);
  d.next_sample = {1.0, SampleState::fresh};
  EXPECT_EQ(d.read(0.004, 1e-3), HalStatus::ok);
  EXPECT_DOUBLE_EQ(d.input(0).value, 500.0);
}

TEST(HalDriver, NaNSampleAndFailedConversionAreFaults) {
  ScriptedDriver d({torque()}, {valve()});
  d.activate();
  d.next_sample = {kNaN, SampleState::fresh};
  EXPECT_EQ(d.read(0.0, 1e-3), HalStatus::fault);
  EXPECT_EQ(d.input(0).status, ChannelStatus::fault);
  EXPECT_TRUE(std::isnan(d.input(0).value));
  d.next_sample = {5.0, SampleState::error};
  EXPECT_EQ(d.read(0.001, 1e-3), HalStatus::fault);
  EXPECT_EQ(d.input_counters(0).faults, 2u);
}

TEST(HalDriver, OutOfRangeSampleIsFlaggedAndCountedNotClipped) {
  ScriptedDriver d({torque()}, {valve()});
  d.activate();
  d.next_sample = {12.0, SampleState::fresh};
  EXPECT_EQ(d.read(0.0, 1e-3), HalStatus::degraded);
  EXPECT_EQ(d.input(0).status, ChannelStatus::fresh);
  EXPECT_TRUE(d.input(0).out_of_range);
  EXPECT_DOUBLE_EQ(d.input(0).value, 6000.0);
  EXPECT_EQ(d.input_counters(0).out_of_range, 1u);
}

TEST(HalDriver, WholeTransferFailureIsAFault) {
  ScriptedDriver d({torque()}, {valve()});
  d.activate();
  d.transfer_ok = false;
  EXPECT_EQ(d.read(0.0, 1e-3), HalStatus::fault);
  EXPECT_EQ(d.counters().transfer_failures, 1u);
}

TEST(HalDriver, WriteScalesTheCommandToRaw) {
  ScriptedDriver d({torque()}, {valve()});
  d.activate();
  ASSERT_TRUE(d.set_output(0, 50.0));
  EXPECT_EQ(d.write(0.0, 1e-3), HalStatus::ok);
  ASSERT_EQ(d.sent.size(), 1u);
  EXPECT_DOUBLE_EQ(d.sent[0], 12.0);  // 50 % of 4-20 mA
  EXPECT_EQ(d.output(0).status, ChannelStatus::fresh);
  EXPECT_DOUBLE_EQ(d.output(0).applied, 50.0);
  EXPECT_FALSE(d.set_output(1, 1.0));  // no such channel
}

TEST(HalDriver, OutOfRangeCommandIsClampedAndReported) {
  ScriptedDriver d({torque()}, {valve()});
  d.activate();
  d.set_output(0, 130.0);
  EXPECT_EQ(d.write(0.0, 1e-3), HalStatus::degraded);
  EXPECT_DOUBLE_EQ(d.sent[0], 20.0);
  EXPECT_TRUE(d.output(0).out_of_range);
  EXPECT_DOUBLE_EQ(d.output(0).commanded, 130.0);
  EXPECT_DOUBLE_EQ(d.output(0).applied, 100.0);
  EXPECT_EQ(d.output_counters(0).out_of_range, 1u);
}

TEST(HalDriver, NonFiniteCommandSendsTheSafeValueAsAFault) {
  ScriptedDriver d({torque()}, {valve()});
  d.activate();
  d.set_output(0, kNaN);
  EXPECT_EQ(d.write(0.0, 1e-3), HalStatus::fault);
  EXPECT_DOUBLE_EQ(d.sent[0], 4.0);  // safe value 0 % = 4 mA
  EXPECT_TRUE(d.output(0).safe);
  EXPECT_EQ(d.output_counters(0).faults, 1u);
}

TEST(HalDriver, WriteWithoutNewCommandResendsItAsStale) {
  ScriptedDriver d({torque()}, {valve()});
  d.activate();
  d.set_output(0, 25.0);
  EXPECT_EQ(d.write(0.000, 1e-3), HalStatus::ok);
  EXPECT_EQ(d.write(0.001, 1e-3), HalStatus::degraded);
  EXPECT_EQ(d.output(0).status, ChannelStatus::stale);
  EXPECT_DOUBLE_EQ(d.sent[0], 8.0);
  EXPECT_EQ(d.output_counters(0).stale, 1u);
}

TEST(HalDriver, RefusedWriteIsAFault) {
  ScriptedDriver d({torque()}, {valve()});
  d.activate();
  d.set_output(0, 25.0);
  d.next_write = SampleState::error;
  EXPECT_EQ(d.write(0.0, 1e-3), HalStatus::fault);
  EXPECT_EQ(d.output(0).status, ChannelStatus::fault);
}

TEST(HalDriver, SafeStateSendsAtOnceAndLatchesUntilReactivation) {
  OutputChannelConfig v = valve();
  v.safe_value = 10.0;  // 10 % = 5.6 mA
  ScriptedDriver d({torque()}, {v});
  d.activate();
  d.set_output(0, 80.0);
  d.write(0.0, 1e-3);
  EXPECT_EQ(d.safe_state(), HalStatus::ok);
  EXPECT_DOUBLE_EQ(d.sent[0], 5.6);
  EXPECT_TRUE(d.safe_latched());
  d.set_output(0, 90.0);  // ignored while latched
  d.write(0.001, 1e-3);
  EXPECT_DOUBLE_EQ(d.sent[0], 5.6);
  EXPECT_TRUE(d.output(0).safe);
  d.deactivate();
  EXPECT_FALSE(d.active());
  d.activate();
  EXPECT_FALSE(d.safe_latched());
  d.set_output(0, 90.0);
  d.write(0.002, 1e-3);
  EXPECT_DOUBLE_EQ(d.sent[0], 18.4);
  EXPECT_EQ(d.counters().safe_state_entries, 1u);
}

TEST(HalDriver, SafeStateIsConfirmedOnlyWhenEveryOutputTookIt) {
  ScriptedDriver d({torque()}, {valve(), {"aux", LinearScaling::volts(0.0, 10.0), 0.0}});
  ASSERT_EQ(d.activate(), HalStatus::ok);
  EXPECT_FALSE(d.safe_state_confirmed());  // nothing delivered yet
  d.next_write = SampleState::error;       // the transfer refuses it
  EXPECT_EQ(d.safe_state(), HalStatus::fault);
  EXPECT_FALSE(d.safe_state_confirmed());
  EXPECT_EQ(d.counters().safe_state_unconfirmed, 1u);
  // A later latched write that gets through confirms it.
  d.next_write = SampleState::fresh;
  EXPECT_EQ(d.write(0.001, 1e-3), HalStatus::ok);
  EXPECT_TRUE(d.safe_state_confirmed());
  // Once taken, a later refusal does not undo it (the outputs hold the safe value).
  d.next_write = SampleState::error;
  EXPECT_EQ(d.write(0.002, 1e-3), HalStatus::fault);
  EXPECT_TRUE(d.safe_state_confirmed());
  EXPECT_TRUE(d.deactivate());
  EXPECT_EQ(d.counters().safe_state_unconfirmed, 1u);  // the exit's refused attempt: confirmed already, not counted
  // Re-activation clears it.
  d.next_write = SampleState::fresh;
  ASSERT_EQ(d.activate(), HalStatus::ok);
  EXPECT_FALSE(d.safe_state_confirmed());
}

TEST(HalDriver, DeactivateSaysWhetherTheSafeValuesTookEffect) {
  ScriptedDriver d({torque()}, {valve()});
  ASSERT_EQ(d.activate(), HalStatus::ok);
  d.next_write = SampleState::error;
  EXPECT_FALSE(d.deactivate());
  EXPECT_FALSE(d.active());
  EXPECT_FALSE(d.deactivate());  // inactive: sends nothing, repeats the last answer
  EXPECT_EQ(d.emits, 1);
  d.next_write = SampleState::fresh;
  ASSERT_EQ(d.activate(), HalStatus::ok);
  EXPECT_TRUE(d.deactivate());
  EXPECT_TRUE(d.deactivate());
}

TEST(HalDriver, DeliverSafeIsGivenTheTickOrTheExitBudget) {
  ScriptedDriver d({torque()}, {valve()});
  d.budgets(0.002, 0.05);
  EXPECT_DOUBLE_EQ(d.safe_state_tick_budget_s(), 0.002);
  EXPECT_DOUBLE_EQ(d.safe_state_exit_budget_s(), 0.05);
  ASSERT_EQ(d.activate(), HalStatus::ok);
  (void)d.safe_state();       // the tick budget
  (void)d.safe_state(0.001);  // less: kept
  (void)d.safe_state(1.0);    // more: capped at the tick budget
  (void)d.safe_state(-1.0);   // nonsense: no wait
  (void)d.safe_state(kNaN);
  d.deactivate();  // the exit budget
  EXPECT_EQ(d.safe_budgets, (std::vector<double>{0.002, 0.001, 0.002, 0.0, 0.0, 0.05}));
  // Budgets that are not finite and >= 0 become 0.
  d.budgets(kNaN, -3.0);
  EXPECT_EQ(d.safe_state_tick_budget_s(), 0.0);
  EXPECT_EQ(d.safe_state_exit_budget_s(), 0.0);
  // write() never goes through deliver_safe(), latched or not.
  ASSERT_EQ(d.activate(), HalStatus::ok);
  (void)d.write(0.0, 1e-3);
  EXPECT_EQ(d.safe_budgets.size(), 6u);
}

TEST(HalDriver, TheLinkStateBoundsEveryStatus) {
  ScriptedDriver d({torque()}, {valve()});
  ASSERT_EQ(d.activate(), HalStatus::ok);
  EXPECT_EQ(d.link_state(), LinkState::ok);
  d.next_sample = {2.0, SampleState::fresh};
  d.set_output(0, 10.0);
  EXPECT_EQ(d.read(0.0, 1e-3), HalStatus::ok);
  d.link(LinkState::warning);
  EXPECT_EQ(d.read(0.001, 1e-3), HalStatus::degraded);
  d.link(LinkState::error_passive);
  EXPECT_EQ(d.read(0.002, 1e-3), HalStatus::degraded);
  d.set_output(0, 10.0);
  EXPECT_EQ(d.write(0.002, 1e-3), HalStatus::degraded);
  d.link(LinkState::bus_off);
  EXPECT_EQ(d.read(0.003, 1e-3), HalStatus::fault);
  EXPECT_EQ(d.input(0).status, ChannelStatus::fresh);  // the channel itself is fine
  d.link(LinkState::down);
  EXPECT_EQ(d.read(0.004, 1e-3), HalStatus::fault);
  d.set_output(0, 10.0);
  EXPECT_EQ(d.write(0.004, 1e-3), HalStatus::fault);
  // The transfer accepted the safe value, but a link that is down carries nothing.
  EXPECT_EQ(d.safe_state(), HalStatus::fault);
  EXPECT_FALSE(d.safe_state_confirmed());
  d.link(LinkState::ok);
  EXPECT_EQ(d.write(0.005, 1e-3), HalStatus::ok);
  EXPECT_TRUE(d.safe_state_confirmed());
  // Activation starts from ok.
  d.link(LinkState::bus_off);
  d.deactivate();
  ASSERT_EQ(d.activate(), HalStatus::ok);
  EXPECT_EQ(d.link_state(), LinkState::ok);
}

TEST(HalDriver, LinkStatesHaveNamesAndStatuses) {
  EXPECT_STREQ(to_string(LinkState::ok), "ok");
  EXPECT_STREQ(to_string(LinkState::warning), "warning");
  EXPECT_STREQ(to_string(LinkState::error_passive), "error_passive");
  EXPECT_STREQ(to_string(LinkState::bus_off), "bus_off");
  EXPECT_STREQ(to_string(LinkState::down), "down");
  EXPECT_EQ(link_status(LinkState::ok), HalStatus::ok);
  EXPECT_EQ(link_status(LinkState::warning), HalStatus::degraded);
  EXPECT_EQ(link_status(LinkState::error_passive), HalStatus::degraded);
  EXPECT_EQ(link_status(LinkState::bus_off), HalStatus::fault);
  EXPECT_EQ(link_status(LinkState::down), HalStatus::fault);
}

TEST(HalDriver, CountersAreListedByName) {
  ScriptedDriver d({torque()}, {valve()});
  (void)d.read(0.0, 1e-3);  // inactive
  ASSERT_EQ(d.activate(), HalStatus::ok);
  (void)d.read(0.0, 1e-3);
  (void)d.read(0.001, 1e-3);
  d.next_write = SampleState::error;
  (void)d.safe_state();
  CounterList list;
  d.describe_counters(list);
  const CounterList expected{{"reads", 2},           {"writes", 1},           {"transfer_failures", 0},
                             {"inactive_calls", 1},  {"safe_state_entries", 1}, {"safe_state_unconfirmed", 1}};
  EXPECT_EQ(list, expected);
  // It appends: a caller may collect several lists into one.
  d.describe_counters(list);
  EXPECT_EQ(list.size(), 12u);
}

TEST(HalDriver, DeactivateDrivesOutputsSafe) {
  ScriptedDriver d({torque()}, {valve()});
  d.activate();
  d.set_output(0, 70.0);
  d.write(0.0, 1e-3);
  d.deactivate();
  EXPECT_DOUBLE_EQ(d.sent[0], 4.0);
}

TEST(HalDriver, ChannelsAreFoundByNameAndBadIndicesAreHarmless) {
  ScriptedDriver d({torque(), {"speed_rpm", LinearScaling{0.0, 10.0, 0.0, 4000.0, 0.0}, 0.01}}, {valve()});
  EXPECT_EQ(d.find_input("speed_rpm"), 1u);
  EXPECT_EQ(d.find_output("valve_pct"), 0u);
  EXPECT_FALSE(d.find_input("nope").has_value());
  EXPECT_EQ(d.input(7).status, ChannelStatus::fault);
  EXPECT_EQ(d.output(7).status, ChannelStatus::fault);
}

void expect_rejected(const std::vector<InputChannelConfig>& in, const std::vector<OutputChannelConfig>& out,
                     const std::string& field, const std::string& rule) {
  try {
    ScriptedDriver d(in, out);
    FAIL() << "expected rejection of " << field;
  } catch (const ConfigurationError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(rule), std::string::npos) << e.what();
  }
}

TEST(HalDriver, ConfigurationErrorsNameFieldAndRule) {
  expect_rejected({{"", LinearScaling{}, 0.0}}, {}, "scripted.inputs[0].name", "must not be empty");
  expect_rejected({torque(), torque()}, {}, "scripted.inputs[1].name", "must be unique");
  expect_rejected({{"y", LinearScaling{}, -1.0}}, {}, "scripted.inputs[0].stale_timeout_s", ">= 0");
  expect_rejected({{"y", LinearScaling{0.0, 0.0, 0.0, 1.0, 0.0}, 0.0}}, {}, "scripted.inputs[0].scaling.raw_max",
                  "must differ");
  expect_rejected({}, {{"", LinearScaling{}, 0.0}}, "scripted.outputs[0].name", "must not be empty");
  expect_rejected({}, {valve(), valve()}, "scripted.outputs[1].name", "must be unique");
  expect_rejected({}, {{"u", LinearScaling::percent_to_4_20ma(), 120.0}}, "scripted.outputs[0].safe_value",
                  "must lie in the engineering range [0, 100]");
  expect_rejected({}, {{"u", LinearScaling{}, kNaN}}, "scripted.outputs[0].safe_value", "must be finite");
  std::vector<InputChannelConfig> many;
  for (std::size_t i = 0; i <= kMaxInputChannels; ++i) many.push_back({"c" + std::to_string(i), LinearScaling{}, 0.0});
  expect_rejected(many, {}, "scripted.inputs", "at most 16 channels, got 17");
  std::vector<OutputChannelConfig> many_out;
  for (std::size_t i = 0; i <= kMaxOutputChannels; ++i)
    many_out.push_back({"c" + std::to_string(i), LinearScaling{}, 0.0});
  expect_rejected({}, many_out, "scripted.outputs", "at most 16 channels, got 17");
}

}  // namespace
}  // namespace cmracd::hal
