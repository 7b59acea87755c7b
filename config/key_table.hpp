#pragma once
// One declaration per profile key (issue 11): its name, the struct field it
// fills, its rule, unit and one-line meaning. The default is not written
// here: it is the field's value in a default-constructed struct, so the C++
// states it once. The same declaration
//   reads the key         read(section, value): checked, then finish() refuses unknown keys;
//   writes it back        write(os, value, indent): the --check-config form, exact numbers;
//   documents it          rows(): the tables of docs/configuration*.md, which
//                         cmracd-config-docs prints and tests/config/docs_tables_test.cpp
//                         compares with the docs.
// Rules between keys (max > min) stay with the code that reads the table.
//
//   KeyTable<SummarySettings> t;
//   t.number("warmup_s", &SummarySettings::warmup_s, Range::non_negative(), "s",
//            "RMS, IAE and max |e_c| ignore the ticks before this");
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "config/exact_numbers.hpp"
#include "config/quoted_text.hpp"
#include "config/yaml_list.hpp"
#include "config/yaml_section.hpp"

namespace cmracd::config {

// One row of a generated docs table.
struct KeyRow {
  std::string key;      // dotted below the table's section, e.g. "realtime.priority"
  std::string type;     // number, integer, boolean, text
  std::string unit;     // "s", "—" when it has none
  std::string fallback; // the default as the docs show it, or "required"
  std::string allowed;  // the rule, as the docs show it
  std::string meaning;
};

// `unless_preset`: required when the mapping is read without a preset's
// values under it (hal.sim without `preset:`, a SocketCAN channel), optional
// over them (read(section, value, Over::preset)).
enum class Presence { optional, required, unless_preset };

// How a docs table shows the mappings and lists below its keys: each key
// of them on its own row ("safe_state.tick_budget_s"), or one row for the
// mapping or list, documented in a table of its own.
enum class Rows { expanded, lists_collapsed, collapsed };

// What the value a table reads into holds before the read: the struct's
// defaults, or a preset's values (a bench of hal/sim/bench_presets.hpp).
enum class Over { defaults, preset };

template <class S>
class KeyTable {
 public:
  // A finite number within `rule`.
  KeyTable& number(std::string name, double S::*field, Range rule, std::string unit, std::string meaning,
                   Presence presence = Presence::optional) {
    Key k = make(std::move(name), "number", std::move(unit), std::move(meaning), presence);
    k.allowed = allowed_text(rule);
    const std::string key = k.name;
    k.read = [=](const YamlSection& s, S& v, Over over) {
      v.*field = needed(presence, over) ? s.number(key, rule) : s.number_or(key, v.*field, rule);
    };
    k.write = [=](std::ostream& os, const S& v) { os << v.*field; };
    k.is_set = [=](const S& v) { return std::isfinite(v.*field); };
    k.fallback = [=](const S& v) { return shown(v.*field); };
    k.default_text_applies = [=](const S& v) { return !std::isfinite(v.*field); };
    keys_.push_back(std::move(k));
    return *this;
  }

  // A number within `rule`, or the word `none`: `unbounded` (±inf), a lifted limit.
  KeyTable& bound(std::string name, double S::*field, Range rule, double unbounded, std::string unit,
                  std::string meaning) {
    Key k = make(std::move(name), "number or `none`", std::move(unit), std::move(meaning), Presence::optional);
    k.allowed = allowed_text(rule);
    const std::string key = k.name;
    k.read = [=](const YamlSection& s, S& v, Over) {
      if (!s.has(key)) return (void)s.number_or(key, 0.0, rule);  // known here (finish()'s list)
      if (is_word(s, key, "none")) return (void)(v.*field = unbounded);
      try {
        v.*field = s.number(key, rule);
      } catch (const ConfigError& e) {
        throw ConfigError(e.file(), e.line(), e.key_path(), e.rule() + " (or none: no limit)");
      }
    };
    k.write = [=](std::ostream& os, const S& v) {
      if (std::isinf(v.*field)) os << "none";
      else os << v.*field;
    };
    k.fallback = [=](const S& v) { return std::isinf(v.*field) ? std::string("`none`") : shown(v.*field); };
    keys_.push_back(std::move(k));
    return *this;
  }

