// The supervisor's state machine and reactions, stage by stage, on a
// scripted driver whose inputs the test sets (docs/supervisor.md's table).
#include "daemon/supervisor/supervisor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "tests/support/allocation_counter.hpp"

namespace cmracd::daemon::supervisor {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Inputs: 0 = y (0..100), 1 = e-stop (0..1), 2 = speed (0..3000). Output 0 = u (0..10).
class ScriptedDriver final : public hal::HalDriver {
 public:
  ScriptedDriver()
      : hal::HalDriver(inputs(), outputs(), "scripted") {}
  double raw[3] = {50.0, 1.0, 1500.0};
  hal::SampleState state[3] = {hal::SampleState::fresh, hal::SampleState::fresh, hal::SampleState::fresh};
  bool refuse_writes = false;
  void link(hal::LinkState s) { set_link_state(s); }  // as a bus driver reports its error frames

 private:
  static std::vector<hal::InputChannelConfig> inputs() {
    return {{"y", hal::LinearScaling{0, 100, 0, 100}, 0.005},
            {"estop", hal::LinearScaling{}, 0.0},
            {"speed", hal::LinearScaling{0, 3000, 0, 3000}, 0.0}};
  }
  static std::vector<hal::OutputChannelConfig> outputs() { return {{"u", hal::LinearScaling{0, 10, 0, 10}, 0.0}}; }
  bool on_activate() override { return true; }
  void on_deactivate() override {}
  bool acquire(double, double, std::span<hal::RawSample> s) override {
    for (int i = 0; i < 3; ++i) s[static_cast<std::size_t>(i)] = {raw[i], state[i]};
    return true;
  }
  bool emit(double, double, std::span<const double>, std::span<hal::SampleState> r) override {
    r[0] = refuse_writes ? hal::SampleState::error : hal::SampleState::fresh;
    return true;
  }
};

Bindings bindings() {
  Bindings b;
  b.period_s = 0.001;
  b.y_low = 0.0;
  b.y_high = 100.0;
  b.u_min = 0.0;
  b.u_max = 10.0;
  b.safe_output = 0.0;
  b.law_refill_ticks = 5;
  return b;
}

struct Loop {
  explicit Loop(SupervisorConfig c = {}, Bindings b = bindings()) : sup(c, b, &events) { (void)hal.activate(); }
  // One tick with the controller asking for u_command (drives when planned).
  double tick(double u_command = 5.0, bool saturated = false, double e_c = 0.0, std::int64_t missed = 0,
              std::uint32_t flags = 0, double theta = 1.0) {
    sup.begin_tick(k, static_cast<double>(k) * 0.001, missed);
    const hal::HalStatus st = hal.read(static_cast<double>(k) * 0.001, 0.001);
    const InputVerdict in = sup.check_inputs(hal, st, false);
    last_plan = sup.plan();
    if (last_plan.reseat) {
      ++reseats;
      sup.reseated();
    }
    control::ControlTelemetry tm;
    tm.e_c = e_c;
    tm.n_theta = 1;
    tm.theta[0] = theta;
    tm.flags = flags;
    control::ConditionedOutput cond{u_command, saturated, false};
    const Drive drove = last_plan.drive != Drive::none && in.usable ? last_plan.drive : Drive::none;
    sup.check_control(tm, u_command, cond, drove);
    const double u = sup.output(drove != Drive::none ? u_command : kNaN, applied, 0.001);
    hal.set_output(0, u);
    const hal::HalStatus ws = hal.write(static_cast<double>(k) * 0.001, 0.001);
    (void)sup.check_write(ws, hal.output(0));
    applied = u;
    ++k;
    return u;
  }
  ScriptedDriver hal;
  SpscRing<Event> events{256};
  Supervisor sup;
  std::int64_t k = 0;
  double applied = 0.0;
  Plan last_plan{};
  int reseats = 0;
};

TEST(Supervisor, AutoArmRunsFromTheFirstTickWithAReset) {
  Loop l;
  EXPECT_DOUBLE_EQ(l.tick(5.0), 5.0);  // no blend at the start
  EXPECT_EQ(l.sup.state(), State::running);
  EXPECT_TRUE(l.last_plan.reset);
  EXPECT_TRUE(l.last_plan.adapt);
}

TEST(Supervisor, OperatorArmWaitsInReadyAtTheSafeValueThenBlendsIn) {
  SupervisorConfig c;
  c.auto_arm = false;
  c.reentry_ramp_s = 0.004;  // 4 ticks
  Loop l(c);
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(l.tick(8.0), 0.0);
  EXPECT_EQ(l.sup.state(), State::ready);
  EXPECT_TRUE(l.sup.command(Command::arm));
  // Blend from the applied 0 to the command 8 over 4 ticks: 2, 4, 6, 8.
  EXPECT_DOUBLE_EQ(l.tick(8.0), 2.0);
  EXPECT_FALSE(l.last_plan.reset);
  EXPECT_TRUE(l.last_plan.reseat);
  EXPECT_FALSE(l.last_plan.adapt);
  EXPECT_DOUBLE_EQ(l.tick(8.0), 4.0);
  EXPECT_DOUBLE_EQ(l.tick(8.0), 6.0);
  EXPECT_DOUBLE_EQ(l.tick(8.0), 8.0);
  EXPECT_FALSE(l.sup.overriding_command());
}

TEST(Supervisor, LostMeasurementIsSafeInTheSameTickAndClearsItself) {
  Loop l;
  for (int i = 0; i < 10; ++i) l.tick(5.0);
  l.hal.raw[0] = kNaN;
  EXPECT_DOUBLE_EQ(l.tick(5.0), 0.0) << "the tick that reads NaN writes the safe value";
  EXPECT_EQ(l.sup.state(), State::tripped);
  EXPECT_EQ(l.sup.active_faults(), bit(FaultClass::measurement_lost));
  l.hal.raw[0] = 50.0;
  for (std::int64_t i = 0; i + 1 < l.sup.clear_ticks(); ++i) EXPECT_DOUBLE_EQ(l.tick(5.0), 0.0);
  const double first = l.tick(5.0);  // the clear tick re-enters: blend from 0
  EXPECT_EQ(l.sup.state(), State::running);
  EXPECT_NEAR(first, 5.0 / static_cast<double>(l.sup.blend_ticks()), 1e-12);
  EXPECT_EQ(l.reseats, 2);  // the start and the re-entry
  // Adaptation waits for the refill and the blend.
  EXPECT_FALSE(l.last_plan.adapt);
  for (std::int64_t i = 0; i < l.sup.blend_ticks(); ++i) l.tick(5.0);
  EXPECT_TRUE(l.last_plan.adapt);
  EXPECT_EQ(l.sup.tally().raised[static_cast<int>(FaultClass::measurement_lost)], 1u);
}

TEST(Supervisor, StaleWithinItsTimeoutHoldsAndFreezesAdaptationOnly) {
  Loop l;
  for (int i = 0; i < 10; ++i) l.tick(5.0);
  l.hal.state[0] = hal::SampleState::none;  // 5 ms timeout: 4 ticks stay stale
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(l.tick(5.0), 5.0);
    EXPECT_FALSE(l.last_plan.adapt);
  }
  EXPECT_EQ(l.sup.active_faults(), 0u);
  l.hal.state[0] = hal::SampleState::fresh;
  l.tick(5.0);
  EXPECT_FALSE(l.last_plan.adapt) << "the regressors refill first";
  for (int i = 0; i < 6; ++i) l.tick(5.0);
  EXPECT_TRUE(l.last_plan.adapt);
}

