// Strict input (issue 9, item 6): what yaml-cpp would accept silently is
// refused with file, line, key path and rule -- repeated keys and sections
// (a correction appended at the end of a profile), a second document, tags,
// anchors, quoted numbers, bytes that are not YAML text, deep nesting, a file
// that is not a regular file or is too large -- a --set is blamed for what it
// breaks, and --check-config's output (describe) quotes every text, so that a
// profile name holding YAML cannot change the loop it prints.
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "config/profile.hpp"
#include "config/profile_file.hpp"
#include "config/quoted_text.hpp"
#include "config/strict_yaml.hpp"
#include "tests/support/profile_text.hpp"

namespace cmracd::config {
namespace {

using test::line_of;

constexpr const char* kFile = "heater.yaml";

// A small valid profile (the heater on the sim HAL with a PI).
const std::string kProfile = R"(profile: heater
loop:
  period_s: 0.25
  measured_channel: air_temp_degc
  actuator_channel: heater_v
hal:
  driver: sim
  sim: {preset: air_heater, seed: 1}
reference:
  program: {kind: square, offset: 35, amplitude: 5, period_s: 400}
controller:
  type: pi
  kp: 0.5
  ki_per_s: 0.02
  reference_model: {order: 1, time_constant_s: 15}
output:
  min: 0
  max: 5
log:
  decimation: 1
)";

std::string shipped(const std::string& name) {
  std::ifstream in(std::string(CMRACD_PROFILES_DIR) + "/" + name);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

ConfigError refusal(const std::string& text, const std::vector<std::string>& sets = {}, const ProfileCheck& check = {}) {
  try {
    (void)parse_profile(text, kFile, sets, check);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return ConfigError("", 0, "", "");
}

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(StrictYaml, TheBaseProfileLoads) { EXPECT_NO_THROW((void)parse_profile(kProfile, kFile, {})); }

TEST(StrictYaml, ARepeatedKeyIsRefusedAtItsSecondLine) {
  const std::string text = kProfile + "output:\n  min: 1\n";
  const ConfigError e = refusal(text);
  EXPECT_EQ(e.file(), kFile);
  EXPECT_EQ(e.line(), 21);  // the second output:
  EXPECT_EQ(e.key_path(), "output");
  EXPECT_TRUE(has(e.rule(), "is given twice (first at line 16)")) << e.what();
}

TEST(StrictYaml, ACorrectionAppendedAtTheEndOfAShippedProfileIsRefused) {
  // yaml-cpp keeps the first loop: and would run 0.25 s: the correction would be ignored.
  const std::string text = shipped("air_heater_sim.yaml");
  ASSERT_FALSE(text.empty());
  const std::string corrected = text + "\nloop:\n  period_s: 0.5\n";
  try {
    (void)parse_profile(corrected, "air_heater_sim.yaml", {});
    ADD_FAILURE() << "the appended loop: was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.line(), line_of(corrected, "\nloop:\n  period_s: 0.5") + 1);
    EXPECT_EQ(e.key_path(), "loop");
    EXPECT_EQ(std::string(e.what()).rfind("air_heater_sim.yaml:", 0), 0u) << e.what();
  }
}

TEST(StrictYaml, RepeatedKeysAnywhere) {
  // In a nested mapping, a flow mapping, a list item, and spelt with quotes.
  const auto at = [](const std::string& from, const std::string& to) {
    std::string t = kProfile;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  struct Case {
    std::string text, key, line_needle;
  };
  const std::vector<Case> cases = {
      {at("  kp: 0.5\n", "  kp: 0.5\n  kp: 0.6\n"), "controller.kp", "kp: 0.6"},
      {at("seed: 1}", "seed: 1, seed: 2}"), "hal.sim.seed", "sim: {preset"},
      {at("  ki_per_s: 0.02\n", "  ki_per_s: 0.02\n  \"kp\": 0.6\n"), "controller.kp", "\"kp\""},
      {at("  sim: {preset: air_heater, seed: 1}\n",
          "  sim:\n    preset: air_heater\n    faults:\n      - {kind: nan, start_s: 1, duration_s: 1}\n"
          "      - kind: nan\n        start_s: 2\n        kind: stuck\n"),
       "hal.sim.faults[1].kind", "kind: stuck"},
  };
  for (const Case& c : cases) {
    const ConfigError e = refusal(c.text);
    EXPECT_EQ(e.key_path(), c.key) << e.what();
    EXPECT_EQ(e.line(), line_of(c.text, c.line_needle)) << e.what();
    EXPECT_TRUE(has(e.rule(), "is given twice")) << e.what();
  }
}

TEST(StrictYaml, ASecondDocumentIsRefused) {
  for (const std::string tail : {"---\nloop: {period_s: 1}\n", "...\n---\n", "---\n"}) {
    const std::string text = kProfile + tail;
    const ConfigError e = refusal(text);
    EXPECT_TRUE(has(e.rule(), "a second YAML document")) << e.what();
    EXPECT_GE(e.line(), 21) << e.what();
  }
  // One document with its start and end markers is a profile.
  EXPECT_NO_THROW((void)parse_profile("---\n" + kProfile + "...\n", kFile, {}));
}

TEST(StrictYaml, TagsAnchorsAndAliasesAreRefused) {
  const auto with = [](const std::string& value) {
    std::string t = kProfile;
    t.replace(t.find("0.25"), 4, value);
    return t;
  };
  for (const std::string tag : {"!!float 0.25", "!!str 0.25", "!foo 0.25", "!<tag:x> 0.25"}) {
    const ConfigError e = refusal(with(tag));
    EXPECT_EQ(e.key_path(), "loop.period_s") << e.what();
    EXPECT_EQ(e.line(), 3) << e.what();
    EXPECT_TRUE(has(e.rule(), "tags (")) << e.what();
  }
  EXPECT_TRUE(has(refusal(with("&p 0.25")).rule(), "anchors")) << refusal(with("&p 0.25")).what();
  const ConfigError alias = refusal(kProfile + "summary: {warmup_s: *p}\n");
  EXPECT_EQ(alias.line(), 21);
  EXPECT_EQ(alias.key_path(), "summary.warmup_s") << alias.what();
  EXPECT_TRUE(has(refusal("!!map\n" + kProfile).rule(), "tags")) << refusal("!!map\n" + kProfile).what();
}

TEST(StrictYaml, AQuotedNumberOrBooleanIsRefused) {
  const auto with = [](const std::string& from, const std::string& to) {
    std::string t = kProfile;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  ConfigError e = refusal(with("period_s: 0.25", "period_s: '0.25'"));
  EXPECT_STREQ(e.what(), "heater.yaml:3: loop.period_s: must be a number, not a quoted string, got '0.25'");
  e = refusal(with("decimation: 1", "decimation: \"1\""));
  EXPECT_EQ(e.key_path(), "log.decimation");
  EXPECT_TRUE(has(e.rule(), "must be an integer, not a quoted string")) << e.what();
  e = refusal(with("output:\n", "output:\n  rate_limit_per_s: '1'\n"));
  EXPECT_EQ(e.key_path(), "output.rate_limit_per_s");
  e = refusal(with("{order: 1, time_constant_s: 15}", "{order: 1, time_constant_s: 15}\n  tracking_time_s: ! 3"));
  EXPECT_TRUE(has(e.rule(), "not a quoted string")) << e.what();  // "!" is YAML's tag of a quoted scalar
  e = refusal(with("seed: 1}", "seed: 1, sensor: {white_sigma_raw: '0.001'}}"));
  EXPECT_EQ(e.key_path(), "hal.sim.sensor.white_sigma_raw") << e.what();
  // A list element, and a boolean.
  e = refusal(with("{kind: square, offset: 35, amplitude: 5, period_s: 400}", "{kind: staircase, period_s: 2, levels: [1, '2']}"));
  EXPECT_EQ(e.key_path(), "reference.program.levels[1]") << e.what();
  EXPECT_TRUE(has(e.rule(), "must be a finite number, not a quoted string")) << e.what();
  e = refusal(with("  actuator_channel: heater_v\n", "  actuator_channel: heater_v\n  realtime: {lock_memory: 'true'}\n"));
  EXPECT_EQ(e.key_path(), "loop.realtime.lock_memory") << e.what();
  EXPECT_TRUE(has(e.rule(), "must be true or false, not a quoted string")) << e.what();
  // Text stays text, quoted or not.
  EXPECT_EQ(parse_profile(with("profile: heater", "profile: '0.25'"), kFile, {}).name, "0.25");
}

TEST(StrictYaml, BytesThatAreNotYamlTextAreRefusedAtTheirLine) {
  for (const std::string& bad : {std::string("\xff"), std::string("\xc3"), std::string("\xed\xa0\x80"),
                                std::string(1, '\0'), std::string("\x1b[31m"), std::string("\x7f")}) {
    std::string text = kProfile;
    text.replace(text.find("  kp:"), 0, "  # " + bad + "\n");
    const ConfigError e = refusal(text);
    EXPECT_EQ(e.line(), 13) << e.what();
    EXPECT_EQ(e.key_path().rfind("controller", 0), 0u) << e.what();  // the mapping the line is in
    EXPECT_TRUE(has(e.rule(), "not UTF-8") || has(e.rule(), "not printable")) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\x1b'), std::string::npos);  // a message prints as written
  }
}

TEST(StrictYaml, DeepNestingIsRefused) {
  const ConfigError e = refusal(kProfile + "summary: {warmup_s: " + std::string(40, '[') + std::string(40, ']') + "}\n");
  EXPECT_TRUE(has(e.rule(), "nests deeper than 32 levels")) << e.what();
  EXPECT_EQ(e.line(), 21);
  // 20 000 levels are refused as fast (the parser stops at the 33rd).
  const ConfigError deep = refusal(kProfile + "x: " + std::string(20000, '[') + "\n");
  EXPECT_GT(deep.line(), 0);
}

TEST(StrictYaml, EmptyKeysAndNonScalarKeysAreRefused) {
  EXPECT_TRUE(has(refusal(kProfile + "\"\": 1\n").rule(), "empty")) << refusal(kProfile + "\"\": 1\n").what();
  EXPECT_TRUE(has(refusal(kProfile + "? [a]\n: 1\n").rule(), "not a list"));
  EXPECT_TRUE(has(refusal("").rule(), "empty"));
  EXPECT_TRUE(has(refusal("# nothing\n").rule(), "empty"));
  EXPECT_TRUE(has(refusal("[1, 2]\n").rule(), "mapping of sections"));
  EXPECT_TRUE(has(refusal("just text\n").rule(), "mapping of sections"));
}

TEST(StrictYaml, AProfileTextLargerThan1MiBIsRefused) {
  const std::string text = kProfile + "# " + std::string(kMaxProfileBytes, 'x') + "\n";
  const ConfigError e = refusal(text);
  EXPECT_TRUE(has(e.rule(), "larger than 1048576 bytes (1 MiB)")) << e.rule();
  EXPECT_EQ(e.line(), 21);
}

// ---------------------------------------------------------------- the file

class ProfileFile : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/cmracd-profile-file-XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override {
    for (const char* f : {"/fifo", "/big.yaml", "/ok.yaml"}) ::unlink((dir_ + f).c_str());
    ::rmdir(dir_.c_str());
  }
  std::string dir_;
};

ConfigError read_error(const std::string& path) {
  try {
    (void)read_profile_file(path);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << path << " was read";
  return ConfigError("", 0, "", "");
}

TEST_F(ProfileFile, OnlyARegularFileIsRead) {
  EXPECT_TRUE(has(read_error("/dev/zero").rule(), "is a character device: a profile must be a regular file"));
  EXPECT_TRUE(has(read_error(dir_).rule(), "is a directory"));
  ASSERT_EQ(::mkfifo((dir_ + "/fifo").c_str(), 0600), 0);
  EXPECT_TRUE(has(read_error(dir_ + "/fifo").rule(), "is a FIFO"));  // at once: no writer is waited for
  EXPECT_TRUE(has(read_error(dir_ + "/none.yaml").rule(), "cannot open the profile for reading: No such file"));
  std::ofstream(dir_ + "/ok.yaml") << kProfile;
  EXPECT_EQ(read_profile_file(dir_ + "/ok.yaml"), kProfile);
  EXPECT_EQ(load_profile(dir_ + "/ok.yaml", {}).name, "heater");
}

TEST_F(ProfileFile, AFileLargerThan1MiBIsRefusedBeforeItIsRead) {
  std::ofstream(dir_ + "/big.yaml") << std::string(kMaxProfileBytes + 1, '#');
  const ConfigError e = read_error(dir_ + "/big.yaml");
  EXPECT_TRUE(has(e.rule(), "larger than 1048576 bytes (1 MiB)")) << e.what();
  std::ofstream(dir_ + "/big.yaml") << "#" + std::string(kMaxProfileBytes - 2, 'x') + "\n";  // exactly 1 MiB
  EXPECT_EQ(read_profile_file(dir_ + "/big.yaml").size(), kMaxProfileBytes);
}

// ---------------------------------------------------------------- --set

TEST(SetAttribution, AnOverridesOwnKeyIsBlamedOnIt) {
  const ConfigError e = refusal(kProfile, {"loop.period_s=-1"});
  EXPECT_EQ(e.file(), "--set loop.period_s=-1");
  EXPECT_EQ(e.line(), 0);
  EXPECT_EQ(e.key_path(), "loop.period_s");
}

TEST(SetAttribution, AnOverrideThatBreaksAnotherKeysRuleIsBlamedOnIt) {
  // output.min=10 breaks output.max's rule (max > min), at the file's line of max.
  const ConfigError e = refusal(kProfile, {"log.decimation=2", "output.min=10"});
  EXPECT_EQ(e.file(), "--set output.min=10");  // not the unrelated log.decimation
  EXPECT_EQ(e.key_path(), "output.max");
  EXPECT_TRUE(has(e.rule(), "(output.max is at heater.yaml:18)")) << e.what();
  // The file's own error stays the file's, whatever the overrides.
  std::string broken = kProfile;
  broken.replace(broken.find("max: 5"), 6, "max: -5");
  const ConfigError f = refusal(broken, {"log.decimation=2"});
  EXPECT_EQ(f.file(), kFile);
  EXPECT_EQ(f.line(), 18);
}

TEST(SetAttribution, AValueIsCheckedAsStrictlyAsTheFile) {
  EXPECT_TRUE(has(refusal(kProfile, {"hal.sim={preset: air_heater, seed: 1, seed: 2}"}).rule(), "is given twice"));
  EXPECT_TRUE(has(refusal(kProfile, {"loop.period_s=!!float 1"}).rule(), "tags"));
  EXPECT_TRUE(has(refusal(kProfile, {"loop.period_s='0.5'"}).rule(), "not a quoted string"));
  EXPECT_TRUE(has(refusal(kProfile, {"loop.period_s=1\n---\n2"}).rule(), "second YAML document"));
  const ConfigError e = refusal(kProfile, {"summary={warmup_s: [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[1]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]}"});
  EXPECT_EQ(e.file().rfind("--set summary=", 0), 0u) << e.what();
}

TEST(SetAttribution, ALaterCheckIsAttributedLikeTheLoadersOwn) {
  // A check after loading (the daemon's: channels against the driver) that
  // fails because an override changed another key: blamed on that override.
  const ProfileCheck needs_seed_1 = [](const Profile& p) {
    if (p.hal.sim.seed != 1) fail_at(p, "loop.measured_channel", "the driver has no input named 'x'");
  };
  const ConfigError e = refusal(kProfile, {"log.decimation=3", "hal.sim.seed=2"}, needs_seed_1);
  EXPECT_EQ(e.file(), "--set hal.sim.seed=2") << e.what();
  EXPECT_EQ(e.key_path(), "loop.measured_channel");
  EXPECT_TRUE(has(e.rule(), "(loop.measured_channel is at heater.yaml:4)")) << e.what();
}

TEST(SetAttribution, FailAtNamesTheKeysLineOrItsOverride) {
  const Profile p = parse_profile(kProfile, kFile, {"loop.actuator_channel=valve"});
  const auto error = [&](const std::string& key) {
    try {
      fail_at(p, key, "rule");
    } catch (const ConfigError& e) {
      return e;
    }
    return ConfigError("", 0, "", "");
  };
  EXPECT_EQ(error("loop.measured_channel").line(), 4);
  EXPECT_EQ(error("loop.actuator_channel").file(), "--set loop.actuator_channel=valve");
  EXPECT_EQ(error("loop.speed_channel").line(), 2);  // not in the file: its mapping, loop:
  EXPECT_EQ(error("supervisor.watchdog.channel").line(), 1);  // no such section: the file's first line
  EXPECT_EQ(error("hal.sim.seed").line(), 8);
}

// ---------------------------------------------------------------- describe

TEST(Describe, TextsAreQuotedSoAProfileNameCannotAddKeys) {
  // A name that, written bare, would end the comment line and set the loop period.
  const Profile p = parse_profile(kProfile, kFile, {"profile=\"a\\nloop:\\n  period_s: 9 # \\\"x\\\"\""});
  ASSERT_EQ(p.name, "a\nloop:\n  period_s: 9 # \"x\"");
  const std::string d = describe(p);
  EXPECT_TRUE(has(d, "profile: \"a\\nloop:\\n  period_s: 9 # \\\"x\\\"\"\n")) << d;
  const Profile again = parse_profile(d, kFile, {});
  EXPECT_EQ(again.name, p.name);
  EXPECT_EQ(again.period_s, 0.25);
  EXPECT_EQ(describe(again), d);
}

TEST(Describe, EveryNumberLoadsAgainAndNoneIsNotFinite) {
  // Robust MRAC-1 leaves plant.gain_abs_min unset (NaN): it must not be printed.
  const Profile p = parse_profile(kProfile, kFile,
                                  {"controller={type: mrac, order: 1, form: robust, plant: {gain_abs_max: 0.2}, "
                                   "reference_model: {order: 1, time_constant_s: 30}, "
                                   "scaling: {output_min: 0, output_max: 50, input_min: 0, input_max: 5}}"});
  const std::string d = describe(p);
  for (const char* bad : {"nan", "inf"}) EXPECT_FALSE(has(d, bad)) << d;
  EXPECT_EQ(describe(parse_profile(d, kFile, {})), d);
  for (const char* name : {"air_heater_sim.yaml", "water_brake_sim.yaml", "water_brake_sim_gain_change.yaml"}) {
    const std::string shipped_d = describe(parse_profile(shipped(name), name, {}));
    for (const char* bad : {"nan", "inf"}) EXPECT_FALSE(has(shipped_d, std::string(": ") + bad)) << shipped_d;
    EXPECT_EQ(describe(parse_profile(shipped_d, name, {})), shipped_d) << name;
  }
}

TEST(QuotedText, EscapesEverythingButPrintableAscii) {
  EXPECT_EQ(quoted_text("air_heater"), "\"air_heater\"");
  EXPECT_EQ(quoted_text("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(quoted_text("a\nb\tc\r"), "\"a\\nb\\tc\\r\"");
  EXPECT_EQ(quoted_text(std::string("\0\x1b\x7f", 3)), "\"\\x00\\x1B\\x7F\"");
  EXPECT_EQ(quoted_text("\xc3\xa9\xe2\x80\xa8\xf0\x9f\x98\x80"), "\"\\u00E9\\u2028\\U0001F600\"");
  EXPECT_EQ(quoted_text("\xff"), "\"\\uFFFD\"");
  // Each reads back, through yaml-cpp, as the text it came from.
  for (const std::string& s : {std::string("# x: y\n---\n- [a, {b}]"), std::string("\xc2\x85\xc2\xa0 \xef\xbb\xbf"),
                              std::string("null"), std::string("~"), std::string(""), std::string("'\"'"),
                              std::string("\0z", 2)}) {
    const YAML::Node n = YAML::Load("k: " + quoted_text(s));
    EXPECT_EQ(n["k"].Scalar(), s) << quoted_text(s);
  }
}

// ---------------------------------------------------------------- messages

TEST(ConfigErrorText, ControlCharactersInKeysAndValuesAreShownEscaped) {
  const ConfigError e = refusal(kProfile + "\"bad\\nkey\\u001b[2J\": 1\n");
  EXPECT_EQ(e.key_path(), "bad\nkey\x1b[2J");
  EXPECT_EQ(std::string(e.what()).rfind("heater.yaml:21: bad\\x0Akey\\x1B[2J: unknown key (known here: ", 0), 0u)
      << e.what();
}

}  // namespace
}  // namespace cmracd::config
