#pragma once
// The signals every second-order controller carries from tick to tick
// (docs/control.md "Tick order"), in the units its law works in:
//   varpi(t) = [r(t), omega1(t), omega2(t), y(t) (, 1)]      seed eq. (2.9)
//   zeta(t)  = W_m varpi, component by component             the seed's omega_bar after eq. 2.43;
//                                                            zeta[0] = W_m r = y_m(t) (eq. 2.28)
//   u_f(t)   = W_m u_applied                                 the seed's u_bar_c after eq. 2.39
// All are advanced at the start of tick t with the values of t-1 (the applied
// u(t-1) and the stored y(t-1), varpi(t-1)), so zeta(t), u_f(t) and y_m(t)
// depend on the past only: the error model e(t) = rho (u_f(t) - theta*^T zeta(t))
// of the spec then holds sample by sample, for any applied u.
#include <array>

#include "control/common/reference_model.hpp"
#include "control/second_order/detail/sensitivity_filters.hpp"
#include "ident/linear_algebra.hpp"

namespace cmracd::control {

template <int N>
struct SecondOrderSignalState {
  SensitivityFilterState omega{};                // omega1, omega2 at t (eq. 2.9 filters)
  std::array<SecondOrderFilterState, N> zeta{};  // W_m varpi_i; zeta[0] is the reference model
  SecondOrderFilterState u_f{};                  // W_m u_applied
  ident::Vector<N> varpi_prev = ident::Vector<N>::Zero();  // varpi(t-1)
  double y_prev = 0.0;                                     // y(t-1)
};

// N = 4 ([r, omega1, omega2, y]) or 5 (with the constant 1 of an offset parameter).
template <int N>
class SecondOrderSignals {
 public:
  static_assert(N == 4 || N == 5, "second-order signal vectors have 4 entries, 5 with an offset");
  using State = SecondOrderSignalState<N>;
  using Varpi = ident::Vector<N>;

  explicit SecondOrderSignals(const SecondOrderReferenceModel& m)
      : model_(m), filters_(SensitivityFilters::for_model(m)) {}

  const SecondOrderReferenceModel& model() const { return model_; }
  const SensitivityFilters& filters() const { return filters_; }

  // Everything in equilibrium at the measured output y0 and the applied command u0:
  // a bumpless start (issue 10). The reference model included: y_m(0) = y0, as if r
  // had been y0 / W_m(1) before the start, so that e_c(0) = y0 - y_m(0) = 0 whatever
  // the first reference is (a brake starts empty against 1000 Nm). The sensitivity
  // filters (after eq. 2.9) and every W_m-filtered signal (after eq. 2.43) are
  // consistent with that past, so the error model e = rho (u_f - theta*^T zeta)
  // holds from the first tick on. The reference the loop then follows moves y_m
  // through W_m from there.
  State steady_state(double y0, double u0) const {
    State s;
    s.omega = filters_.steady_state(u0, y0);
    s.varpi_prev = varpi_of(s.omega, y0 / model_.dc_gain(), y0);
    for (int i = 0; i < N; ++i) s.zeta[i] = control::steady_state(model_, s.varpi_prev(i));
    s.u_f = control::steady_state(model_, u0);
    s.y_prev = y0;
    return s;
  }

  // Tick step 1: the applied u(t-1) and the stored y(t-1), varpi(t-1) move every filter to t.
  void advance(State& s, double u_applied_prev) const {
    filters_.advance(s.omega, u_applied_prev, s.y_prev);
    for (int i = 0; i < N; ++i) control::advance(model_, s.zeta[i], s.varpi_prev(i));
    control::advance(model_, s.u_f, u_applied_prev);
  }

  Varpi varpi(const State& s, double r, double y) const { return varpi_of(s.omega, r, y); }

  Varpi zeta(const State& s) const {
    Varpi z;
    for (int i = 0; i < N; ++i) z(i) = s.zeta[i].y;
    return z;
  }
  static double y_m(const State& s) { return s.zeta[0].y; }
  static double u_f(const State& s) { return s.u_f.y; }

  // Tick end: keep varpi(t) and y(t) for the next advance.
  static void store(State& s, const Varpi& varpi, double y) {
    s.varpi_prev = varpi;
    s.y_prev = y;
  }

 private:
  static Varpi varpi_of(const SensitivityFilterState& w, double r, double y) {
    Varpi v;
    v(0) = r;
    v(1) = w.omega1;
    v(2) = w.omega2;
    v(3) = y;
    if constexpr (N == 5) v(4) = 1.0;
    return v;
  }

  SecondOrderReferenceModel model_;
  SensitivityFilters filters_;
};

}  // namespace cmracd::control
