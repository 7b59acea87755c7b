#include "hal/socketcan/socketcan_driver.hpp"

#include <net/if.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <utility>

#include "hal/config_error.hpp"

namespace cmracd::hal::socketcan {

namespace {

std::vector<InputChannelConfig> input_channels(const SocketCanDriverConfig& c) {
  std::vector<InputChannelConfig> v;
  for (const auto& in : c.inputs) v.push_back(in.channel);
  return v;
}

std::vector<OutputChannelConfig> output_channels(const SocketCanDriverConfig& c) {
  std::vector<OutputChannelConfig> v;
  for (const auto& out : c.outputs) v.push_back(out.channel);
  return v;
}

bool same_frame(const CanSignal& a, const CanSignal& b) { return a.id == b.id && a.extended == b.extended; }

// Signals of one frame must agree on its length: a frame has one DLC.
template <class List>
void check_shared_frames(const List& list, const std::string& field) {
  for (std::size_t i = 0; i < list.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (same_frame(list[i].frame, list[j].frame) && list[i].frame.dlc != list[j].frame.dlc)
        reject(field + "[" + std::to_string(i) + "].frame.dlc",
               "must equal the dlc of " + field.substr(field.rfind('.') + 1) + "[" + std::to_string(j) +
                   "], which shares its frame (" + std::to_string(list[j].frame.dlc) + "), got " +
                   std::to_string(list[i].frame.dlc));
}

void require_in(const std::string& field, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi))
    reject(field, "must be in [" + format_value(lo) + ", " + format_value(hi) + "]", v);
}

// The wait of a retry round on a full queue: short, so that a queue that
// drains without signalling POLLOUT (AF_UNIX signals it only below a quarter
// of the buffer) is retried soon, and a pause when POLLOUT came but the send
// still would block (CAN_RAW's ENOBUFS from a full tx queue does not show in
// poll), so that the retry never spins.
constexpr std::int64_t kPollSliceNs = 1'000'000;
constexpr std::int64_t kRetryPauseNs = 100'000;

void pause_ns(std::int64_t ns) {
  if (ns <= 0) return;
  const timespec d{static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
  // EINTR ends the pause early; the caller's deadline decides what follows.
  (void)::clock_nanosleep(CLOCK_MONOTONIC, 0, &d, nullptr);
}

}  // namespace

void SocketCanDriverConfig::validate() const {
  if (interface.empty() || interface.size() >= IFNAMSIZ)
    reject("socketcan.interface",
           "must be a network interface name of 1 to " + std::to_string(IFNAMSIZ - 1) + " characters, got '" + interface + "'");
  require_integer_in("socketcan.max_frames_per_tick", max_frames_per_tick, 1, 4096);
  require_in("socketcan.safe_state.tick_budget_s", safe_state.tick_budget_s, 0.0, 0.1);
  require_in("socketcan.safe_state.exit_budget_s", safe_state.exit_budget_s, 0.0, 10.0);
  require_integer_in("socketcan.reopen.max_attempts", reopen.max_attempts, 0, 1000000);
  if (!(reopen.initial_backoff_s > 0.0 && reopen.initial_backoff_s <= 3600.0))
    reject("socketcan.reopen.initial_backoff_s", "must be in (0, 3600]", reopen.initial_backoff_s);
  if (!(reopen.max_backoff_s >= reopen.initial_backoff_s && reopen.max_backoff_s <= 3600.0))
    reject("socketcan.reopen.max_backoff_s",
           "must be in [initial_backoff_s, 3600] = [" + format_value(reopen.initial_backoff_s) + ", 3600]",
           reopen.max_backoff_s);
  for (std::size_t i = 0; i < inputs.size(); ++i) inputs[i].frame.validate("socketcan.inputs[" + std::to_string(i) + "].frame");
  for (std::size_t i = 0; i < outputs.size(); ++i)
    outputs[i].frame.validate("socketcan.outputs[" + std::to_string(i) + "].frame");
  check_shared_frames(inputs, "socketcan.inputs");
  check_shared_frames(outputs, "socketcan.outputs");
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const CanSignal& a = outputs[i].frame;
    const std::string f = "socketcan.outputs[" + std::to_string(i) + "].frame";
    // Two outputs writing the same byte would send whichever was packed last.
    for (std::size_t j = 0; j < i; ++j) {
      const CanSignal& b = outputs[j].frame;
      if (same_frame(a, b) && a.start_byte < b.start_byte + b.length && b.start_byte < a.start_byte + a.length)
        reject(f + ".start_byte", "bytes " + std::to_string(a.start_byte) + ".." +
                                      std::to_string(a.start_byte + a.length - 1) + " overlap outputs[" +
                                      std::to_string(j) + "] (bytes " + std::to_string(b.start_byte) + ".." +
                                      std::to_string(b.start_byte + b.length - 1) + ") in the same frame");
    }
    // A CAN identifier has one sender: the module sends the input frames.
    for (std::size_t j = 0; j < inputs.size(); ++j)
      if (same_frame(a, inputs[j].frame))
        reject(f + ".id", "must differ from every input frame's id (a CAN id has one sender), inputs[" +
                              std::to_string(j) + "] uses it too");
  }
}

