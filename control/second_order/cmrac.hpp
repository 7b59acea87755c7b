#pragma once
// Combined MRAC of second order, seed §2.1.3 eq. (2.27)-(2.43): the direct law
// plus closed-loop estimation errors e_cl computed from an online identifier's
// estimates (RLS, RIV or SL on the ARX model of eq. 2.27), in two forms
// (docs/control_second_order.md):
//   seed:   per tick, engineering units; laws (2.40)-(2.43) with N_c = 1 + omega_bar^T omega_bar,
//           e_cl from the current estimates (matching.hpp), optional coupling
//           of e_cl into the identifier (2.36)-(2.39) (gamma_couple), dead zone (2.52).
//   robust: per unit; the augmented-error direct law with rho^ = k^_p / k_m taken from the
//           identifier, then the indirect step (Gauss-Newton descent of 1/2 |e_cl|^2, gain in
//           (0, 2)); projection of theta and of the estimates (k^_p on its sign's side, away
//           from zero; |b^_p0| < 1 for the zero cancellation), leakage (e-modification
//           towards the start by default), dead zone, freezing of the direct step while
//           limited, of both steps while disabled or with lost excitation; the identifier
//           always runs on the applied u. Identifier and laws run once
//           every adaptation_period_ticks ticks on block averages of the exact 1-ms regressions
//           (y = phi^T x and e = rho (u_f - theta*^T zeta) are linear, so they hold for averages).
// The tick allocates nothing and reads no clock.
#include <cstdint>

#include "control/common/adaptation_form.hpp"
#include "control/common/controller_io.hpp"
#include "ident/plant_identifier.hpp"
#include "ident/arx_admissible_set.hpp"
#include "control/common/reference_model.hpp"
#include "control/second_order/detail/common.hpp"
#include "control/second_order/matching.hpp"
#include "control/second_order/robust_law.hpp"
#include "control/second_order/seed_law.hpp"
#include "control/second_order/detail/signals.hpp"
#include "control/common/signal_scaling.hpp"

namespace cmracd::control {

template <bool HasOffset = false>
struct CmracSecondOrderConfig {
  using Identifier = PlantIdentifier<2, 2, HasOffset>;
  static constexpr int kParameters = kSecondOrderParameters<HasOffset>;
  static_assert(Identifier::kParameters == kParameters, "ARX and controller vectors have the same size");
  using Theta = SecondOrderTheta<HasOffset>;

  AdaptationForm form = AdaptationForm::robust;
  SecondOrderReferenceModel reference_model{};
  PlantKnowledge plant{};  // gain_sign: the known sign of k_p
  SignalScaling scaling{};  // robust form only
  // Kind, forgetting, instruments; its theta0 / p0 are the warm start of the
  // estimates and their covariance, in form units (per unit for robust).
  // RIV with InstrumentSource::external is fed zy = y_m, zw = r.
  typename Identifier::Config identifier{};
  Theta theta0 = Theta::Unit(kThetaK);         // warm start of theta, form units (u = r)
  bool start_at_certainty_equivalence = false;  // theta(0) = theta* of the identifier's initial estimate
  SeedLawConfig seed{};
  RobustLawConfig<kParameters> robust{};
  double gamma_indirect = 0.05;           // robust: indirect (Gauss-Newton) gain per update, in (0, 2)
  double b_p0_max = 0.98;                 // robust: |b^_p0| <= b_p0_max < 1 (zero cancellation)
  // robust: both pole estimates within this radius (per 1-ms sample; the
  // brake's slow pole is 0.998): a fit with an unstable pole never reaches
  // the certainty-equivalence step (issue 10).
  double pole_radius_max = 0.9999;
  bool freeze_on_lost_excitation = true;  // robust: needs identifier.min_excitation_ratio > 0
};

// Sums over the current block of the identifier's regression y = phi^T x.
template <int N>
struct RegressionBlock {
  ident::Vector<N> phi = ident::Vector<N>::Zero();
  ident::Vector<N> v = ident::Vector<N>::Zero();  // RIV instruments
  double y = 0.0;
  void add(const ident::Vector<N>& phi_t, const ident::Vector<N>& v_t, double y_t) {
    phi += phi_t;
    v += v_t;
    y += y_t;
  }
  void reset() { *this = RegressionBlock{}; }
};

template <bool HasOffset = false>
class CmracSecondOrder {
 public:
  using Config = CmracSecondOrderConfig<HasOffset>;
  using Identifier = typename Config::Identifier;
  static constexpr int kParameters = Config::kParameters;
  using Theta = typename Config::Theta;
  using Signals = SecondOrderSignals<kParameters>;

  struct State {
    Theta theta = Theta::Zero();  // controller parameters, form units
    typename Identifier::State identifier{};
    typename Signals::State signals{};
    DirectBlock<kParameters> block{};
    RegressionBlock<kParameters> regression{};
    Theta e_cl = Theta::Zero();  // closed-loop estimation errors at the last update
    double rho = 1.0;            // robust: k^_p / k_m used by the last update
    double e_i = 0.0;            // identification error y_i - y of the last update (eq. 2.31), form units
    double eps = 0.0;            // robust: augmented error of the last update
    double n_c = 1.0;            // seed: N_c of (2.40)-(2.43)
    double n_i = 1.0;            // seed: N_i of (2.36)-(2.39), reported only
    ControlTelemetry telemetry{};
    std::uint64_t ticks = 0;
    std::uint64_t updates = 0;  // adaptation updates that changed theta
  };

  // Throws std::invalid_argument naming the field and the rule broken.
  explicit CmracSecondOrder(const Config& config);

  const Config& config() const { return config_; }
  const Identifier& identifier() const { return identifier_; }
  // theta(0): config.theta0, or theta* of the identifier's initial estimate.
  const Theta& initial_theta() const { return theta_init_; }

  // Equilibrium at the measured y0 and the applied u0 (engineering units): the
  // reference model starts at y_m(0) = y0, the filters and the identifier's
  // histories at (y0, u0), so e_c(0) = 0 (bumpless). (y0, u0, r0) is every law's
  // start contract; r0, the first reference, is not needed here.
  State initial_state(double y0 = 0.0, double u0 = 0.0, double r0 = 0.0) const;

  // theta [k, theta1, theta2, theta0 (, d)], the ARX estimates
  // [-a_p1, -a_p2, k_p, k_p b_p0 (, c)] and e_cl (in theta's order).
  static TelemetryColumns telemetry_columns();

  // u(t) in engineering units; updates s.telemetry. A non-finite y, r or u_applied_prev
  // leaves the state untouched and returns the last command (flag kInputRejected).
  double step(State& s, const ControlInput& in) const;

 private:
  double step_seed(State& s, const ControlInput& in) const;
  double step_robust(State& s, const ControlInput& in) const;
  std::uint32_t robust_update(State& s) const;
  bool project_estimate(State& s) const;
  ident::AdmissibleSet<kParameters> build_admissible_set() const;
  IndirectStep indirect_gate(const State& s, const ident::SecondOrderPlant& p, bool at_bound) const;
  void finish(State& s, double u_work, double y_work, double ym_work, double e_i, double eps,
              std::uint32_t flags) const;

  Config config_;
  PerUnit units_;
  Signals signals_;
  Identifier identifier_;
  double rho_sign_;
  Theta theta_init_;
  ident::AdmissibleSet<kParameters> admissible_set_{};  // robust form: what is known of the estimates
};

extern template class CmracSecondOrder<false>;
extern template class CmracSecondOrder<true>;

}  // namespace cmracd::control
