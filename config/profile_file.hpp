#pragma once
// Reading a profile file: a regular file of at most kMaxProfileBytes
// (strict_yaml.hpp), read with that bound. `--config /dev/zero`, a FIFO, a
// directory or a runaway file fail at once with a message, instead of
// blocking or reading without end.
#include <string>

namespace cmracd::config {

// The file's bytes; throws ConfigError (file, line 0, the rule) when it
// cannot be opened, is not a regular file, or is larger than the bound.
std::string read_profile_file(const std::string& file);

}  // namespace cmracd::config