SocketCanDriver::SocketCanDriver(const SocketCanDriverConfig& config, CanOpener opener)
    : HalDriver(input_channels(config), output_channels(config), "socketcan"), config_(config), opener_(std::move(opener)) {
  config_.validate();
  for (const auto& in : config_.inputs) {
    const can_filter f{in.frame.can_id(), (in.frame.extended ? CAN_EFF_MASK : CAN_SFF_MASK) | CAN_EFF_FLAG | CAN_RTR_FLAG};
    const bool seen = std::any_of(filter_.begin(), filter_.end(),
                                  [&](const can_filter& g) { return g.can_id == f.can_id; });
    if (!seen) filter_.push_back(f);
  }
  for (std::size_t i = 0; i < config_.outputs.size(); ++i) {
    const CanSignal& s = config_.outputs[i].frame;
    std::size_t k = 0;
    while (k < n_tx_frames_ && tx_frames_[k].can_id != s.can_id()) ++k;
    if (k == n_tx_frames_) {
      tx_frames_[k] = can_frame{};  // bytes no output uses are sent as 0
      tx_frames_[k].can_id = s.can_id();
      tx_frames_[k].len = s.dlc;
      ++n_tx_frames_;
    }
    frame_of_output_[i] = k;
  }
  if (!opener_) {
    // `this` outlives the opener (a member); quiet_open_ is set around a reopen on the tick.
    opener_ = [this] { return open_can_raw(config_.interface, filter_, !quiet_open_); };
  }
  set_safe_state_budgets(config_.safe_state.tick_budget_s, config_.safe_state.exit_budget_s);
}

SocketCanDriver::~SocketCanDriver() {
  // Leave the actuators at their safe values when the daemon lets go.
  deactivate();
}

bool SocketCanDriver::on_activate() {
  OpenResult r = opener_();
  if (r.fd < 0) {
    set_activation_error(r.error.empty() ? "SocketCAN: opening " + config_.interface + " failed (no reason given)"
                                         : std::move(r.error));
    return false;
  }
  transport_ = CanTransport(r.fd);
  // The real opener set it before bind; another descriptor (a socketpair)
  // gets it here, before the peer can queue a frame. Without it frames are
  // still used, counted as untimed.
  if (!transport_.enable_timestamps()) ++can_counters_.timestamp_errors;
  controller_state_ = LinkState::ok;
  bus_event_ = false;
  down_ = false;
  proven_ = false;
  gave_up_ = false;
  attempts_ = 0;
  backoff_s_ = config_.reopen.initial_backoff_s;
  next_attempt_t_s_ = 0.0;
  return true;
}

void SocketCanDriver::on_deactivate() {
  if (!transport_.close()) ++can_counters_.close_errors;
}

void SocketCanDriver::publish_link_state() {
  LinkState s = controller_state_;
  if (bus_event_ && s < LinkState::warning) s = LinkState::warning;
  if (down_) s = LinkState::down;
  set_link_state(s);
}

void SocketCanDriver::link_lost(double t_s) {
  if (!transport_.close()) ++can_counters_.close_errors;
  ++can_counters_.link_down;
  down_ = true;
  if (proven_) {  // a link that worked starts the back-off afresh
    attempts_ = 0;
    backoff_s_ = config_.reopen.initial_backoff_s;
  }
  proven_ = false;
  schedule_reopen(t_s);
}

void SocketCanDriver::schedule_reopen(double t_s) {
  next_attempt_t_s_ = t_s + backoff_s_;
  backoff_s_ = std::min(2.0 * backoff_s_, config_.reopen.max_backoff_s);
}

