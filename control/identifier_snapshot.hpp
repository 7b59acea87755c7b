#pragma once
// The identifier's learned part as named doubles, and the helpers the laws'
// snapshots share (control/law_snapshot.hpp). The block of the active kind
// (ident/rls.hpp, riv.hpp, sl.hpp), N = its parameter count:
//   rls  rls.theta[N], rls.P[N,N] (row-major), rls.applied
//   riv  riv.theta[N], riv.P[N,N], riv.applied (gates bootstrap_ls_updates),
//        riv.aux_theta[N], riv.have_aux (the auxiliary model of instrument_builder.hpp)
//   sl   sl.theta[N], sl.applied
// The excitation window and the change detector start afresh, as after resume_state().
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include "control/common/robust_modifications.hpp"
#include "ident/plant_identifier.hpp"

namespace cmracd::control {

namespace detail::snapshot {

inline void name_vector(std::vector<std::string>& names, const std::string& prefix, int n) {
  for (int i = 0; i < n; ++i) names.push_back(prefix + "[" + std::to_string(i) + "]");
}
inline void name_matrix(std::vector<std::string>& names, const std::string& prefix, int n) {
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) names.push_back(prefix + "[" + std::to_string(i) + "," + std::to_string(j) + "]");
}
template <class M>
void put(double*& out, const M& m) {  // row-major for a matrix
  for (int i = 0; i < m.rows(); ++i)
    for (int j = 0; j < m.cols(); ++j) *out++ = m(i, j);
}
template <class M>
void get(const double*& in, M& m) {
  for (int i = 0; i < m.rows(); ++i)
    for (int j = 0; j < m.cols(); ++j) m(i, j) = *in++;
}

inline bool fail(std::string* why, const std::string& what) {
  if (why != nullptr) *why = what;
  return false;
}
// Counters travel as doubles: a whole number in [0, 2^53] (exact in a double).
inline bool get_count(const double*& in, std::uint64_t& c) {
  const double v = *in++;
  if (!(v >= 0.0 && v <= 9007199254740992.0 && v == std::floor(v))) return false;
  c = static_cast<std::uint64_t>(v);
  return true;
}
// Box membership with a relative tolerance for the per-unit <-> engineering
// round trip of a theta the law left on a bound (first order, direct_law.cpp project()).
template <int N>
bool in_box(const ParameterBox<N>& b, const ident::Vector<N>& x) {
  for (int i = 0; i < N; ++i) {
    const double tl = 1e-12 * (1.0 + std::fabs(b.lower(i))), tu = 1e-12 * (1.0 + std::fabs(b.upper(i)));
    if (!(x(i) >= b.lower(i) - tl && x(i) <= b.upper(i) + tu)) return false;
  }
  return true;
}

template <int NA, int NB, bool O>
std::size_t identifier_size(const PlantIdentifier<NA, NB, O>& id) {
  constexpr std::size_t n = PlantIdentifier<NA, NB, O>::kParameters;
  switch (id.kind()) {
    case IdentifierKind::rls: return n + n * n + 1;
    case IdentifierKind::riv: return n + n * n + 1 + n + 1;
    case IdentifierKind::sl: break;
  }
  return n + 1;
}

template <int NA, int NB, bool O>
void identifier_names(const PlantIdentifier<NA, NB, O>& id, std::vector<std::string>& names) {
  constexpr int n = PlantIdentifier<NA, NB, O>::kParameters;
  const std::string k = to_string(id.kind());
  name_vector(names, k + ".theta", n);
  if (id.kind() != IdentifierKind::sl) name_matrix(names, k + ".P", n);
  names.push_back(k + ".applied");
  if (id.kind() == IdentifierKind::riv) {
    name_vector(names, "riv.aux_theta", n);
    names.push_back("riv.have_aux");
  }
}

template <int NA, int NB, bool O>
void identifier_export(const PlantIdentifier<NA, NB, O>& id, const typename PlantIdentifier<NA, NB, O>::State& s,
                       double*& out) {
  switch (id.kind()) {
    case IdentifierKind::rls:
      put(out, s.rls.theta);
      put(out, s.rls.p);
      *out++ = static_cast<double>(s.rls.counters.applied);
      return;
    case IdentifierKind::riv:
      put(out, s.riv.theta);
      put(out, s.riv.p);
      *out++ = static_cast<double>(s.riv.counters.applied);
      put(out, s.instruments.theta_aux);
      *out++ = s.instruments.have_auxiliary_model ? 1.0 : 0.0;
      return;
    case IdentifierKind::sl: break;
  }
  put(out, s.sl.theta);
  *out++ = static_cast<double>(s.sl.counters.applied);
}

// Decodes the identifier block into s and checks it. RLS: P symmetric,
// positive definite (Cholesky, as the guard of ident/covariance_guard.hpp)
// and within trace_max. RIV: its P approximates (sum v phi^T)^-1 and is not
// symmetric (ident/riv.hpp), so it gets the RIV guard's test, |trace| <=
// trace_max; an auxiliary model must be stable (instrument_builder.hpp only adopts stable ones).
template <int NA, int NB, bool O>
bool identifier_import(const PlantIdentifier<NA, NB, O>& id, typename PlantIdentifier<NA, NB, O>::State& s,
                       const double*& in, std::string* why) {
  constexpr int n = PlantIdentifier<NA, NB, O>::kParameters;
  const auto& c = id.config();
  switch (id.kind()) {
    case IdentifierKind::rls: {
      get(in, s.rls.theta);
      get(in, s.rls.p);
      if (!get_count(in, s.rls.counters.applied)) return fail(why, "rls.applied is not a count");
      const auto& p = s.rls.p;
      if (!(p - p.transpose()).isZero(1e-12 * (1.0 + p.cwiseAbs().maxCoeff())))
        return fail(why, "rls.P is not symmetric");
      if (Eigen::LLT<ident::Matrix<n>>(p).info() != Eigen::Success)
        return fail(why, "rls.P is not positive definite");
      if (!(p.trace() <= c.rls.guard.trace_max)) return fail(why, "rls.P: trace exceeds the guard's trace_max");
      return true;
    }
    case IdentifierKind::riv: {
      get(in, s.riv.theta);
      get(in, s.riv.p);
      if (!get_count(in, s.riv.counters.applied)) return fail(why, "riv.applied is not a count");
      get(in, s.instruments.theta_aux);
      const double have = *in++;
      if (!(have == 0.0 || have == 1.0)) return fail(why, "riv.have_aux must be 0 or 1");
      s.instruments.have_auxiliary_model = have == 1.0;
      if (!(std::fabs(s.riv.p.trace()) <= c.riv.guard.trace_max))
        return fail(why, "riv.P: |trace| exceeds the guard's trace_max");
      if (s.instruments.have_auxiliary_model &&
          !ident::arx_denominator_stable<NA>(s.instruments.theta_aux))
        return fail(why, "riv.aux_theta is not a stable auxiliary model");
      return true;
    }
    case IdentifierKind::sl: break;
  }
  get(in, s.sl.theta);
  if (!get_count(in, s.sl.counters.applied)) return fail(why, "sl.applied is not a count");
  return true;
}

// Size and finiteness, before anything is decoded.
inline bool check_input(std::size_t expected, const double* in, std::size_t n, std::string* why) {
  if (n != expected)
    return fail(why, "expected " + std::to_string(expected) + " adapted values, got " + std::to_string(n));
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(in[i])) return fail(why, "adapted value " + std::to_string(i) + " is not finite");
  return true;
}

}  // namespace detail::snapshot

}  // namespace cmracd::control
