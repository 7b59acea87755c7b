// The operator's commands at the tick boundary (daemon/tick_operator.cpp) on
// the shipped air-heater profile: every command is answered applied or
// refused with a reason, each does what it says, the status is published
// every tick, and none of it allocates.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "config/profile.hpp"
#include "daemon/adaptation_export.hpp"
#include "daemon/bench_factory.hpp"
#include "daemon/loop_clock.hpp"
#include "daemon/loop_runner.hpp"
#include "daemon/operator/loop_port.hpp"
#include "daemon/tick_pipeline.hpp"
#include "tests/support/allocation_counter.hpp"

#ifndef CMRACD_PROFILES
#error "CMRACD_PROFILES must name config/profiles"
#endif

namespace cmracd::daemon {
namespace {

using op::CommandKind;

struct Rig {
  explicit Rig(std::vector<std::string> sets = {})
      : profile(config::load_profile(std::string(CMRACD_PROFILES) + "/air_heater_sim.yaml", with_base(std::move(sets)))),
        bench(make_bench(profile)),
        controller(make_controller(profile.controller)),
        fallback(make_controller(*profile.supervisor.fallback)),
        exports(controller->adapted_size()) {
    bench.driver->activate();
    pipeline = std::make_unique<TickPipeline>(make_pipeline_config(profile, *bench.driver), *bench.driver, *controller,
                                              fallback.get(), nullptr, nullptr, bench.truth);
    pipeline->attach_operator(&port, &exports, 0);
  }
  static std::vector<std::string> with_base(std::vector<std::string> sets) {
    sets.insert(sets.begin(), {"supervisor.arm=operator", "supervisor.fallback={type: pi, kp: 0.5, ki_per_s: 0.0167, reference_model: {order: 1, time_constant_s: 30}}"});
    return sets;
  }
  // Sends one command, runs one tick, returns the reply.
  op::LoopReply command(op::LoopCommand c) {
    c.id = ++id;
    EXPECT_TRUE(port.commands.try_push(c));
    tick();
    op::LoopReply r;
    EXPECT_TRUE(port.replies.try_pop(r)) << "no reply";
    EXPECT_EQ(r.id, c.id);
    return r;
  }
  op::LoopReply command(CommandKind kind) {
    op::LoopCommand c;
    c.kind = kind;
    return command(c);
  }
  void tick() {
    pipeline->tick(k++);
    pipeline->publish_status(op::TimingFigures{});
  }
  void ticks(int n) {
    for (int i = 0; i < n; ++i) tick();
  }
  op::StatusSnapshot status() const {
    op::StatusSnapshot s;
    EXPECT_TRUE(port.status.load(s));
    return s;
  }

