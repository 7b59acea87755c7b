#pragma once
// What a law has learned, as a flat vector of named doubles: what is saved to
// the state directory and restored as a warm start (issue 12, item 6). It is
// what resume_state() keeps (control/law_resume.hpp): the controller
// parameters theta, the identifier's estimates and covariance, and the
// counters that change behaviour; the signal part is re-seated by
// initial_state() / resume_state(). Per law (N = its parameter count):
//   PI          nothing
//   MRAC-1      theta[N] (law coordinates: engineering in the seed form, per unit in the robust)
//   CMRAC-1     theta[N], identifier_updates (gates indirect_warmup_updates), identifier block
//   MRAC-2      theta[N] (form units), rho (rho^ = k_p / k_m, adapted by the robust form), updates
//   CMRAC-2     theta[N], updates, identifier block (rho and e_cl follow from it, as in initial_state())
// identifier block: control/identifier_snapshot.hpp.
// import_adapted() is all or nothing: it decodes into a copy of the state,
// checks the copy and only then assigns it. Not checked: the identifier's
// admissible set (private to the law), onto which the law's first update
// projects the estimate anyway. export and a successful import allocate
// nothing (a refused import builds its message).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "control/identifier_snapshot.hpp"
#include "control/law_resume.hpp"
#include "control/second_order/detail/common.hpp"

