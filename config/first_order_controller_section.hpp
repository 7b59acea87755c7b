#pragma once
// The keys of `controller: {type: mrac | cmrac, order: 1, offset: true | false, ...}`:
// the first-order adaptive laws of control/first_order/mrac.hpp and
// control/first_order/cmrac.hpp (docs/configuration_controller.md). As for the
// second-order laws, every value is range-checked when read; the built
// configuration is then checked by constructing the law once, and a rule it
// rejects becomes a ConfigError at the controller section.
#include <ostream>
#include <vector>

#include "config/key_table.hpp"
#include "control/first_order/cmrac.hpp"
#include "control/first_order/mrac.hpp"

namespace cmracd::config {

class YamlSection;

// `controller` is the whole controller section (type, order and offset already read).
template <bool HasOffset>
control::FirstOrderLawConfig<HasOffset> parse_mrac_first_order(const YamlSection& controller, double period_s);
template <bool HasOffset>
control::CmracFirstOrderConfig<HasOffset> parse_cmrac_first_order(const YamlSection& controller, double period_s);

extern template control::FirstOrderLawConfig<false> parse_mrac_first_order<false>(const YamlSection&, double);
extern template control::FirstOrderLawConfig<true> parse_mrac_first_order<true>(const YamlSection&, double);
extern template control::CmracFirstOrderConfig<false> parse_cmrac_first_order<false>(const YamlSection&, double);
extern template control::CmracFirstOrderConfig<true> parse_cmrac_first_order<true>(const YamlSection&, double);

// The keys of `robust:` (into the law's own configuration), for the parser,
// the resolved profile and the docs.
template <bool HasOffset>
const KeyTable<control::FirstOrderLawConfig<HasOffset>>& robust_keys_first_order();

// The controller keys of CMRAC-1 (MRAC-1's are a subset), for the docs.
std::vector<KeyRow> first_order_rows();

// The key values, as lines of the resolved profile (indented under `controller:`).
void describe_law(std::ostream& os, const control::FirstOrderLawConfig<false>& c);
void describe_law(std::ostream& os, const control::FirstOrderLawConfig<true>& c);
void describe_law(std::ostream& os, const control::CmracFirstOrderConfig<false>& c);
void describe_law(std::ostream& os, const control::CmracFirstOrderConfig<true>& c);

}  // namespace cmracd::config
