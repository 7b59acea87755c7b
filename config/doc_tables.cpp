#include "config/doc_tables.hpp"

#include <stdexcept>

#include "config/profile_keys.hpp"
#include "config/supervisor_section.hpp"

namespace cmracd::config {

namespace {
const std::string kBegin = "<!-- keys: ";
const std::string kEnd = "<!-- end keys -->";
}  // namespace

std::vector<DocTable> doc_tables() {
  return {
      {"loop", markdown_table(loop_keys().rows())},
      {"output", markdown_table(output_keys().rows())},
      {"log", markdown_table(log_keys().rows())},
      {"summary", markdown_table(summary_keys().rows())},
      {"supervisor", markdown_table(supervisor_key_rows())},
  };
}

std::string with_generated_tables(const std::string& doc, std::vector<std::string>& found) {
  const std::vector<DocTable> tables = doc_tables();
  std::string out;
  std::size_t at = 0;
  for (;;) {
    const std::size_t begin = doc.find(kBegin, at);
    if (begin == std::string::npos) break;
    const std::size_t line_end = doc.find('\n', begin);
    const std::size_t name_end = doc.find_first_of(" -", begin + kBegin.size());
    if (line_end == std::string::npos || name_end == std::string::npos || name_end > line_end)
      throw std::invalid_argument("a '" + kBegin + "' marker without a name and a line end");
    const std::string name = doc.substr(begin + kBegin.size(), name_end - begin - kBegin.size());
    const std::size_t end = doc.find(kEnd, line_end);
    if (end == std::string::npos) throw std::invalid_argument("the table '" + name + "' has no '" + kEnd + "'");
    const DocTable* table = nullptr;
    for (const DocTable& t : tables)
      if (t.name == name) table = &t;
    if (!table) throw std::invalid_argument("no declared table is named '" + name + "'");
    out += doc.substr(at, line_end + 1 - at) + table->markdown;
    found.push_back(name);
    at = end;
  }
  return out + doc.substr(at);
}

}  // namespace cmracd::config