namespace cmracd::control {

// ---- PI: nothing adapted.
inline std::vector<std::string> adapted_names(const PiController&) { return {}; }
inline void export_adapted(const PiController&, const PiState&, double*) {}
inline bool import_adapted(const PiController&, PiState&, const double* in, std::size_t n, std::string* why) {
  return detail::snapshot::check_input(0, in, n, why);
}
inline std::string law_description(const PiController&) { return "PI"; }

// ---- MRAC-1 (control/first_order/mrac.hpp).
template <bool O>
std::vector<std::string> adapted_names(const MracFirstOrder<O>&) {
  std::vector<std::string> n;
  detail::snapshot::name_vector(n, "theta", kFirstOrderParameters<O>);
  return n;
}
template <bool O>
void export_adapted(const MracFirstOrder<O>&, const typename MracFirstOrder<O>::State& s, double* out) {
  detail::snapshot::put(out, s.law.theta);
}
template <bool O>
bool import_adapted(const MracFirstOrder<O>& law, typename MracFirstOrder<O>::State& s, const double* in,
                    std::size_t n, std::string* why) {
  using namespace detail::snapshot;
  if (!check_input(kFirstOrderParameters<O>, in, n, why)) return false;
  typename MracFirstOrder<O>::State t = s;
  get(in, t.law.theta);
  // The robust form's box is stated in engineering units (direct_law.hpp); the seed form has none.
  const auto eng = law.parameters(t);
  if (law.config().form == AdaptationForm::robust && !in_box(law.config().bounds, eng))
    return fail(why, "theta lies outside the law's bounds");
  fill_parameters<O>(t.telemetry, eng);
  s = t;
  return true;
}
template <bool O>
std::string law_description(const MracFirstOrder<O>& law) {
  return std::string("MRAC-1 ") + to_string(law.config().form) + (O ? " offset" : "");
}

// ---- CMRAC-1 (control/first_order/cmrac.hpp).
template <bool O>
std::vector<std::string> adapted_names(const CmracFirstOrder<O>& law) {
  std::vector<std::string> n;
  detail::snapshot::name_vector(n, "theta", kFirstOrderParameters<O>);
  n.push_back("identifier_updates");
  detail::snapshot::identifier_names(law.identifier(), n);
  return n;
}
template <bool O>
void export_adapted(const CmracFirstOrder<O>& law, const typename CmracFirstOrder<O>::State& s, double* out) {
  detail::snapshot::put(out, s.law.theta);
  *out++ = static_cast<double>(s.identifier_updates);
  detail::snapshot::identifier_export(law.identifier(), s.identifier, out);
}
template <bool O>
bool import_adapted(const CmracFirstOrder<O>& law, typename CmracFirstOrder<O>::State& s, const double* in,
                    std::size_t n, std::string* why) {
  using namespace detail::snapshot;
  constexpr int kN = kFirstOrderParameters<O>;
  if (!check_input(kN + 1 + identifier_size(law.identifier()), in, n, why)) return false;
  typename CmracFirstOrder<O>::State t = s;
  get(in, t.law.theta);
  if (!get_count(in, t.identifier_updates)) return fail(why, "identifier_updates is not a count");
  if (!identifier_import(law.identifier(), t.identifier, in, why)) return false;
  const auto eng = law.parameters(t);
  if (law.config().law.form == AdaptationForm::robust && !in_box(law.config().law.bounds, eng))
    return fail(why, "theta lies outside the law's bounds (law.bounds)");
  fill_parameters<O>(t.telemetry, eng);
  const auto est = law.estimates(t);
  for (int i = 0; i < kN; ++i) t.telemetry.estimates[static_cast<std::size_t>(i)] = est(i);
  t.telemetry.n_estimates = static_cast<std::uint8_t>(kN);
  s = t;
  return true;
}
template <bool O>
std::string law_description(const CmracFirstOrder<O>& law) {
  return std::string("CMRAC-1 ") + to_string(law.config().law.form) + " " + to_string(law.identifier().kind()) +
         (O ? " offset" : "");
}

// ---- MRAC-2 (control/second_order/mrac.hpp).
template <bool O>
std::vector<std::string> adapted_names(const MracSecondOrder<O>&) {
  std::vector<std::string> n;
  detail::snapshot::name_vector(n, "theta", MracSecondOrder<O>::kParameters);
  n.push_back("rho");
  n.push_back("updates");
  return n;
}
template <bool O>
void export_adapted(const MracSecondOrder<O>&, const typename MracSecondOrder<O>::State& s, double* out) {
  detail::snapshot::put(out, s.theta);
  *out++ = s.rho;
  *out++ = static_cast<double>(s.updates);
}
template <bool O>
bool import_adapted(const MracSecondOrder<O>& law, typename MracSecondOrder<O>::State& s, const double* in,
                    std::size_t n, std::string* why) {
  using namespace detail::snapshot;
  const auto& c = law.config();
  if (!check_input(MracSecondOrder<O>::kParameters + 2, in, n, why)) return false;
  typename MracSecondOrder<O>::State t = s;
  get(in, t.theta);
  t.rho = *in++;
  if (!get_count(in, t.updates)) return fail(why, "updates is not a count");
  if (c.form == AdaptationForm::robust) {
    // robust_law.hpp: theta in robust.bounds, rho^ in sgn(rho) [rho_min, rho_max].
    if (!c.robust.bounds.contains(t.theta)) return fail(why, "theta lies outside the law's bounds (robust.bounds)");
    const double mag = rho_sign(c.reference_model, c.plant.gain_sign) * t.rho;
    if (!(mag >= c.robust.rho_min && mag <= c.robust.rho_max))
      return fail(why, "rho lies outside sgn(k_p / k_m) [robust.rho_min, robust.rho_max]");
  }
  copy_to(t.telemetry.theta, t.telemetry.n_theta, t.theta);
  s = t;
  return true;
}
template <bool O>
std::string law_description(const MracSecondOrder<O>& law) {
  return std::string("MRAC-2 ") + to_string(law.config().form) + (O ? " offset" : "");
}

// ---- CMRAC-2 (control/second_order/cmrac.hpp).
template <bool O>
std::vector<std::string> adapted_names(const CmracSecondOrder<O>& law) {
  std::vector<std::string> n;
  detail::snapshot::name_vector(n, "theta", CmracSecondOrder<O>::kParameters);
  n.push_back("updates");
  detail::snapshot::identifier_names(law.identifier(), n);
  return n;
}
template <bool O>
void export_adapted(const CmracSecondOrder<O>& law, const typename CmracSecondOrder<O>::State& s, double* out) {
  detail::snapshot::put(out, s.theta);
  *out++ = static_cast<double>(s.updates);
  detail::snapshot::identifier_export(law.identifier(), s.identifier, out);
}
template <bool O>
bool import_adapted(const CmracSecondOrder<O>& law, typename CmracSecondOrder<O>::State& s, const double* in,
                    std::size_t n, std::string* why) {
  using namespace detail::snapshot;
  const auto& c = law.config();
  if (!check_input(CmracSecondOrder<O>::kParameters + 1 + identifier_size(law.identifier()), in, n, why))
    return false;
  typename CmracSecondOrder<O>::State t = s;
  get(in, t.theta);
  if (!get_count(in, t.updates)) return fail(why, "updates is not a count");
  if (!identifier_import(law.identifier(), t.identifier, in, why)) return false;
  if (c.form == AdaptationForm::robust && !c.robust.bounds.contains(t.theta))
    return fail(why, "theta lies outside the law's bounds (robust.bounds)");
  // rho^ and e_cl from the estimate, as initial_state() sets them (cmrac.cpp).
  const auto& x = law.identifier().theta(t.identifier);
  const auto p = plant_from_estimate<O>(x);
  t.rho = p.k_p / c.reference_model.k_m;
  t.e_cl = closed_loop_errors<O>(t.theta, p, c.reference_model);
  copy_to(t.telemetry.theta, t.telemetry.n_theta, t.theta);
  copy_to(t.telemetry.estimates, t.telemetry.n_estimates, x);
  s = t;
  return true;
}
template <bool O>
std::string law_description(const CmracSecondOrder<O>& law) {
  return std::string("CMRAC-2 ") + to_string(law.config().form) + " " + to_string(law.identifier().kind()) +
         (O ? " offset" : "");
}

}  // namespace cmracd::control
