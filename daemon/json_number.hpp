#pragma once
// A double as a JSON number: 9 significant digits, and `null` for what JSON
// cannot carry (NaN, infinities): a summary never prints a number that a
// JSON reader refuses, nor a made-up 0 for "no value".
#include <cmath>
#include <cstdio>
#include <string>

namespace cmracd::daemon {

inline std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

}  // namespace cmracd::daemon