  config::Profile profile;
  Bench bench;
  std::unique_ptr<ControllerSlot> controller, fallback;
  op::LoopPort port;
  AdaptationExport exports;
  std::unique_ptr<TickPipeline> pipeline;
  std::int64_t k = 0;
  std::uint64_t id = 0;
};

bool applied(const op::LoopReply& r) { return r.outcome == op::Outcome::applied && r.reason[0] == '\0'; }
std::string reason(const op::LoopReply& r) { return r.reason.data(); }

TEST(TickOperator, CommandsFollowTheSupervisorsStatesAndSayWhyNot) {
  Rig rig;
  rig.ticks(2);
  EXPECT_EQ(rig.status().state, supervisor::State::ready);
  const auto hold = rig.command(CommandKind::hold);
  EXPECT_EQ(hold.outcome, op::Outcome::refused);
  EXPECT_NE(reason(hold).find("READY"), std::string::npos) << reason(hold);
  EXPECT_TRUE(applied(rig.command(CommandKind::arm)));
  EXPECT_EQ(rig.status().state, supervisor::State::running);
  EXPECT_TRUE(applied(rig.command(CommandKind::hold)));
  EXPECT_TRUE(applied(rig.command(CommandKind::resume)));
  EXPECT_EQ(rig.command(CommandKind::acknowledge_faults).outcome, op::Outcome::refused);
  EXPECT_TRUE(applied(rig.command(CommandKind::disarm)));
  EXPECT_EQ(rig.status().state, supervisor::State::ready);
  EXPECT_EQ(rig.status().commands_applied, 4u);
  EXPECT_EQ(rig.status().commands_refused, 2u);
}

TEST(TickOperator, SetpointRampsAtItsRateAndIsCheckedAgainstTheChannelRange) {
  Rig rig;
  rig.ticks(2);
  const double sp0 = rig.status().setpoint;
  op::LoopCommand c;
  c.kind = CommandKind::set_setpoint;
  c.value = sp0 + 2.0;
  c.ramp_per_s = 0.5;  // 4 s to go, 16 ticks of 0.25 s
  EXPECT_TRUE(applied(rig.command(c)));
  EXPECT_NEAR(rig.status().setpoint, sp0 + 0.125, 1e-12);
  EXPECT_DOUBLE_EQ(rig.status().setpoint_target, sp0 + 2.0);
  rig.ticks(15);
  EXPECT_NEAR(rig.status().setpoint, sp0 + 2.0, 1e-12);
  c.value = 1e6;  // beyond the thermocouple channel's 0..200 degC
  const auto r = rig.command(c);
  EXPECT_EQ(r.outcome, op::Outcome::refused);
  EXPECT_NE(reason(r).find("range"), std::string::npos) << reason(r);
  c.value = sp0;
  c.ramp_per_s = -1.0;
  EXPECT_EQ(rig.command(c).outcome, op::Outcome::refused);
  c.value = std::nan("");
  c.ramp_per_s = 0.0;
  EXPECT_EQ(rig.command(c).outcome, op::Outcome::refused);
}

TEST(TickOperator, SetProgramRunsFromItsOwnStart) {
  Rig rig;
  rig.ticks(40);
  op::LoopCommand c;
  c.kind = CommandKind::set_program;
  c.program.kind = control::ProgramKind::constant;
  c.program.offset = 33.0;
  EXPECT_TRUE(applied(rig.command(c)));
  EXPECT_DOUBLE_EQ(rig.status().setpoint, 33.0);
}

TEST(TickOperator, SwitchingControllersIsBumplessAndFreezeHoldsTheParameters) {
  Rig rig;
  rig.ticks(2);
  ASSERT_TRUE(applied(rig.command(CommandKind::arm)));
  rig.ticks(400);  // 100 s of adaptation
  op::LoopCommand sw;
  sw.kind = CommandKind::switch_controller;
  sw.controller = 1;
  double u_prev = rig.status().u;
  ASSERT_TRUE(applied(rig.command(sw)));
  EXPECT_EQ(rig.status().controller, 1);
  // The output chain's rate limit (1 V/s) bounds every step; the blend starts at the applied value.
  double worst = std::fabs(rig.status().u - u_prev);
  for (int i = 0; i < 200; ++i) {
    u_prev = rig.status().u;
    rig.tick();
    worst = std::max(worst, std::fabs(rig.status().u - u_prev));
  }
  EXPECT_LE(worst, 1.0 * 0.25 + 1e-9);
  sw.controller = 0;
  ASSERT_TRUE(applied(rig.command(sw)));
  sw.controller = 7;
  EXPECT_EQ(rig.command(sw).outcome, op::Outcome::refused);

  rig.ticks(100);
  ASSERT_TRUE(applied(rig.command(CommandKind::freeze)));
  const auto frozen = rig.status();
  EXPECT_TRUE(frozen.frozen);
  rig.ticks(200);
  EXPECT_EQ(std::memcmp(frozen.theta.data(), rig.status().theta.data(), sizeof frozen.theta), 0);
  EXPECT_EQ(std::memcmp(frozen.estimates.data(), rig.status().estimates.data(), sizeof frozen.estimates), 0);
  ASSERT_TRUE(applied(rig.command(CommandKind::unfreeze)));
  rig.ticks(200);
  EXPECT_NE(std::memcmp(frozen.theta.data(), rig.status().theta.data(), sizeof frozen.theta), 0)
      << "adaptation goes on once unfrozen";
}

TEST(TickOperator, ResetAdaptationRestartsFromTheProfilesParameters) {
  Rig rig;
  rig.ticks(2);
  const auto initial = rig.status().theta;
  ASSERT_TRUE(applied(rig.command(CommandKind::arm)));
  rig.ticks(400);
  EXPECT_NE(rig.status().theta, initial);
  ASSERT_TRUE(applied(rig.command(CommandKind::reset_adaptation)));
  // The law restarts from theta0 in the tick of the command (its first step may adapt once).
  const auto& t = rig.controller->telemetry().theta;
  for (std::size_t i = 0; i < initial.size(); ++i) EXPECT_NEAR(t[i], initial[i], 1e-3) << i;
}

TEST(TickOperator, SaveParametersOffersTheAdaptedStateToTheSaver) {
  Rig rig;
  rig.ticks(2);
  ASSERT_TRUE(applied(rig.command(CommandKind::arm)));
  rig.ticks(100);
  ASSERT_TRUE(applied(rig.command(CommandKind::save_parameters)));
  std::vector<double> values;
  std::uint64_t tick = 0;
  ASSERT_TRUE(rig.exports.take(values, tick));
  EXPECT_EQ(tick, static_cast<std::uint64_t>(rig.k - 1));
  std::vector<double> now(rig.controller->adapted_size());
  rig.controller->export_adapted(now.data());
  EXPECT_EQ(values, now);
}

TEST(TickOperator, ReloadIsAcceptedOnlyWhileDisarmed) {
  Rig rig;
  rig.ticks(2);
  ASSERT_TRUE(applied(rig.command(CommandKind::arm)));
  rig.port.reload.store(op::LoopPort::reload_pending);
  rig.tick();
  EXPECT_EQ(rig.port.reload.load(), op::LoopPort::reload_refused);
  EXPECT_EQ(rig.port.reload_refused_in.load(), static_cast<int>(supervisor::State::running));
  EXPECT_FALSE(rig.pipeline->end_requested());
  ASSERT_TRUE(applied(rig.command(CommandKind::disarm)));
  rig.port.reload.store(op::LoopPort::reload_pending);
  rig.tick();
  EXPECT_EQ(rig.port.reload.load(), op::LoopPort::reload_accepted);
  EXPECT_TRUE(rig.pipeline->end_requested());
}

TEST(TickOperator, CommandsStatusAndSavesAllocateNothing) {
  Rig rig;
  rig.pipeline->attach_operator(&rig.port, &rig.exports, 8);  // a periodic save every 8 ticks too
  rig.ticks(2);
  std::vector<double> values;
  values.reserve(rig.exports.size());
  std::uint64_t tick = 0;
  const test::AllocationScope scope;
  const CommandKind kinds[] = {CommandKind::arm,       CommandKind::set_setpoint,      CommandKind::switch_controller,
                               CommandKind::freeze,    CommandKind::unfreeze,          CommandKind::hold,
                               CommandKind::resume,    CommandKind::reset_adaptation,  CommandKind::save_parameters,
                               CommandKind::set_program, CommandKind::disarm,          CommandKind::acknowledge_faults};
  for (int round = 0; round < 20; ++round)
    for (const CommandKind kind : kinds) {
      op::LoopCommand c;
      c.kind = kind;
      c.value = 36.0;
      c.ramp_per_s = 0.1;
      c.controller = round % 2;
      c.program.kind = control::ProgramKind::constant;
      c.program.offset = 34.0;
      (void)rig.command(c);
      rig.ticks(5);
      (void)rig.exports.take(values, tick);  // the saver's side, into reserved room
    }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_GT(rig.status().commands_applied, 100u);
}

}  // namespace
}  // namespace cmracd::daemon