TEST(Supervisor, LatchedFaultHoldsUntilAcknowledgedThenReady) {
  SupervisorConfig c;
  c.measurement_range.response.latched = true;
  Loop l(c);
  l.tick();
  l.hal.raw[0] = 120.0;  // 20 % beyond the range, margin 5 %
  EXPECT_DOUBLE_EQ(l.tick(), 0.0);
  EXPECT_EQ(l.sup.state(), State::fault);
  l.hal.raw[0] = 50.0;
  for (int i = 0; i < 50; ++i) EXPECT_DOUBLE_EQ(l.tick(), 0.0);
  EXPECT_EQ(l.sup.state(), State::fault) << "latched: the condition's end does not clear it";
  EXPECT_FALSE(l.sup.command(Command::arm)) << "no arming out of FAULT";
  EXPECT_TRUE(l.sup.command(Command::acknowledge));
  EXPECT_EQ(l.sup.state(), State::ready);
  EXPECT_EQ(l.sup.active_faults(), 0u);
  EXPECT_TRUE(l.sup.command(Command::arm));
  l.tick();
  EXPECT_EQ(l.sup.state(), State::running);
  EXPECT_TRUE(l.sup.ever_latched());
}

TEST(Supervisor, RampReactionLeavesAtItsRateFromTheAppliedValue) {
  SupervisorConfig c;
  c.ramp_rate_per_s = 1000.0;  // 1 per tick at 1 ms
  Loop l(c);
  for (int i = 0; i < 5; ++i) l.tick(8.0);
  l.hal.raw[1] = 1.0;
  // A latch-up: at the rail, an error of 40 (> 5 % of 100) that does not shrink, 200 ticks.
  double u = 0.0;
  int k = 0;
  for (; k < 400 && l.sup.state() == State::running; ++k) u = l.tick(8.0, true, 40.0);
  EXPECT_EQ(l.sup.state(), State::fault);
  EXPECT_EQ(k, 200);
  EXPECT_DOUBLE_EQ(u, 7.0) << "the ramp starts in the detection tick";
  EXPECT_DOUBLE_EQ(l.tick(8.0), 6.0);
  for (int i = 0; i < 10; ++i) u = l.tick(8.0);
  EXPECT_DOUBLE_EQ(u, 0.0);
}

