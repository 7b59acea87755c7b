// hal.socketcan: onto SocketCanDriverConfig: a full section gives the
// structs written, defaults are the documented ones, every class of error
// (unknown key, wrong type, out-of-range value, a bad id, bytes beyond the
// frame, overlapping outputs) names file, line, key path and rule, and the
// two hardware profiles load, round-trip through --check-config, and keep
// everything but hal: identical to their sim profiles.
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/profile_text.hpp"

#include "tests/support/scaling_expect.hpp"

#include "config/hal_section.hpp"
#include "config/profile.hpp"

namespace cmracd::config {
namespace {

namespace sc = hal::socketcan;

constexpr const char* kFile = "bench.yaml";

HalSelection parse(const std::string& text) { return parse_hal(YamlSection::root(YAML::Load(text), kFile).section("hal"), 1e-3); }

ConfigError parse_error(const std::string& text) {
  try {
    (void)parse(text);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError for:\n" << text;
  return ConfigError("", 0, "", "");
}

using test::line_of;  // tests/support/profile_text.hpp

// A valid section; the error tests replace one piece of it.
const std::string kModule = R"(hal:
  driver: socketcan
  socketcan:
    interface: can1
    max_frames_per_tick: 16
    inputs:
      - name: torque_nm
        scaling: {kind: load_cell_0_10v, full_scale_nm: 5000}
        stale_timeout_s: 0.005
        frame: {id: 0x181, dlc: 4, start_byte: 0, length: 2, endian: little, signed: true,
                counts_to_raw: {factor: 0.001, offset: 0}}
      - name: speed_rpm
        scaling: {raw_min: 0, raw_max: 4000, eng_min: 0, eng_max: 4000}
        frame: {id: 0x181, dlc: 4, start_byte: 2, length: 2, endian: big, counts_to_raw: {factor: 1}}
    outputs:
      - name: valve_cmd_v
        scaling: {kind: volts, min_v: 0, max_v: 10}
        safe_value: 0
        frame: {id: 0x201, dlc: 4, start_byte: 0, length: 2, counts_to_raw: {factor: 0.001}}
      - name: aux_v
        scaling: {kind: volts, min_v: -5, max_v: 5}
        safe_value: 1
        frame: {id: 0x1ABCDEF, extended: true, length: 4, signed: true, counts_to_raw: {factor: 0.01, offset: -0.5}}
)";

// kModule with the first occurrence of `from` replaced by `to`.
std::string with(const std::string& from, const std::string& to) {
  std::string t = kModule;
  const std::size_t at = t.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) t.replace(at, from.size(), to);
  return t;
}

TEST(SocketCanSection, AFullSectionGivesTheStructsWritten) {
  const HalSelection h = parse(kModule);
  EXPECT_EQ(h.driver, DriverKind::socketcan);
  const sc::SocketCanDriverConfig& c = h.socketcan;
  EXPECT_EQ(c.interface, "can1");
  EXPECT_EQ(c.max_frames_per_tick, 16);
  ASSERT_EQ(c.inputs.size(), 2u);
  EXPECT_EQ(c.inputs[0].channel.name, "torque_nm");
  EXPECT_EQ(c.inputs[0].channel.stale_timeout_s, 0.005);
  EXPECT_EQ(c.inputs[0].channel.scaling.eng_max, 5000.0);
  EXPECT_EQ(c.inputs[0].frame.id, 0x181u);  // hex in YAML
  EXPECT_EQ(c.inputs[0].frame.dlc, 4);
  EXPECT_TRUE(c.inputs[0].frame.is_signed);
  EXPECT_EQ(c.inputs[0].frame.factor, 0.001);
  EXPECT_EQ(c.inputs[1].frame.start_byte, 2);
  EXPECT_EQ(c.inputs[1].frame.endian, sc::Endian::big);
  ASSERT_EQ(c.outputs.size(), 2u);
  EXPECT_EQ(c.outputs[1].channel.safe_value, 1.0);
  EXPECT_TRUE(c.outputs[1].frame.extended);
  EXPECT_EQ(c.outputs[1].frame.id, 0x1ABCDEFu);
  EXPECT_EQ(c.outputs[1].frame.length, 4);
  EXPECT_EQ(c.outputs[1].frame.offset, -0.5);
}

TEST(SocketCanSection, DefaultsAreTheDocumentedOnes) {
  const HalSelection h = parse(
      "hal: {driver: socketcan, socketcan: {outputs: [{name: u, scaling: {kind: volts, min_v: 0, max_v: 5}, "
      "frame: {id: 0x10, length: 1, counts_to_raw: {factor: 1}}}]}}");
  const sc::SocketCanDriverConfig& c = h.socketcan;
  EXPECT_EQ(c.interface, "can0");
  EXPECT_EQ(c.max_frames_per_tick, 64);
  EXPECT_TRUE(c.inputs.empty());
  const sc::CanSignal& f = c.outputs.at(0).frame;
  EXPECT_FALSE(f.extended);
  EXPECT_EQ(f.dlc, 8);
  EXPECT_EQ(f.start_byte, 0);
  EXPECT_EQ(f.endian, sc::Endian::little);
  EXPECT_FALSE(f.is_signed);
  EXPECT_EQ(f.offset, 0.0);
  EXPECT_EQ(c.safe_state.tick_budget_s, 0.0002);
  EXPECT_EQ(c.safe_state.exit_budget_s, 0.05);
  EXPECT_EQ(c.reopen.max_attempts, 10);
  EXPECT_EQ(c.reopen.initial_backoff_s, 0.1);
  EXPECT_EQ(c.reopen.max_backoff_s, 5.0);
}

TEST(SocketCanSection, SafeStateBudgetsAndTheReopenPolicy) {
  const HalSelection h = parse(with("max_frames_per_tick: 16\n",
                                    "max_frames_per_tick: 16\n"
                                    "    safe_state: {tick_budget_s: 0.0005, exit_budget_s: 0.2}\n"
                                    "    reopen: {max_attempts: 3, initial_backoff_s: 0.25, max_backoff_s: 2}\n"));
  const sc::SocketCanDriverConfig& c = h.socketcan;
  EXPECT_EQ(c.safe_state.tick_budget_s, 0.0005);
  EXPECT_EQ(c.safe_state.exit_budget_s, 0.2);
  EXPECT_EQ(c.reopen.max_attempts, 3);
  EXPECT_EQ(c.reopen.initial_backoff_s, 0.25);
  EXPECT_EQ(c.reopen.max_backoff_s, 2.0);
  // Each key alone; the others keep their defaults.
  const HalSelection one = parse(with("max_frames_per_tick: 16\n", "max_frames_per_tick: 16\n    reopen: {max_attempts: 0}\n"));
  EXPECT_EQ(one.socketcan.reopen.max_attempts, 0);
  EXPECT_EQ(one.socketcan.reopen.initial_backoff_s, 0.1);
  EXPECT_EQ(one.socketcan.safe_state.exit_budget_s, 0.05);
}

struct Case {
  std::string from, to;    // the edit to kModule
  std::string key_path;    // where the error must be
  std::string rule;        // the rule, exactly (or its start when prefix is set)
  std::string line_needle; // the text on the error's line
  bool prefix = false;
};

void expect_case(const Case& c) {
  const std::string text = with(c.from, c.to);
  const ConfigError e = parse_error(text);
  EXPECT_EQ(e.file(), kFile);
  EXPECT_EQ(e.key_path(), c.key_path) << e.what();
  if (c.prefix)
    EXPECT_EQ(e.rule().rfind(c.rule, 0), 0u) << e.what();
  else
    EXPECT_EQ(e.rule(), c.rule) << e.what();
  EXPECT_EQ(e.line(), line_of(text, c.line_needle)) << e.what();
}

TEST(SocketCanSectionErrors, UnknownKeysAtEveryLevel) {
  expect_case({"max_frames_per_tick: 16", "max_frame_per_tick: 16", "hal.socketcan.max_frame_per_tick", "unknown key",
               "max_frame_per_tick", true});
  expect_case({"stale_timeout_s: 0.005", "stale_timeout: 0.005", "hal.socketcan.inputs[0].stale_timeout", "unknown key",
               "stale_timeout:", true});
  expect_case({"endian: little, signed: true", "endianness: little, signed: true",
               "hal.socketcan.inputs[0].frame.endianness", "unknown key", "endianness", true});
  expect_case({"counts_to_raw: {factor: 0.001, offset: 0}", "counts_to_raw: {factor: 0.001, ofset: 0}",
               "hal.socketcan.inputs[0].frame.counts_to_raw.ofset", "unknown key", "ofset", true});
}

TEST(SocketCanSectionErrors, WrongTypes) {
  expect_case({"id: 0x181, dlc: 4, start_byte: 0", "id: abc, dlc: 4, start_byte: 0", "hal.socketcan.inputs[0].frame.id",
               "must be an integer in [0, 536870911], got 'abc'", "id: abc"});
  expect_case({"signed: true", "signed: maybe", "hal.socketcan.inputs[0].frame.signed", "must be true or false, got 'maybe'",
               "signed: maybe"});
  expect_case({"endian: big", "endian: middle", "hal.socketcan.inputs[1].frame.endian",
               "must be one of little, big; got 'middle'", "endian: middle"});
  expect_case({"interface: can1", "interface: [can1]", "hal.socketcan.interface", "must be a text value, got a list",
               "interface:"});
  expect_case({"frame: {id: 0x201", "frame: 0x201\n        x: {id: 0x201", "hal.socketcan.outputs[0].frame",
               "must be a mapping of keys to values", "frame: 0x201", true});
}

TEST(SocketCanSectionErrors, ValuesOutOfTheirRange) {
  expect_case({"max_frames_per_tick: 16", "max_frames_per_tick: 0", "hal.socketcan.max_frames_per_tick",
               "must be an integer in [1, 4096], got 0", "max_frames_per_tick"});
  expect_case({"dlc: 4, start_byte: 2", "dlc: 9, start_byte: 2", "hal.socketcan.inputs[1].frame.dlc",
               "must be an integer in [1, 8], got 9", "dlc: 9"});
  expect_case({"start_byte: 2", "start_byte: 8", "hal.socketcan.inputs[1].frame.start_byte",
               "must be an integer in [0, 7], got 8", "start_byte: 8"});
  expect_case({"length: 2, endian: big", "length: 3, endian: big", "hal.socketcan.inputs[1].frame.length",
               "must be 1, 2 or 4 bytes, got 3", "length: 3"});
  expect_case({"counts_to_raw: {factor: 1}", "counts_to_raw: {factor: 0}", "hal.socketcan.inputs[1].frame.counts_to_raw.factor",
               "must not be 0", "factor: 0}"});
  expect_case({"interface: can1", "interface: a_very_long_name0", "hal.socketcan.interface",
               "must be a network interface name of 1 to 15 characters, got 'a_very_long_name0'", "interface:"});
}

TEST(SocketCanSectionErrors, BadIdentifiers) {
  // 0x800 needs 12 bits: an 11-bit id cannot carry it.
  expect_case({"id: 0x201", "id: 0x800", "hal.socketcan.outputs[0].frame.id",
               "must be <= 0x7FF for an 11-bit identifier (set extended: true for 29 bits), got 0x800", "id: 0x800"});
  expect_case({"id: 0x1ABCDEF", "id: 0x20000000", "hal.socketcan.outputs[1].frame.id",
               "must be an integer in [0, 536870911], got 536870912", "id: 0x20000000"});
  // An output on an input's id: two senders of one identifier.
  expect_case({"id: 0x201", "id: 0x181", "hal.socketcan.outputs[0].frame.id",
               "must differ from every input frame's id (a CAN id has one sender), inputs[0] uses it too", "id: 0x181, dlc: 4, start_byte: 0, length: 2, counts"});
}

TEST(SocketCanSectionErrors, BytesBeyondTheFrameAndOverlaps) {
  // Bytes 3..4 in a 4-byte frame (0..3).
  expect_case({"dlc: 4, start_byte: 2", "dlc: 4, start_byte: 3", "hal.socketcan.inputs[1].frame.start_byte",
               "start_byte + length must be <= dlc (4): bytes 3..4 are not all in the frame", "start_byte: 3"});
  // Both outputs in 0x201: aux at bytes 1..4 overlaps valve's 0..1.
  const std::string text = with("id: 0x1ABCDEF, extended: true, length: 4",
                                "id: 0x201, dlc: 4, start_byte: 1, length: 2");
  const ConfigError e = parse_error(text);
  EXPECT_EQ(e.key_path(), "hal.socketcan.outputs[1].frame.start_byte");
  EXPECT_EQ(e.rule(), "bytes 1..2 overlap outputs[0] (bytes 0..1) in the same frame");
  EXPECT_EQ(e.line(), line_of(text, "start_byte: 1"));
  // One frame, one DLC.
  const ConfigError d = parse_error(with("id: 0x181, dlc: 4, start_byte: 2", "id: 0x181, dlc: 8, start_byte: 2"));
  EXPECT_EQ(d.key_path(), "hal.socketcan.inputs[1].frame.dlc");
  EXPECT_EQ(d.rule(), "must equal the dlc of inputs[0], which shares its frame (4), got 8");
  // A default DLC is named as not in the file.
  const ConfigError n = parse_error(with("frame: {id: 0x181, dlc: 4, start_byte: 2", "frame: {id: 0x181, start_byte: 2"));
  EXPECT_EQ(n.key_path(), "hal.socketcan.inputs[1].frame.dlc");
  EXPECT_NE(n.rule().find("is not in the file"), std::string::npos) << n.rule();
}

TEST(SocketCanSectionErrors, MissingPiecesAndChannelRules) {
  expect_case({"frame: {id: 0x201, dlc: 4, start_byte: 0, length: 2, counts_to_raw: {factor: 0.001}}", "",
               "hal.socketcan.outputs[0].frame", "is required (a mapping)", "- name: valve_cmd_v"});
  expect_case({"counts_to_raw: {factor: 1}", "counts_to_raw: {offset: 1}",
               "hal.socketcan.inputs[1].frame.counts_to_raw.factor", "is required", "counts_to_raw: {offset", true});
  expect_case({"safe_value: 1", "safe_value: 7", "hal.socketcan.outputs[1].safe_value",
               "must lie in the engineering range [-5, 5], got 7", "safe_value: 7"});
  expect_case({"name: speed_rpm", "name: torque_nm", "hal.socketcan.inputs[1].name",
               "must be unique among inputs, 'torque_nm' repeats", "name: torque_nm\n        scaling: {raw_min"});
  const ConfigError e = parse_error("hal:\n  driver: socketcan\n  sim: {preset: water_brake}\n");
  EXPECT_EQ(e.key_path(), "hal.socketcan");
  EXPECT_EQ(e.rule(), "is required when driver is socketcan (a mapping)");
  EXPECT_EQ(e.line(), 1);  // an absent key: the line of its mapping's key, hal:
}

TEST(SocketCanSectionErrors, SafeStateAndReopenKeys) {
  const std::string at = "max_frames_per_tick: 16\n";
  auto plus = [&](const std::string& extra) { return at + "    " + extra + "\n"; };
  expect_case({at, plus("safe_state: {tick_budget_s: 0.2}"), "hal.socketcan.safe_state.tick_budget_s",
               "must be in [0, 0.1], got 0.2", "tick_budget_s"});
  expect_case({at, plus("safe_state: {exit_budget_s: -1}"), "hal.socketcan.safe_state.exit_budget_s",
               "must be in [0, 10], got -1", "exit_budget_s"});
  expect_case({at, plus("safe_state: {exit_budget: 1}"), "hal.socketcan.safe_state.exit_budget", "unknown key",
               "exit_budget", true});
  expect_case({at, plus("reopen: {max_attempts: -1}"), "hal.socketcan.reopen.max_attempts",
               "must be an integer in [0, 1000000], got -1", "max_attempts"});
  expect_case({at, plus("reopen: {initial_backoff_s: 0}"), "hal.socketcan.reopen.initial_backoff_s",
               "must be in (0, 3600], got 0", "initial_backoff_s"});
  expect_case({at, plus("reopen: 3"), "hal.socketcan.reopen", "must be a mapping of keys to values", "reopen: 3", true});
  // Between keys (hal's rule, at the key): the cap below the first wait.
  expect_case({at, plus("reopen: {initial_backoff_s: 1, max_backoff_s: 0.5}"), "hal.socketcan.reopen.max_backoff_s",
               "must be in [initial_backoff_s, 3600] = [1, 3600], got 0.5", "reopen:"});
}

TEST(SocketCanSection, SafeStateAndReopenRoundTripThroughCheckConfig) {
  const std::string text = with("max_frames_per_tick: 16\n",
                                "max_frames_per_tick: 16\n"
                                "    safe_state: {tick_budget_s: 0.0003, exit_budget_s: 0.125}\n"
                                "    reopen: {max_attempts: 7, initial_backoff_s: 0.05, max_backoff_s: 1.5}\n");
  const HalSelection h = parse(text);
  std::ostringstream text_again;
  write_hal(text_again, h);
  const HalSelection again = parse(text_again.str());
  EXPECT_EQ(again.socketcan.safe_state.tick_budget_s, 0.0003);
  EXPECT_EQ(again.socketcan.safe_state.exit_budget_s, 0.125);
  EXPECT_EQ(again.socketcan.reopen.max_attempts, 7);
  EXPECT_EQ(again.socketcan.reopen.initial_backoff_s, 0.05);
  EXPECT_EQ(again.socketcan.reopen.max_backoff_s, 1.5);
}

// --- The shipped hardware profiles ---------------------------------------

std::string profile_path(const std::string& name) { return std::string(CMRACD_PROFILES_DIR) + "/" + name + ".yaml"; }

void expect_same(const sc::CanSignal& a, const sc::CanSignal& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.extended, b.extended);
  EXPECT_EQ(a.dlc, b.dlc);
  EXPECT_EQ(a.start_byte, b.start_byte);
  EXPECT_EQ(a.length, b.length);
  EXPECT_EQ(a.endian, b.endian);
  EXPECT_EQ(a.is_signed, b.is_signed);
  EXPECT_EQ(a.factor, b.factor);
  EXPECT_EQ(a.offset, b.offset);
}

