#include "config/socketcan_section.hpp"

#include <memory>
#include <optional>

#include "config/channel_section.hpp"
#include "config/hal_field_mapping.hpp"

namespace cmracd::config {

namespace sc = hal::socketcan;

namespace {

// The frame: part of a channel. Each key's own range is checked here, with
// its line; the rules between keys (start_byte + length <= dlc, 11-bit ids
// without `extended`, overlaps) are hal's, mapped back to the key.
sc::CanSignal read_frame(const YamlSection& f) {
  sc::CanSignal s;
  s.id = static_cast<std::uint32_t>(f.integer("id", 0, 0x1FFFFFFF));
  s.extended = f.boolean_or("extended", false);
  s.dlc = static_cast<std::uint8_t>(f.integer_or("dlc", 8, 1, 8));
  s.start_byte = static_cast<std::uint8_t>(f.integer_or("start_byte", 0, 0, 7));
  const long length = f.integer("length", 1, 4);
  if (length == 3) f.fail("length", "must be 1, 2 or 4 bytes, got 3");
  s.length = static_cast<std::uint8_t>(length);
  s.endian = f.choice_or("endian", "little", {"little", "big"}) == "little" ? sc::Endian::little : sc::Endian::big;
  s.is_signed = f.boolean_or("signed", false);
  const YamlSection c = f.section("counts_to_raw");
  s.factor = c.number("factor", Range::any());  // != 0: hal's rule, at this key
  s.offset = c.number_or("offset", 0.0, Range::any());
  c.finish();
  f.finish();
  return s;
}

template <class List>
void check_count(const YamlSection& s, const char* key, const List& list, std::size_t max) {
  if (list.size() > max) s.fail(key, "at most " + std::to_string(max) + " channels, got " + std::to_string(list.size()));
}

}  // namespace

sc::SocketCanDriverConfig parse_socketcan(const YamlSection& s) {
  sc::SocketCanDriverConfig c;
  c.interface = s.text_or("interface", c.interface);
  c.max_frames_per_tick = static_cast<int>(s.integer_or("max_frames_per_tick", c.max_frames_per_tick, 1, 4096));
  if (const std::optional<YamlSection> b = s.section_if("safe_state")) {
    c.safe_state.tick_budget_s = b->number_or("tick_budget_s", c.safe_state.tick_budget_s, Range::closed(0.0, 0.1));
    c.safe_state.exit_budget_s = b->number_or("exit_budget_s", c.safe_state.exit_budget_s, Range::closed(0.0, 10.0));
    b->finish();
  }
  if (const std::optional<YamlSection> r = s.section_if("reopen")) {
    c.reopen.max_attempts = static_cast<int>(r->integer_or("max_attempts", c.reopen.max_attempts, 0, 1000000));
    c.reopen.initial_backoff_s =
        r->number_or("initial_backoff_s", c.reopen.initial_backoff_s, Range::open_closed(0.0, 3600.0));
    // >= initial_backoff_s: hal's rule, reported at this key.
    c.reopen.max_backoff_s = r->number_or("max_backoff_s", c.reopen.max_backoff_s, Range::open_closed(0.0, 3600.0));
    r->finish();
  }
  const std::vector<YamlSection> inputs = s.sections("inputs");
  const std::vector<YamlSection> outputs = s.sections("outputs");
  check_count(s, "inputs", inputs, hal::kMaxInputChannels);
  check_count(s, "outputs", outputs, hal::kMaxOutputChannels);
  for (const YamlSection& in : inputs) {
    sc::SocketCanInputConfig input;
    input.channel = read_input_channel(in, nullptr);
    input.frame = read_frame(in.section("frame"));
    in.finish();
    c.inputs.push_back(input);
  }
  for (const YamlSection& out : outputs) {
    sc::SocketCanOutputConfig output;
    output.channel = read_output_channel(out, nullptr);
    output.frame = read_frame(out.section("frame"));
    out.finish();
    c.outputs.push_back(output);
  }
  s.finish();
  hal_detail::with_hal_errors_mapped(s, "socketcan", "the built-in defaults", [&] {
    (void)std::make_unique<sc::SocketCanDriver>(c, [] { return sc::OpenResult{-1, "not opened at configure time"}; });
  });
  return c;
}

}  // namespace cmracd::config
