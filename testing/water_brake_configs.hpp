#pragma once
// The configurations the second-order tests and benchmarks run on the seed's
// water brake at 1 ms (testing/water_brake_plant.hpp).
//
// Reference model: poles 0.70 and exp(-1 ms / 50 ms) = 0.9802, b_m0 = 0, unity DC gain.
// The fast pole is the plant's own (from the offline ARX model): placing both
// poles fast would need theta0* = (a_p1 - a_m1) / k_p ~ 80 per unit, a
// derivative gain that feeds the 0.2 % FS noise into the valve 40 times over;
// keeping 0.70 leaves theta0* = -5.95, theta2* = 4.26 and makes the dominant
// time constant 10 times faster than the plant's 0.5 s.
#include <cmath>

#include "control/second_order/cmrac.hpp"
#include "control/second_order/mrac.hpp"
#include "control/second_order/matching.hpp"
#include "control/second_order/prior.hpp"
#include "testing/water_brake_plant.hpp"

namespace cmracd::test {

inline control::SecondOrderReferenceModel model_from_poles(double p1, double p2, double b_m0) {
  control::SecondOrderReferenceModel m;
  m.a_m1 = -(p1 + p2);
  m.a_m2 = p1 * p2;
  m.b_m0 = b_m0;
  m.k_m = (1.0 + m.a_m1 + m.a_m2) / (1.0 + b_m0);
  return m;
}

// A hand-checkable robust MRAC-2: identity scaling (per unit = raw over
// [0, 1]), W_m with b_m0 = 0 and unity DC gain, the library's leakage
// (e-modification towards the start: nothing on a first step from theta0).
inline control::MracSecondOrderConfig<false> unit_mrac_robust() {
  control::MracSecondOrderConfig<false> c;
  c.form = control::AdaptationForm::robust;
  c.reference_model = model_from_poles(0.5, 0.8, 0.0);
  c.theta0 << 0.2, 0.25, 0.1, 0.2;
  c.robust.gamma = 0.5;
  c.robust.rho_min = 0.1;
  c.robust.rho_max = 2.0;
  c.robust.bounds.lower << 0.01, -10, -10, -10;
  c.robust.bounds.upper << 10, 10, 10, 10;
  c.rho0 = 1.0;
  c.gamma_rho = 0.5;
  return c;
}

inline constexpr double kWaterBrakeModelTauS = 0.1;  // dominant time constant of W_m

inline control::SecondOrderReferenceModel water_brake_reference_model() {
  return model_from_poles(0.70, std::exp(-kWaterBrakePeriodS / kWaterBrakeModelTauS), 0.0);
}

inline control::SignalScaling water_brake_scaling() {
  control::SignalScaling s;
  s.output = {0.0, kTorqueFullScaleNm};
  s.input = {0.0, kValveFullScaleV};
  return s;
}

// theta* of the nominal per-unit model for the reference model above.
inline control::SecondOrderTheta<false> water_brake_theta_star(double gain = 1.0) {
  return control::matching_theta<false>(seed_water_brake_per_unit().scaled_b(gain).plant(),
                                        water_brake_reference_model());
}

// Projection box: k within [0.05, 20] (k* = 1.88 nominal, 0.94 at twice the gain);
// the others within +-50 per unit (theta0* = -5.95, theta2* = 4.26).
inline control::ParameterBox<4> water_brake_box() {
  control::ParameterBox<4> b;
  b.lower << 0.05, -2.0, -50.0, -50.0;
  b.upper << 20.0, 2.0, 50.0, 50.0;
  return b;
}

// Robust MRAC-2. rho = k_p / k_m = 0.003194 / 0.006 = 0.53 nominal (1.06 at twice the gain);
// rho_max = 4 allows an eightfold gain; gamma * rho_max = 1.6 < 2.
inline control::MracSecondOrderConfig<false> water_brake_mrac_robust(int decimation = 20) {
  control::MracSecondOrderConfig<false> c;
  c.form = control::AdaptationForm::robust;
  c.reference_model = water_brake_reference_model();
  c.scaling = water_brake_scaling();
  c.theta0 = water_brake_theta_star();
  c.robust.gamma = 0.4;
  c.robust.rho_min = 0.05;
  c.robust.rho_max = 4.0;
  c.robust.bounds = water_brake_box();
  c.robust.adaptation_period_ticks = decimation;
  c.rho0 = c.reference_model.k_m > 0 ? seed_water_brake_per_unit().b1 / c.reference_model.k_m : 1.0;
  c.gamma_rho = 0.4;
  return c;
}

// Robust CMRAC-2: RLS with directional forgetting lambda' = 0.95 per 20-ms block (memory
// ~0.4 s), warm-started at the nominal per-unit model with the structured prior of
// control/second_order/prior.hpp (gain uncertain, poles and zero as identified offline).
// Measured on the noisy gain doubling: lambda' = 0.99 recovers in ~3 set-point steps
// (RMS 18.3 Nm over 60 s), 0.95 within the first step (16.9 Nm); at M = 10, lambda' = 0.9
// is too noisy and bursts (theta up to 18, 32 Nm).
inline control::CmracSecondOrderConfig<false> water_brake_cmrac_robust(
    control::IdentifierKind kind = control::IdentifierKind::rls, int decimation = 20) {
  control::CmracSecondOrderConfig<false> c;
  c.form = control::AdaptationForm::robust;
  c.reference_model = water_brake_reference_model();
  c.scaling = water_brake_scaling();
  const auto x0 = ident::to_arx(seed_water_brake_per_unit().plant());
  control::StructuredPriorSpec prior;
  prior.equation_noise_sigma = 3e-4;  // ~3 sigma_v / M for sigma_v = 0.2 % FS, M = 20
  const auto p0 = control::structured_prior_covariance<false>(x0, prior);
  c.identifier.kind = kind;
  c.identifier.rls.forgetting = ident::Forgetting::directional;
  c.identifier.rls.lambda = 0.95;
  c.identifier.rls.theta0 = x0;
  c.identifier.rls.p0 = p0;
  c.identifier.riv.forgetting = ident::Forgetting::exponential;
  c.identifier.riv.lambda = 0.999;
  c.identifier.riv.theta0 = x0;
  c.identifier.riv.p0 = p0;
  c.identifier.instruments.source = ident::InstrumentSource::external;
  c.identifier.sl.theta0 = x0;
  c.start_at_certainty_equivalence = true;
  c.robust.gamma = 0.4;
  c.robust.rho_min = 0.05;
  c.robust.rho_max = 4.0;
  c.robust.bounds = water_brake_box();
  c.robust.adaptation_period_ticks = decimation;
  c.gamma_indirect = 0.05;
  return c;
}

}  // namespace cmracd::test
