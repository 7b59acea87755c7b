// cmracd-config-docs [--check] FILE.md...: writes the generated key tables
// (config/doc_tables.hpp) into the docs, or with --check exits 1 naming every
// file whose tables differ from the declarations, and every declared table
// that no file holds (or that two hold). Exit 2 on a bad marker or file.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "config/doc_tables.hpp"

namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot be read");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path + ": could not be written");
}

}  // namespace

int main(int argc, char** argv) {
  bool check = false;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--check") check = true;
    else files.push_back(a);
  }
  if (files.empty()) {
    std::cerr << "usage: cmracd-config-docs [--check] FILE.md...\n";
    return 2;
  }
  std::map<std::string, int> where;
  bool differ = false;
  try {
    for (const std::string& f : files) {
      const std::string doc = read_file(f);
      std::vector<std::string> found;
      std::string generated;
      try {
        generated = cmracd::config::with_generated_tables(doc, found);
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(f + ": " + e.what());
      }
      for (const std::string& n : found) ++where[n];
      if (generated == doc) continue;
      if (check) {
        std::cerr << f << ": its generated key tables differ from config/'s declarations "
                  << "(run bash scripts/config_docs.sh)\n";
        differ = true;
      } else {
        write_file(f, generated);
        std::cout << f << ": tables rewritten\n";
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "cmracd-config-docs: " << e.what() << "\n";
    return 2;
  }
  for (const auto& t : cmracd::config::doc_tables()) {
    const int n = where[t.name];
    if (n != 1) {
      std::cerr << "table '" << t.name << "' is in " << n << " of the files (it must be in exactly one)\n";
      differ = true;
    }
  }
  return differ ? 1 : 0;
}
