// ns per tick of the second-order controllers on the water brake's 1-ms loop:
// MRAC-2 and CMRAC-2 in both forms, CMRAC-2 with each identifier, per-tick
// (M = 1) and multi-rate (M = 20, the water-brake profile: identifier and laws
// once per block, filters and accumulation every tick). The inputs are a
// recorded closed-loop run (robust CMRAC-2 on the noisy, gain-doubling brake),
// so the numbers include realistic guard checks. Each iteration is one tick.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "control/second_order/cmrac.hpp"
#include "control/second_order/mrac.hpp"
#include "testing/second_order_closed_loop.hpp"
#include "testing/water_brake_configs.hpp"

namespace {

using namespace cmracd;

struct Recording {
  std::vector<control::ControlInput> in;
};

const Recording& recording() {
  static const Recording rec = [] {
    Recording out;
    const control::CmracSecondOrder<false> c(test::water_brake_cmrac_robust());
    const test::WaterBrakeCase k{10.0, 2.0, 10000, 1 << 15, true, 1};
    test::WaterBrakePlant plant = test::make_water_brake(k);
    const test::RunSpec spec = test::water_brake_spec(k, test::water_brake_reference_model());
    const double y0 = spec.levels.front(), u0 = y0 / test::seed_water_brake_nm_per_v().dc_gain();
    plant.reset_steady(u0);
    auto s = c.initial_state(y0, u0, y0);
    // Re-run the loop, recording what the controller was given.
    struct Recorder {
      const control::CmracSecondOrder<false>& c;
      Recording& out;
      double step(control::CmracSecondOrder<false>::State& st, const control::ControlInput& in) const {
        out.in.push_back(in);
        return c.step(st, in);
      }
    } recorder{c, out};
    test::run_closed_loop(recorder, s, plant, u0, spec);
    return out;
  }();
  return rec;
}

template <class Controller>
void run(benchmark::State& state, const Controller& c) {
  const Recording& rec = recording();
  auto s = c.initial_state(1000.0, 1000.0 / 508.3, 1000.0);
  std::size_t t = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(c.step(s, rec.in[t]));
    if (++t == rec.in.size()) t = 0;
  }
}

void BM_MracSeed(benchmark::State& state) {
  auto cfg = test::water_brake_mrac_robust();
  cfg.form = control::AdaptationForm::seed;
  cfg.seed.gamma = 1e-11;
  cfg.theta0 = control::matching_theta<false>(test::seed_water_brake_nm_per_v().plant(), cfg.reference_model);
  run(state, control::MracSecondOrder<false>(cfg));
}

void BM_MracRobust(benchmark::State& state) {
  run(state, control::MracSecondOrder<false>(test::water_brake_mrac_robust(static_cast<int>(state.range(0)))));
}

void BM_CmracRobust(benchmark::State& state) {
  const auto kind = static_cast<control::IdentifierKind>(state.range(0));
  run(state, control::CmracSecondOrder<false>(test::water_brake_cmrac_robust(kind, static_cast<int>(state.range(1)))));
}

// As the profiles run it: the plant-change detector on (the YAML default of the
// robust form; the C++ default is off). Its score test adds an outer product
// and a 4 x 4 Cholesky solve to every identifier update.
void BM_CmracRobustChangeDetection(benchmark::State& state) {
  auto cfg = test::water_brake_cmrac_robust(static_cast<control::IdentifierKind>(state.range(0)),
                                            static_cast<int>(state.range(1)));
  cfg.identifier.change.enabled = true;
  run(state, control::CmracSecondOrder<false>(cfg));
}

void BM_CmracSeed(benchmark::State& state) {
  auto cfg = test::water_brake_cmrac_robust(static_cast<control::IdentifierKind>(state.range(0)));
  cfg.form = control::AdaptationForm::seed;
  cfg.seed.gamma = 1e-9;
  const auto x0 = ident::to_arx(test::seed_water_brake_nm_per_v().plant());
  cfg.identifier.rls.theta0 = cfg.identifier.riv.theta0 = cfg.identifier.sl.theta0 = x0;
  cfg.identifier.rls.p0 = cfg.identifier.riv.p0 = 100.0 * ident::Matrix<4>::Identity();
  run(state, control::CmracSecondOrder<false>(cfg));
}

// The distribution of single-tick times, for the worst tick a 1 ms loop must
// budget: at M = 20 one tick in 20 runs the identifier and the law, the
// others only the filters. Each tick is timed with two steady_clock reads;
// their own cost (the median of timing an empty span) is subtracted.
// Counters: p50, p95 (the block ticks are the top 5 %), p99, p99.9 and max, in ns.
void BM_CmracRobustTickDistribution(benchmark::State& state) {
  using clock = std::chrono::steady_clock;
  const auto kind = static_cast<control::IdentifierKind>(state.range(0));
  const control::CmracSecondOrder<false> c(test::water_brake_cmrac_robust(kind, static_cast<int>(state.range(1))));
  const Recording& rec = recording();
  auto s = c.initial_state(1000.0, 1000.0 / 508.3, 1000.0);
  std::vector<double> ns(rec.in.size()), empty(rec.in.size());
  for (std::size_t t = 0; t < empty.size(); ++t) {
    const auto a = clock::now();
    const auto b = clock::now();
    empty[t] = std::chrono::duration<double, std::nano>(b - a).count();
  }
  std::nth_element(empty.begin(), empty.begin() + static_cast<long>(empty.size() / 2), empty.end());
  const double overhead = empty[empty.size() / 2];
  for (auto _ : state) {
    for (std::size_t t = 0; t < rec.in.size(); ++t) {
      const auto a = clock::now();
      benchmark::DoNotOptimize(c.step(s, rec.in[t]));
      const auto b = clock::now();
      ns[t] = std::chrono::duration<double, std::nano>(b - a).count() - overhead;
    }
  }
  std::sort(ns.begin(), ns.end());
  const auto at = [&](double q) { return ns[std::min(ns.size() - 1, static_cast<std::size_t>(q * static_cast<double>(ns.size())))]; };
  state.counters["p50_ns"] = at(0.5);
  state.counters["p95_ns"] = at(0.95);
  state.counters["p99_ns"] = at(0.99);
  state.counters["p99_9_ns"] = at(0.999);
  state.counters["max_ns"] = ns.back();
  state.counters["timer_overhead_ns"] = overhead;
}

BENCHMARK(BM_MracSeed)->Name("mrac2_seed");
BENCHMARK(BM_MracRobust)->Name("mrac2_robust/M")->Arg(1)->Arg(20);
// kind: 0 rls, 1 riv, 2 sl
BENCHMARK(BM_CmracRobust)->Name("cmrac2_robust/kind/M")->ArgsProduct({{0, 1, 2}, {1, 20}});
BENCHMARK(BM_CmracRobustChangeDetection)->Name("cmrac2_robust_change_detection/kind/M")->ArgsProduct({{0, 1}, {1, 20}});
BENCHMARK(BM_CmracSeed)->Name("cmrac2_seed/kind")->Arg(0)->Arg(1)->Arg(2);
// One iteration = the whole 32 768-tick recording, each tick timed; the counters are of the last pass.
BENCHMARK(BM_CmracRobustTickDistribution)->Name("cmrac2_robust_tick_distribution/kind/M")
    ->ArgsProduct({{0, 1, 2}, {1, 20}})->Iterations(3)->Unit(benchmark::kMillisecond);

}  // namespace
