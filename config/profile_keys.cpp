#include "config/profile_keys.hpp"

namespace cmracd::config {

namespace {

KeyTable<RealtimeSettings> realtime_keys() {
  KeyTable<RealtimeSettings> t;
  t.integer("priority", &RealtimeSettings::priority, 0, 99, "",
            "SCHED_FIFO priority of the loop thread (real clock only)")
      .default_means("normal scheduler");
  t.boolean("lock_memory", &RealtimeSettings::lock_memory,
            "`mlockall(MCL_CURRENT | MCL_FUTURE)` before the loop: no page faults in it");
  t.integer("cpu", &RealtimeSettings::cpu, -1, 1023, "",
            "pin the loop thread to this CPU (isolate it with `isolcpus=` for the best jitter)")
      .default_means("no pinning");
  t.integer("cpu_dma_latency_us", &RealtimeSettings::cpu_dma_latency_us, -1, 100000, "µs",
            "PM QoS request held in `/dev/cpu_dma_latency` for the run (0: no deep idle states), as `cyclictest` "
            "does")
      .default_means("leave the kernel's");
  return t;
}

}  // namespace

const KeyTable<Profile>& loop_keys() {
  static const KeyTable<Profile> t = [] {
    KeyTable<Profile> k;
    k.number("period_s", &Profile::period_s, Range::closed(1e-5, 60.0), "s",
             "the fixed loop period (0.25 heater, 0.001 water brake)", Presence::required);
    k.text("measured_channel", &Profile::measured_channel, "an input of the driver",
           "the measurement the loop closes on", Presence::required);
    k.text("actuator_channel", &Profile::actuator_channel, "an output of the driver",
           "the actuator it drives; its `safe_value` is sent on a measurement fault", Presence::required);
    k.text("speed_channel", &Profile::speed_channel, "an input of the driver", "shaft speed for the propeller law");
    k.section("realtime", &Profile::realtime, realtime_keys());
    return k;
  }();
  return t;
}

const KeyTable<control::OutputChainConfig>& output_keys() {
  using C = control::OutputChainConfig;
  static const KeyTable<C> t = [] {
    KeyTable<C> k;
    k.number("min", &C::u_min, Range::any(), "actuator unit", "lower saturation of the command", Presence::required)
        .allowed("finite");
    k.number("max", &C::u_max, Range::any(), "actuator unit", "upper saturation of the command", Presence::required)
        .allowed("finite, > min");
    k.number("rate_limit_per_s", &C::rate_limit_per_s, Range::positive(), "actuator unit / s",
             "rate limit of the command")
        .default_shown_as("no limit");
    return k;
  }();
  return t;
}

const KeyTable<LogSettings>& log_keys() {
  static const KeyTable<LogSettings> t = [] {
    KeyTable<LogSettings> k;
    k.integer("decimation", &LogSettings::decimation, 1, 1000000, "ticks",
              "write every n-th tick (`--set log.decimation=10` gives 100 Hz at 1 kHz)");
    k.integer("ring_capacity", &LogSettings::ring_capacity, 16, 1 << 24, "records",
              "records buffered between the tick and the writer thread; on the real clock a full ring drops "
              "(counted in the summary), on the virtual clock the loop waits");
    return k;
  }();
  return t;
}

const KeyTable<SummarySettings>& summary_keys() {
  static const KeyTable<SummarySettings> t = [] {
    KeyTable<SummarySettings> k;
    k.number("warmup_s", &SummarySettings::warmup_s, Range::non_negative(), "s",
             "RMS, IAE and max |e_c| ignore the ticks before this");
    k.number("settling_band", &SummarySettings::settling_band, Range::open(0.0, 1.0), "",
             "settling band as a fraction of each step");
    return k;
  }();
  return t;
}

}  // namespace cmracd::config
