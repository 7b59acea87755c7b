// config/key_table.hpp: one declaration reads a key, writes it back and
// documents it; config/doc_tables.hpp puts the tables into the docs.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "config/config_error.hpp"
#include "config/doc_tables.hpp"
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
