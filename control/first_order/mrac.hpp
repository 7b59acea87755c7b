#pragma once
// Direct MRAC of first order, seed §2.1.3 eq. (2.1)-(2.5), in the seed form
// (the thesis's law, raw units, dead zone 2.52) or the robust form (per-unit,
// time-aligned normalized gradient, projection, leakage, dead zone, freezing);
// see direct_law.hpp for both laws and docs/control_first_order.md.
//
//   u(t) = theta(t) y(t) + k(t) r(t) (+ d(t))                       (2.3)
//
// With HasOffset the law carries a constant d, so a plant with an operating
// point offset (the heater's ambient, A y = B u + c) is matched exactly:
// d* = -c / b_p. Immutable after construction; one step() per tick; no
// allocation, no I/O.
#include "control/common/controller_io.hpp"
#include "control/first_order/direct_law.hpp"

namespace cmracd::control {

template <bool HasOffset = false>
class MracFirstOrder {
 public:
  using Config = FirstOrderLawConfig<HasOffset>;
  using Params = FirstOrderParameters<HasOffset>;

  struct State {
    FirstOrderLawState<HasOffset> law{};
    ControlTelemetry telemetry{};
  };

  explicit MracFirstOrder(const Config& c) : law_(c) {}  // throws std::invalid_argument

  const Config& config() const { return law_.config(); }

  // The start contract of every law: output y0, command u0 and reference r0 at
  // the operating point. y_m(0) = y0; parameters from theta0. MRAC-1 keeps no
  // input or reference history, so u0 and r0 are not needed.
  State initial_state(double y0 = 0.0, double u0 = 0.0, double r0 = 0.0) const;

  // [theta, k (, d)]: ControlTelemetry's theta.
  static TelemetryColumns telemetry_columns();

  // u(t) in engineering units, before the output chain.
  double step(State& s, const ControlInput& in) const;

  // [theta, k (, d)] in engineering units.
  Params parameters(const State& s) const { return law_.to_engineering(s.law.theta); }

 private:
  FirstOrderDirectLaw<HasOffset> law_;
};

extern template class MracFirstOrder<false>;
extern template class MracFirstOrder<true>;

}  // namespace cmracd::control
