// The supervisor's cost per tick: every stage a tick runs (begin_tick,
// check_inputs, plan, check_control, output, watchdog, check_write), in
// RUNNING with every detector enabled. The driver is a minimal one whose
// load cell alternates by 1 Nm (a frozen reading would rightly trip the
// stuck detector); its read() is timed alone too, and is the HAL's cost,
// not the supervisor's: supervisor = supervisor_tick_with_read - hal_read.
// Goal: <= 50 ns per tick.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "daemon/supervisor/supervisor.hpp"
#include "hal/hal_driver.hpp"

namespace {

using namespace cmracd;
using namespace cmracd::daemon::supervisor;

// Load cell (alternating 4.000 / 4.002 V), e-stop (released), speed; valve, watchdog.
class BenchDriver final : public hal::HalDriver {
 public:
  BenchDriver() : hal::HalDriver(inputs(), outputs(), "bench") {}

 private:
  static std::vector<hal::InputChannelConfig> inputs() {
    return {{"torque_nm", hal::LinearScaling::load_cell_0_10v(5000.0), 0.005},
            {"estop", hal::LinearScaling{}, 0.0},
            {"speed_rpm", hal::LinearScaling{0, 10, 0, 3000}, 0.0}};
  }
  static std::vector<hal::OutputChannelConfig> outputs() {
    return {{"valve_cmd_v", hal::LinearScaling::volts(0.0, 10.0), 0.0}, {"watchdog", hal::LinearScaling{}, 0.0}};
  }
  bool on_activate() override { return true; }
  void on_deactivate() override {}
  bool acquire(double, double, std::span<hal::RawSample> s) override {
    s[0] = {4.0 + 0.002 * static_cast<double>(n_++ & 1), hal::SampleState::fresh};
    s[1] = {1.0, hal::SampleState::fresh};
    s[2] = {5.0, hal::SampleState::fresh};
    return true;
  }
  bool emit(double, double, std::span<const double>, std::span<hal::SampleState> r) override {
    for (auto& x : r) x = hal::SampleState::fresh;
    return true;
  }
  std::uint64_t n_ = 0;
};

void hal_read(benchmark::State& state) {
  BenchDriver hal;
  (void)hal.activate();
  double t = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(hal.read(t, 0.001));
    t += 0.001;
  }
}
BENCHMARK(hal_read)->Name("hal_read/bench_driver");

void supervisor_tick(benchmark::State& state) {
  BenchDriver hal;
  (void)hal.activate();
  (void)hal.write(0.0, 0.001);
  SupervisorConfig c;
  c.estop.channel = "estop";
  c.watchdog.channel = "watchdog";
  c.plant_limits.push_back({"speed_rpm", 500.0, 2500.0, {}});
  c.plant_limits.push_back({"torque_nm", -100.0, 4800.0, {}});
  Bindings b;
  b.period_s = 0.001;
  b.y_low = 0.0;
  b.y_high = 5000.0;
  b.u_min = 0.0;
  b.u_max = 10.0;
  b.estop_input = 1;
  b.plant_limit_inputs[0] = 2;
  b.plant_limit_inputs[1] = 0;
  b.watchdog_output = 1;
  b.law_refill_ticks = 44;
  daemon::SpscRing<Event> events(64);
  Supervisor sup(c, b, &events);
  control::ControlTelemetry tm;
  tm.n_theta = 4;
  tm.n_estimates = 4;
  tm.theta = {0.93, 0.8, 2.0, -2.8, 0, 0};
  tm.estimates = {1.699, -0.6996, 0.0032, -0.0026, 0, 0};
  std::int64_t k = 0;
  double u = 5.0;
  for (auto _ : state) {
    const double t = static_cast<double>(k) * 0.001;
    sup.begin_tick(k, t, 0);
    const hal::HalStatus read = hal.read(t, 0.001);
    const InputVerdict in = sup.check_inputs(hal, read, false);
    const Plan p = sup.plan();
    if (p.reseat) sup.reseated();
    tm.e_c = 0.5 * static_cast<double>(k & 7);  // a changing error, inside every band
    tm.flags = (k % 20 == 0) ? control::kFrozenSaturation : 0u;  // a flag on update ticks, none that trips
    const control::ConditionedOutput cond{5.0 + 0.01 * static_cast<double>(k & 3), false, false};
    sup.check_control(tm, cond.u, cond, p.drive);
    u = sup.output(cond.u, u, 0.001);
    benchmark::DoNotOptimize(sup.watchdog_level());
    benchmark::DoNotOptimize(sup.check_write(hal::HalStatus::ok, hal.output(0)));
    benchmark::DoNotOptimize(in.y);
    ++k;
  }
  if (sup.state() != State::running || sup.active_faults() != 0)
    state.SkipWithError(("the supervisor left RUNNING, faults " + std::to_string(sup.active_faults())).c_str());
}
BENCHMARK(supervisor_tick)->Name("supervisor_tick_with_read/all_detectors");

}  // namespace
