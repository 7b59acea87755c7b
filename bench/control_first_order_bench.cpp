// ns per tick of the first-order controllers: MRAC-1 (seed and robust form)
// and CMRAC-1 with each identifier, on the heater (offset parameter on, so
// three controller and three identifier parameters), in closed loop with the
// plant and the output chain as the daemon runs them. One iteration is one
// tick: controller step + control::condition + the plant's difference
// equation (the last two cost ~1-2 ns together). The loop tracks a 30 <-> 40
// degC square wave from a converged start, so the robust laws' projection,
// dead-zone and excitation checks run on realistic values every tick.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "control/first_order/cmrac.hpp"
#include "control/first_order/mrac.hpp"
#include "control/common/output_chain.hpp"

namespace {

using namespace cmracd::control;

// The heater: Ts = 0.25 s, tau = 30 s, 6 degC/V above 20 degC.
struct Heater {
  double a = std::exp(-0.25 / 30.0);
  double y = 35.0;
  double step(double u) { return y = a * y + (1.0 - a) * (20.0 + 6.0 * u); }
};

FirstOrderLawConfig<true> law(AdaptationForm form) {
  FirstOrderLawConfig<true> c;
  c.form = form;
  c.reference_model = FirstOrderReferenceModel::from_time_constant(20.0, 0.25);
  c.plant = {1, 0.01, 0.2};
  c.gamma = form == AdaptationForm::robust ? 30.0 : 1e-4;
  c.scaling.output = {20.0, 50.0};
  c.scaling.input = {0.0, 5.0};
  c.theta0 = {-0.0828, 0.2495, -3.333};
  c.bounds.lower = {-5.0, 1e-3, -50.0};
  c.bounds.upper = {5.0, 5.0, 50.0};
  if (form == AdaptationForm::robust) {
    c.leakage.kind = LeakageKind::sigma;
    c.leakage.rate = 1e-6;
    c.leakage.prior = c.theta0;
    c.dead_zone.normalized = 1e-6;
  }
  return c;
}

CmracFirstOrder<true>::Config cmrac(IdentifierKind kind, AdaptationForm form) {
  CmracFirstOrder<true>::Config c;
  c.law = law(form);
  c.identifier.kind = kind;
  const FirstOrderParameters<true> theta0{0.9917, 0.0498, 0.166};
  c.identifier.rls.theta0 = c.identifier.riv.theta0 = c.identifier.sl.theta0 = theta0;
  c.identifier.instruments.source = cmracd::ident::InstrumentSource::external;
  c.identifier.min_excitation_ratio = form == AdaptationForm::robust ? 1e-4 : 0.0;
  c.gamma_indirect = 0.1;
  return c;
}

template <class Ctrl>
void run(benchmark::State& state, const Ctrl& ctrl, typename Ctrl::State s) {
  Heater plant;
  const OutputChainConfig chain{0.0, 5.0, std::numeric_limits<double>::infinity(), 0.25};
  OutputChainState cs{};
  ControlInput in;
  std::uint64_t t = 0;
  for (auto _ : state) {
    in.r = (t++ % 800) < 400 ? 40.0 : 30.0;
    in.y = plant.y;
    const ConditionedOutput out = condition(chain, cs, ctrl.step(s, in));
    benchmark::DoNotOptimize(out);
    plant.step(out.u);
    in.u_applied_prev = out.u;
    in.actuator_limited_prev = out.limited();
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Mrac1(benchmark::State& state) {
  const auto form = state.range(0) ? AdaptationForm::robust : AdaptationForm::seed;
  const MracFirstOrder<true> ctrl(law(form));
  state.SetLabel(to_string(form));
  run(state, ctrl, ctrl.initial_state(35.0));
}
BENCHMARK(BM_Mrac1)->Arg(0)->Arg(1);

void BM_Cmrac1(benchmark::State& state) {
  const auto kind = static_cast<IdentifierKind>(state.range(0));
  const auto form = state.range(1) ? AdaptationForm::robust : AdaptationForm::seed;
  const CmracFirstOrder<true> ctrl(cmrac(kind, form));
  state.SetLabel(std::string(to_string(kind)) + " " + to_string(form));
  run(state, ctrl, ctrl.initial_state(35.0, 2.5));
}
BENCHMARK(BM_Cmrac1)->ArgsProduct({{0, 1, 2}, {0, 1}});

}  // namespace
