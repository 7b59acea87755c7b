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
bool same_row(const KeyRow& a, const KeyRow& b) {
  return a.key == b.key && a.type == b.type && a.unit == b.unit && a.fallback == b.fallback && a.allowed == b.allowed &&
         a.meaning == b.meaning;
}
}  // namespace

std::string markdown_table(const std::vector<KeyRow>& rows) {
  std::string out = "| key | type | unit | default | allowed | meaning |\n|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const KeyRow& r = rows[i];
    // A key that several kinds share (an estimator's p0) is shown once.
    bool shown = false;
    for (std::size_t j = 0; j < i; ++j) shown = shown || same_row(rows[j], r);
    if (shown) continue;
    out += "| `" + r.key + "` | " + r.type + " | " + cell(r.unit) + " | " + cell(r.fallback) + " | " +
           cell(r.allowed) + " | " + cell(r.meaning) + " |\n";
  }
  return out;
}

}  // namespace cmracd::config
