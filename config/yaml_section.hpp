#pragma once
// Typed, checked reading of one YAML mapping. Every read names its key; a
// missing required key, a wrong type or a value outside its rule throws a
// ConfigError carrying file, line and the full key path; finish() rejects
// keys nobody read (typos do not silently fall back to defaults). Where a
// number, an integer or a boolean is expected, the scalar must be plain:
// '0.25' (quoted) is text, and is refused, as are values that are not
// finite (.nan, .inf).
//
//   YamlSection loop = root.section("loop");
//   double period = loop.number("period_s", Range::positive());
//   loop.finish();
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "config/config_error.hpp"

namespace cmracd::config {

// A closed or open numeric interval, and how to say it in a message.
struct Range {
  double min = -1e308;
  double max = 1e308;
  bool min_open = false;
  bool max_open = false;

  static Range any() { return {}; }
  static Range positive() { return {0.0, 1e308, true, false}; }
  static Range non_negative() { return {0.0, 1e308, false, false}; }
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range open_closed(double lo, double hi) { return {lo, hi, true, false}; }
  static Range open(double lo, double hi) { return {lo, hi, true, true}; }
  bool contains(double v) const;
  std::string describe() const;  // e.g. "must be in (0, 1]"
};

class YamlSection {
 public:
  // `line`: where the section is written (its key's line); by default the node's own.
  YamlSection(YAML::Node node, std::string file, std::string path, int line = -1);

  // The root section of a parsed document.
  static YamlSection root(const YAML::Node& doc, const std::string& file);

  bool has(const std::string& key) const;
  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 1-based line of this section's key (0: made by --set)
  // 1-based line of `key` if this mapping has it, else this section's line;
  // 0 for a node that --set created (it has no line in the file).
  int key_line(const std::string& key) const;

  double number(const std::string& key, const Range& rule) const;
  double number_or(const std::string& key, double fallback, const Range& rule) const;
  long integer(const std::string& key, long min, long max) const;
  long integer_or(const std::string& key, long fallback, long min, long max) const;
  bool boolean_or(const std::string& key, bool fallback) const;
  std::string text(const std::string& key) const;
  std::string text_or(const std::string& key, const std::string& fallback) const;
  // One of `choices`; the message lists them.
  std::string choice(const std::string& key, const std::vector<std::string>& choices) const;
  std::string choice_or(const std::string& key, const std::string& fallback,
                        const std::vector<std::string>& choices) const;
  std::vector<double> numbers(const std::string& key, std::size_t min_count, std::size_t max_count) const;
  std::optional<std::vector<double>> numbers_if(const std::string& key, std::size_t min_count,
                                                std::size_t max_count) const;

  YamlSection section(const std::string& key) const;
  std::optional<YamlSection> section_if(const std::string& key) const;
  // A sequence of mappings, e.g. a list of faults.
  std::vector<YamlSection> sections(const std::string& key) const;

  // Throws for the first key in this mapping that no read above asked for.
  void finish() const;

  // A key of an earlier vocabulary: refused, naming the key that replaced it
  // (`renamed_to`, a path from this section), so that an old profile fails
  // loudly instead of half-applying.
  void refuse_renamed(const std::string& old_key, const std::string& renamed_to) const;

  // An error about this section's key (or the section itself when key is empty).
  [[noreturn]] void fail(const std::string& key, const std::string& rule) const;

 private:
  YAML::Node child(const std::string& key) const;  // marks the key used
  std::string key_path(const std::string& key) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
  int line_ = 0;
  mutable std::set<std::string> used_;
};

}  // namespace cmracd::config
