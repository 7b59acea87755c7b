#pragma once
// UTF-8 as YAML 1.2 reads it (§5.1 "c-printable"): what a profile's bytes
// and its text values may be, checked by strict_yaml.cpp, and decoded by
// quoted_text.cpp to write every text value back as pure ASCII.
#include <cstddef>
#include <string_view>

namespace cmracd::config::utf8 {

// The length (1-4) of the code point that starts at s[i], stored in cp; 0
// when the bytes there are not UTF-8 (a stray continuation byte, an overlong
// form, a surrogate, a value above U+10FFFF, a sequence cut short).
inline std::size_t decode(std::string_view s, std::size_t i, char32_t& cp) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char b0 = byte(i);
  if (b0 < 0x80) {
    cp = b0;
    return 1;
  }
  std::size_t n = 0;
  char32_t min = 0;
  if ((b0 & 0xE0) == 0xC0) n = 2, cp = b0 & 0x1F, min = 0x80;
  else if ((b0 & 0xF0) == 0xE0) n = 3, cp = b0 & 0x0F, min = 0x800;
  else if ((b0 & 0xF8) == 0xF0) n = 4, cp = b0 & 0x07, min = 0x10000;
  else return 0;
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (byte(i + k) & 0x3F);
  }
  if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
  return n;
}

inline bool valid(std::string_view s) {
  char32_t cp = 0;
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t n = decode(s, i, cp);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

// YAML 1.2 c-printable: tab, line feed, carriage return, the printable ASCII,
// NEL, and the rest of Unicode but the C1 controls, surrogates, U+FFFE/FFFF.
inline bool yaml_printable(char32_t cp) {
  return cp == 0x09 || cp == 0x0A || cp == 0x0D || (cp >= 0x20 && cp <= 0x7E) || cp == 0x85 ||
         (cp >= 0xA0 && cp <= 0xD7FF) || (cp >= 0xE000 && cp <= 0xFFFD) || (cp >= 0x10000 && cp <= 0x10FFFF);
}

}  // namespace cmracd::config::utf8
