#include "config/yaml_section.hpp"

#include <gtest/gtest.h>

#include "config/set_override.hpp"

namespace cmracd::config {
namespace {

// Line numbers below refer to this document (line 1 is "loop:").
const char* kDoc =
    "loop:\n"
    "  period_s: 0.25\n"
    "  name: heater\n"
    "controller:\n"
    "  gamma: -1\n"
    "  form: fancy\n"
    "  gains: [1, 2, x]\n"
    "  typo_key: 3\n";

YamlSection root() { return YamlSection::root(YAML::Load(kDoc), "air.yaml"); }

// Runs f, expects a ConfigError, and returns it.
template <class F>
ConfigError expect_error(F f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError";
  return ConfigError("", 0, "", "");
}

TEST(YamlSection, ReadsTypedValues) {
  const auto loop = root().section("loop");
  EXPECT_DOUBLE_EQ(loop.number("period_s", Range::positive()), 0.25);
  EXPECT_EQ(loop.text("name"), "heater");
  EXPECT_DOUBLE_EQ(loop.number_or("missing_s", 7.0, Range::positive()), 7.0);
  EXPECT_NO_THROW(loop.finish());
}

TEST(YamlSection, OutOfRangeNamesFileLineKeyAndRule) {
  const auto c = root().section("controller");
  const auto e = expect_error([&] { c.number("gamma", Range::open(0.0, 2.0)); });
  EXPECT_EQ(e.file(), "air.yaml");
  EXPECT_EQ(e.line(), 5);
  EXPECT_EQ(e.key_path(), "controller.gamma");
  EXPECT_EQ(e.rule(), "must be in (0, 2), got -1");
  EXPECT_STREQ(e.what(), "air.yaml:5: controller.gamma: must be in (0, 2), got -1");
}

TEST(YamlSection, WrongTypeAndBadChoice) {
  const auto c = root().section("controller");
  EXPECT_EQ(expect_error([&] { root().section("loop").number("name", Range::any()); }).rule(),
            "must be a number, got 'heater'");
  EXPECT_EQ(expect_error([&] { c.choice("form", {"seed", "robust"}); }).rule(),
            "must be one of seed, robust; got 'fancy'");
  const auto e = expect_error([&] { c.numbers("gains", 3, 3); });
  EXPECT_EQ(e.key_path(), "controller.gains[2]");
  EXPECT_EQ(e.line(), 7);
}

TEST(YamlSection, MissingRequiredKey) {
  const auto e = expect_error([&] { root().section("loop").number("rate_hz", Range::positive()); });
  EXPECT_EQ(e.key_path(), "loop.rate_hz");
  EXPECT_EQ(e.rule(), "is required (must be > 0)");
}

TEST(YamlSection, UnknownKeyIsRejectedByFinish) {
  const auto c = root().section("controller");
  (void)c.text("form");
  (void)c.has("gamma");  // asking whether a key exists does not consume it
  const auto e = expect_error([&] { c.finish(); });
  EXPECT_EQ(e.key_path(), "controller.gamma");
  EXPECT_EQ(e.line(), 5);
  EXPECT_NE(e.rule().find("unknown key"), std::string::npos);
}

TEST(SetOverride, ReplacesAndCreatesKeysAsYaml) {
  YAML::Node doc = YAML::Load(kDoc);
  apply_override(doc, parse_set_argument("loop.period_s=0.001"));
  apply_override(doc, parse_set_argument("log.decimation=10"));
  apply_override(doc, parse_set_argument("controller.gains=[4, 5]"));
  const auto r = YamlSection::root(doc, "air.yaml");
  EXPECT_DOUBLE_EQ(r.section("loop").number("period_s", Range::positive()), 0.001);
  EXPECT_EQ(r.section("log").integer("decimation", 1, 1000), 10);
  EXPECT_EQ(r.section("controller").numbers("gains", 2, 2), (std::vector<double>{4, 5}));
  // The other keys are untouched.
  EXPECT_EQ(r.section("loop").text("name"), "heater");
}

TEST(SetOverride, RejectsMalformedArguments) {
  EXPECT_EQ(expect_error([] { parse_set_argument("loop.period_s"); }).rule(), "an override must look like key.path=value");
  EXPECT_NE(expect_error([] { parse_set_argument("faults[0].t=3"); }).rule().find("list elements"), std::string::npos);
  YAML::Node doc = YAML::Load(kDoc);
  const auto e = expect_error([&] { apply_override(doc, parse_set_argument("loop.name.x=1")); });
  EXPECT_EQ(e.file(), "--set loop.name.x=1");
  EXPECT_NE(e.rule().find("'loop.name' is a value"), std::string::npos) << e.rule();
}

}  // namespace
}  // namespace cmracd::config