  // A list of [min_count, max_count] finite numbers, written on one line;
  // a list given replaces the whole of the one before (a preset's).
  KeyTable& numbers(std::string name, std::vector<double> S::*field, std::size_t min_count, std::size_t max_count,
                    std::string unit, std::string meaning, Presence presence = Presence::optional) {
    Key k = make(std::move(name), "list of numbers", std::move(unit), std::move(meaning), presence);
    k.allowed = std::to_string(min_count) + " .. " + std::to_string(max_count) + " finite numbers";
    const std::string key = k.name;
    k.read = [=](const YamlSection& s, S& v, Over over) {
      if (needed(presence, over)) v.*field = s.numbers(key, min_count, max_count);
      else if (auto given = s.numbers_if(key, min_count, max_count)) v.*field = std::move(*given);
    };
    k.write = [=](std::ostream& os, const S& v) { os << list_text(v.*field); };
    k.fallback = [=](const S& v) { return "`" + list_text(v.*field) + "`"; };
    keys_.push_back(std::move(k));
    return *this;
  }

  // A fixed-size (Eigen) vector: exactly V::RowsAtCompileTime finite numbers.
  template <class V>
  KeyTable& vector(std::string name, V S::*field, std::string unit, std::string meaning,
                   Presence presence = Presence::optional) {
    constexpr std::size_t n = static_cast<std::size_t>(V::RowsAtCompileTime);
    Key k = make(std::move(name), "list of " + std::to_string(n) + " numbers", std::move(unit), std::move(meaning),
                 presence);
    k.allowed = "finite";
    const std::string key = k.name;
    k.read = [=](const YamlSection& s, S& v, Over over) {
      if (!needed(presence, over) && !s.has(key)) return (void)s.numbers_if(key, n, n);  // known here
      const std::vector<double> given = s.numbers(key, n, n);
      for (std::size_t i = 0; i < n; ++i) (v.*field)(static_cast<Eigen::Index>(i)) = given[i];
    };
    k.write = [=](std::ostream& os, const S& v) { os << yaml_list(v.*field); };
    k.fallback = [=](const S& v) {
      std::ostringstream os;
      use_exact_numbers(os);
      os << "`" << yaml_list(v.*field) << "`";
      return os.str();
    };
    keys_.push_back(std::move(k));
    return *this;
  }

  // An integer in [min, max], stored in any integral field.
  template <class Int>
  KeyTable& integer(std::string name, Int S::*field, long min, long max, std::string unit, std::string meaning,
                    Presence presence = Presence::optional) {
    Key k = make(std::move(name), "integer", std::move(unit), std::move(meaning), presence);
    k.allowed = integer_text(min) + " .. " + integer_text(max);
    const std::string key = k.name;
    k.read = [=](const YamlSection& s, S& v, Over over) {
      v.*field = static_cast<Int>(needed(presence, over) ? s.integer(key, min, max)
                                                        : s.integer_or(key, static_cast<long>(v.*field), min, max));
    };
    k.write = [=](std::ostream& os, const S& v) { os << static_cast<long>(v.*field); };  // a uint8_t is no char
    k.fallback = [=](const S& v) { return integer_text(static_cast<long>(v.*field)); };
    keys_.push_back(std::move(k));
    return *this;
  }

  KeyTable& boolean(std::string name, bool S::*field, std::string meaning) {
    Key k = make(std::move(name), "boolean", "", std::move(meaning), Presence::optional);
    const std::string key = k.name;
    k.read = [=](const YamlSection& s, S& v, Over) { v.*field = s.boolean_or(key, v.*field); };
    k.write = [=](std::ostream& os, const S& v) { os << (v.*field ? "true" : "false"); };
    k.fallback = [=](const S& v) { return std::string(v.*field ? "true" : "false"); };
    keys_.push_back(std::move(k));
    return *this;
  }

