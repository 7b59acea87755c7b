#pragma once
// The direct adaptive law shared by the first-order MRAC and CMRAC: its
// configuration, its state (parameters, reference model, the previous tick)
// and the three parts of a tick the controllers compose (tick order of
// docs/control.md):
//   begin()  y_m(t) from the model advanced with r(t-1); e_c(t) = y - y_m (2.18)
//   adapt()  the direct update of theta(t)
//   finish() u(t) = theta(t)^T varpi(t); store varpi(t), u(t), r(t), y(t)
//
// seed form (raw units, the thesis's discretization, eq. 2.4-2.5, 2.24-2.25):
//   theta(t) = theta(t-1) - gamma sgn(b_p) [e_c(t) varpi(t) + extra]
//   no change while |e_c| <= Delta (eq. 2.52: its "0" is read as "no change").
// robust form (per-unit, time-aligned, normalized):
//   eps(t)   = e(t) + a_m e(t-1) = b_p (u(t-1) - theta*^T varpi(t-1))   (exact)
//   theta(t) = theta(t-1) - gamma sgn(b_p) eps varpi(t-1) / m^2 + leakage,
//   m^2 = 1 + |varpi(t-1)|^2, then projection onto the box. With u(t-1) =
//   theta(t-1)^T varpi(t-1) the parameter error obeys
//   phi(t) = (I - gamma |b_p| varpi varpi^T / m^2) phi(t-1): a contraction
//   along varpi for every varpi exactly when 0 < gamma |b_p|_max < 2 (per-unit).
// Multi-tick option (adaptation_period_ticks = D > 1): with p = -a_m the model pole,
//   e(t) - p^D e(t-D) = b_p sum_j p^(D-1-j) (u - theta*^T varpi)(t-D+j)   (exact),
// so with theta held over the block the same law runs once per block on
// z = sum_j p^(D-1-j) varpi(t-D+j) in place of varpi(t-1). The error's signal
// grows about D-fold while its noise does not; D = 1 is the law above.
#include <cmath>
#include <cstdint>
#include <limits>

#include "control/common/adaptation_form.hpp"
#include "control/common/controller_io.hpp"
#include "control/first_order/detail/units.hpp"
#include "control/common/reference_model.hpp"
#include "control/common/plant_knowledge.hpp"
#include "control/common/robust_modifications.hpp"

namespace cmracd::control {

template <bool HasOffset>
struct FirstOrderLawConfig {
  static constexpr int kN = kFirstOrderParameters<HasOffset>;
  using Params = FirstOrderParameters<HasOffset>;

  AdaptationForm form = AdaptationForm::robust;
  FirstOrderReferenceModel reference_model{};
  PlantKnowledge plant{};
  double gamma = 0.5;  // seed: raw gain of (2.4); robust: normalized, 0 < gamma |b_p|max,pu < 2
  // robust only: per-unit ranges. Without an offset parameter both must start at 0.
  SignalScaling scaling{};
  // Warm start [theta, k (, d)], engineering units (u per y, u per r, u).
  Params theta0 = Params::Zero();
  // robust only. Engineering units. k must lie strictly on its known-sign
  // side, sgn(k*) = sgn(b_m) sgn(b_p): the defaults suit sgn = +1.
  ParameterBox<kN> bounds = default_bounds();
  Leakage<kN> leakage{};  // robust only; prior in engineering units
  DeadZone dead_zone{};   // seed: absolute only (Delta of 2.52, on |e_c|); robust: on eps
  SaturationHandling saturation = SaturationHandling::freeze;  // robust only
  // robust only: the direct step runs once per this many ticks (see above).
  std::uint32_t adaptation_period_ticks = 1;

