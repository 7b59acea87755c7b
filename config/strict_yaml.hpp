#pragma once
// The YAML a profile may be written in, checked on yaml-cpp's event stream
// before any node tree is built. yaml-cpp itself accepts much that would run
// a loop other than the one the file seems to describe, and says nothing:
//
//   - a repeated key or section: the FIRST wins, so a correction appended at
//     the end of a profile is silently ignored;
//   - a second document (`---`): silently ignored;
//   - tags (`!!str 5`, `!foo`), anchors and aliases (`&a`, `*a`);
//   - non-scalar or empty keys, nesting without bound, bytes that are not
//     YAML text (control characters, invalid UTF-8).
//
// Each is refused here with the file, the line and the key path. What this
// pass cannot know is the schema: a quoted scalar where a number is expected
// ('0.25') is refused by YamlSection, which sees the scalar's tag.
#include <cstddef>
#include <string>

namespace cmracd::config {

// A profile is a small text; a bound keeps `--config /dev/zero` or a wrong
// file from being read without end.
inline constexpr std::size_t kMaxProfileBytes = std::size_t{1} << 20;  // 1 MiB
// A profile nests about six levels; the bound keeps a hostile file from
// driving yaml-cpp's recursive parser (and the node tree) deep.
inline constexpr int kMaxYamlNesting = 32;

struct StrictYamlSource {
  std::string file;       // for messages: a file name, or "--set key=value"
  std::string base_path;  // key path of the document's root ("" for a profile, the key for a --set value)
  bool root_must_be_mapping = true;
  bool with_lines = true;  // false for a --set value: its lines are not the file's
};

// Throws ConfigError at the first thing above; returns when `text` is one
// YAML document of plain mappings, lists and scalars.
void check_strict_yaml(const std::string& text, const StrictYamlSource& source);

}  // namespace cmracd::config