bool SocketCanDriver::try_reopen(double t_s, bool force) {
  if (!force) {
    if (gave_up_ || t_s < next_attempt_t_s_) return false;
    if (attempts_ >= config_.reopen.max_attempts) {
      gave_up_ = true;
      ++can_counters_.reopen_gave_up;
      return false;
    }
  }
  ++attempts_;
  ++can_counters_.reopen_attempts;
  quiet_open_ = true;  // on the tick: the default opener allocates no message
  OpenResult r = opener_();
  quiet_open_ = false;
  if (r.fd < 0) {
    last_reopen_errno_ = r.err;
    schedule_reopen(t_s);
    return false;
  }
  transport_ = CanTransport(r.fd);
  if (!transport_.enable_timestamps()) ++can_counters_.timestamp_errors;
  ++can_counters_.reopens;
  down_ = false;
  gave_up_ = false;
  controller_state_ = LinkState::ok;  // a new socket: no error frame has said otherwise yet
  return true;
}

bool SocketCanDriver::acquire(double t_s, double dt_s, std::span<RawSample> samples) {
  last_t_s_ = t_s;
  bus_event_ = false;
  if (!transport_.is_open() && !try_reopen(t_s, false)) {
    publish_link_state();
    return false;  // down: every input is missing, the transfer failed
  }
  // One clock reading per read: a frame's age is this minus its kernel
  // receive time, both CLOCK_REALTIME (the clock SO_TIMESTAMPNS uses).
  const std::int64_t now_ns = realtime_ns();
  ReceivedFrame rx;
  bool transfer_ok = true;
  for (int budget = config_.max_frames_per_tick;; --budget) {
    if (budget == 0) {
      ++can_counters_.budget_exhausted;
      break;
    }
    const ReceiveStatus st = transport_.receive(rx);
    if (st == ReceiveStatus::nothing_pending) break;
    if (st == ReceiveStatus::error) {
      ++can_counters_.receive_errors;
      // A record that is not a can_frame (EMSGSIZE) leaves the socket
      // usable; anything else (peer closed, ENETDOWN, ENODEV, EBADF) is a
      // dead descriptor. The samples decoded before the error are good.
      if (transport_.last_errno() != EMSGSIZE) link_lost(t_s);
      transfer_ok = false;
      break;
    }
    proven_ = true;
    if (is_error_frame(rx.frame)) {
      take_error_frame(rx.frame);
      continue;
    }
    ++can_counters_.frames_received;
    double age_s = 0.0;
    if (rx.rx_time_ns < 0) {
      ++can_counters_.untimed_frames;
    } else if (now_ns > rx.rx_time_ns) {
      age_s = static_cast<double>(now_ns - rx.rx_time_ns) * 1e-9;  // a clock stepped back: age 0
    }
    take_frame(rx.frame, age_s, dt_s, samples);
  }
  publish_link_state();
  return transfer_ok;
}

void SocketCanDriver::take_frame(const can_frame& f, double age_s, double dt_s, std::span<RawSample> samples) {
  bool used = false;
  bool wrong_dlc = false;
  bool stale = false;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const CanSignal& s = config_.inputs[i].frame;
    if (!s.matches(f)) continue;
    used = true;
    double raw = 0.0;
    // A frame has one length: any other than the configured one is a
    // different mapping or a broken sender, even when the signal's bytes fit.
    if (f.len != s.dlc || !decode(s, f, raw)) {
      samples[i] = RawSample{samples[i].raw, SampleState::error};
      wrong_dlc = true;
      continue;
    }
    // Older than the oldest value the base class would still hold for it
    // (stale_timeout_s after the tick that took it, which is up to dt after
    // it arrived): as if it never came.
    if (age_s > config_.inputs[i].channel.stale_timeout_s + dt_s) {
      stale = true;
      continue;
    }
    samples[i] = RawSample{raw, SampleState::fresh};  // a later frame of the id this tick overwrites it
  }
  if (!used) ++can_counters_.frames_ignored;
  if (wrong_dlc) ++can_counters_.dlc_mismatches;
  if (stale) ++can_counters_.stale_frames;
}

void SocketCanDriver::take_error_frame(const can_frame& f) {
  ++can_counters_.error_frames;
  const ErrorFrameInfo e = decode_error_frame(f);
  // In the order the kernel's states follow: a restart ends bus-off, the
  // latest controller state reported holds, bus-off wins over both.
  if (e.restarted) {
    ++can_counters_.restarts;
    controller_state_ = LinkState::ok;
  }
  if (e.error_passive) {
    ++can_counters_.error_passive;
    controller_state_ = LinkState::error_passive;
  } else if (e.error_warning) {
    ++can_counters_.error_warning;
    controller_state_ = LinkState::warning;
  } else if (e.error_active) {
    controller_state_ = LinkState::ok;
  }
  if (e.bus_off) {
    ++can_counters_.bus_off;
    controller_state_ = LinkState::bus_off;
  }
  // Events, not states: they degrade the read they arrive in.
  if (e.no_ack) {
    ++can_counters_.no_ack;
    bus_event_ = true;
  }
  if (e.controller_overflow) {
    ++can_counters_.controller_overflow;
    bus_event_ = true;
  }
  if (e.tx_timeout) {
    ++can_counters_.tx_timeouts;
    bus_event_ = true;
  }
}

