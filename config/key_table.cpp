#include "config/key_table.hpp"

namespace cmracd::config {

namespace {
// A table cell: '|' would end it.
std::string cell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}
}  // namespace

std::string markdown_table(const std::vector<KeyRow>& rows) {
  std::string out = "| key | type | unit | default | allowed | meaning |\n|---|---|---|---|---|---|\n";
  for (const KeyRow& r : rows)
    out += "| `" + r.key + "` | " + r.type + " | " + cell(r.unit) + " | " + cell(r.fallback) + " | " +
           cell(r.allowed) + " | " + cell(r.meaning) + " |\n";
  return out;
}

}  // namespace cmracd::config
