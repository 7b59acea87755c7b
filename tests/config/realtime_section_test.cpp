// loop.realtime: parsed into RealtimeSettings, defaults off, each key range-checked
// with file, line and key path, unknown keys rejected, written back by describe().
#include <gtest/gtest.h>

#include <string>

#include "config/profile.hpp"

namespace cmracd::config {
namespace {

const std::string kProfile = R"(profile: rt
loop:
  period_s: 0.001
  measured_channel: torque_nm
  actuator_channel: valve_cmd_v
  realtime: {priority: 80, lock_memory: true, cpu: 1}
hal:
  driver: sim
  sim: {preset: water_brake_arx}
reference:
  program: {kind: constant, offset: 1000}
controller:
  type: pi
  kp: 0.01
  ki_per_s: 0.1
  reference_model: {order: 1, time_constant_s: 0.1}
output: {min: 0, max: 10}
)";

std::string with_realtime(const std::string& mapping) {
  std::string t = kProfile;
  const std::string from = "{priority: 80, lock_memory: true, cpu: 1}";
  t.replace(t.find(from), from.size(), mapping);
  return t;
}

TEST(RealtimeSection, ParsesAndIsWrittenBack) {
  const Profile p = parse_profile(kProfile, "rt.yaml", {});
  EXPECT_EQ(p.realtime.priority, 80);
  EXPECT_TRUE(p.realtime.lock_memory);
  EXPECT_EQ(p.realtime.cpu, 1);
  EXPECT_EQ(p.realtime.cpu_dma_latency_us, -1);
  EXPECT_NE(describe(p).find("  realtime:\n    priority: 80\n    lock_memory: true\n    cpu: 1\n    cpu_dma_latency_us: -1\n"),
            std::string::npos)
      << describe(p);
}

TEST(RealtimeSection, DefaultsAreTheNormalScheduler) {
  const Profile p = parse_profile(with_realtime("{}"), "rt.yaml", {});
  EXPECT_EQ(p.realtime.priority, 0);
  EXPECT_FALSE(p.realtime.lock_memory);
  EXPECT_EQ(p.realtime.cpu, -1);
}

TEST(RealtimeSection, RangesAndUnknownKeysNameTheKey) {
  struct Case {
    std::string mapping, key_path, rule_part;
  };
  for (const Case& c : {Case{"{priority: 100}", "loop.realtime.priority", "99"},
                        Case{"{priority: -1}", "loop.realtime.priority", "0"},
                        Case{"{cpu: -2}", "loop.realtime.cpu", "-1"},
                        Case{"{cpu_dma_latency_us: -5}", "loop.realtime.cpu_dma_latency_us", "-1"},
                        Case{"{lock_memory: maybe}", "loop.realtime.lock_memory", ""},
                        Case{"{prio: 80}", "loop.realtime.prio", "unknown key"}}) {
    try {
      (void)parse_profile(with_realtime(c.mapping), "rt.yaml", {});
      ADD_FAILURE() << c.mapping << " was accepted";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.file(), "rt.yaml");
      EXPECT_EQ(e.line(), 6) << e.what();
      EXPECT_EQ(e.key_path(), c.key_path) << e.what();
      EXPECT_NE(e.rule().find(c.rule_part), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace cmracd::config
