#pragma once
// A text value written for the resolved profile (--check-config): always in
// YAML double quotes, with every character outside printable ASCII escaped
// (\n, \t, \xNN, \uNNNN, \UNNNNNNNN), so that whatever a profile name or a
// channel name holds — a line break, a '#', a quote, `key: value` — it reads
// back as the same text and cannot start a key, a comment or a document of
// its own. The output is pure ASCII on one line.
#include <string>
#include <string_view>

namespace cmracd::config {

// `text` must be UTF-8 (strict_yaml.cpp refuses anything else in a profile);
// a byte that is not is written as the replacement character U+FFFD.
std::string quoted_text(std::string_view text);

}  // namespace cmracd::config