  static ParameterBox<kN> default_bounds() {
    ParameterBox<kN> b;
    b.lower = Params::Constant(-1e9);
    b.upper = Params::Constant(1e9);
    b.lower(kGain) = 1e-12;
    return b;
  }
};

template <bool HasOffset>
struct FirstOrderLawState {
  using Params = FirstOrderParameters<HasOffset>;
  Params theta = Params::Zero();     // law coordinates: engineering (seed) or per-unit (robust)
  FirstOrderFilterState ym{};        // y_m(t), engineering units
  Params varpi_prev = Params::Zero();  // varpi(t-1), law coordinates
  // robust: the current block of the error model (law coordinates)
  Params z = Params::Zero();         // sum_j p^(D-1-j) varpi(t-D+j) so far
  double du = 0.0;                   // sum_j p^(D-1-j) (u_applied - u)(t-D+j) so far
  double e_block = 0.0;              // e at the start of the block
  double last_eps = 0.0;             // the error of the last completed block
  std::uint32_t in_block = 0;        // ticks accumulated
  bool limited_in_block = false;
  bool block_end = false;            // this tick completed a block (the law may have adapted)
  double y_prev = 0.0;               // y(t-1), r(t-1), y_m(t-1), engineering units
  double r_prev = 0.0;
  double ym_prev = 0.0;
  double u_prev = 0.0;               // u(t-1) as computed (before the output chain), engineering units
  std::uint64_t ticks = 0;           // steps taken; the first has no previous tick
};

template <bool HasOffset>
class FirstOrderDirectLaw {
 public:
  static constexpr int kN = kFirstOrderParameters<HasOffset>;
  using Config = FirstOrderLawConfig<HasOffset>;
  using Params = FirstOrderParameters<HasOffset>;
  using State = FirstOrderLawState<HasOffset>;
  using Units = FirstOrderUnits<HasOffset>;

  explicit FirstOrderDirectLaw(const Config& c);  // throws std::invalid_argument

  const Config& config() const { return config_; }
  const Units& units() const { return units_; }
  bool robust() const { return config_.form == AdaptationForm::robust; }
  double sign() const { return static_cast<double>(config_.plant.gain_sign); }
  // c_m of the reference model in law coordinates (0 in the seed form).
  double model_offset() const { return model_offset_; }

  // y_m(0) = y0 (no initial control error); parameters theta0_eng.
  State initial_state(double y0, const Params& theta0_eng) const;

  // Advances y_m to t (except on the first tick) and returns e_c(t), engineering.
  double begin(State& s, const ControlInput& in) const;

  // Direct update of theta(t). `extra` is added inside the seed's bracket
  // (CMRAC's e_theta, e_k of 2.24-2.25), ignored by the robust form. `frozen`
  // holds it (the caller's operator / excitation freeze); the robust form
  // applies `saturation` itself. Sets kFrozenSaturation / kInDeadZone /
  // kProjected in flags; returns the error the law used (e_c or eps, law units).
  double adapt(State& s, const ControlInput& in, double e_c, bool frozen, const Params& extra,
               std::uint32_t& flags) const;

  // u(t) in engineering units; stores the tick for the next one.
  double finish(State& s, const ControlInput& in) const;

  // A tick whose y, r or u_applied is not finite is ignored (kInputRejected).
  static bool finite(const ControlInput& in) { return inputs_finite(in); }
  // Telemetry of an ignored tick: the state is untouched, the last command repeated.
  static double reject_tick(const State& s, ControlTelemetry& t) {
    t.flags = kInputRejected;
    t.u = s.u_prev;
    return s.u_prev;
  }

  // Projection onto the box, in engineering units; true if a bound was hit.
  bool project(Params& theta_law) const;

  Params to_engineering(const Params& theta_law) const {
    return robust() ? units_.parameters_to_engineering(theta_law) : theta_law;
  }
  Params to_law(const Params& theta_eng) const { return robust() ? units_.parameters_to_law(theta_eng) : theta_eng; }

 private:
  void validate() const;

  Config config_;
  Units units_;
  Leakage<kN> leakage_law_;  // prior in law coordinates
  double model_offset_ = 0.0;
  double pole_power_ = 0.0;  // p^D, p = -a_m
};

// The telemetry fields every first-order controller fills the same way.
template <bool HasOffset>
void fill_parameters(ControlTelemetry& t, const FirstOrderParameters<HasOffset>& theta_eng) {
  for (int i = 0; i < kFirstOrderParameters<HasOffset>; ++i) t.theta[static_cast<std::size_t>(i)] = theta_eng(i);
  t.n_theta = static_cast<std::uint8_t>(kFirstOrderParameters<HasOffset>);
}

extern template class FirstOrderDirectLaw<false>;
extern template class FirstOrderDirectLaw<true>;

}  // namespace cmracd::control
