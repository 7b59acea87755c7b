#pragma once
// Profile texts in tests: where a needle sits, so that tests assert the
// line an error names without counting lines by hand.
#include <gtest/gtest.h>

#include <string>

namespace cmracd::test {

// The 1-based line of the first occurrence of `needle` in `text`.
inline int line_of(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  int line = 1;
  for (std::size_t i = 0; i < at && i < text.size(); ++i) line += text[i] == '\n' ? 1 : 0;
  return line;
}

}  // namespace cmracd::test
