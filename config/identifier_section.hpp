#pragma once
// `controller.identifier:` — the online identifier inside a CMRAC
// (ident/plant_identifier.hpp: RLS, RIV or SL on the ARX regression), one
// parser for the first- and the second-order laws, so that both read the same
// keys with the same rules (docs/configuration_controller.md, "identifier"):
//
//   identifier:
//     kind: rls                   # rls | riv | sl
//     forgetting: directional     # rls: none | exponential | directional; riv: none | exponential
//     lambda: 0.999
//     theta0: [0.9, 0.1, 0]       # the ARX vector, in the law's units
//     p0: {diagonal: [1.0e6, 1.0e6, 1.0e6]}   # or {matrix: [N*N, row-major]}
//                                             # or {structured_prior: {...}} (order 2)
//     min_excitation_ratio: 0
//     instruments: external       # riv: external | auxiliary_estimates
//     sl: {alpha: 1, beta: 1}     # sl
//
// One declaration per key (identifier_section.cpp) reads it, and
// describe_identifier() writes the resolved values with the same, so the
// output of --check-config parses back to the same configuration (a
// structured prior is written out as its matrix).
#include <ostream>
#include <vector>

#include "config/key_table.hpp"

#include "ident/plant_identifier.hpp"

namespace cmracd::config {

class YamlSection;

// `controller` is the whole controller section; reads and finishes its
// `identifier` mapping. The structured prior exists only for the
// second-order identifier (control/second_order/prior.hpp); elsewhere the key
// is rejected with that reason. `default_theta0` is the initial estimate when
// identifier.theta0 is not given: zeros, or what the caller derives so that
// the default meets its own rules (the robust CMRAC-1 keeps |b^| >= gain_abs_min).
// change_detection_by_default: the robust forms detect plant changes unless
// the profile says otherwise, the seed forms only if it says so (SL never:
// it keeps no covariance).
template <class Identifier>
typename Identifier::Config parse_identifier(const YamlSection& controller,
                                             const ident::Vector<Identifier::kParameters>& default_theta0,
                                             bool change_detection_by_default);

// The keys of `identifier:` (second order: its docs table).
std::vector<KeyRow> identifier_rows();

// The `identifier:` block, indented under `controller:`.
template <class Identifier>
void describe_identifier(std::ostream& os, const typename Identifier::Config& c);

using FirstOrderIdentifier = control::PlantIdentifier<1, 1, false>;
using FirstOrderOffsetIdentifier = control::PlantIdentifier<1, 1, true>;
using SecondOrderIdentifier = control::PlantIdentifier<2, 2, false>;
using SecondOrderOffsetIdentifier = control::PlantIdentifier<2, 2, true>;

extern template FirstOrderIdentifier::Config parse_identifier<FirstOrderIdentifier>(const YamlSection&,
                                                                                   const ident::Vector<2>&, bool);
extern template FirstOrderOffsetIdentifier::Config parse_identifier<FirstOrderOffsetIdentifier>(const YamlSection&,
                                                                                               const ident::Vector<3>&, bool);
extern template SecondOrderIdentifier::Config parse_identifier<SecondOrderIdentifier>(const YamlSection&,
                                                                                     const ident::Vector<4>&, bool);
extern template SecondOrderOffsetIdentifier::Config parse_identifier<SecondOrderOffsetIdentifier>(
    const YamlSection&, const ident::Vector<5>&, bool);
extern template void describe_identifier<FirstOrderIdentifier>(std::ostream&, const FirstOrderIdentifier::Config&);
extern template void describe_identifier<FirstOrderOffsetIdentifier>(std::ostream&,
                                                                     const FirstOrderOffsetIdentifier::Config&);
extern template void describe_identifier<SecondOrderIdentifier>(std::ostream&, const SecondOrderIdentifier::Config&);
extern template void describe_identifier<SecondOrderOffsetIdentifier>(std::ostream&, const SecondOrderOffsetIdentifier::Config&);

}  // namespace cmracd::config