using test::expect_same;  // LinearScaling (tests/support/scaling_expect.hpp)

void expect_same(const sc::SocketCanDriverConfig& a, const sc::SocketCanDriverConfig& b) {
  EXPECT_EQ(a.interface, b.interface);
  EXPECT_EQ(a.max_frames_per_tick, b.max_frames_per_tick);
  EXPECT_EQ(a.safe_state.tick_budget_s, b.safe_state.tick_budget_s);
  EXPECT_EQ(a.safe_state.exit_budget_s, b.safe_state.exit_budget_s);
  EXPECT_EQ(a.reopen.max_attempts, b.reopen.max_attempts);
  EXPECT_EQ(a.reopen.initial_backoff_s, b.reopen.initial_backoff_s);
  EXPECT_EQ(a.reopen.max_backoff_s, b.reopen.max_backoff_s);
  ASSERT_EQ(a.inputs.size(), b.inputs.size());
  for (std::size_t i = 0; i < a.inputs.size(); ++i) {
    EXPECT_EQ(a.inputs[i].channel.name, b.inputs[i].channel.name);
    expect_same(a.inputs[i].channel.scaling, b.inputs[i].channel.scaling);
    EXPECT_EQ(a.inputs[i].channel.stale_timeout_s, b.inputs[i].channel.stale_timeout_s);
    expect_same(a.inputs[i].frame, b.inputs[i].frame);
  }
  ASSERT_EQ(a.outputs.size(), b.outputs.size());
  for (std::size_t i = 0; i < a.outputs.size(); ++i) {
    EXPECT_EQ(a.outputs[i].channel.name, b.outputs[i].channel.name);
    expect_same(a.outputs[i].channel.scaling, b.outputs[i].channel.scaling);
    EXPECT_EQ(a.outputs[i].channel.safe_value, b.outputs[i].channel.safe_value);
    expect_same(a.outputs[i].frame, b.outputs[i].frame);
  }
}

