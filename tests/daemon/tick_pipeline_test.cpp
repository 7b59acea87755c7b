// The tick pipeline on the simulated air heater with the PI baseline: it
// tracks, a sensor fault drives the output to the safe value in the same
// tick, and a whole run allocates nothing.
#include "daemon/tick_pipeline.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "control/common/pi_controller.hpp"
#include "daemon/csv_log_writer.hpp"
#include "daemon/loop_runner.hpp"
#include "hal/sim/bench_presets.hpp"
#include "hal/sim/sim_driver.hpp"
#include "tests/support/allocation_counter.hpp"

namespace cmracd::daemon {
namespace {

control::PiConfig heater_pi() {
  // Lambda tuning on the heater's K = 6 degC/V, tau = 30 s, lambda = 10 s.
  auto c = control::PiConfig::lambda_tuned(6.0, 30.0, 0.0, 10.0, 0.25);
  c.first = control::FirstOrderReferenceModel::from_time_constant(10.0, 0.25);
  return c;
}

PipelineConfig heater_pipeline() {
  PipelineConfig p;
  p.period_s = 0.25;
  p.program.kind = control::ProgramKind::square;
  p.program.offset = 35.0;
  p.program.amplitude = 5.0;
  p.program.period_s = 800.0;  // 400 s high, 400 s low
  p.output = control::OutputChainConfig{0.0, 5.0, 1e9, 0.25};
  p.safe_output = 0.0;
  p.summary.warmup_s = 100.0;
  return p;
}

struct Bench {
  explicit Bench(hal::sim::SimDriverConfig sim) : driver(sim), slot(make_slot(control::PiController(heater_pi()))) {
    driver.activate();
  }
  hal::sim::SimDriver driver;
  std::unique_ptr<ControllerSlot> slot;
};

TEST(TickPipeline, PiTracksTheSimulatedHeater) {
  auto sim = hal::sim::air_heater_bench();
  sim.actuator = hal::sim::ActuatorModelConfig{};  // linear actuator for this check
  sim.actuator.min = 0.0;
  sim.actuator.max = 5.0;
  Bench b(sim);
  TickPipeline p(heater_pipeline(), b.driver, *b.slot, nullptr, nullptr, nullptr, &b.driver.truth());
  VirtualClock clock;
  // 1400 s: the square is at 30 degC from 1200 s on; 200 s later (about 7
  // plant time constants) the output has settled on the set-point.
  const auto stats = run_loop(p, clock, 0.25, 4 * 1400, nullptr);
  EXPECT_EQ(stats.ticks, 5600);
  EXPECT_NEAR(p.last_record().y, 30.0, 0.4);  // sensor noise ~0.1 degC
  EXPECT_NEAR(p.last_record().ym, 30.0, 1e-6);
  EXPECT_EQ(p.summary().steps_seen(), 3);  // 40 -> 30 -> 40 -> 30 after the start at 40
  EXPECT_EQ(p.fault_ticks(), 0u);
  EXPECT_TRUE(std::isfinite(p.last_record().y_true));
}

TEST(TickPipeline, SensorFaultSendsSafeValueInTheSameTick) {
  auto sim = hal::sim::air_heater_bench();
  sim.faults.push_back(hal::sim::FaultEvent{hal::sim::FaultKind::nan, 200.0, 5.0});
  Bench b(sim);
  auto cfg = heater_pipeline();
  cfg.safe_output = 0.0;
  TickPipeline p(cfg, b.driver, *b.slot, nullptr, nullptr, nullptr, &b.driver.truth());
  const std::int64_t fault_tick = static_cast<std::int64_t>(200.0 / 0.25);
  for (std::int64_t k = 0; k < fault_tick; ++k) p.tick(k);
  EXPECT_GT(p.last_record().u, 0.5) << "heating before the fault";
  p.tick(fault_tick);  // the first tick that reads NaN
  // Self-clearing by default: TRIPPED, the safe value, the fault class in the log.
  EXPECT_EQ(p.last_record().supervisor_state, static_cast<std::uint32_t>(supervisor::State::tripped));
  EXPECT_EQ(p.last_record().active_faults, supervisor::bit(supervisor::FaultClass::measurement_lost));
  EXPECT_DOUBLE_EQ(p.last_record().u, 0.0);
  EXPECT_DOUBLE_EQ(b.driver.output(hal::sim::SimDriver::kCommand).applied, 0.0);
  for (std::int64_t k = fault_tick + 1; k < fault_tick + 40; ++k) p.tick(k);  // 10 s: fault over after 5 s
  EXPECT_EQ(p.last_record().supervisor_state, static_cast<std::uint32_t>(supervisor::State::running));
  // 5 s at 0.25 s in fault, then the clear time less the tick that clears it.
  EXPECT_EQ(p.fault_ticks(), 20u + static_cast<std::uint64_t>(p.supervisor().clear_ticks()) - 1u);
}

TEST(TickPipeline, AWholeRunAllocatesNothing) {
  Bench b(hal::sim::air_heater_bench());
  SpscRing<TelemetryRecord> ring(1 << 12);
  auto cfg = heater_pipeline();
  TickPipeline p(cfg, b.driver, *b.slot, nullptr, &ring, nullptr, &b.driver.truth());
  VirtualClock clock;
  const test::AllocationScope scope;
  run_loop(p, clock, 0.25, 20000, nullptr);  // the ring fills and drops: dropping must not allocate either
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_GT(ring.dropped(), 0u);
}

// The fault paths allocate nothing either: a lost measurement (TRIPPED and
// back, a re-entry), a refused write (FAULT), the events ring filling.
TEST(TickPipeline, FaultsReentriesAndEventsAllocateNothing) {
  auto sim = hal::sim::air_heater_bench();
  sim.faults.push_back(hal::sim::FaultEvent{hal::sim::FaultKind::nan, 100.0, 5.0});
  sim.faults.push_back(hal::sim::FaultEvent{hal::sim::FaultKind::spike, 300.0, 0.25, 2.0});
  sim.faults.push_back(hal::sim::FaultEvent{hal::sim::FaultKind::write_error, 400.0, 5.0});
  Bench b(sim);
  SpscRing<TelemetryRecord> ring(1 << 12);
  SpscRing<supervisor::Event> events(4);
  auto cfg = heater_pipeline();
  cfg.supervisor.commands = {{350.0, supervisor::Command::acknowledge}, {351.0, supervisor::Command::arm}};
  TickPipeline p(cfg, b.driver, *b.slot, nullptr, &ring, &events, &b.driver.truth());
  VirtualClock clock;
  const test::AllocationScope scope;
  run_loop(p, clock, 0.25, 4 * 500, nullptr);
  (void)p.stop(4 * 500, 0.0);
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_GE(p.supervisor().tally().total_raised(), 3u) << "lost, rate and write faults were raised";
  EXPECT_GT(events.dropped(), 0u) << "the event ring filled and dropped";
}

}  // namespace
}  // namespace cmracd::daemon

namespace cmracd::daemon {
namespace {

TEST(TickPipeline, LosslessLogWaitsForTheWriterInsteadOfDropping) {
  // The virtual clock's log: a ring of 16 records and a writer thread; 2000
  // ticks are all written, none dropped.
  Bench b(hal::sim::air_heater_bench());
  SpscRing<TelemetryRecord> ring(16);
  const std::string path = ::testing::TempDir() + "cmracd_lossless.csv";
  CsvLogWriter writer(path, CsvColumns{true, {"kp", "ki_per_s", "integral"}, {}, {}}, ring);
  auto cfg = heater_pipeline();
  cfg.lossless_log = true;
  TickPipeline p(cfg, b.driver, *b.slot, nullptr, &ring, nullptr, &b.driver.truth());
  writer.start();
  for (std::int64_t k = 0; k < 2000; ++k) p.tick(k);
  writer.stop();
  EXPECT_EQ(ring.dropped(), 0u);
  EXPECT_EQ(writer.written(), 2000u);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace cmracd::daemon
