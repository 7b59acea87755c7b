#pragma once
// Scripted faults: what a bench does to a driver, at given times since the
// run started, for given durations. Input faults act on the raw sample the
// HAL receives, so they show up in the channel's status and value exactly
// as a real driver would report them (HalDriver's rules):
//   nan           the conversion yields NaN              -> status fault, value NaN
//   stuck         the sample freezes (at `value`, or at  -> status fresh: a stuck
//                 the sample of the first faulty tick     sensor looks healthy to a
//                 when value is NaN)                      driver; the supervisor's job
//   dropout       no new sample (a lost frame)           -> stale with the last value
//                                                           held, fault once older than
//                                                           the channel's stale_timeout_s
//   out_of_range  the sample reads `value` (e.g. 12 V on -> fresh, out_of_range flag,
//                 a 0-10 V input, a broken 4-20 mA loop)  value converted, not clipped
//   spike         `value` (raw) is added to the sample  -> fresh: a loose connector or
//                                                           a broken wire jumps
// Output faults act on the actuator:
//   write_error     the DAC refuses the write           -> output status fault; the
//                                                          actuator keeps the old command
//   actuator_stuck  the actuator freezes where it is    -> invisible to the driver
// Faults of the bench around the plant:
//   read_error      the whole read transfer fails       -> HalStatus::fault (hal_read)
//   estop           the e-stop input reads pressed (0)  -> needs SimDriverConfig::estop
//   stall           the first read of the fault sleeps  -> a loop stall of `value`
//                   `value` seconds (real clock only:      seconds: missed deadlines
//                   the virtual clock has no deadline)
// Overlapping input faults: dropout, then nan, then out_of_range, then stuck
// take precedence in that order. Ticks are computed as for the schedule:
// active on ticks k with start <= k < start + duration.
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace cmracd::hal::sim {

enum class FaultKind : std::uint8_t {
  nan, stuck, dropout, out_of_range, write_error, actuator_stuck, spike, read_error, estop, stall
};

const char* to_string(FaultKind k);
inline constexpr std::uint32_t fault_bit(FaultKind k) { return 1u << static_cast<unsigned>(k); }

inline constexpr std::size_t kMaxFaultEvents = 32;

struct FaultEvent {
  FaultKind kind = FaultKind::nan;
  double start_s = 0.0;
  double duration_s = std::numeric_limits<double>::infinity();  // inf: until the end
  double value = std::numeric_limits<double>::quiet_NaN();      // raw units: stuck, out_of_range, spike; stall: seconds
};

struct ActiveFaults {
  std::uint32_t mask = 0;  // fault_bit() of every active kind
  double stuck_value = std::numeric_limits<double>::quiet_NaN();
  double out_of_range_value = std::numeric_limits<double>::quiet_NaN();
  double spike_value = 0.0;
  double stall_s = 0.0;
  bool stall_starts = false;  // this tick is a stall fault's first
  bool has(FaultKind k) const { return (mask & fault_bit(k)) != 0; }
};

class FaultScript {
 public:
  FaultScript(const std::vector<FaultEvent>& events, double period_s, const std::string& field);

  // Linear in the number of events (<= 32), no allocation.
  ActiveFaults active(std::int64_t tick) const;
  std::size_t size() const { return count_; }
  std::int64_t start_tick(std::size_t i) const { return start_[i]; }
  std::int64_t end_tick(std::size_t i) const { return end_[i]; }

 private:
  std::array<FaultEvent, kMaxFaultEvents> events_{};
  std::array<std::int64_t, kMaxFaultEvents> start_{};
  std::array<std::int64_t, kMaxFaultEvents> end_{};  // exclusive
  std::size_t count_ = 0;
};

}  // namespace cmracd::hal::sim
