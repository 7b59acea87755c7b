#pragma once
// The driver interface of DESIGN.md ("HAL driver"), after ros2_control's
// hardware_interface lifecycle and ArduPilot's AP_HAL: configure (the
// constructor, from a plain config struct), activate(), read(t, dt),
// write(t, dt), safe_state(), deactivate().
//
// The public calls are non-virtual and shared by every driver (the NVI
// idiom): scaling, range checks, stale timeouts, status and counters are done
// here, once, the same way for the null, sim and hardware drivers. A driver
// implements four hooks that move raw values only. Everything the tick
// touches is preallocated at construction: read() and write() never
// allocate, never block, never throw. A hook must return within the tick
// (non-blocking I/O; "nothing new" is SampleState::none, not a wait).
//
// Tick order: read(t) -> (conditioning, control) -> set_output() -> write(t).
// safe_state() sends every output's safe value at once and latches: write()
// keeps sending the safe values until the next activate() re-arms the driver.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include "hal/channel.hpp"

namespace cmracd::hal {

// ok: every channel fresh and in range. degraded: some channel stale or out
// of range, none in fault. fault: some channel in fault, or the driver's
// transfer failed. inactive: the call did nothing (driver not active).
enum class HalStatus : std::uint8_t { ok, degraded, fault, inactive };

const char* to_string(HalStatus s);

struct RawSample {
  double raw = 0.0;
  SampleState state = SampleState::none;
};

struct DriverCounters {
  std::uint64_t reads = 0;
  std::uint64_t writes = 0;
  std::uint64_t transfer_failures = 0;  // a hook reported the whole transfer failed
  std::uint64_t inactive_calls = 0;     // read/write while not active
  std::uint64_t safe_state_entries = 0;
};

class HalDriver {
 public:
  virtual ~HalDriver() = default;
  HalDriver(const HalDriver&) = delete;
  HalDriver& operator=(const HalDriver&) = delete;

  // --- Lifecycle ----------------------------------------------------------
  // Opens the transfer (hook), clears the safe-state latch, and marks every
  // input unsampled (fault) until its first fresh sample.
  HalStatus activate();
  // Acquires every input, scales, checks ranges and timeouts, updates status.
  HalStatus read(double t_s, double dt_s);
  // Scales and sends every output's command (or its safe value when latched).
  HalStatus write(double t_s, double dt_s);
  // Sends the safe values now and latches them (see above). Safe to call in
  // any state; sends only while active (deactivate() already sent them).
  HalStatus safe_state();
  // safe_state(), then closes the transfer (hook).
  void deactivate();

  bool active() const { return active_; }
  bool safe_latched() const { return safe_latched_; }
  // Why the last activate() failed, for the operator ("" after a successful
  // one). Activation is not on the tick path, so a string is fine here.
  const std::string& activation_error() const { return activation_error_; }

  // --- Channels (indices resolved at configure time) ----------------------
  std::size_t input_count() const { return n_inputs_; }
  std::size_t output_count() const { return n_outputs_; }
  std::optional<std::size_t> find_input(std::string_view name) const;
  std::optional<std::size_t> find_output(std::string_view name) const;

  // An index >= count yields a reading in fault (never undefined behaviour).
  const InputReading& input(std::size_t i) const { return i < n_inputs_ ? inputs_[i] : kNoInput; }
  const ChannelCounters& input_counters(std::size_t i) const { return i < n_inputs_ ? in_counters_[i] : kNoCounters; }
  const InputChannelConfig& input_config(std::size_t i) const { return in_config_.at(i); }  // configure time

  // The command for the next write(), engineering units; false if no such channel.
  bool set_output(std::size_t i, double value) {
    if (i >= n_outputs_) return false;
    outputs_[i].commanded = value;
    commanded_[i] = true;
    return true;
  }
  const OutputRecord& output(std::size_t i) const { return i < n_outputs_ ? outputs_[i] : kNoOutput; }
  const ChannelCounters& output_counters(std::size_t i) const { return i < n_outputs_ ? out_counters_[i] : kNoCounters; }
  const OutputChannelConfig& output_config(std::size_t i) const { return out_config_.at(i); }

  const DriverCounters& counters() const { return counters_; }
  void reset_counters();

 protected:
  // Validates the channels (count, names unique and non-empty, scaling,
  // safe values in range); `field` prefixes error messages ("null_driver").
  HalDriver(std::span<const InputChannelConfig> inputs, std::span<const OutputChannelConfig> outputs,
            const std::string& field);

  // false: the device could not be opened; the driver stays inactive and
  // should say why with set_activation_error() (device, step, errno).
  virtual bool on_activate() = 0;
  virtual void on_deactivate() = 0;
  // Fill samples[i] for every input (pre-set to {NaN, none}). false: the
  // transfer as a whole failed (the tick's status is fault).
  virtual bool acquire(double t_s, double dt_s, std::span<RawSample> samples) = 0;
  // Send raw[i]; set result[i] to fresh (sent) or error (refused). false:
  // the transfer as a whole failed.
  virtual bool emit(double t_s, double dt_s, std::span<const double> raw, std::span<SampleState> result) = 0;

  // For on_activate(): the reason activation failed.
  void set_activation_error(std::string reason) { activation_error_ = std::move(reason); }

 private:
  void process_input(std::size_t i, const RawSample& s, double t_s);
  HalStatus send(double t_s, double dt_s);

  static const InputReading kNoInput;
  static const OutputRecord kNoOutput;
  static const ChannelCounters kNoCounters;

  std::size_t n_inputs_ = 0;
  std::size_t n_outputs_ = 0;
  std::array<InputChannelConfig, kMaxInputChannels> in_config_{};
  std::array<OutputChannelConfig, kMaxOutputChannels> out_config_{};
  std::array<InputReading, kMaxInputChannels> inputs_{};
  std::array<double, kMaxInputChannels> last_fresh_t_s_{};
  std::array<bool, kMaxInputChannels> ever_fresh_{};
  std::array<ChannelCounters, kMaxInputChannels> in_counters_{};
  std::array<RawSample, kMaxInputChannels> samples_{};
  std::array<OutputRecord, kMaxOutputChannels> outputs_{};
  std::array<bool, kMaxOutputChannels> commanded_{};
  std::array<ChannelCounters, kMaxOutputChannels> out_counters_{};
  std::array<double, kMaxOutputChannels> raw_out_{};
  std::array<SampleState, kMaxOutputChannels> out_result_{};
  DriverCounters counters_{};
  bool active_ = false;
  bool safe_latched_ = false;
  std::string activation_error_;
};

}  // namespace cmracd::hal
