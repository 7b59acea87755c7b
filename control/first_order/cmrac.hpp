#pragma once
// Combined MRAC of first order, seed §2.1.3 eq. (2.15)-(2.25): the direct law
// of MRAC plus an online identifier (RLS, RIV or SL: CMRAC-RLS, -RIV, -SL)
// whose estimates enter the parameter update through the closed-loop
// estimation errors e_theta, e_k (, e_d) of matching.hpp.
//
// seed form (raw units, eq. 2.24-2.25, dead zone 2.52 on |e_c|):
//   theta(t) = theta(t-1) - gamma sgn(b_p) [e_c(t) y(t) + e_theta(t)]
//   k(t)     = k(t-1)     - gamma sgn(b_p) [e_c(t) r(t) + e_k(t)]
//   optional coupling of eq. (2.22)-(2.23): the identifier's estimate
//   [-a^, b^ (, c^)] descends 1/2 |e_cl|^2 with gain gamma_couple.
// robust form (per-unit): the robust direct step of MRAC, then an indirect
//   step that descends 1/2 (e_theta^2 + e_k^2 (+ e_d^2)) componentwise with
//   the gradient normalized by b^2 (each e is linear in its parameter with
//   slope b^), so each error shrinks by (1 - gamma_indirect) per tick:
//   stable for 0 < gamma_indirect < 2. b^ is projected to its known side with
//   gain_abs_min <= |b^| <= gain_abs_max (for RLS / RIV in the metric of P, so the
//   other estimates follow as least squares would); the step is skipped
//   (kIndirectSkipped) while b^ sits at a bound, the estimates are not finite,
//   their certainty-equivalence parameters lie outside law.bounds (they
//   contradict what is known), or the identifier is still warming up. Freezing: operator and lost excitation hold both
//   steps; a limited actuator holds the direct step only (the identifier is
//   told the applied u, so the indirect step stays correct).
#include <cstdint>

#include "control/common/controller_io.hpp"
#include "control/first_order/direct_law.hpp"
#include "ident/plant_identifier.hpp"
#include "ident/arx_admissible_set.hpp"

namespace cmracd::control {

template <bool HasOffset = false>
struct CmracFirstOrderConfig {
  using Identifier = PlantIdentifier<1, 1, HasOffset>;

  FirstOrderLawConfig<HasOffset> law{};
  // theta0 and p0 are of the engineering-unit ARX model [-a_p, b_p (, c)]
  // (seed convention); the robust form converts them to per-unit. nk = 1.
  typename Identifier::Config identifier{};
  double gamma_indirect = 0.1;  // robust: normalized gain of the indirect step, in (0, 2)
  double gamma_couple = 0.0;    // seed: coupling (2.22)-(2.23) into the identifier; 0 = off
  std::uint32_t indirect_warmup_updates = 0;  // robust: applied identifier updates before the indirect step
  // Start at the certainty-equivalence parameters of the identifier's
  // initial estimate instead of law.theta0.
  bool start_at_certainty_equivalence = false;
  // Robust form: the identifier's pole estimate -a^ is projected into
  // |-a^| <= pole_radius_max (per identifier sample) with b^'s bounds: an
  // RLS fit on a plant with unmodelled dynamics finds -a^ ~ 1.01-1.1 and the
  // certainty-equivalence step then pulls the gain there (issue 10). 0.9999
  // admits time constants up to 1e4 samples (2500 s on the heater).
  double pole_radius_max = 0.9999;
};

template <bool HasOffset = false>
class CmracFirstOrder {
 public:
  static constexpr int kN = kFirstOrderParameters<HasOffset>;
  using Config = CmracFirstOrderConfig<HasOffset>;
  using Identifier = typename Config::Identifier;
  using Params = FirstOrderParameters<HasOffset>;

  struct State {
    FirstOrderLawState<HasOffset> law{};
    typename Identifier::State identifier{};  // in law coordinates
    std::uint64_t identifier_updates = 0;     // applied updates
    ControlTelemetry telemetry{};
  };

  explicit CmracFirstOrder(const Config& c);  // throws std::invalid_argument

  const Config& config() const { return config_; }
  const Identifier& identifier() const { return identifier_; }

  // The start contract of every law: output y0, command u0 and reference r0 at
  // the operating point; y_m(0) = y0. The first-order regressors hold y and u
  // only, so r0 is not needed.
  State initial_state(double y0 = 0.0, double u0 = 0.0, double r0 = 0.0) const;

  // theta [theta, k (, d)], the ARX estimates [-a_p, b_p (, c)] and e_cl, engineering units.
  static TelemetryColumns telemetry_columns();

  // u(t) in engineering units, before the output chain.
  double step(State& s, const ControlInput& in) const;

  // [theta, k (, d)] and the estimate [-a_p, b_p (, c)], engineering units.
  Params parameters(const State& s) const { return law_.to_engineering(s.law.theta); }
  Params estimates(const State& s) const {
    return law_.units().arx_to_engineering(identifier_.theta(s.identifier));
  }
  // theta(0) in engineering units (law.theta0, or the certainty-equivalence start).
  const Params& initial_parameters() const { return theta0_eng_; }

 private:
  static typename Identifier::Config identifier_in_law_units(const Config& c, const FirstOrderUnits<HasOffset>& u);
  void validate() const;
  bool project_estimate(State& s) const;       // onto admissible_set_; true if moved
  bool project_gain_estimate(State& s) const;  // b^ alone, the fallback of an inexact projection
  IndirectStep indirect_gate(const State& s, const Params& arx, bool b_at_bound) const;
  void indirect_step(State& s, const Params& arx, std::uint32_t& flags) const;
  void couple(State& s, const Params& theta_before, const Params& e_cl) const;

  Config config_;
  FirstOrderDirectLaw<HasOffset> law_;
  Identifier identifier_;
  Params theta0_eng_;
  ident::AdmissibleSet<kN> admissible_set_{};  // robust form: what is known of [-a^, b^ (, c^)]
  double b_min_law_ = 0.0;  // |b^| bounds in law coordinates
  double b_max_law_ = 0.0;
};

extern template class CmracFirstOrder<false>;
extern template class CmracFirstOrder<true>;

}  // namespace cmracd::control
