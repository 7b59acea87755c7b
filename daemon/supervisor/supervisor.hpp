#pragma once
// The supervisor (docs/supervisor.md): an explicit state machine between the
// controller and the actuator, with one detector per fault class. It sits in
// the tick as four stages (daemon/tick_pipeline.cpp):
//
//   begin_tick    scripted/queued commands, missed deadlines (overruns)
//   check_inputs  after hal.read: measurement, HAL read, e-stop, plant limits
//   plan          which controller drives, whether to re-seat it, adapt or not
//   check_control after the controller and the output chain: control detectors
//   output        the value to write: the command (blended on re-entry), held,
//                 the safe value, or a ramp to it
//   check_write   after hal.write: a refused write
//
// A fault raised at any stage changes what output() returns in the same
// tick: the safe value (or the start of the ramp, or the fallback's first
// command) is written within the tick of detection. Everything is
// preallocated; no stage allocates, locks or logs: events leave through
// the ring given at construction.
#include <array>
#include <cstdint>

#include "control/common/controller_io.hpp"
#include "control/common/output_chain.hpp"
#include "daemon/spsc_ring.hpp"
#include "daemon/supervisor/control_detectors.hpp"
#include "daemon/supervisor/measurement_detectors.hpp"
#include "daemon/supervisor/persistence.hpp"
#include "daemon/supervisor/supervisor_config.hpp"
#include "daemon/supervisor/supervisor_event.hpp"
#include "hal/hal_driver.hpp"

namespace cmracd::daemon::supervisor {

// What the daemon resolved at configure time for the supervisor: the
// profile's channels (by bench_factory.cpp) and the ranges, the period and
// the controllers' needs (by the tick pipeline, from the driver and the laws).
struct Bindings {
  double period_s = 1.0;
  std::size_t measured_input = 0;
  double y_low = 0.0, y_high = 1.0;  // the measured channel's engineering range
  double u_min = 0.0, u_max = 1.0;   // the output chain's range
  double safe_output = 0.0;
  int estop_input = -1;              // -1: none
  std::array<int, kMaxPlantLimits> plant_limit_inputs{};
  int watchdog_output = -1;          // -1: none
  int law_refill_ticks = 10;         // the controller's regressor depth (ControllerSlot)
  bool has_fallback = false;
};

enum class Drive : std::uint8_t { none, primary, fallback };

struct Plan {
  Drive drive = Drive::none;
  bool reseat = false;  // re-seat the driving controller at (y, u_applied, r) before its step
  bool reset = false;   // ... from its initial parameters (first arm)
  bool adapt = true;    // adaptation enabled this tick
};

struct InputVerdict {
  double y = 0.0;       // the measurement to control on (held while stale)
  bool usable = false;  // finite, fresh or stale within its timeout, in range
  bool fresh = false;
};

class Supervisor {
 public:
  // Throws std::invalid_argument naming the `supervisor.` key of a broken rule.
  Supervisor(const SupervisorConfig& config, const Bindings& bindings, SpscRing<Event>* events);

  void begin_tick(std::int64_t k, double t_s, std::int64_t missed_deadlines);
  InputVerdict check_inputs(const hal::HalDriver& hal, hal::HalStatus read_status, bool transfer_failed);
  Plan plan() const {
    Plan p;
    p.reseat = reseat_pending_;
    p.reset = reset_pending_;
    p.adapt = refill_left_ == 0 && !stale_ && blend_left_ == 0;
    if (state_ == State::running) {
      p.drive = Drive::primary;
    } else if ((state_ == State::tripped || state_ == State::fault) && reaction_ == Reaction::fallback) {
      // The fallback (a PI, a fixed law) runs as it is, its integrator included;
      // the primary is not stepped, so its parameters are kept as they were.
      p.drive = Drive::fallback;
      p.adapt = true;
    }
    return p;
  }
  void reseated() { reseat_pending_ = reset_pending_ = false; }
  // u_command: the driving controller's command; cond: after the output chain.
  void check_control(const control::ControlTelemetry& tm, double u_command, const control::ConditionedOutput& cond,
                     Drive drove);
  // The value to write. u_conditioned: the output chain's value (ignored when no controller drove).
  double output(double u_conditioned, double u_applied_prev, double dt_s);
  // The applied value differs from the controller's command (re-entry blend):
  // the controller is told so, as if the actuator were limited.
  bool overriding_command() const { return blending_; }
  // The hardware-watchdog output's level this tick (toggles while healthy).
  double watchdog_level();
  // True: the write was refused and a fault raised; send the safe value again now.
  bool check_write(hal::HalStatus write_status, const hal::OutputRecord& actuator);