  // A non-empty text (an empty one would read as "none" where "none" is the default).
  KeyTable& text(std::string name, std::string S::*field, std::string allowed, std::string meaning,
                 Presence presence = Presence::optional) {
    Key k = make(std::move(name), "text", "", std::move(meaning), presence);
    k.allowed = allowed;
    const std::string key = k.name;
    k.read = [=](const YamlSection& s, S& v, Over over) {
      if (!needed(presence, over) && !s.has(key)) return (void)s.text_or(key, "");  // known here
      v.*field = s.text(key);
      if ((v.*field).empty()) s.fail(key, "must not be empty (" + allowed + "), got an empty text");
    };
    k.write = [=](std::ostream& os, const S& v) { os << quoted_text(v.*field); };
    k.is_set = [=](const S& v) { return !(v.*field).empty(); };
    k.fallback = [=](const S& v) { return (v.*field).empty() ? std::string("none") : v.*field; };
    keys_.push_back(std::move(k));
    return *this;
  }

  // A mapping below this one, declared by its own table (rows are prefixed "name.").
  template <class Sub>
  KeyTable& section(std::string name, Sub S::*field, const KeyTable<Sub>& sub,
                    Presence presence = Presence::optional) {
    Key k = make(std::move(name), "mapping", "", "", presence);
    const std::string key = k.name;
    k.read = [=](const YamlSection& s, S& v, Over over) {
      if (needed(presence, over)) sub.read(s.section(key), v.*field, over);
      else if (const auto child = s.section_if(key)) sub.read(*child, v.*field, over);
    };
    k.write_block = [=](std::ostream& os, const S& v, int indent) { sub.write(os, v.*field, indent); };
    k.sub_rows = [=](const S& defaults) { return sub.rows_from(defaults.*field); };
    keys_.push_back(std::move(k));
    return *this;
  }

  // The keys of `sub` in this same mapping (a block of keys several
  // mappings share, e.g. a detector's response or a channel's), filling `field`.
  template <class Sub>
  KeyTable& merge(Sub S::*field, const KeyTable<Sub>& sub) {
    Key k = make("", "", "", "", Presence::optional);
    k.read = [=](const YamlSection& s, S& v, Over over) { sub.read_keys(s, v.*field, over); };
    k.write_inline = [=](std::ostream& os, const S& v, int indent) { sub.write(os, v.*field, indent); };
    k.sub_rows = [=](const S& defaults) { return sub.rows_from(defaults.*field); };
    k.merged = true;
    keys_.push_back(std::move(k));
    return *this;
  }

  // A list of mappings, each declared by `item`, at most `max_count`; a list
  // given replaces the whole of the one before (a preset's).
  template <class Item>
  KeyTable& list(std::string name, std::vector<Item> S::*field, const KeyTable<Item>& item, std::size_t max_count,
                 std::string noun = "entries") {
    Key k = make(std::move(name), "list", "", "", Presence::optional);
    k.allowed = "≤ " + std::to_string(max_count) + " " + noun;
    const std::string key = k.name;
    k.read = [=](const YamlSection& s, S& v, Over) {
      if (!s.has(key)) return (void)s.sections(key);  // known here
      const std::vector<YamlSection> entries = s.sections(key);
      if (entries.size() > max_count)
        s.fail(key, "at most " + std::to_string(max_count) + " " + noun + ", got " + std::to_string(entries.size()));
      (v.*field).clear();
      for (const YamlSection& e : entries) {
        Item one{};
        item.read(e, one, Over::defaults);
        (v.*field).push_back(std::move(one));
      }
    };
    k.write = [=](std::ostream& os, const S&) { os << "[]"; };  // an empty list (write() picks)
    k.write_block = [=](std::ostream& os, const S& v, int indent) {
      for (const Item& one : v.*field) {
        std::ostringstream entry;
        use_exact_numbers(entry);
        item.write(entry, one, indent + 2);
        std::string text = entry.str();
        if (text.empty()) text = std::string(static_cast<std::size_t>(indent + 2), ' ') + "{}\n";
        text[static_cast<std::size_t>(indent)] = '-';  // "  - key: ..." for the entry's first key
        os << text;
      }
    };
    k.block_if = [=](const S& v) { return !(v.*field).empty(); };
    k.sub_rows = [=](const S&) {
      std::vector<KeyRow> rows = item.rows_from(Item{});
      for (KeyRow& r : rows) r.key = "[]." + r.key;
      return rows;
    };
    keys_.push_back(std::move(k));
    return *this;
  }