bool SocketCanDriver::emit(double t_s, double, std::span<const double> raw, std::span<SampleState> result) {
  last_t_s_ = t_s;
  return transmit(raw, result, 0);
}

bool SocketCanDriver::deliver_safe(std::span<const double> raw, std::span<SampleState> result, double budget_s) {
  // A dead link gets one open attempt whatever the back-off says: the safe
  // frame is worth it (bounded: one non-blocking open).
  if (!transport_.is_open()) (void)try_reopen(last_t_s_, true);
  const std::int64_t deadline_ns =
      budget_s > 0.0 ? monotonic_ns() + static_cast<std::int64_t>(budget_s * 1e9) : std::int64_t{0};
  return transmit(raw, result, deadline_ns);
}

SendStatus SocketCanDriver::send_frame(const can_frame& f, std::int64_t deadline_ns) {
  SendStatus st = transport_.send(f);
  while (st == SendStatus::would_block && deadline_ns > 0) {
    const std::int64_t left = deadline_ns - monotonic_ns();
    if (left <= 0) break;
    const bool writable = transport_.wait_writable(std::min(left, kPollSliceNs));
    ++can_counters_.safe_retries;
    st = transport_.send(f);
    if (st == SendStatus::would_block && writable) pause_ns(std::min(deadline_ns - monotonic_ns(), kRetryPauseNs));
  }
  return st;
}

bool SocketCanDriver::transmit(std::span<const double> raw, std::span<SampleState> result, std::int64_t deadline_ns) {
  bool transfer_ok = true;
  for (std::size_t i = 0; i < raw.size(); ++i)
    if (!encode(config_.outputs[i].frame, raw[i], tx_frames_[frame_of_output_[i]])) ++can_counters_.encode_clamps;
  for (std::size_t k = 0; k < n_tx_frames_; ++k) {
    SampleState outcome = SampleState::fresh;
    if (!transport_.is_open()) {
      outcome = SampleState::error;  // down: nothing to send on
      transfer_ok = false;
    } else {
      const SendStatus st = send_frame(tx_frames_[k], deadline_ns);
      if (st == SendStatus::sent) {
        ++can_counters_.frames_sent;
        proven_ = true;
      } else if (st == SendStatus::would_block) {
        outcome = SampleState::error;
        ++can_counters_.send_would_block;  // a full queue: this frame is lost, the next tick sends a new one
      } else {
        outcome = SampleState::error;
        ++can_counters_.send_errors;
        transfer_ok = false;  // the bus or the peer is gone (EPIPE, ENETDOWN, ENODEV, EBADF)
        if (transport_.last_errno() != EMSGSIZE) link_lost(last_t_s_);
      }
    }
    for (std::size_t i = 0; i < raw.size(); ++i)
      if (frame_of_output_[i] == k) result[i] = outcome;
  }
  publish_link_state();
  return transfer_ok;
}

void SocketCanDriver::describe_counters(CounterList& out) const {
  HalDriver::describe_counters(out);
  const SocketCanCounters& c = can_counters_;
  const std::pair<const char*, std::uint64_t> mine[] = {
      {"frames_received", c.frames_received},
      {"frames_ignored", c.frames_ignored},
      {"dlc_mismatches", c.dlc_mismatches},
      {"stale_frames", c.stale_frames},
      {"untimed_frames", c.untimed_frames},
      {"receive_errors", c.receive_errors},
      {"budget_exhausted", c.budget_exhausted},
      {"frames_sent", c.frames_sent},
      {"send_would_block", c.send_would_block},
      {"send_errors", c.send_errors},
      {"encode_clamps", c.encode_clamps},
      {"safe_retries", c.safe_retries},
      {"error_frames", c.error_frames},
      {"bus_off", c.bus_off},
      {"error_passive", c.error_passive},
      {"error_warning", c.error_warning},
      {"no_ack", c.no_ack},
      {"controller_overflow", c.controller_overflow},
      {"tx_timeouts", c.tx_timeouts},
      {"restarts", c.restarts},
      {"link_down", c.link_down},
      {"reopen_attempts", c.reopen_attempts},
      {"reopens", c.reopens},
      {"reopen_gave_up", c.reopen_gave_up},
      {"close_errors", c.close_errors},
      {"timestamp_errors", c.timestamp_errors},
  };
  for (const auto& [name, value] : mine) out.emplace_back(name, value);
}

}  // namespace cmracd::hal::socketcan
