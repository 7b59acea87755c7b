// The sim driver as a HAL driver: time, delay, transducers, determinism,
// the seed's ARX plant, and the truth boundary.
#include "hal/sim/sim_driver.hpp"

#include <cmath>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>

#include "hal/sim/bench_presets.hpp"

namespace cmracd::hal::sim {
namespace {

// The truth is not part of the driver interface a controller is given.
template <typename D>
concept HasTruth = requires(const D& d) { d.truth(); };
static_assert(HasTruth<SimDriver>);
static_assert(!HasTruth<HalDriver>, "HalDriver must not expose the sim's truth");
static_assert(std::is_base_of_v<HalDriver, SimDriver>);

SimDriverConfig unit_bench(double period_s = 1e-3) {
  SimDriverConfig c;
  c.period_s = period_s;
  c.plant.kind = PlantKind::arx;
  c.plant.arx.a = {-0.9};
  c.plant.arx.b = {0.1};
  c.command.scaling = LinearScaling::volts(0.0, 10.0);
  c.measurement.scaling = LinearScaling::volts(0.0, 10.0);
  c.measurement.scaling.tolerance_raw = 100.0;
  return c;
}

TEST(SimDriver, SeedArxPlantFollowsTheSeedsDifferenceEquation) {
  // Seed §3.1.4: y(t) = 1.699 y(t-1) - 0.6996 y(t-2) + 1.597 u(t-1) - 1.292 u(t-2),
  // simulated here independently and compared sample by sample.
  auto c = water_brake_bench(/*seed_arx=*/true);
  c.sensor = {};
  c.actuator = {};
  c.measurement.scaling = LinearScaling::volts(-1e4, 1e4);
  c.command.scaling = LinearScaling::volts(-10.0, 10.0);
  SimDriver d(c);
  d.activate();
  std::vector<double> y(600, 0.0), u(600, 0.0);
  for (int t = 0; t < 600; ++t) {
    u[static_cast<std::size_t>(t)] = ((t / 37) % 2 == 0) ? 1.0 : -0.5;
    if (t >= 2)
      y[static_cast<std::size_t>(t)] = 1.699 * y[t - 1] - 0.6996 * y[t - 2] + 1.597 * u[t - 1] - 1.292 * u[t - 2];
    else if (t == 1)
      y[1] = 1.597 * u[0];
  }
  for (int t = 0; t < 600; ++t) {
    d.read(t * 1e-3, 1e-3);
    ASSERT_NEAR(d.input(0).value, y[static_cast<std::size_t>(t)], 1e-9 * (1.0 + std::fabs(y[t]))) << t;
    d.set_output(0, u[static_cast<std::size_t>(t)]);
    d.write(t * 1e-3, 1e-3);
  }
  EXPECT_NEAR(d.truth().plant.dc_gain, 0.305 / 0.0006, 1e-9);
}

TEST(SimDriver, InputDelayShiftsTheResponseByWholeSamples) {
  // 3 samples of delay: a step written at tick 0 first moves y at tick 4
  // (ARX nk = 1 plus 3): y(4) = 0.1.
  auto c = unit_bench();
  c.input_delay_samples = 3;
  SimDriver d(c);
  d.activate();
  for (int k = 0; k <= 5; ++k) {
    d.read(k * 1e-3, 1e-3);
    if (k <= 3) {
      EXPECT_DOUBLE_EQ(d.input(0).value, 0.0) << k;
    }
    if (k == 4) {
      EXPECT_NEAR(d.input(0).value, 0.1, 1e-15);
    }
    d.set_output(0, 1.0);
    d.write(k * 1e-3, 1e-3);
  }
}

TEST(SimDriver, LateReadCatchesUpHoldingTheCommandAndRepeatedReadIsStale) {
  auto c = unit_bench();
  c.measurement.stale_timeout_s = 0.01;
  SimDriver d(c);
  d.activate();
  d.read(0.0, 1e-3);
  d.set_output(0, 1.0);
  d.write(0.0, 1e-3);
  // Five ticks later: y(5) = 1 - 0.9^5.
  EXPECT_EQ(d.read(0.005, 1e-3), HalStatus::ok);
  EXPECT_NEAR(d.input(0).value, 1.0 - std::pow(0.9, 5), 1e-14);
  EXPECT_EQ(d.truth().tick, 5);
  // Same tick again: no new sample.
  EXPECT_EQ(d.read(0.0052, 1e-3), HalStatus::degraded);
  EXPECT_EQ(d.input(0).status, ChannelStatus::stale);
  // Time going backwards is counted and does not move the world.
  d.read(0.001, 1e-3);
  EXPECT_EQ(d.truth().clock_regressions, 1u);
  EXPECT_EQ(d.truth().tick, 5);
}

TEST(SimDriver, TimeIsCountedFromTheFirstRead) {
  // A monotonic clock starts anywhere: ticks count from the first read.
  auto c = unit_bench();
  c.faults = {{FaultKind::nan, 0.002, 0.001, 0.0}};
  SimDriver d(c);
  d.activate();
  const double t0 = 12345.678;
  for (int k = 0; k < 4; ++k) {
    d.read(t0 + k * 1e-3, 1e-3);
    EXPECT_EQ(d.input(0).status == ChannelStatus::fault, k == 2) << k;
  }
}

TEST(SimDriver, TooLateAReadSkipsAheadAndCountsTheSlip) {
  auto c = unit_bench();
  c.max_catch_up_ticks = 10;
  SimDriver d(c);
  d.activate();
  d.read(0.0, 1e-3);
  d.read(0.025, 1e-3);  // 25 ticks late: 10 replayed, 15 skipped
  EXPECT_EQ(d.truth().tick, 10);
  EXPECT_EQ(d.truth().catch_up_slips, 15u);
  d.read(0.026, 1e-3);  // the clock agrees again: one tick
  EXPECT_EQ(d.truth().tick, 11);
}

TEST(SimDriver, AStallWhoseTickACatchUpPassesOverStillHappens) {
  // A loop already late at the stall's tick replays it inside a catch-up;
  // the stall must still happen (at that read), once. Under a loaded CI
  // machine this was the difference between a stall and none.
  auto c = unit_bench();
  c.faults = {{FaultKind::stall, 0.003, 0.001, 0.02}};
  SimDriver d(c);
  d.activate();
  d.read(0.0, 1e-3);
  d.read(0.005, 1e-3);  // replays ticks 1..5: tick 3 is the stall's first
  EXPECT_EQ(d.truth().tick, 5);
  EXPECT_DOUBLE_EQ(d.truth().stalled_s, 0.02);
  d.read(0.0052, 1e-3);  // the same tick again: no second stall
  d.read(0.006, 1e-3);
  EXPECT_DOUBLE_EQ(d.truth().stalled_s, 0.02);
}

TEST(SimDriver, TransducersApartFromTheChannelsSimulateACalibrationError) {
  // The HAL believes 0-10 V = 0-100 %; the valve really does 0-10 V =
  // 0-110 %. And the sensor really puts out 0-10 V over 0-99 units while
  // the HAL believes 0-100. Plant DC gain 1, command 50 %: the plant sees
  // 55, the sensor says 55 / 99 * 10 V = 5.5556 V, the HAL reads 55.556.
  auto c = unit_bench();
  c.command.scaling = LinearScaling::percent_to_0_10v();
  c.actuator_transducer = LinearScaling{0.0, 10.0, 0.0, 110.0, 0.0};
  c.measurement.scaling = LinearScaling{0.0, 10.0, 0.0, 100.0, 0.0};
  c.sensor_transducer = LinearScaling{0.0, 10.0, 0.0, 99.0, 0.0};
  c.initial_input = 50.0;  // the actuator's command at rest, in the real units
  SimDriver d(c);
  d.activate();
  d.read(0.0, 1e-3);
  EXPECT_NEAR(d.truth().y_true, 50.0, 1e-12);
  for (int k = 0; k < 400; ++k) {
    d.read(k * 1e-3, 1e-3);
    d.set_output(0, 50.0);
    d.write(k * 1e-3, 1e-3);
  }
  EXPECT_NEAR(d.truth().u_plant, 55.0, 1e-12);
  EXPECT_NEAR(d.truth().y_true, 55.0, 1e-9);
  EXPECT_NEAR(d.input(0).value, 55.0 / 99.0 * 100.0, 1e-8);
}

TEST(SimDriver, FourToTwentyMilliampValveChannelReachesThePlant) {
  // 75 % on 4-20 mA is 16 mA; the plant (in %) sees 75.
  auto c = unit_bench();
  c.command.scaling = LinearScaling::percent_to_4_20ma();
  c.measurement.scaling = LinearScaling{0.0, 10.0, 0.0, 100.0, 0.0};
  SimDriver d(c);
  d.activate();
  d.read(0.0, 1e-3);
  d.set_output(0, 75.0);
  d.write(0.0, 1e-3);
  EXPECT_DOUBLE_EQ(d.output(0).raw, 16.0);
  d.read(1e-3, 1e-3);
  EXPECT_NEAR(d.truth().u_plant, 75.0, 1e-12);
}

TEST(SimDriver, SameSeedGivesTheSameRunBitForBit) {
  auto c = water_brake_bench(/*seed_arx=*/true);
  c.plant.arx.equation_noise_sigma = 0.03;
  c.sensor.coloured_sigma_raw = 0.001;
  c.sensor.coloured_pole = 0.95;
  c.seed = 99;
  SimDriver a(c), b(c);
  a.activate();
  b.activate();
  for (int k = 0; k < 2000; ++k) {
    a.read(k * 1e-3, 1e-3);
    b.read(k * 1e-3, 1e-3);
    ASSERT_EQ(a.input(0).raw, b.input(0).raw) << k;
    ASSERT_EQ(a.truth().y_true, b.truth().y_true) << k;
    const double u = 2.0 + std::sin(k * 0.01);
    a.set_output(0, u);
    b.set_output(0, u);
    a.write(k * 1e-3, 1e-3);
    b.write(k * 1e-3, 1e-3);
  }
}

TEST(SimDriver, SafeStateDrivesTheActuatorToTheSafeValue) {
  auto c = unit_bench();
  c.command.safe_value = 0.5;
  SimDriver d(c);
  d.activate();
  d.read(0.0, 1e-3);
  d.set_output(0, 8.0);
  d.write(0.0, 1e-3);
  d.safe_state();
  for (int k = 1; k < 300; ++k) {
    d.read(k * 1e-3, 1e-3);
    d.set_output(0, 8.0);  // ignored: latched
    d.write(k * 1e-3, 1e-3);
  }
  EXPECT_NEAR(d.truth().y_true, 0.5, 1e-9);
}

TEST(SimDriver, BenchPresetsAreValidAndAtRest) {
  for (const auto& c : {water_brake_bench(false), water_brake_bench(true), air_heater_bench()}) {
    SimDriver d(c);
    ASSERT_EQ(d.activate(), HalStatus::ok);
    EXPECT_NE(d.read(0.0, c.period_s), HalStatus::fault);
    EXPECT_EQ(d.input(0).status, ChannelStatus::fresh);
  }
  // The heater at 0 V reads the ambient, within the sensor noise and LSB
  // (0.1 degC and 0.15 degC).
  SimDriver h(air_heater_bench());
  h.activate();
  h.read(0.0, 0.25);
  EXPECT_NEAR(h.input(0).value, 20.0, 0.6);
}

}  // namespace
}  // namespace cmracd::hal::sim
