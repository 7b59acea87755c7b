#pragma once
// First-order plants and a closed loop for the first-order controller tests.
// The plants are written straight from their difference equations and are
// known only to the test: the controller sees y, r and the applied u.
//
//   heater():      the air heater of DESIGN.md / seed ch. 3-4: Ts = 0.25 s,
//                  time constant 30 s, 6 degC per volt above a 20 degC ambient,
//                  command 0-5 V. Exact ZOH sampling of
//                  tau dy/dt = -(y - 20) + 6 u:  y(t+1) = a y + (1 - a)(20 + 6 u),
//                  a = exp(-0.25 / 30) = 0.991701, so in the seed's form
//                  a_p = -a, b_p = 6 (1 - a) = 0.049793, c = 20 (1 - a) = 0.165976.
//   literature():  Åström & Wittenmark, Adaptive Control (2nd ed., 1995), ch. 5,
//                  the MRAS for a first-order system (Examples 5.2 and 5.7): G(s) = b / (s + a),
//                  a = 1, b = 0.5, model G_m(s) = b_m / (s + a_m), a_m = b_m = 2,
//                  square-wave command; sampled here with a ZOH at h = 0.1 s:
//                  a_p = -exp(-0.1) = -0.904837, b_p = 0.5 (1 - exp(-0.1)) = 0.047581,
//                  a_m = -exp(-0.2) = -0.818731, b_m = 1 - exp(-0.2) = 0.181269.
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>

#include "control/common/controller_io.hpp"
#include "control/common/output_chain.hpp"
#include "control/common/reference_model.hpp"
#include "ident/transfer_forms.hpp"

namespace cmracd::test {

struct FirstOrderPlantSim {
  double a_p = 0.0;
  double b_p = 0.0;
  double c = 0.0;  // offset: y(t+1) = -a_p y(t) + b_p u(t) + c
  double y = 0.0;  // output at the current tick

  ident::FirstOrderPlant truth() const { return {a_p, b_p, c}; }
  // Advances one tick with u applied over (t, t+1]; returns y(t+1).
  double step(double u) {
    y = -a_p * y + b_p * u + c;
    return y;
  }
  double dc_gain() const { return b_p / (1.0 + a_p); }
};

struct HeaterModel {
  double period_s = 0.25;
  double time_constant_s = 30.0;
  double gain_degc_per_v = 6.0;
  double ambient_degc = 20.0;
};

inline FirstOrderPlantSim heater(const HeaterModel& m = {}) {
  const double a = std::exp(-m.period_s / m.time_constant_s);
  return {-a, m.gain_degc_per_v * (1.0 - a), m.ambient_degc * (1.0 - a), m.ambient_degc};
}

// The heater's actuator: 0-5 V, no rate limit.
inline control::OutputChainConfig heater_output_chain() {
  return {0.0, 5.0, std::numeric_limits<double>::infinity(), 0.25};
}

inline FirstOrderPlantSim literature_plant() {
  const double a = std::exp(-0.1);
  return {-a, 0.5 * (1.0 - a), 0.0, 0.0};
}

inline control::FirstOrderReferenceModel literature_reference_model() {
  const double am = std::exp(-0.2);
  return {-am, 1.0 - am};
}

// Square wave between lo and hi with the given period (ticks), starting at hi.
inline double square(std::uint64_t t, std::uint64_t period, double lo, double hi) {
  return (t % period) < period / 2 ? hi : lo;
}

// One closed-loop tick as the test sees it.
struct LoopSample {
  std::uint64_t t = 0;
  double r = 0.0, y = 0.0, u_cmd = 0.0, u_applied = 0.0;
  bool limited = false;
};

struct LoopSignals {
  std::function<double(std::uint64_t)> reference;
  std::function<double(std::uint64_t)> measurement_noise = nullptr;  // added to y before the controller
  std::function<double(std::uint64_t)> output_disturbance = nullptr;  // added to the plant state each tick
  std::function<bool(std::uint64_t)> adaptation_enabled = nullptr;
};

// Runs n ticks: measure, step the controller, condition the command with the
// output chain (control::condition), apply it to the plant, feed the applied
// value and the limited flag back at the next tick. on_tick sees each tick.
template <class Controller, class OnTick>
void run_loop(const Controller& ctrl, typename Controller::State& s, FirstOrderPlantSim& plant,
              const control::OutputChainConfig& chain, const LoopSignals& sig, std::uint64_t n, OnTick on_tick) {
  control::OutputChainState cs{};
  double u_prev = 0.0;
  bool limited_prev = false;
  for (std::uint64_t t = 0; t < n; ++t) {
    control::ControlInput in;
    in.r = sig.reference(t);
    in.y = plant.y + (sig.measurement_noise ? sig.measurement_noise(t) : 0.0);
    in.u_applied_prev = u_prev;
    in.actuator_limited_prev = limited_prev;
    in.adaptation_enabled = sig.adaptation_enabled ? sig.adaptation_enabled(t) : true;
    const double u = ctrl.step(s, in);
    const control::ConditionedOutput out = control::condition(chain, cs, u);
    on_tick(LoopSample{t, in.r, in.y, u, out.u, out.limited()}, s);
    plant.step(out.u);
    if (sig.output_disturbance) plant.y += sig.output_disturbance(t);
    u_prev = out.u;
    limited_prev = out.limited();
  }
}

// An output chain that never limits (matching tests).
inline control::OutputChainConfig unlimited_chain() {
  return {-1e12, 1e12, std::numeric_limits<double>::infinity(), 1.0};
}

}  // namespace cmracd::test
