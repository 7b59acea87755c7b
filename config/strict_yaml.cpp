#include "config/strict_yaml.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <optional>
#include <sstream>
#include <unordered_map>
#include <vector>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include "config/config_error.hpp"
#include "config/utf8.hpp"

namespace cmracd::config {

namespace {

std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

// A tag as the file wrote it: yaml-cpp expands "!!str" to "tag:yaml.org,2002:str".
std::string written_tag(const std::string& tag) {
  const std::string core = "tag:yaml.org,2002:";
  return tag.rfind(core, 0) == 0 ? "!!" + tag.substr(core.size()) : tag;
}

// The first byte sequence that is not YAML text: where (offset, line) and why.
struct BadText {
  std::size_t offset;
  std::size_t length;
  int line;
  std::string rule;
};

std::optional<BadText> first_bad_text(const std::string& text) {
  int line = 1;
  char32_t cp = 0;
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8::decode(text, i, cp);
    char what[96];
    if (n == 0) {
      std::snprintf(what, sizeof what, "byte 0x%02X is not UTF-8 text (a profile is UTF-8)",
                    static_cast<unsigned>(static_cast<unsigned char>(text[i])));
      return BadText{i, 1, line, what};
    }
    if (!utf8::yaml_printable(cp)) {
      std::snprintf(what, sizeof what,
                    "character U+%04X is not printable (YAML text has no control characters but tab and line breaks)",
                    static_cast<unsigned>(cp));
      return BadText{i, n, line, what};
    }
    if (cp == '\n') ++line;
    i += n;
  }
  return std::nullopt;
}

int count_lines(const std::string& text) {
  return 1 + static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

// Follows the event stream with a stack of open mappings and lists, so that
// every node has its key path, and refuses what StrictYamlSource forbids.
class Checker : public YAML::EventHandler {
 public:
  explicit Checker(const StrictYamlSource& source) : source_(source) {}

  int documents() const { return documents_; }
  int last_line() const { return last_line_; }
  // The key path where the parser stopped: the key being read, or the open mapping or list.
  std::string error_path() const {
    if (stack_.empty()) return source_.base_path;
    const Frame& top = stack_.back();
    if (top.mapping && top.want_key) return top.path;
    return next_path();
  }
  // The key path of the first node that started on `line`, or on the nearest line before it.
  std::string path_at_line(int line) const {
    auto it = line_paths_.upper_bound(line);
    if (it == line_paths_.begin()) return source_.base_path;
    return std::prev(it)->second;
  }

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1)
      fail(mark, source_.base_path,
           source_.root_must_be_mapping
               ? "a second YAML document starts here; a profile is one document (remove the '---' and what follows, "
                 "or merge it into the profile)"
               : "holds a second YAML document; a value is one document");
  }
  void OnDocumentEnd() override {}

  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    if (at_key()) fail(mark, stack_.back().path, "a key must be a name; this one is empty");
    value(mark, "?", anchor, false);
    if (stack_.empty() && source_.root_must_be_mapping)
      fail(mark, source_.base_path, "a profile must be a YAML mapping of sections; this document is empty");
    done();
  }

  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    fail(mark, at_key() ? stack_.back().path : next_path(),
         "aliases (*name) are not allowed in a profile: write the value out");
  }

  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                const std::string& text) override {
    if (at_key()) {
      Frame& top = stack_.back();
      record(mark, join(top.path, text));
      check_anchor_and_tag(mark, join(top.path, text), tag, anchor, true);
      if (text.empty()) fail(mark, top.path, "a key must be a name; this one is empty");
      if (!utf8::valid(text)) fail(mark, top.path, "a key must be UTF-8 text");
      const auto [it, inserted] = top.keys.emplace(text, line_of(mark));
      if (!inserted)
        fail(mark, join(top.path, text),
             "is given twice" + (it->second > 0 ? " (first at line " + std::to_string(it->second) + ")" : std::string()) +
                 ": only one of the two would take effect, so a repeated key or section is refused; give it once");
      top.key = text;
      top.want_key = false;
      return;
    }
    value(mark, tag, anchor, true);
    if (stack_.empty() && source_.root_must_be_mapping)
      fail(mark, source_.base_path, "a profile must be a YAML mapping of sections, got a single value");
    if (!utf8::valid(text)) fail(mark, next_path(), "is not UTF-8 text: yaml-cpp decodes the escapes \\N and \\_ to single bytes, and \\uD800-\\uDFFF "
                                       "are surrogates; write the character itself (or \\u0085, \\u00A0)");
    done();
  }

  void OnSequenceStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(mark, tag, anchor, false);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    open(mark, tag, anchor, true);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Frame {
    bool mapping = true;
    std::string path;
    bool want_key = true;  // mapping: the next node is a key
    std::string key;       // mapping: the key whose value comes next
    std::unordered_map<std::string, int> keys;  // mapping: every key so far, with its line
    std::size_t index = 0;                      // list: the next element's index
  };

  int line_of(const YAML::Mark& mark) {
    if (!mark.is_null()) last_line_ = mark.line + 1;
    return source_.with_lines ? last_line_ : 0;
  }

  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& path, const std::string& rule) {
    throw ConfigError(source_.file, line_of(mark), path, rule);
  }

  bool at_key() const { return !stack_.empty() && stack_.back().mapping && stack_.back().want_key; }

  // The key path of the node that comes next.
  std::string next_path() const {
    if (stack_.empty()) return source_.base_path;
    const Frame& top = stack_.back();
    if (top.mapping) return join(top.path, top.key);
    return top.path + "[" + std::to_string(top.index) + "]";
  }

  void record(const YAML::Mark& mark, const std::string& path) {
    if (!mark.is_null()) line_paths_.emplace(mark.line + 1, path);
  }

  void check_anchor_and_tag(const YAML::Mark& mark, const std::string& path, const std::string& tag,
                            YAML::anchor_t anchor, bool scalar) {
    if (anchor != YAML::NullAnchor) fail(mark, path, "anchors (&name) are not allowed in a profile: write the value out");
    // "?": no tag; "!": a quoted scalar (YAML's non-specific tag), which
    // YamlSection refuses where a number or a boolean is expected.
    const bool plain = tag == "?" || (scalar && tag == "!");
    if (!plain)
      fail(mark, path, "tags (" + written_tag(tag) + ") are not allowed in a profile: write the plain value");
  }

  // Checks shared by every value node (not a key).
  void value(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor, bool scalar) {
    record(mark, next_path());
    check_anchor_and_tag(mark, next_path(), tag, anchor, scalar);
  }

  void open(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor, bool mapping) {
    const char* what = mapping ? "a mapping" : "a list";
    if (at_key()) fail(mark, stack_.back().path, std::string("a key must be a name, not ") + what);
    value(mark, tag, anchor, false);
    if (stack_.empty() && source_.root_must_be_mapping && !mapping)
      fail(mark, source_.base_path, "a profile must be a YAML mapping of sections, got a list");
    if (static_cast<int>(stack_.size()) >= kMaxYamlNesting)
      fail(mark, next_path(), "nests deeper than " + std::to_string(kMaxYamlNesting) + " levels of mappings and lists");
    Frame f;
    f.mapping = mapping;
    f.path = next_path();
    stack_.push_back(std::move(f));
  }

  void close() {
    if (!stack_.empty()) stack_.pop_back();
    done();
  }

  // A value node is complete: its mapping wants a key again, its list the next element.
  void done() {
    if (stack_.empty()) return;
    Frame& top = stack_.back();
    if (top.mapping) top.want_key = true;
    else ++top.index;
  }

  const StrictYamlSource& source_;
  std::vector<Frame> stack_;
  std::map<int, std::string> line_paths_;
  int documents_ = 0;
  int last_line_ = 1;
};

