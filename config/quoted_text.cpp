#include "config/quoted_text.hpp"

#include <cstdio>

#include "config/utf8.hpp"

namespace cmracd::config {

std::string quoted_text(std::string_view text) {
  std::string out = "\"";
  char32_t cp = 0;
  for (std::size_t i = 0; i < text.size();) {
    std::size_t n = utf8::decode(text, i, cp);
    if (n == 0) {
      cp = 0xFFFD;
      n = 1;
    }
    i += n;
    switch (cp) {
      case '"': out += "\\\""; continue;
      case '\\': out += "\\\\"; continue;
      case '\n': out += "\\n"; continue;
      case '\t': out += "\\t"; continue;
      case '\r': out += "\\r"; continue;
      default: break;
    }
    if (cp >= 0x20 && cp <= 0x7E) {
      out += static_cast<char>(cp);
      continue;
    }
    char esc[16];
    if (cp < 0x80) std::snprintf(esc, sizeof esc, "\\x%02X", static_cast<unsigned>(cp));
    else if (cp <= 0xFFFF) std::snprintf(esc, sizeof esc, "\\u%04X", static_cast<unsigned>(cp));
    else std::snprintf(esc, sizeof esc, "\\U%08X", static_cast<unsigned>(cp));
    out += esc;
  }
  out += '"';
  return out;
}

}  // namespace cmracd::config
