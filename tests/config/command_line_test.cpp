// The command line's strict input (issue 9, item 6): every flag but --set
// once, --duration a decimal number, and checked against the ticks it gives
// at the profile's period (at least one, at most 2^53).
#include "daemon/command_line.hpp"

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace cmracd::daemon {
namespace {

CommandLine parse(std::vector<std::string> args) {
  args.insert(args.begin(), "cmracd");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  return parse_command_line(static_cast<int>(argv.size()), argv.data());
}

std::string usage_error(const std::vector<std::string>& args) {
  try {
    (void)parse(args);
  } catch (const UsageError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted";
  return "";
}

TEST(CommandLine, ASingleValuedFlagGivenTwiceIsRefused) {
  EXPECT_EQ(usage_error({"--config", "a.yaml", "--config", "b.yaml"}), "--config is given twice; give it once");
  for (const std::vector<std::string>& twice :
       {std::vector<std::string>{"--duration", "1", "--duration", "2"}, {"--log", "a.csv", "--log", "b.csv"},
        {"--summary", "a.json", "--summary", "b.json"}, {"--clock", "real", "--clock", "virtual"},
        {"--check-config", "--check-config"}}) {
    std::vector<std::string> args = {"--config", "a.yaml"};
    args.insert(args.end(), twice.begin(), twice.end());
    EXPECT_EQ(usage_error(args), twice[0] + " is given twice; give it once");
  }
  // --set is the one flag that repeats.
  const CommandLine c = parse({"--config", "a.yaml", "--set", "a=1", "--set", "b=2", "--check-config"});
  EXPECT_EQ(c.overrides, (std::vector<std::string>{"a=1", "b=2"}));
}

TEST(CommandLine, DurationIsADecimalNumberOfSeconds) {
  EXPECT_EQ(*parse({"--config", "a", "--duration", "600"}).duration_s, 600.0);
  EXPECT_EQ(*parse({"--config", "a", "--duration", "0.5"}).duration_s, 0.5);
  EXPECT_EQ(*parse({"--config", "a", "--duration", ".5"}).duration_s, 0.5);
  EXPECT_EQ(*parse({"--config", "a", "--duration", "1e3"}).duration_s, 1000.0);
  EXPECT_EQ(*parse({"--config", "a", "--duration", "2.5E-1"}).duration_s, 0.25);
  for (const char* bad : {"0x10", "inf", "nan", "-1", "+1", "0", "0.0", " 1", "1 ", "1s", "", ".", "e5", "1e", "1e+",
                          "1,5", "infinity", "0x1p3"}) {
    const std::string m = usage_error({"--config", "a", "--duration", bad});
    EXPECT_NE(m.find("--duration"), std::string::npos) << bad << ": " << m;
  }
  EXPECT_NE(usage_error({"--config", "a", "--duration", "1e999"}).find("too large"), std::string::npos);
}

TEST(CommandLine, DurationGivesAtLeastOneTickAndNoOverflow) {
  EXPECT_EQ(duration_ticks(3600, 0.25), 14400);
  EXPECT_EQ(duration_ticks(0.001, 0.001), 1);
  EXPECT_EQ(duration_ticks(0.0005, 0.001), 1);  // rounded to the nearest tick, as the run counts them
  EXPECT_EQ(duration_ticks(9007199254740.992, 0.001), kMaxRunTicks);
  try {
    (void)duration_ticks(0.0004, 0.001);
    ADD_FAILURE() << "0.0004 s at 1 ms was accepted";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "--duration 0.0004 s at loop.period_s 0.001 s rounds to 0 ticks: a run needs at least one");
  }
  try {
    (void)duration_ticks(1e16, 0.001);
    ADD_FAILURE() << "1e16 s at 1 ms was accepted";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "--duration 1e+16 s at loop.period_s 0.001 s is 1e+19 ticks, more than the "
                           "9007199254740992 (2^53) a run may have");
  }
  CommandLine none;
  EXPECT_NO_THROW(check_duration(none, 1e-5));
  CommandLine c;
  c.duration_s = 1e-6;
  EXPECT_THROW(check_duration(c, 0.25), UsageError);
}

}  // namespace
}  // namespace cmracd::daemon
