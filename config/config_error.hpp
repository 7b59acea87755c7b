#pragma once
// A configuration error names what and where (file, line, key path) and the
// rule broken; the daemon prints it and exits with code 2 (DESIGN.md).
#include <cstdio>
#include <stdexcept>
#include <string>

namespace cmracd::config {

class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, int line, std::string key_path, std::string rule)
      : std::runtime_error(format(file, line, key_path, rule)),
        file_(std::move(file)),
        line_(line),
        key_path_(std::move(key_path)),
        rule_(std::move(rule)) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 1-based; 0 when unknown (e.g. a --set override)
  const std::string& key_path() const { return key_path_; }
  const std::string& rule() const { return rule_; }

  // A text as a message shows it: every control character (a line break,
  // NUL, a terminal escape) as \xNN, so that a message is one line that a
  // terminal prints as written, whatever a profile's keys and values hold.
  static std::string printable(const std::string& s) {
    std::string out;
    for (const char c : s) {
      const auto u = static_cast<unsigned char>(c);
      if (u < 0x20 || u == 0x7F) {
        char esc[8];
        std::snprintf(esc, sizeof esc, "\\x%02X", static_cast<unsigned>(u));
        out += esc;
      } else {
        out += c;
      }
    }
    return out;
  }

 private:
  static std::string format(const std::string& file, int line, const std::string& key_path, const std::string& rule) {
    // Appended piecewise: GCC 12's -Wrestrict misfires on the chained operator+ at -O3.
    std::string m = file.empty() ? std::string("<config>") : printable(file);
    if (line > 0) m.append(":").append(std::to_string(line));
    m.append(": ").append(key_path.empty() ? std::string("(top level)") : printable(key_path)).append(": ").append(printable(rule));
    return m;
  }

  std::string file_;
  int line_;
  std::string key_path_;
  std::string rule_;
};

}  // namespace cmracd::config
