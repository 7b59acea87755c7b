#pragma once
// The keys of `controller: {type: mrac | cmrac, order: 2, ...}`: the second-order
// adaptive laws of control/second_order/mrac.hpp and control/second_order/cmrac.hpp
// (docs/configuration_controller.md). Every value is range-checked when read;
// the built configuration is then checked by constructing the law once, and a
// rule it rejects becomes a ConfigError at the controller section.
#include <ostream>
#include <vector>

#include "config/key_table.hpp"
#include "control/second_order/cmrac.hpp"
#include "control/second_order/mrac.hpp"

namespace cmracd::config {

class YamlSection;

// `controller` is the whole controller section (type and order already read);
// HasOffset is `offset:` (the constant d in the law, the ARX constant c).
template <bool HasOffset>
control::MracSecondOrderConfig<HasOffset> parse_mrac_second_order(const YamlSection& controller, double period_s);
template <bool HasOffset>
control::CmracSecondOrderConfig<HasOffset> parse_cmrac_second_order(const YamlSection& controller, double period_s);

// The keys of `robust:` (N = 4, 5 with offset) and `seed:` (gamma_couple
// with cmrac only), for the parser, the resolved profile and the docs.
template <int N>
const KeyTable<control::RobustLawConfig<N>>& robust_keys_second_order();
const KeyTable<control::SeedLawConfig>& seed_keys_second_order(bool cmrac);
// The controller keys of MRAC-2 or CMRAC-2 (robust: and seed: collapsed), for the docs.
std::vector<KeyRow> second_order_rows(bool cmrac);

// The key values, as lines of the resolved profile (indented under `controller:`).
void describe_law(std::ostream& os, const control::MracSecondOrderConfig<false>& c);
void describe_law(std::ostream& os, const control::MracSecondOrderConfig<true>& c);
void describe_law(std::ostream& os, const control::CmracSecondOrderConfig<false>& c);
void describe_law(std::ostream& os, const control::CmracSecondOrderConfig<true>& c);

}  // namespace cmracd::config