  // One of `options` (the YAML word and the value it stands for).
  template <class E>
  KeyTable& choice(std::string name, E S::*field, std::vector<std::pair<std::string, E>> options, std::string meaning,
                   Presence presence = Presence::optional) {
    Key k = make(std::move(name), "word", "", std::move(meaning), presence);
    std::vector<std::string> words;
    for (const auto& o : options) words.push_back(o.first);
    for (const auto& w : words) k.allowed += (k.allowed.empty() ? "" : ", ") + ("`" + w + "`");
    const std::string key = k.name;
    const auto word_of = [options](E e) {
      for (const auto& o : options)
        if (o.second == e) return o.first;
      return std::string("?");
    };
    k.read = [=](const YamlSection& s, S& v, Over over) {
      const std::string w = needed(presence, over) ? s.choice(key, words) : s.choice_or(key, word_of(v.*field), words);
      for (const auto& o : options)
        if (o.first == w) v.*field = o.second;
    };
    k.write = [=](std::ostream& os, const S& v) { os << word_of(v.*field); };
    k.fallback = [=](const S& v) { return "`" + word_of(v.*field) + "`"; };
    keys_.push_back(std::move(k));
    return *this;
  }

  // A key read and written by its own code (a form with several spellings,
  // e.g. a channel scaling): `read` fills v from the section, `write` gives
  // the key's lines below it at `indent`, `rows` its docs rows.
  KeyTable& custom(std::string name, std::function<void(const YamlSection&, S&, Over)> read,
                   std::function<void(std::ostream&, const S&, int)> write, std::vector<KeyRow> rows) {
    Key k = make(std::move(name), "", "", "", Presence::optional);
    k.read = std::move(read);
    k.write_block = std::move(write);
    k.sub_rows = [rows](const S&) { return rows; };
    k.merged = true;  // the rows name their own keys
    keys_.push_back(std::move(k));
    return *this;
  }

  // A key of an earlier vocabulary: refused at its line, naming the key that
  // replaced it (YamlSection::refuse_renamed). No docs row.
  KeyTable& renamed(std::string old_key, std::string renamed_to) {
    Key k = make(old_key, "", "", "", Presence::optional);
    k.read = [=](const YamlSection& s, S&, Over) { s.refuse_renamed(old_key, renamed_to); };
    k.write_block = [](std::ostream&, const S&, int) {};
    k.sub_rows = [](const S&) { return std::vector<KeyRow>{}; };
    k.merged = true;
    keys_.push_back(std::move(k));
    return *this;
  }

  // A key that does not belong here, refused at its line with `rule` (why,
  // and what to write instead). No docs row.
  KeyTable& refused(std::string key, std::string rule) {
    Key k = make(key, "", "", "", Presence::optional);
    k.read = [=](const YamlSection& s, S&, Over) {
      if (s.has(key)) s.fail(key, rule);
    };
    k.write_block = [](std::ostream&, const S&, int) {};
    k.sub_rows = [](const S&) { return std::vector<KeyRow>{}; };
    k.merged = true;
    keys_.push_back(std::move(k));
    return *this;
  }

