#pragma once
// The SocketCAN driver: a CANopen-style I/O module on a CAN bus. Inputs
// arrive as frames the module sends on its own (PDOs, cyclic or on change);
// outputs leave as frames this driver sends once per write(). Each channel
// is a CanSignal (can_signal.hpp) in one frame; several channels may share
// a frame. Scaling, ranges, stale timeouts and status are the base class's
// (hal/hal_driver.hpp); this driver moves raw values only.
//
// Tick behaviour (docs/hal.md "SocketCAN"):
//  - acquire() drains what is pending, at most max_frames_per_tick frames,
//    without waiting; the last frame of an id this tick wins. An input whose
//    frame did not come is SampleState::none (stale, then fault, by the
//    base class's stale_timeout_s). A frame too short for a signal is an
//    error sample. A receive error is a failed transfer.
//  - emit() packs every output into its frame and sends each frame once; a
//    frame that would block is not retried (never wait on the tick): its
//    outputs report error, counted.
// The descriptor comes from an injectable opener (can_open.hpp), by default
// the real CAN_RAW socket with a filter on the input ids.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hal/hal_driver.hpp"
#include "hal/socketcan/can_open.hpp"
#include "hal/socketcan/can_signal.hpp"
#include "hal/socketcan/can_transport.hpp"

namespace cmracd::hal::socketcan {

struct SocketCanInputConfig {
  InputChannelConfig channel{};
  CanSignal frame{};
};

struct SocketCanOutputConfig {
  OutputChannelConfig channel{};
  CanSignal frame{};
};

struct SocketCanDriverConfig {
  std::string interface = "can0";  // the network interface (ip link), 1..15 characters
  std::vector<SocketCanInputConfig> inputs;
  std::vector<SocketCanOutputConfig> outputs;
  // Receive budget per read(): bounds the time a burst (or a babbling node)
  // can take from the tick. What is left waits for the next tick.
  int max_frames_per_tick = 64;

  void validate() const;  // field prefix "socketcan"
};

struct SocketCanCounters {
  std::uint64_t frames_received = 0;
  std::uint64_t frames_ignored = 0;       // no input has that id (a filter lets only input ids through)
  std::uint64_t short_frames = 0;         // per signal: its frame came without its bytes (an error sample)
  std::uint64_t receive_errors = 0;       // receive failed: the tick's transfer failed
  std::uint64_t budget_exhausted = 0;     // reads that stopped at max_frames_per_tick with frames possibly left
  std::uint64_t frames_sent = 0;
  std::uint64_t send_would_block = 0;     // a frame not sent because the queue was full
  std::uint64_t send_errors = 0;
  std::uint64_t encode_clamps = 0;        // an output's counts clamped to its integer's range
};

class SocketCanDriver final : public HalDriver {
 public:
  // Validates (throws hal::ConfigurationError naming the field); opens
  // nothing: activate() calls `opener` (empty: the real CAN_RAW path).
  explicit SocketCanDriver(const SocketCanDriverConfig& config, CanOpener opener = {});
  ~SocketCanDriver() override;

  const SocketCanCounters& can_counters() const { return can_counters_; }
  const SocketCanDriverConfig& config() const { return config_; }
  // The CAN_RAW_FILTER the real opener sets: one exact-match entry per distinct input id.
  const std::vector<can_filter>& filter() const { return filter_; }

 private:
  bool on_activate() override;
  void on_deactivate() override;
  bool acquire(double t_s, double dt_s, std::span<RawSample> samples) override;
  bool emit(double t_s, double dt_s, std::span<const double> raw, std::span<SampleState> result) override;

  SocketCanDriverConfig config_;
  CanOpener opener_;
  std::vector<can_filter> filter_;
  CanTransport transport_;
  SocketCanCounters can_counters_{};
  // Distinct output frames, built at configure time: frame_of_output_[i] is
  // output i's index into tx_frames_.
  std::array<can_frame, kMaxOutputChannels> tx_frames_{};
  std::array<std::size_t, kMaxOutputChannels> frame_of_output_{};
  std::size_t n_tx_frames_ = 0;
};

}  // namespace cmracd::hal::socketcan