TEST(Supervisor, FallbackTakesControlFaultsOnly) {
  SupervisorConfig c;
  c.control_latch.response.reaction = Reaction::fallback;
  Bindings b = bindings();
  b.has_fallback = true;
  Loop l(c, b);
  for (int i = 0; i < 5; ++i) l.tick(8.0);
  for (int i = 0; i < 200; ++i) l.tick(8.0, true, 40.0);
  EXPECT_EQ(l.sup.state(), State::fault);
  EXPECT_EQ(l.sup.plan().drive, Drive::fallback);
  SupervisorConfig bad;
  bad.measurement_lost.response.reaction = Reaction::fallback;
  EXPECT_THROW(Supervisor(bad, b, nullptr), std::invalid_argument);
  EXPECT_THROW(Supervisor(c, bindings(), nullptr), std::invalid_argument) << "fallback without a fallback controller";
}

TEST(Supervisor, EstopIsActiveLowAndAnUnreadableOneCountsAsPressed) {
  Bindings b = bindings();
  b.estop_input = 1;
  Loop l({}, b);
  EXPECT_DOUBLE_EQ(l.tick(5.0), 5.0);
  l.hal.raw[1] = 0.0;
  EXPECT_DOUBLE_EQ(l.tick(5.0), 0.0);
  EXPECT_EQ(l.sup.state(), State::fault);
  Loop m({}, b);
  m.tick(5.0);
  m.hal.state[1] = hal::SampleState::error;
  EXPECT_DOUBLE_EQ(m.tick(5.0), 0.0);
  EXPECT_EQ(m.sup.active_faults(), bit(FaultClass::operator_estop));
}

TEST(Supervisor, PlantLimitTripsAfterItsPersistence) {
  SupervisorConfig c;
  PlantLimitSettings lim;
  lim.channel = "speed";
  lim.max = 2000.0;
  lim.response.persistence_s = 0.003;
  c.plant_limits.push_back(lim);
  Bindings b = bindings();
  b.plant_limit_inputs[0] = 2;
  Loop l(c, b);
  l.tick();
  l.hal.raw[2] = 2100.0;
  EXPECT_GT(l.tick(), 0.0);
  EXPECT_GT(l.tick(), 0.0);
  EXPECT_DOUBLE_EQ(l.tick(), 0.0);  // third tick beyond
  EXPECT_EQ(l.sup.active_faults(), bit(FaultClass::plant_limit));
}

TEST(Supervisor, ANonFiniteCommandOrParameterIsAControlFaultAtOnce) {
  Loop l;
  l.tick(5.0);
  EXPECT_DOUBLE_EQ(l.tick(kNaN), 5.0 - 10.0 * 0.001 * 1000.0 / 1000.0) << "ramp from 5 at 10 V/s: 4.99";
  EXPECT_EQ(l.sup.active_faults(), bit(FaultClass::control_nonfinite));
  Loop m;
  m.tick(5.0);
  m.tick(5.0, false, 0.0, 0, 0, std::numeric_limits<double>::infinity());
  EXPECT_EQ(m.sup.state(), State::fault);
}

TEST(Supervisor, IdentifierGuardRefusingUpdatesTooLong) {
  SupervisorConfig c;
  c.control_identifier.response.persistence_s = 0.1;  // 100 ticks
  Bindings b = bindings();
  b.law_refill_ticks = 2 * 20 + 4;  // a law adapting every 20 ticks: sightings 20 apart are one run
  Loop l(c, b);
  // The law reports a guarded update every 20th tick (its adaptation block).
  int k = 0;
  for (; k < 1000 && l.sup.state() != State::fault; ++k)
    l.tick(5.0, false, 0.0, 0, k % 20 == 0 ? control::kIdentifierSkipped : 0u);
  EXPECT_EQ(l.sup.active_faults(), bit(FaultClass::control_identifier));
  // Seen at ticks 0, 20, ..., 80, each within the gap of the last: the run
  // has lasted 100 ticks at tick 99, which trips (the loop ran ticks 0..99).
  EXPECT_EQ(k, 100);
}

