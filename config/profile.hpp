#pragma once
// A cmracd profile: the whole configuration of one run, loaded from YAML,
// validated, and given to the daemon as plain typed structs. Names (channel
// names) are resolved to indices by the daemon at configure time; the tick
// never sees a string. Every key is documented in docs/configuration.md.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "config/controller_spec.hpp"
#include "config/hal_section.hpp"
#include "config/supervisor_section.hpp"
#include "control/common/output_chain.hpp"
#include "control/common/prefilter.hpp"
#include "control/common/reference_program.hpp"

namespace cmracd::config {

struct LogSettings {
  int decimation = 1;            // write every n-th tick
  std::size_t ring_capacity = 1 << 16;  // telemetry records buffered between tick and writer
};

// How the real-clock loop asks the kernel for determinism (loop.realtime).
// Applied to the loop thread only, on the real clock only; a request the
// kernel refuses stops the run with the reason (it never runs silently
// without what the profile asked for).
struct RealtimeSettings {
  int priority = 0;          // SCHED_FIFO priority 1..99; 0 = the normal scheduler
  bool lock_memory = false;  // mlockall(MCL_CURRENT | MCL_FUTURE): no page faults in the loop
  int cpu = -1;              // pin the loop thread to this CPU; -1 = no pinning
  // Held in /dev/cpu_dma_latency for the run (the PM QoS request cyclictest
  // makes): keeps the CPUs out of deep idle states whose exit latency would
  // show up as wake-up jitter. -1 = leave the kernel's default.
  int cpu_dma_latency_us = -1;
};

struct SummarySettings {
  double warmup_s = 0.0;
  double settling_band = 0.02;
};

// Where a key's value came from: the file and its line, or the --set that
// gave it ("--set key.path=value", line 0).
struct KeyOrigin {
  std::string file;
  int line = 0;
};

struct Profile {
  std::string name;
  std::string file;  // where it was loaded from
  double period_s = 1.0;
  std::string measured_channel;  // HAL input the controller closes the loop on
  std::string actuator_channel;  // HAL output it drives
  std::string speed_channel;     // optional: HAL input for the propeller law
  RealtimeSettings realtime;
  HalSelection hal;
  control::ReferenceProgramConfig program;
  control::PrefilterConfig prefilter;
  ControllerSpec controller;
  control::OutputChainConfig output;
  SupervisorSection supervisor;  // supervisor: (defaults when absent) and its fallback controller
  LogSettings log;
  SummarySettings summary;
  // Where every key of the profile was given ("loop.measured_channel",
  // "hal.sim.faults[0].kind"), for the checks made after loading, against
  // the driver: their messages name a line too (fail_at).
  std::map<std::string, KeyOrigin> origins;
};

// A ConfigError for `key_path`, a key of p checked after loading: at the
// line or the --set p.origins has for it, or for the nearest mapping above
// it (a key left to its default), else at the file's first line.
[[noreturn]] void fail_at(const Profile& p, const std::string& key_path, const std::string& rule);

// A check made once a profile is loaded, which may throw ConfigError: the
// daemon's configure-time checks (channels against the driver), given to
// load_profile so that their errors are attributed to a --set as the
// loader's own are.
using ProfileCheck = std::function<void(const Profile&)>;

// Reads and validates FILE (a regular file of at most 1 MiB) with the
// overrides ("key.path=value") applied first, then runs `check` on it.
// Throws ConfigError (file, line, key path, rule) on any problem, naming the
// --set whose value broke a rule (its own key's or another's); returns only
// a complete, valid profile.
Profile load_profile(const std::string& file, const std::vector<std::string>& overrides,
                     const ProfileCheck& check = {});

// The same from a YAML text (tests; `file` is used in messages).
Profile parse_profile(const std::string& yaml_text, const std::string& file, const std::vector<std::string>& overrides,
                      const ProfileCheck& check = {});

// The resolved profile as YAML, for --check-config: a profile that loads
// again (every text quoted and escaped, every number in a form that reads
// back to the same double) and runs the same loop.
std::string describe(const Profile& p);

}  // namespace cmracd::config
