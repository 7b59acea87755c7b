#pragma once
// The `reference:` section: the set-point program and its prefilter.
//   reference:
//     program: {kind: square, offset: 35, amplitude: 5, period_s: 400}
//     prefilter_time_constant_s: 5
#include <ostream>
#include <vector>

#include "config/key_table.hpp"

#include "control/common/prefilter.hpp"
#include "control/common/reference_program.hpp"

namespace cmracd::config {

class YamlSection;

struct ReferenceSettings {
  control::ReferenceProgramConfig program{};
  control::PrefilterConfig prefilter{};  // its period is the loop's
};

// The section's keys and the program's (the docs tables).
const KeyTable<ReferenceSettings>& reference_keys();
std::vector<KeyRow> program_rows();

ReferenceSettings parse_reference(const YamlSection& reference, double period_s);

// The `reference:` section with exactly the keys parse_reference reads for
// the program's kind (--check-config; parses back to the same settings).
void describe_reference(std::ostream& os, const control::ReferenceProgramConfig& program,
                        const control::PrefilterConfig& prefilter);

}  // namespace cmracd::config
