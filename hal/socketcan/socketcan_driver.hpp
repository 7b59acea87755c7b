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
//    base class's stale_timeout_s). A frame whose length is not its
//    configured dlc is an error sample. A frame older than the input's
//    stale_timeout_s + dt (kernel receive time, CLOCK_REALTIME, against the
//    clock at the read) counts as not received: a backlog after a stall is
//    stale, not fresh. A receive error is a failed transfer.
//  - Error frames set the link state (bus-off, error-passive, warning; no
//    ACK, overflow and tx timeout degrade the read they arrive in).
//  - A dead descriptor (peer closed, ENETDOWN, ENODEV, EBADF, ...) makes the
//    link down; reads then reopen it through the opener with a bounded
//    number of attempts and exponential back-off on the tick's time, one
//    non-blocking open per attempt.
//  - emit() packs every output into its frame and sends each frame once; a
//    frame that would block is not retried (never wait on the tick): its
//    outputs report error, counted. The safe-state delivery retries a full
//    queue with poll(POLLOUT) within its budget (safe_state config).
// The descriptor comes from an injectable opener (can_open.hpp), by default
// the real CAN_RAW socket with a filter on the input ids.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hal/hal_driver.hpp"
#include "hal/socketcan/can_error_frame.hpp"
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

// How long a safe-state delivery may wait for a full transmit queue.
struct SafeStateBudgetConfig {
  double tick_budget_s = 0.0002;  // safe_state() on the tick (entering FAULT): [0, 0.1]
  double exit_budget_s = 0.05;    // deactivate() at the end of the run: [0, 10]
};

// Reopening a dead link: attempt k (1-based) waits min(initial * 2^(k-1),
// max) after the previous failure. Attempts are consecutive failures since
// the link last carried a frame; after max_attempts the driver gives up
// (the link stays down, reads stay fault). max_attempts 0: never reopen.
struct ReopenConfig {
  int max_attempts = 10;
  double initial_backoff_s = 0.1;
  double max_backoff_s = 5.0;
};

struct SocketCanDriverConfig {
  std::string interface = "can0";  // the network interface (ip link), 1..15 characters
  std::vector<SocketCanInputConfig> inputs;
  std::vector<SocketCanOutputConfig> outputs;
  // Receive budget per read(): bounds the time a burst (or a babbling node)
  // can take from the tick. What is left waits for the next tick.
  int max_frames_per_tick = 64;
  SafeStateBudgetConfig safe_state{};
  ReopenConfig reopen{};

  void validate() const;  // field prefix "socketcan"
};

struct SocketCanCounters {
  std::uint64_t frames_received = 0;      // data frames (error frames are counted below)
  std::uint64_t frames_ignored = 0;       // no input has that id (a filter lets only input ids through)
  std::uint64_t dlc_mismatches = 0;       // a frame whose length is not its configured dlc (error samples)
  std::uint64_t stale_frames = 0;         // a frame older than its input's limit on arrival (not used)
  std::uint64_t untimed_frames = 0;       // a frame without a receive timestamp (taken as received now)
  std::uint64_t receive_errors = 0;       // receive failed: the tick's transfer failed
  std::uint64_t budget_exhausted = 0;     // reads that stopped at max_frames_per_tick with frames possibly left
  std::uint64_t frames_sent = 0;
  std::uint64_t send_would_block = 0;     // a frame not sent because the queue was full
  std::uint64_t send_errors = 0;
  std::uint64_t encode_clamps = 0;        // an output's counts clamped to its integer's range
  std::uint64_t safe_retries = 0;         // re-sends of a safe-state frame after a full queue
  std::uint64_t error_frames = 0;         // every error frame received
  std::uint64_t bus_off = 0;
  std::uint64_t error_passive = 0;
  std::uint64_t error_warning = 0;
  std::uint64_t no_ack = 0;
  std::uint64_t controller_overflow = 0;  // rx or tx overflow in the controller: frames lost
  std::uint64_t tx_timeouts = 0;
  std::uint64_t restarts = 0;             // the controller restarted after bus-off
  std::uint64_t link_down = 0;            // times the descriptor died
  std::uint64_t reopen_attempts = 0;
  std::uint64_t reopens = 0;              // attempts that opened a descriptor
  std::uint64_t reopen_gave_up = 0;       // times max_attempts ran out
  std::uint64_t close_errors = 0;         // close() of the descriptor reported an error
  std::uint64_t timestamp_errors = 0;     // SO_TIMESTAMPNS refused on an opened descriptor
};

class SocketCanDriver final : public HalDriver {
 public:
  // Validates (throws hal::ConfigurationError naming the field); opens
  // nothing: activate() calls `opener` (empty: the real CAN_RAW path), and
  // so does a reopen.
  explicit SocketCanDriver(const SocketCanDriverConfig& config, CanOpener opener = {});
  ~SocketCanDriver() override;

  const SocketCanCounters& can_counters() const { return can_counters_; }
  const SocketCanDriverConfig& config() const { return config_; }
  // The CAN_RAW_FILTER the real opener sets: one exact-match entry per distinct input id.
  const std::vector<can_filter>& filter() const { return filter_; }
  // errno of the last failed reopen attempt (0 if none, or the opener gave none).
  int last_reopen_errno() const { return last_reopen_errno_; }
  // The base's counters, then every SocketCanCounters field by its name.
  void describe_counters(CounterList& out) const override;

 private:
  bool on_activate() override;
  void on_deactivate() override;
  bool acquire(double t_s, double dt_s, std::span<RawSample> samples) override;
  bool emit(double t_s, double dt_s, std::span<const double> raw, std::span<SampleState> result) override;
  bool deliver_safe(std::span<const double> raw, std::span<SampleState> result, double budget_s) override;

  void take_frame(const can_frame& f, double age_s, double dt_s, std::span<RawSample> samples);
  void take_error_frame(const can_frame& f);
  // Packs and sends every output frame; deadline_ns (CLOCK_MONOTONIC) > 0
  // retries a full queue until then.
  bool transmit(std::span<const double> raw, std::span<SampleState> result, std::int64_t deadline_ns);
  SendStatus send_frame(const can_frame& f, std::int64_t deadline_ns);
  void link_lost(double t_s);
  bool try_reopen(double t_s, bool force);
  void schedule_reopen(double t_s);
  void publish_link_state();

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

  // Link state: the controller's (from error frames), a one-read event, and
  // the descriptor's (down while closed).
  LinkState controller_state_ = LinkState::ok;
  bool bus_event_ = false;
  bool down_ = false;
  bool proven_ = false;      // the current descriptor has carried a frame
  bool gave_up_ = false;
  bool quiet_open_ = false;  // the default opener builds no message (reopen on the tick)
  int attempts_ = 0;         // consecutive reopen attempts since the link last carried a frame
  double backoff_s_ = 0.0;
  double next_attempt_t_s_ = 0.0;
  double last_t_s_ = 0.0;
  int last_reopen_errno_ = 0;
};

}  // namespace cmracd::hal::socketcan
