#include "hal/socketcan/socketcan_driver.hpp"

#include <net/if.h>

#include <algorithm>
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

}  // namespace

void SocketCanDriverConfig::validate() const {
  if (interface.empty() || interface.size() >= IFNAMSIZ)
    reject("socketcan.interface",
           "must be a network interface name of 1 to " + std::to_string(IFNAMSIZ - 1) + " characters, got '" + interface + "'");
  require_integer_in("socketcan.max_frames_per_tick", max_frames_per_tick, 1, 4096);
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
    opener_ = [iface = config_.interface, f = filter_] { return open_can_raw(iface, f); };
  }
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
  return true;
}

void SocketCanDriver::on_deactivate() { transport_.close(); }

bool SocketCanDriver::acquire(double, double, std::span<RawSample> samples) {
  can_frame frame{};
  int budget = config_.max_frames_per_tick;
  while (budget > 0) {
    const ReceiveStatus st = transport_.receive(frame);
    if (st == ReceiveStatus::nothing_pending) return true;
    if (st == ReceiveStatus::error) {
      ++can_counters_.receive_errors;
      return false;  // the samples decoded before the error are kept: they are good
    }
    --budget;
    ++can_counters_.frames_received;
    bool used = false;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const CanSignal& s = config_.inputs[i].frame;
      if (!s.matches(frame)) continue;
      used = true;
      double raw = 0.0;
      if (decode(s, frame, raw)) {
        samples[i] = RawSample{raw, SampleState::fresh};  // a later frame of the id this tick overwrites it
      } else {
        samples[i] = RawSample{samples[i].raw, SampleState::error};
        ++can_counters_.short_frames;
      }
    }
    if (!used) ++can_counters_.frames_ignored;
  }
  ++can_counters_.budget_exhausted;
  return true;
}

bool SocketCanDriver::emit(double, double, std::span<const double> raw, std::span<SampleState> result) {
  bool transfer_ok = true;
  for (std::size_t i = 0; i < raw.size(); ++i)
    if (!encode(config_.outputs[i].frame, raw[i], tx_frames_[frame_of_output_[i]])) ++can_counters_.encode_clamps;
  for (std::size_t k = 0; k < n_tx_frames_; ++k) {
    const SendStatus st = transport_.send(tx_frames_[k]);
    SampleState outcome = SampleState::fresh;
    if (st == SendStatus::sent) {
      ++can_counters_.frames_sent;
    } else {
      outcome = SampleState::error;
      if (st == SendStatus::would_block) {
        ++can_counters_.send_would_block;  // a full queue: this frame is lost, the next tick sends a new one
      } else {
        ++can_counters_.send_errors;
        transfer_ok = false;  // the bus or the peer is gone (EPIPE, ENETDOWN): the transfer failed
      }
    }
    for (std::size_t i = 0; i < raw.size(); ++i)
      if (frame_of_output_[i] == k) result[i] = outcome;
  }
  return transfer_ok;
}

}  // namespace cmracd::hal::socketcan