  // The last key: written only when `pred` holds (e.g. it names a channel).
  KeyTable& written_if(std::function<bool(const S&)> pred) {
    keys_.back().is_set = std::move(pred);
    return *this;
  }
  // The last key: read and written only when `pred` holds on what the keys
  // above it read (a plant kind's own keys); elsewhere it is an unknown key.
  KeyTable& applies_if(std::function<bool(const S&)> pred) {
    keys_.back().applies = std::move(pred);
    return *this;
  }
  // The last key: a rule of its own value beyond its range ("" when met),
  // checked where the key is written and reported at its line.
  KeyTable& rule(std::function<std::string(const S&)> check) {
    keys_.back().check = std::move(check);
    return *this;
  }
  // The last key's value as written back, where the plain form is not how a
  // profile writes it (a CAN id in hex).
  KeyTable& written_as(std::function<std::string(const S&)> text) {
    auto f = std::move(text);
    keys_.back().write = [f](std::ostream& os, const S& v) { os << f(v); };
    return *this;
  }

  // Docs only: what the default means, shown after it ("0 (normal scheduler)"),
  // or the whole default cell when the value itself says nothing ("no limit"):
  // for a number, only where the default is unset (NaN) or unbounded.
  KeyTable& default_means(std::string note) {
    keys_.back().default_note = std::move(note);
    return *this;
  }
  KeyTable& default_shown_as(std::string text) {
    keys_.back().default_text = std::move(text);
    return *this;
  }
  // Docs only: the meaning of the last key where the declaration has none
  // (a mapping or a list, shown on one row by Rows::collapsed).
  KeyTable& about(std::string meaning) {
    keys_.back().meaning = std::move(meaning);
    return *this;
  }
  // Docs only: the default cell, always (a default that depends on other keys).
  KeyTable& default_is(std::string text) {
    keys_.back().default_always = std::move(text);
    return *this;
  }
  // Docs only: the rule in words where the range alone does not say it.
  KeyTable& allowed(std::string text) {
    keys_.back().allowed = std::move(text);
    return *this;
  }

  // Every declared key from `s` into `v` (absent keys keep v's values), then
  // refuses the keys nobody declared.
  void read(const YamlSection& s, S& v, Over over = Over::defaults) const {
    read_keys(s, v, over);
    s.finish();
  }
  // The same without finish(): for a table merged into a larger mapping.
  void read_keys(const YamlSection& s, S& v, Over over = Over::defaults) const {
    for (const Key& k : keys_) {
      if (k.applies && !k.applies(v)) continue;
      k.read(s, v, over);
      if (k.check && s.has(k.name))
        if (const std::string broken = k.check(v); !broken.empty()) s.fail(k.name, broken);
    }
  }

  // "key: value" lines at `indent` spaces; an optional key without a value
  // (NaN, empty text) is left out, so that it reads back unset.
  void write(std::ostream& os, const S& v, int indent) const {
    const std::string pad(static_cast<std::size_t>(indent), ' ');
    for (const Key& k : keys_) {
      if (k.applies && !k.applies(v)) continue;
      if (k.write_inline || (k.write_block && k.merged)) {
        (k.write_inline ? k.write_inline : k.write_block)(os, v, indent);
        continue;
      }
      if (k.is_set && !k.is_set(v)) continue;
      if (k.write_block && (!k.block_if || k.block_if(v))) {
        os << pad << k.name << ":\n";
        k.write_block(os, v, indent + 2);
        continue;
      }
      os << pad << k.name << ": ";
      k.write(os, v);
      os << "\n";
    }
  }

