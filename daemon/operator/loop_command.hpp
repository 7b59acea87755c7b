#pragma once
// What the operator interface (daemon/operator/) asks of the running loop,
// and what the loop answers. Both are plain fixed-size values: they cross
// between the socket's thread and the tick through wait-free SPSC rings
// (daemon/operator/loop_port.hpp) and are applied at a tick boundary
// (DESIGN.md "Commands from outside ... take effect at a tick boundary").
#include <array>
#include <cstdint>

#include "control/common/reference_program.hpp"

namespace cmracd::daemon::op {

enum class CommandKind : std::uint8_t {
  arm,
  disarm,
  hold,
  resume,
  acknowledge_faults,
  set_setpoint,       // value, ramp_per_s (0: a step)
  set_program,        // program
  switch_controller,  // controller: an index into ServiceInfo::controllers
  freeze,             // adaptation frozen: the laws step with adapt = false
  unfreeze,
  reset_adaptation,   // the driving law restarts from its initial parameters
  save_parameters,    // the adapted state is copied out and written by the persistence thread
  reload,             // SIGHUP: end this run for the new profile (READY only)
};

inline constexpr int kCommandKindCount = 13;

struct LoopCommand {
  std::uint64_t id = 0;  // chosen by the sender; the reply carries it back
  CommandKind kind = CommandKind::arm;
  double value = 0.0;
  double ramp_per_s = 0.0;
  int controller = 0;
  control::ReferenceProgramConfig program{};
};

enum class Outcome : std::uint8_t { applied, refused };

struct LoopReply {
  std::uint64_t id = 0;
  Outcome outcome = Outcome::refused;
  std::uint64_t tick = 0;              // the tick boundary it was decided at
  std::array<char, 120> reason{};      // NUL-terminated; empty when applied
};

}  // namespace cmracd::daemon::op
