#pragma once
// The generated key tables of docs/configuration*.md, by name. In a doc a
// table sits between
//   <!-- keys: NAME (generated from config/'s declarations: bash scripts/config_docs.sh) -->
//   <!-- end keys -->
// and `cmracd-config-docs` rewrites it from the declarations (key_table.hpp);
// with --check it only compares, and ctest runs that (config.docs_tables).
#include <string>
#include <vector>

namespace cmracd::config {

struct DocTable {
  std::string name;      // e.g. "loop"
  std::string markdown;  // the table, ending in a newline
};

std::vector<DocTable> doc_tables();

// `doc` with every marked table replaced by its generated text. Throws
// std::invalid_argument naming the marker for an unknown name or an
// unterminated table; `found` receives the names it replaced.
std::string with_generated_tables(const std::string& doc, std::vector<std::string>& found);

}  // namespace cmracd::config
