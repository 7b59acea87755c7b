// config/key_table.hpp: one declaration reads a key, writes it back and
// documents it; config/doc_tables.hpp puts the tables into the docs.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "config/config_error.hpp"
#include "config/doc_tables.hpp"
#include "config/exact_numbers.hpp"
#include "config/key_table.hpp"

namespace cmracd::config {
namespace {

struct Inner {
  bool on = false;
};
struct Settings {
  double period_s = 0.5;
  double limit = std::numeric_limits<double>::infinity();
  int count = 3;
  std::string name;
  Inner inner;
};

KeyTable<Settings> table() {
  KeyTable<Inner> inner;
  inner.boolean("on", &Inner::on, "switch");
  KeyTable<Settings> t;
  t.number("period_s", &Settings::period_s, Range::positive(), "s", "the period", Presence::required);
  t.number("limit", &Settings::limit, Range::positive(), "V/s", "a limit").default_shown_as("no limit");
  t.integer("count", &Settings::count, 1, 10, "", "how many").default_means("three");
  t.text("name", &Settings::name, "a channel", "its name");
  t.section("inner", &Settings::inner, inner);
  return t;
}

YamlSection section_of(const std::string& text) { return YamlSection(YAML::Load(text), "f.yaml", "s"); }

TEST(KeyTable, ReadsWhatIsGivenAndKeepsTheStructsDefaultsForTheRest) {
  Settings s;
  table().read(section_of("period_s: 0.25\ninner: {on: true}\n"), s);
  EXPECT_DOUBLE_EQ(s.period_s, 0.25);
  EXPECT_TRUE(std::isinf(s.limit));
  EXPECT_EQ(s.count, 3);
  EXPECT_TRUE(s.inner.on);
}

TEST(KeyTable, RefusesWhatBreaksARuleAtItsKeyAndUnknownKeys) {
  const auto error_of = [](const std::string& text) {
    Settings s;
    try {
      table().read(section_of(text), s);
    } catch (const ConfigError& e) {
      return e.key_path() + " | " + e.rule();
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("count: 3\n").find("s.period_s"), std::string::npos);  // required
  EXPECT_NE(error_of("period_s: -1\n").find("s.period_s | must be > 0"), std::string::npos);
  EXPECT_NE(error_of("period_s: 1\ncount: 11\n").find("s.count"), std::string::npos);
  EXPECT_NE(error_of("period_s: 1\nname: ''\n").find("must not be empty (a channel)"), std::string::npos);
  EXPECT_NE(error_of("period_s: 1\ncuont: 2\n").find("s.cuont"), std::string::npos);
  EXPECT_NE(error_of("period_s: 1\ninner: {of: true}\n").find("s.inner.of"), std::string::npos);
}

TEST(KeyTable, WritesWhatReadsBackToTheSameValues) {
  Settings s;
  s.period_s = 0.1;
  s.count = 7;
  s.name = "valve";
  s.inner.on = true;
  std::ostringstream os;
  table().write(os, s, 0);
  EXPECT_EQ(os.str(), "period_s: 0.1\ncount: 7\nname: \"valve\"\ninner:\n  on: true\n");  // limit: unbounded, left out
  Settings back;
  table().read(section_of(os.str()), back);
  EXPECT_DOUBLE_EQ(back.period_s, 0.1);
  EXPECT_EQ(back.count, 7);
  EXPECT_EQ(back.name, "valve");
  EXPECT_TRUE(back.inner.on);
}

TEST(KeyTable, DocumentsEachKeyWithItsDefaultFromTheStruct) {
  const std::string md = markdown_table(table().rows());
  EXPECT_NE(md.find("| `period_s` | number | s | required | > 0 | the period |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `limit` | number | V/s | no limit | > 0 | a limit |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `count` | integer | — | 3 (three) | 1 .. 10 | how many |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `name` | text | — | none | a channel | its name |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `inner.on` | boolean | — | false |  | switch |"), std::string::npos) << md;
}

// The forms the hal: section needs: a preset underneath, a word that lifts
// a limit, keys of one kind only, a rule of one value, lists that replace.
enum class Shape { round, square };
struct Item {
  double at = std::numeric_limits<double>::quiet_NaN();
};
struct Bench {
  Shape shape = Shape::round;
  double radius = 1.0;
  double side = 1.0;
  double limit = std::numeric_limits<double>::infinity();
  int teeth = 2;
  std::vector<Item> items;
};

KeyTable<Bench> bench_table() {
  KeyTable<Item> item;
  item.number("at", &Item::at, Range::any(), "s", "when");
  KeyTable<Bench> t;
  t.choice("shape", &Bench::shape, {{"round", Shape::round}, {"square", Shape::square}}, "the shape",
           Presence::unless_preset);
  t.number("radius", &Bench::radius, Range::positive(), "m", "radius", Presence::unless_preset)
      .applies_if([](const Bench& b) { return b.shape == Shape::round; });
  t.number("side", &Bench::side, Range::positive(), "m", "side", Presence::unless_preset)
      .applies_if([](const Bench& b) { return b.shape == Shape::square; });
  t.bound("limit", &Bench::limit, Range::positive(), std::numeric_limits<double>::infinity(), "m/s", "a limit");
  t.integer("teeth", &Bench::teeth, 1, 9, "", "teeth").rule([](const Bench& b) {
    return b.teeth % 2 ? "must be even, got " + std::to_string(b.teeth) : std::string();
  });
  t.list("items", &Bench::items, item, 2, "items");
  return t;
}

std::string error_reading(const std::string& text, Over over) {
  Bench b;
  try {
    bench_table().read(section_of(text), b, over);
  } catch (const ConfigError& e) {
    return e.key_path() + " | " + e.rule();
  }
  return "no error";
}

TEST(KeyTable, OverAPresetEveryKeyIsOptionalWithoutOneTheMarkedAreRequired) {
  Bench preset;
  preset.radius = 4.0;
  preset.items = {Item{1.0}};
  Bench b = preset;
  bench_table().read(section_of("teeth: 4\n"), b, Over::preset);
  EXPECT_EQ(b.radius, 4.0);
  EXPECT_EQ(b.teeth, 4);
  ASSERT_EQ(b.items.size(), 1u);  // an absent list keeps the preset's
  bench_table().read(section_of("items: [{at: 5}, {at: 6}]\n"), b, Over::preset);
  ASSERT_EQ(b.items.size(), 2u);  // a given list replaces it whole
  EXPECT_EQ(b.items[0].at, 5.0);
  EXPECT_EQ(error_reading("teeth: 4\n", Over::defaults), "s.shape | is required");
  EXPECT_NE(error_reading("shape: round\n", Over::defaults).find("s.radius | is required"), std::string::npos);
  EXPECT_EQ(error_reading("shape: round\nradius: 2\n", Over::defaults), "no error");
}

TEST(KeyTable, KeysOfAnotherKindAreUnknownAndRulesAndWordsAreKept) {
  EXPECT_NE(error_reading("shape: round\nradius: 1\nside: 2\n", Over::defaults).find("s.side | unknown key"),
            std::string::npos);
  EXPECT_EQ(error_reading("shape: round\nradius: 1\nteeth: 3\n", Over::defaults), "s.teeth | must be even, got 3");
  EXPECT_EQ(error_reading("shape: round\nradius: 1\nlimit: -1\n", Over::defaults),
            "s.limit | must be > 0, got -1 (or none: no limit)");
  EXPECT_EQ(error_reading("shape: round\nradius: 1\nitems: [{}, {}, {}]\n", Over::defaults),
            "s.items | at most 2 items, got 3");
  Bench b;
  bench_table().read(section_of("shape: square\nside: 3\nlimit: 2\n"), b);
  EXPECT_EQ(b.side, 3.0);
  EXPECT_EQ(b.limit, 2.0);
  bench_table().read(section_of("limit: none\n"), b, Over::preset);
  EXPECT_TRUE(std::isinf(b.limit));
}

TEST(KeyTable, WritesOnlyTheKindsKeysLiftedLimitsAsNoneAndEmptyEntriesAsMappings) {
  Bench b;
  b.shape = Shape::square;
  b.side = 2.5;
  b.items = {Item{}, Item{7.0}};  // the first writes no key of its own
  std::ostringstream os;
  use_exact_numbers(os);
  bench_table().write(os, b, 0);
  EXPECT_EQ(os.str(), "shape: square\nside: 2.5\nlimit: none\nteeth: 2\nitems:\n  - {}\n  - at: 7\n");
  Bench back;
  bench_table().read(section_of(os.str()), back);
  EXPECT_EQ(back.side, 2.5);
  EXPECT_TRUE(std::isinf(back.limit));
  ASSERT_EQ(back.items.size(), 2u);
  EXPECT_TRUE(std::isnan(back.items[0].at));
  EXPECT_EQ(back.items[1].at, 7.0);
  b.items.clear();
  std::ostringstream empty;
  bench_table().write(empty, b, 0);
  EXPECT_NE(empty.str().find("items: []\n"), std::string::npos) << empty.str();
}

TEST(DocTables, AStaleTableIsRewrittenAndAnUnknownOneRefused) {
  const std::string stale = "text\n<!-- keys: log (generated) -->\n| old |\n<!-- end keys -->\nmore\n";
  std::vector<std::string> found;
  const std::string fresh = with_generated_tables(stale, found);
  EXPECT_NE(fresh, stale);
  EXPECT_EQ(found, std::vector<std::string>{"log"});
  EXPECT_NE(fresh.find("| `decimation` | integer |"), std::string::npos) << fresh;
  EXPECT_NE(fresh.find("<!-- end keys -->\nmore\n"), std::string::npos) << fresh;
  std::vector<std::string> again;
  EXPECT_EQ(with_generated_tables(fresh, again), fresh);  // generated once, stable
  EXPECT_THROW(with_generated_tables("<!-- keys: nosuch -->\n<!-- end keys -->\n", found), std::invalid_argument);
  EXPECT_THROW(with_generated_tables("<!-- keys: log -->\n| unterminated |\n", found), std::invalid_argument);
}

}  // namespace
}  // namespace cmracd::config
