#pragma once
// Direct MRAC of second order, seed §2.1.3 eq. (2.7)-(2.13), in two forms
// (docs/control_second_order.md):
//   seed:   u = theta^T varpi (2.9), theta <- theta - gamma sgn(k_p) e_c varpi per tick
//           (2.10)-(2.13), optional dead zone (2.52); engineering units.
//   robust: per-unit signals; the time-aligned normalized augmented-error law
//           (robust_law.hpp) with rho^ = k_p/k_m adapted, projection,
//           leakage, dead zone, freezing while the actuator was limited or
//           adaptation is disabled; once every adaptation_period_ticks ticks on
//           block averages.
// One call per tick (controller_io.hpp); the state is a plain struct. The tick
// allocates nothing and reads no clock.
#include <cstdint>

#include "control/common/adaptation_form.hpp"
#include "control/common/controller_io.hpp"
#include "control/common/reference_model.hpp"
#include "control/common/robust_modifications.hpp"
#include "control/second_order/detail/common.hpp"
#include "control/second_order/matching.hpp"
#include "control/second_order/robust_law.hpp"
#include "control/second_order/seed_law.hpp"
#include "control/second_order/detail/signals.hpp"
#include "control/common/signal_scaling.hpp"

namespace cmracd::control {

template <bool HasOffset = false>
struct MracSecondOrderConfig {
  static constexpr int kParameters = kSecondOrderParameters<HasOffset>;
  using Theta = SecondOrderTheta<HasOffset>;

  AdaptationForm form = AdaptationForm::robust;
  SecondOrderReferenceModel reference_model{};  // W_m of eq. 2.8; Lambda = -b_m0, h = 1
  PlantKnowledge plant{};                       // gain_sign: the known sign of k_p
  SignalScaling scaling{};                      // robust form only (the seed form runs on raw units)
  Theta theta0 = Theta::Unit(kThetaK);          // warm start [k, theta1, theta2, theta0 (, d)], form units (u = r)
  SeedLawConfig seed{};
  RobustLawConfig<kParameters> robust{};
  double gamma_rho = 0.5;  // robust: gain of rho^ (0 holds rho0); stability needs < 2
  double rho0 = 1.0;       // robust: initial rho^ = k_p / k_m, per unit
};

template <bool HasOffset = false>
class MracSecondOrder {
 public:
  using Config = MracSecondOrderConfig<HasOffset>;
  static constexpr int kParameters = Config::kParameters;
  using Theta = typename Config::Theta;
  using Signals = SecondOrderSignals<kParameters>;

  struct State {
    Theta theta = Theta::Zero();  // controller parameters, form units
    double rho = 1.0;             // robust: rho^
    typename Signals::State signals{};
    DirectBlock<kParameters> block{};
    ControlTelemetry telemetry{};
    std::uint64_t ticks = 0;
    std::uint64_t updates = 0;  // adaptation updates that changed theta
  };

  // Throws std::invalid_argument naming the field and the rule broken.
  explicit MracSecondOrder(const Config& config);

  const Config& config() const { return config_; }

  // Equilibrium at the measured y0 and the applied u0 (engineering units): the
  // reference model starts at y_m(0) = y0 and the filters at (y0, u0), so e_c(0) = 0;
  // u(0) = theta^T varpi(0) equals u0 when theta matches the plant and r(0) = y0
  // (a prefilter started at y0). (y0, u0, r0) is every law's start contract; r0,
  // the first reference, is not needed here.
  State initial_state(double y0 = 0.0, double u0 = 0.0, double r0 = 0.0) const;

  // theta [k, theta1, theta2, theta0 (, d)]: ControlTelemetry's theta.
  static TelemetryColumns telemetry_columns();

  // u(t) in engineering units; updates s.telemetry. A non-finite y, r or u_applied_prev
  // leaves the state untouched and returns the last command (flag kInputRejected).
  double step(State& s, const ControlInput& in) const;

 private:
  double step_seed(State& s, const ControlInput& in) const;
  double step_robust(State& s, const ControlInput& in) const;
  void finish(State& s, double u_work, double y_work, double ym_work, double eps, std::uint32_t flags) const;

  Config config_;
  PerUnit units_;
  Signals signals_;
  double rho_sign_;
};

extern template class MracSecondOrder<false>;
extern template class MracSecondOrder<true>;

}  // namespace cmracd::control