  // Applied at once (call at a tick boundary). False: refused in this state.
  bool command(Command c);
  // The operator switched the driving controller: while running, the new one
  // re-enters as after a hold (re-seated at the operating point, adaptation
  // refilled, the command blended), so the switch is bumpless.
  void request_reentry() {
    if (state_ == State::running) reenter();
  }
  // The operator reset the adaptation: the driving law restarts from its
  // initial parameters at its next re-seat (now while running, else at the arm).
  void request_reset() {
    reset_pending_ = true;
    if (state_ == State::running) reenter();
  }

  State state() const { return state_; }
  std::uint32_t active_faults() const { return active_; }
  std::uint32_t latched_faults() const { return latched_; }
  bool ever_latched() const { return tally_.latched_raised > 0; }
  const FaultTally& tally() const { return tally_; }
  std::int64_t missed_deadlines() const { return missed_total_; }
  const SupervisorConfig& config() const { return config_; }
  std::int64_t refill_ticks() const { return refill_ticks_; }
  std::int64_t blend_ticks() const { return blend_ticks_; }
  std::int64_t clear_ticks() const { return clear_ticks_; }
  double ramp_rate() const { return ramp_rate_; }  // actuator units per second

 private:
  struct Detector {
    Response response{};
    std::int64_t clear_run = 0;
  };

  // One detector's verdict this tick. Inline: the common case (no fault,
  // none active) is one test; the rest is condition_changed().
  void condition(FaultClass c, bool holds, double value) {
    const std::uint32_t b = bit(c);
    if (holds || (active_ & b)) condition_changed(c, holds, value);
  }
  void condition_changed(FaultClass c, bool holds, double value);
  void raise(FaultClass c, double value);
  void clear(FaultClass c);
  // The state the active faults call for; nothing to do without a fault (inline).
  void settle_state() {
    if (active_ || state_ == State::tripped) settle_state_changed();
  }
  void settle_state_changed();
  void enter(State s);
  void reenter();            // back to a controller: re-seat, refill, blend
  Reaction reaction() const;  // the worst reaction among the active faults (cached)
  void update_reaction();
  void emit(EventKind kind, FaultClass c = FaultClass::measurement_lost, double value = 0.0);
  std::int64_t ticks_of(double s, std::int64_t default_ticks) const;

  SupervisorConfig config_;
  Bindings b_;
  SpscRing<Event>* events_;
  std::array<Detector, kFaultClassCount> det_{};
  std::array<PlantLimitSettings, kMaxPlantLimits> limits_{};
  std::array<Persistence, kMaxPlantLimits> limit_persist_{};
  std::size_t n_limits_ = 0;
  std::array<ScriptedCommand, kMaxScriptedCommands> script_{};
  std::size_t n_script_ = 0, next_script_ = 0;

  // Resolved thresholds.
  double y_min_ok_ = 0.0, y_max_ok_ = 0.0, tracking_band_ = 0.0, ramp_rate_ = 0.0;
  std::int64_t clear_ticks_ = 10, refill_ticks_ = 10, blend_ticks_ = 200, watchdog_ticks_ = 1;
  Persistence range_p_, tracking_p_;
  SparsePersistence pinned_p_, identifier_p_;
  RateDetector rate_;
  StuckDetector stuck_;
  LatchDetector latch_;
  OverrunDetector overrun_;

  State state_ = State::init;
  std::uint32_t active_ = 0, latched_ = 0;
  std::array<Reaction, kFaultClassCount> reaction_of_{};
  Reaction reaction_ = Reaction::safe;
  FaultTally tally_{};
  std::int64_t k_ = 0;
  double t_s_ = 0.0;
  std::int64_t missed_total_ = 0;
  bool stale_ = false;
  double last_u_drive_ = 0.0;  // the last applied value, for stuck detection
  // Re-entry.
  bool reseat_pending_ = false, reset_pending_ = false;
  std::int64_t refill_left_ = 0, blend_left_ = 0;
  bool blending_ = false;
  double blend_from_ = 0.0;
  // Reactions.
  bool ramp_started_ = false;
  double ramp_u_ = 0.0, hold_u_ = 0.0;
  // Watchdog.
  std::int64_t wd_count_ = 0;
  bool wd_high_ = false;
};

}  // namespace cmracd::daemon::supervisor