TEST(SocketCanProfiles, BothLoadAndRoundTripThroughCheckConfig) {
  for (const char* name : {"water_brake", "air_heater"}) {
    SCOPED_TRACE(name);
    const Profile p = load_profile(profile_path(name), {});
    EXPECT_EQ(p.name, name);
    ASSERT_EQ(p.hal.driver, DriverKind::socketcan);
    EXPECT_EQ(p.hal.socketcan.interface, "can0");
    const Profile again = parse_profile(describe(p), "resolved.yaml", {});
    ASSERT_EQ(again.hal.driver, DriverKind::socketcan);
    expect_same(again.hal.socketcan, p.hal.socketcan);
    EXPECT_EQ(describe(again).substr(describe(again).find('\n')), describe(p).substr(describe(p).find('\n')));
  }
}

TEST(SocketCanProfiles, ChannelsAreTheSimPresetsAndSafeValuesTheSafeState) {
  const Profile brake = load_profile(profile_path("water_brake"), {});
  const Profile brake_sim = load_profile(profile_path("water_brake_sim"), {});
  ASSERT_EQ(brake.hal.socketcan.inputs.size(), 1u);
  ASSERT_EQ(brake.hal.socketcan.outputs.size(), 1u);
  // The loop sees what it sees in simulation: same names, scalings, timeouts.
  EXPECT_EQ(brake.hal.socketcan.inputs[0].channel.name, brake_sim.hal.sim.measurement.name);
  expect_same(brake.hal.socketcan.inputs[0].channel.scaling, brake_sim.hal.sim.measurement.scaling);
  EXPECT_EQ(brake.hal.socketcan.inputs[0].channel.stale_timeout_s, brake_sim.hal.sim.measurement.stale_timeout_s);
  EXPECT_EQ(brake.hal.socketcan.outputs[0].channel.name, brake_sim.hal.sim.command.name);
  expect_same(brake.hal.socketcan.outputs[0].channel.scaling, brake_sim.hal.sim.command.scaling);
  EXPECT_EQ(brake.hal.socketcan.outputs[0].channel.safe_value, 0.0);  // valve closed: the brake drains
  const Profile heater = load_profile(profile_path("air_heater"), {});
  const Profile heater_sim = load_profile(profile_path("air_heater_sim"), {});
  EXPECT_EQ(heater.hal.socketcan.inputs.at(0).channel.name, heater_sim.hal.sim.measurement.name);
  expect_same(heater.hal.socketcan.inputs.at(0).channel.scaling, heater_sim.hal.sim.measurement.scaling);
  EXPECT_EQ(heater.hal.socketcan.outputs.at(0).channel.name, heater_sim.hal.sim.command.name);
  expect_same(heater.hal.socketcan.outputs.at(0).channel.scaling, heater_sim.hal.sim.command.scaling);
  EXPECT_EQ(heater.hal.socketcan.outputs.at(0).channel.safe_value, 0.0);  // no heating power
}

// The hardware profile is the sim profile with another hal: the file's
// other sections must stay copies of the sim profile's (its header says so),
// but for the supervisor's, which waits for the operator on a real bench.
TEST(SocketCanProfiles, EverythingButHalIsTheSimProfiles) {
  for (const auto& [hw, sim] : std::vector<std::pair<std::string, std::string>>{{"water_brake", "water_brake_sim"},
                                                                                {"air_heater", "air_heater_sim"}}) {
    SCOPED_TRACE(hw);
    const YAML::Node a = YAML::LoadFile(profile_path(hw));
    const YAML::Node b = YAML::LoadFile(profile_path(sim));
    std::vector<std::string> keys_a, keys_b;
    for (const auto& kv : a) keys_a.push_back(kv.first.Scalar());
    for (const auto& kv : b) keys_b.push_back(kv.first.Scalar());
    EXPECT_EQ(keys_a, keys_b);
    for (const std::string& key : keys_b) {
      if (key == "hal" || key == "profile" || key == "supervisor") continue;
      EXPECT_EQ(YAML::Dump(a[key]), YAML::Dump(b[key])) << key << " differs from " << sim << ".yaml";
    }
  }
}

}  // namespace
}  // namespace cmracd::config
