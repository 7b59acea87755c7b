#pragma once
// A cmracd profile: the whole configuration of one run, loaded from YAML,
// validated, and given to the daemon as plain typed structs. Names (channel
// names) are resolved to indices by the daemon at configure time; the tick
// never sees a string. Every key is documented in docs/configuration.md.
#include <string>
#include <vector>

#include "config/controller_spec.hpp"
#include "config/hal_section.hpp"
#include "config/supervisor_section.hpp"
#include "control/output_chain.hpp"
#include "control/prefilter.hpp"
#include "control/reference_program.hpp"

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
};

// Reads and validates FILE with the overrides ("key.path=value") applied
// first. Throws ConfigError (file, line, key path, rule) on any problem;
// returns only a complete, valid profile.
Profile load_profile(const std::string& file, const std::vector<std::string>& overrides);

// The same from a YAML text (tests; `file` is used in messages).
Profile parse_profile(const std::string& yaml_text, const std::string& file, const std::vector<std::string>& overrides);

// The resolved profile as YAML-like text, for --check-config.
std::string describe(const Profile& p);

}  // namespace cmracd::config
