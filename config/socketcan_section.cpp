#include "config/socketcan_section.hpp"

#include <cstdio>
#include <memory>
#include <string>

#include "config/channel_section.hpp"
#include "config/hal_field_mapping.hpp"

namespace cmracd::config {

namespace sc = hal::socketcan;

namespace {

// A channel of the module: its own keys plus the frame it sits in.
template <class Channel>
KeyTable<Channel> can_channel_keys(const KeyTable<decltype(Channel::channel)>& channel) {
  KeyTable<Channel> t;
  t.merge(&Channel::channel, channel);
  t.section("frame", &Channel::frame, can_frame_keys(), Presence::required);
  return t;
}

}  // namespace

// Each key's own range is checked here, with its line; the rules between
// keys (start_byte + length <= dlc, 11-bit ids without `extended`,
// overlaps) are hal's, mapped back to the key.
const KeyTable<sc::CanSignal>& can_frame_keys() {
  using F = sc::CanSignal;
  static const KeyTable<F> t = [] {
    KeyTable<F> k;
    k.integer("id", &F::id, 0, 0x1FFFFFFF, "", "the CAN identifier", Presence::required)
        .allowed("0–`0x7FF`; with `extended: true` 0–`0x1FFFFFFF` (hex `0x181` or decimal)")
        .written_as([](const F& f) {  // as a CAN database lists it; 0x181 reads back as the same integer
          char id[16];
          std::snprintf(id, sizeof id, "0x%X", static_cast<unsigned>(f.id));
          return std::string(id);
        });
    k.boolean("extended", &F::extended, "a 29-bit identifier (CAN 2.0B)");
    k.integer("dlc", &F::dlc, 1, 8, "bytes", "the frame's data length; outputs are sent with it")
        .allowed("1 .. 8; the same for every channel of one frame");
    k.integer("start_byte", &F::start_byte, 0, 7, "byte", "the value's first byte in the data field")
        .allowed("0 .. 7; `start_byte + length` ≤ `dlc`");
    k.integer("length", &F::length, 1, 4, "bytes", "the integer's size", Presence::required)
        .allowed("1, 2, 4")
        .rule([](const F& f) { return f.length == 3 ? "must be 1, 2 or 4 bytes, got 3" : ""; });
    k.choice("endian", &F::endian, {{"little", sc::Endian::little}, {"big", sc::Endian::big}},
             "byte order: little (Intel, CANopen), big (Motorola)");
    k.boolean("signed", &F::is_signed, "two's complement");
    k.custom(
        "counts_to_raw",
        [](const YamlSection& s, F& f, Over) {
          const YamlSection c = s.section("counts_to_raw");
          f.factor = c.number("factor", Range::any());  // != 0: hal's rule, at this key
          f.offset = c.number_or("offset", 0.0, Range::any());
          c.finish();
        },
        [](std::ostream& os, const F& f, int indent) {
          os << std::string(static_cast<std::size_t>(indent), ' ') << "counts_to_raw: {factor: " << f.factor
             << ", offset: " << f.offset << "}\n";
        },
        {{"counts_to_raw.factor", "number", "raw per count", "required", "finite, ≠ 0",
          "raw = counts · factor + offset"},
         {"counts_to_raw.offset", "number", "raw", "0", "finite", "raw at 0 counts"}});
    return k;
  }();
  return t;
}

const KeyTable<sc::SocketCanDriverConfig>& socketcan_keys() {
  using C = sc::SocketCanDriverConfig;
  static const KeyTable<C> t = [] {
    KeyTable<sc::SafeStateBudgetConfig> safe;
    safe.number("tick_budget_s", &sc::SafeStateBudgetConfig::tick_budget_s, Range::closed(0.0, 0.1), "s",
                "longest wait of `safe_state()` on the tick (entering FAULT) for a full transmit queue to take "
                "the safe frame; 0: one try");
    safe.number("exit_budget_s", &sc::SafeStateBudgetConfig::exit_budget_s, Range::closed(0.0, 10.0), "s",
                "the same at the end of the run (`deactivate()`); what it cannot deliver is reported as not "
                "confirmed");
    KeyTable<sc::ReopenConfig> reopen;
    reopen.integer("max_attempts", &sc::ReopenConfig::max_attempts, 0, 1000000, "",
                   "reopen attempts in a row after the link dies (until one carries a frame); 0: never reopen");
    reopen.number("initial_backoff_s", &sc::ReopenConfig::initial_backoff_s, Range::open_closed(0.0, 3600.0), "s",
                  "loop time from the link's death to the first attempt; each failure doubles it");
    // >= initial_backoff_s: hal's rule, reported at this key.
    reopen.number("max_backoff_s", &sc::ReopenConfig::max_backoff_s, Range::open_closed(0.0, 3600.0), "s",
                  "the longest wait between attempts")
        .allowed("[`initial_backoff_s`, 3600]");
    const KeyTable<sc::SocketCanInputConfig> input = can_channel_keys<sc::SocketCanInputConfig>(input_channel_keys());
    const KeyTable<sc::SocketCanOutputConfig> output =
        can_channel_keys<sc::SocketCanOutputConfig>(output_channel_keys());
    KeyTable<C> k;
    k.text("interface", &C::interface, "1–15 characters (`IFNAMSIZ`)", "the network interface (`ip link show`)");
    k.integer("max_frames_per_tick", &C::max_frames_per_tick, 1, 4096, "frames",
              "receive budget of one `read()`; the rest waits for the next tick");
    k.section("safe_state", &C::safe_state, safe);
    k.section("reopen", &C::reopen, reopen);
    k.list("inputs", &C::inputs, input, hal::kMaxInputChannels, "channels")
        .allowed("≤ 16, names unique")
        .about("input channels, each with `frame`: the channels the module sends");
    k.list("outputs", &C::outputs, output, hal::kMaxOutputChannels, "channels")
        .allowed("≤ 16, names unique")
        .about("output channels, each with `frame`: sent every `write()`");
    return k;
  }();
  return t;
}

sc::SocketCanDriverConfig parse_socketcan(const YamlSection& s) {
  sc::SocketCanDriverConfig c;
  socketcan_keys().read(s, c);
  hal_detail::with_hal_errors_mapped(s, "socketcan", "the built-in defaults", [&] {
    (void)std::make_unique<sc::SocketCanDriver>(c, [] { return sc::OpenResult{-1, "not opened at configure time"}; });
  });
  return c;
}

}  // namespace cmracd::config