TEST(Supervisor, ABusOffOrDownLinkIsAHalFaultAndAWarningIsNot) {
  Loop l;
  l.tick();
  l.hal.link(hal::LinkState::error_passive);  // degraded: the loop goes on
  EXPECT_DOUBLE_EQ(l.tick(5.0), 5.0);
  EXPECT_EQ(l.sup.active_faults(), 0u);
  // Bus-off: nothing read, and the write did not reach the actuator either (latched).
  l.hal.link(hal::LinkState::bus_off);
  EXPECT_DOUBLE_EQ(l.tick(5.0), 0.0);
  EXPECT_EQ(l.sup.active_faults(), bit(FaultClass::hal_read) | bit(FaultClass::hal_write));
  EXPECT_EQ(l.sup.state(), State::fault);
  l.hal.link(hal::LinkState::ok);  // a "restarted" error frame: the read clears, the write fault waits for the operator
  for (std::int64_t i = 0; i < l.sup.clear_ticks(); ++i) l.tick(5.0);
  EXPECT_EQ(l.sup.active_faults(), bit(FaultClass::hal_write));
  EXPECT_TRUE(l.sup.command(Command::acknowledge));
  EXPECT_TRUE(l.sup.command(Command::arm));
  l.tick(5.0);
  EXPECT_EQ(l.sup.state(), State::running);
  l.hal.link(hal::LinkState::down);
  l.tick(5.0);
  EXPECT_TRUE(l.sup.active_faults() & bit(FaultClass::hal_read));
}

TEST(Supervisor, ARefusedWriteIsALatchedFault) {
  Loop l;
  l.tick();
  l.hal.refuse_writes = true;
  l.tick();
  EXPECT_EQ(l.sup.state(), State::fault);
  EXPECT_EQ(l.sup.active_faults(), bit(FaultClass::hal_write));
}

TEST(Supervisor, MissedDeadlinesFreezeAdaptationAndTripTheOverrunDetector) {
  Loop l;
  l.tick();
  EXPECT_TRUE(l.last_plan.adapt);
  EXPECT_DOUBLE_EQ(l.tick(7.0, false, 0.0, 2), 7.0);  // two missed, below the 3 in a row: no blend, no re-seat
  EXPECT_EQ(l.sup.state(), State::running);
  EXPECT_FALSE(l.last_plan.reseat);
  EXPECT_FALSE(l.last_plan.adapt) << "the regressors span the gap";
  l.tick(5.0, false, 0.0, 1);
  EXPECT_EQ(l.sup.state(), State::fault);
  EXPECT_EQ(l.sup.active_faults(), bit(FaultClass::timing_overrun));
  EXPECT_EQ(l.sup.missed_deadlines(), 3);
}

TEST(Supervisor, HoldKeepsTheOutputAndResumeBlendsBack) {
  SupervisorConfig c;
  c.reentry_ramp_s = 0.002;
  Loop l(c);
  l.tick(6.0);
  EXPECT_TRUE(l.sup.command(Command::hold));
  EXPECT_DOUBLE_EQ(l.tick(9.0), 6.0);
  EXPECT_DOUBLE_EQ(l.tick(9.0), 6.0);
  EXPECT_FALSE(l.sup.command(Command::hold));
  EXPECT_TRUE(l.sup.command(Command::resume));
  EXPECT_DOUBLE_EQ(l.tick(9.0), 7.5);
  EXPECT_DOUBLE_EQ(l.tick(9.0), 9.0);
}

TEST(Supervisor, WatchdogTogglesWhileHealthyAndStopsInFault) {
  SupervisorConfig c;
  c.watchdog.channel = "wd";
  Loop l(c);
  l.tick();
  const double a = l.sup.watchdog_level(), b = l.sup.watchdog_level();
  EXPECT_NE(a, b);
  l.hal.refuse_writes = true;
  l.tick();
  ASSERT_EQ(l.sup.state(), State::fault);
  const double x = l.sup.watchdog_level(), y = l.sup.watchdog_level();
  EXPECT_EQ(x, y);
}

TEST(Supervisor, EveryStageAllocatesNothingAndEventsAreRecorded) {
  Loop l;
  {
    const test::AllocationScope scope;
    for (int i = 0; i < 5; ++i) l.tick();
    l.hal.raw[0] = kNaN;
    l.tick();
    EXPECT_EQ(scope.allocations(), 0u);
  }
  Event e;
  std::vector<EventKind> kinds;
  while (l.events.try_pop(e)) kinds.push_back(e.kind);
  // INIT->READY, READY->RUNNING, the fault, RUNNING->TRIPPED.
  ASSERT_EQ(kinds.size(), 4u);
  EXPECT_EQ(kinds[2], EventKind::fault_raised);
  EXPECT_EQ(kinds[3], EventKind::transition);
}

}  // namespace
}  // namespace cmracd::daemon::supervisor