// Runs the checker over the whole stream: every document (a second is refused).
void run(const std::string& text, Checker& checker) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  while (parser.HandleNextDocument(checker)) {
  }
}

}  // namespace

void check_strict_yaml(const std::string& text, const StrictYamlSource& source) {
  const std::optional<BadText> bad = first_bad_text(text);
  if (bad) {
    // Say which key the bad bytes sit in: follow the text with them blanked
    // out as far as it parses, and take the key path of their line.
    std::string blanked = text;
    blanked.replace(bad->offset, bad->length, bad->length, '_');
    Checker probe(source);
    try {
      run(blanked, probe);
    } catch (const std::exception&) {
      // Whatever else is wrong: the bad text comes first in the report.
    }
    throw ConfigError(source.file, source.with_lines ? bad->line : 0, probe.path_at_line(bad->line), bad->rule);
  }
  Checker checker(source);
  try {
    run(text, checker);
  } catch (const YAML::Exception& e) {
    const int line = e.mark.is_null() ? checker.last_line() : std::min(e.mark.line + 1, count_lines(text));
    throw ConfigError(source.file, source.with_lines ? line : 0, checker.error_path(), "not valid YAML: " + e.msg);
  }
  if (checker.documents() == 0 && source.root_must_be_mapping)
    throw ConfigError(source.file, source.with_lines ? 1 : 0, source.base_path,
                      "the profile is empty (a YAML mapping of sections is expected)");
}

}  // namespace cmracd::config
