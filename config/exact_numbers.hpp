#pragma once
// Numbers in a resolved profile (--check-config) are written in the shortest
// form that reads back to the same double (std::to_chars), so that the
// printed profile, saved and loaded again, is the same configuration:
// 0.1 stays "0.1", and a reference-model pole computed from a time constant
// keeps all its digits instead of the stream's default six.
#include <ostream>

namespace cmracd::config {

// From now on `os` writes every double (and float) exactly, ignoring the
// stream's precision; integers and text are unchanged.
void use_exact_numbers(std::ostream& os);

}  // namespace cmracd::config