  // The docs table's rows, defaults from a default-constructed S.
  std::vector<KeyRow> rows(Rows shown = Rows::expanded) const { return rows_from(S{}, shown); }
  // ... with the defaults of `defaults` (a section's defaults are its parent's).
  std::vector<KeyRow> rows_from(const S& defaults, Rows shown = Rows::expanded) const {
    std::vector<KeyRow> out;
    for (const Key& k : keys_) {
      const bool collapse = !k.merged && k.sub_rows &&
                            (shown == Rows::collapsed || (shown == Rows::lists_collapsed && k.type == "list"));
      if (collapse) {
        std::string fallback = k.presence == Presence::unless_preset ? "preset's; required without"
                               : k.type == "list"                    ? "`[]`"
                                                                     : "—";
        if (!k.default_always.empty()) fallback = k.default_always;
        out.push_back({k.name, k.type, "—", fallback, k.allowed.empty() ? "below" : k.allowed, k.meaning});
        continue;
      }
      if (k.sub_rows) {
        for (KeyRow r : k.sub_rows(defaults)) {
          if (!k.merged) r.key = k.name + (r.key.rfind("[]", 0) == 0 ? "" : ".") + r.key;
          out.push_back(std::move(r));
        }
        continue;
      }
      const bool text = !k.default_text.empty() && (!k.default_text_applies || k.default_text_applies(defaults));
      std::string fallback = k.presence == Presence::required ? "required" : text ? k.default_text : k.fallback(defaults);
      if (k.presence == Presence::unless_preset) fallback = "preset's; required without";
      if (!k.default_always.empty()) fallback = k.default_always;
      if (!k.default_note.empty()) fallback += " (" + k.default_note + ")";
      out.push_back({k.name, k.type, k.unit.empty() ? "—" : k.unit, fallback, k.allowed, k.meaning});
    }
    return out;
  }

 private:
  struct Key {
    std::string name, type, unit, meaning, allowed, default_note, default_text, default_always;
    Presence presence = Presence::optional;
    std::function<void(const YamlSection&, S&, Over)> read;
    std::function<void(std::ostream&, const S&)> write;
    std::function<void(std::ostream&, const S&, int)> write_block;   // a section or list below the key
    std::function<void(std::ostream&, const S&, int)> write_inline;  // merged keys
    std::function<bool(const S&)> is_set;
    std::function<bool(const S&)> block_if;  // a list: block form when not empty, else write()'s "[]"
    std::function<bool(const S&)> applies;
    std::function<std::string(const S&)> check;
    std::function<std::string(const S&)> fallback;
    std::function<std::vector<KeyRow>(const S&)> sub_rows;
    std::function<bool(const S&)> default_text_applies;  // empty: always
    bool merged = false;
  };

  static bool needed(Presence p, Over over) {
    return p == Presence::required || (p == Presence::unless_preset && over == Over::defaults);
  }
  // Whether `key` holds the plain word `word` (false for a number or a mapping).
  static bool is_word(const YamlSection& s, const std::string& key, const std::string& word) {
    try {
      return s.text(key) == word;
    } catch (const ConfigError&) {
      return false;  // not a text: the number read says what is wrong
    }
  }
  static std::string list_text(const std::vector<double>& v) {
    std::ostringstream os;
    use_exact_numbers(os);
    os << "[";
    for (std::size_t i = 0; i < v.size(); ++i) os << (i ? ", " : "") << v[i];
    os << "]";
    return os.str();
  }
  static Key make(std::string name, std::string type, std::string unit, std::string meaning, Presence p) {
    Key k;
    k.name = std::move(name);
    k.type = std::move(type);
    k.unit = std::move(unit);
    k.meaning = std::move(meaning);
    k.presence = p;
    return k;
  }
  static std::string shown(double v) {
    if (std::isinf(v)) return v > 0 ? "unbounded" : "-unbounded";
    if (std::isnan(v)) return "unset";
    std::ostringstream os;
    use_exact_numbers(os);
    os << v;
    return os.str();
  }
  static std::string integer_text(long v) { return std::to_string(v); }
  // Range::describe() without its "must be ": "> 0", "in [1e-05, 60]".
  static std::string allowed_text(const Range& r) {
    std::string d = r.describe();
    const std::string lead = "must be ";
    if (d.rfind(lead, 0) == 0) d = d.substr(lead.size());
    return d;
  }

  std::vector<Key> keys_;
};

// A docs table: "| key | type | unit | default | allowed | meaning |" and its
// rows, keys in backticks, as docs/configuration*.md hold them.
std::string markdown_table(const std::vector<KeyRow>& rows);

}  // namespace cmracd::config
