#include "daemon/supervisor/supervisor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cmracd::daemon::supervisor {

namespace {

// Defaults in ticks (supervisor_config.hpp): they scale with the period as
// the shipped benches' plants do.
constexpr std::int64_t kStuckWindowTicks = 1000;
constexpr std::int64_t kPinnedTicks = 20000;
constexpr std::int64_t kIdentifierTicks = 20000;
constexpr std::int64_t kTrackingTicks = 2000;
constexpr std::int64_t kLatchTicks = 200;
constexpr std::int64_t kClearTicks = 10;
constexpr std::int64_t kBlendTicks = 200;
constexpr double kRateSpanPerTick = 0.2;

int severity(Reaction r) {  // the worst reaction wins: the safe value over a ramp over the fallback
  switch (r) {
    case Reaction::safe: return 2;
    case Reaction::ramp: return 1;
    case Reaction::fallback: return 0;
  }
  return 2;
}

void check_response(const Response& r, FaultClass c, bool has_fallback) {
  const std::string key = std::string("supervisor.") + to_string(c);
  if (std::isfinite(r.persistence_s) ? r.persistence_s < 0.0 : !std::isnan(r.persistence_s))
    throw std::invalid_argument(key + ".persistence_s: must be a finite number >= 0");
  if (r.reaction == Reaction::fallback && !is_control_fault(c))
    throw std::invalid_argument(key + ".reaction: fallback answers control faults only (the measurement or the "
                                      "actuator is what failed here); use safe or ramp");
  if (r.reaction == Reaction::fallback && !has_fallback)
    throw std::invalid_argument(key + ".reaction: fallback needs a supervisor.fallback controller");
}

}  // namespace

Supervisor::Supervisor(const SupervisorConfig& config, const Bindings& bindings, SpscRing<Event>* events)
    : config_(config), b_(bindings), events_(events) {
  if (!(b_.period_s > 0.0)) throw std::invalid_argument("supervisor: the loop period must be > 0");
  if (!(b_.y_high > b_.y_low)) throw std::invalid_argument("supervisor: the measured channel's range is empty");
  if (config.plant_limits.size() > kMaxPlantLimits)
    throw std::invalid_argument("supervisor.plant_limits: at most " + std::to_string(kMaxPlantLimits) + " limits");
  if (config.commands.size() > kMaxScriptedCommands)
    throw std::invalid_argument("supervisor.commands: at most " + std::to_string(kMaxScriptedCommands) + " commands");

  const auto set = [&](FaultClass c, const Response& r) {
    check_response(r, c, b_.has_fallback);
    det_[static_cast<std::size_t>(c)].response = r;
  };
  set(FaultClass::measurement_lost, config.measurement_lost.response);
  set(FaultClass::measurement_range, config.measurement_range.response);
  set(FaultClass::measurement_rate, config.measurement_rate.response);
  set(FaultClass::measurement_stuck, config.measurement_stuck.response);
  set(FaultClass::control_nonfinite, config.control_nonfinite.response);
  set(FaultClass::control_pinned, config.control_pinned.response);
  set(FaultClass::control_identifier, config.control_identifier.response);
  set(FaultClass::control_tracking, config.control_tracking.response);
  set(FaultClass::control_latch, config.control_latch.response);
  set(FaultClass::timing_overrun, config.overrun.response);
  set(FaultClass::hal_read, config.hal_read.response);
  set(FaultClass::hal_write, config.hal_write.response);
  set(FaultClass::operator_estop, config.estop.response);
  // Plant limits share one class; the class latches and reacts as the
  // strictest of them (each limit's own response decides when it trips).
  Response limit_response{true, 0.0, false, Reaction::fallback};
  for (std::size_t i = 0; i < config.plant_limits.size(); ++i) {
    const PlantLimitSettings& l = config.plant_limits[i];
    check_response(l.response, FaultClass::plant_limit, b_.has_fallback);
    limits_[i] = l;
    limit_persist_[i] = Persistence(ticks_of(l.response.persistence_s, 1));
    limit_response.latched = limit_response.latched || l.response.latched;
    if (severity(l.response.reaction) > severity(limit_response.reaction)) limit_response.reaction = l.response.reaction;
  }
  n_limits_ = config.plant_limits.size();
  if (n_limits_ == 0) limit_response.reaction = Reaction::safe;
  det_[static_cast<std::size_t>(FaultClass::plant_limit)].response = limit_response;

  for (std::size_t i = 0; i < config.commands.size(); ++i) script_[i] = config.commands[i];
  n_script_ = config.commands.size();
  std::stable_sort(script_.begin(), script_.begin() + static_cast<std::ptrdiff_t>(n_script_),
                   [](const ScriptedCommand& a, const ScriptedCommand& b) { return a.t_s < b.t_s; });

  const double span = b_.y_high - b_.y_low;
  const double margin = config.measurement_range.margin_fraction * span;
  y_min_ok_ = b_.y_low - margin;
  y_max_ok_ = b_.y_high + margin;
  tracking_band_ = config.control_tracking.band_fraction * span;
  ramp_rate_ = std::isnan(config.ramp_rate_per_s) ? (b_.u_max - b_.u_min) : config.ramp_rate_per_s;
  if (!(ramp_rate_ > 0.0)) throw std::invalid_argument("supervisor.ramp_rate_per_s: must be > 0");
  clear_ticks_ = ticks_of(config.clear_s, kClearTicks);
  blend_ticks_ = ticks_of(config.reentry_ramp_s, kBlendTicks);
  refill_ticks_ = config.refill_ticks >= 0 ? config.refill_ticks : b_.law_refill_ticks;
  watchdog_ticks_ = ticks_of(config.watchdog.toggle_period_s, 1);

  range_p_ = Persistence(ticks_of(config.measurement_range.response.persistence_s, 1));
  tracking_p_ = Persistence(ticks_of(config.control_tracking.response.persistence_s, kTrackingTicks));
  const std::int64_t gap = std::max<std::int64_t>(refill_ticks_, 10);
  pinned_p_ = SparsePersistence(ticks_of(config.control_pinned.response.persistence_s, kPinnedTicks), gap);
  identifier_p_ = SparsePersistence(ticks_of(config.control_identifier.response.persistence_s, kIdentifierTicks), gap);
  const double max_rate = std::isnan(config.measurement_rate.max_rate_per_s)
                              ? kRateSpanPerTick * span / b_.period_s
                              : config.measurement_rate.max_rate_per_s;
  if (!(max_rate > 0.0)) throw std::invalid_argument("supervisor.measurement_rate.max_rate_per_s: must be > 0");
  rate_ = RateDetector(max_rate);
  const auto& st = config.measurement_stuck;
  stuck_ = StuckDetector(ticks_of(st.window_s, kStuckWindowTicks), st.min_std_fraction * span,
                         st.actuator_move_fraction * (b_.u_max - b_.u_min));
  const auto& la = config.control_latch;
  latch_ = LatchDetector(ticks_of(la.response.persistence_s, kLatchTicks), la.min_error_fraction * span,
                         la.shrink_fraction);
  overrun_ = OverrunDetector(config.overrun.max_consecutive, config.overrun.max_in_window, config.overrun.window_ticks);
  ramp_u_ = hold_u_ = last_u_drive_ = b_.safe_output;
}

std::int64_t Supervisor::ticks_of(double s, std::int64_t default_ticks) const {
  if (std::isnan(s)) return std::max<std::int64_t>(default_ticks, 1);
  return std::max<std::int64_t>(1, std::llround(s / b_.period_s));
}

void Supervisor::emit(EventKind kind, FaultClass c, double value) {
  if (!events_) return;
  Event e;
  e.kind = kind;
  e.tick = k_;
  e.t_s = t_s_;
  e.from = e.to = state_;
  e.fault = c;
  e.value = value;
  e.reaction = det_[static_cast<std::size_t>(c)].response.reaction;
  e.latched = det_[static_cast<std::size_t>(c)].response.latched;
  (void)events_->try_push(e);  // a full ring counts the drop (the summary reports it)
}

void Supervisor::enter(State s) {
  if (s == state_) return;
  ++tally_.transitions;
  if (events_) {
    Event e;
    e.kind = EventKind::transition;
    e.tick = k_;
    e.t_s = t_s_;
    e.from = state_;
    e.to = s;
    (void)events_->try_push(e);
  }
  state_ = s;
}

void Supervisor::reenter() {
  reseat_pending_ = true;
  refill_left_ = refill_ticks_;
  blend_left_ = blend_ticks_;
  blending_ = false;
  latch_.reset();
  tracking_p_.reset();
  rate_.forget();
  ramp_started_ = false;
}

void Supervisor::begin_tick(std::int64_t k, double t_s, std::int64_t missed) {
  k_ = k;
  t_s_ = t_s;
  if (state_ == State::init) {
    enter(State::ready);
    if (config_.auto_arm) {
      // The start of a run is the start the laws were designed for: reset
      // at the first measurement, adaptation from the first tick, no blend.
      enter(State::running);
      reseat_pending_ = reset_pending_ = true;
    }
  }
  while (next_script_ < n_script_ && script_[next_script_].t_s <= t_s + 0.5 * b_.period_s)
    (void)command(script_[next_script_++].command);
  if (missed > 0) {
    missed_total_ += missed;
    // The regressors span the gap now: no adaptation until they hold fresh
    // samples only. The law and its reference go on (a late tick is no
    // reason to restart the reference from y or blend the command).
    refill_left_ = std::max(refill_left_, refill_ticks_);
  }
  condition(FaultClass::timing_overrun, config_.overrun.response.enabled && overrun_.update(k, missed),
            static_cast<double>(missed));
  settle_state();
}

InputVerdict Supervisor::check_inputs(const hal::HalDriver& hal, hal::HalStatus read_status, bool transfer_failed) {
  const hal::InputReading& in = hal.input(b_.measured_input);
  InputVerdict v;
  v.y = in.value;
  v.fresh = in.status == hal::ChannelStatus::fresh && std::isfinite(in.value);
  const bool stale = in.status == hal::ChannelStatus::stale && std::isfinite(in.value);
  const bool lost = !v.fresh && !stale;
  // The transfer failed, the driver is not active, or its link is bus-off or down (CAN).
  const hal::LinkState link = hal.link_state();
  const bool read_failed = transfer_failed || read_status == hal::HalStatus::inactive ||
                           link == hal::LinkState::bus_off || link == hal::LinkState::down;
  condition(FaultClass::hal_read, config_.hal_read.response.enabled && read_failed, static_cast<double>(read_status));
  condition(FaultClass::measurement_lost, config_.measurement_lost.response.enabled && lost, in.age_s);
  const bool outside = !lost && (in.value < y_min_ok_ || in.value > y_max_ok_);
  condition(FaultClass::measurement_range,
            config_.measurement_range.response.enabled && range_p_.update(outside), in.value);
  // A value outside the range is the range detector's; the rate is judged between in-range samples.
  if (outside) rate_.forget();
  condition(FaultClass::measurement_rate,
            config_.measurement_rate.response.enabled && !outside && rate_.update(t_s_, in.value, v.fresh), in.value);
  condition(FaultClass::measurement_stuck,
            config_.measurement_stuck.response.enabled && stuck_.update(in.value, v.fresh, last_u_drive_), in.value);

  if (b_.estop_input >= 0) {
    const hal::InputReading& e = hal.input(static_cast<std::size_t>(b_.estop_input));
    const bool readable = e.status != hal::ChannelStatus::fault && std::isfinite(e.value);
    // Unreadable counts as pressed: a broken e-stop wire must stop the bench.
    const bool pressed = !readable || (config_.estop.active_low ? e.value < config_.estop.threshold
                                                                : e.value > config_.estop.threshold);
    condition(FaultClass::operator_estop, config_.estop.response.enabled && pressed, e.value);
  }
  bool beyond = false;
  double beyond_value = 0.0;
  for (std::size_t i = 0; i < n_limits_; ++i) {
    const hal::InputReading& r = hal.input(static_cast<std::size_t>(b_.plant_limit_inputs[i]));
    const bool readable = r.status != hal::ChannelStatus::fault && std::isfinite(r.value);
    const bool out = !readable || r.value < limits_[i].min || r.value > limits_[i].max;  // fail-safe
    if (limits_[i].response.enabled && limit_persist_[i].update(out)) {
      beyond = true;
      beyond_value = r.value;
    }
  }
  if (n_limits_ > 0) condition(FaultClass::plant_limit, beyond, beyond_value);

  // Stale within its timeout: the loop goes on on the held value, adaptation
  // frozen; once fresh again the regressors refill before it resumes.
  const bool was_stale = stale_;
  stale_ = stale;
  if (was_stale && !stale_ && refill_left_ < refill_ticks_) refill_left_ = refill_ticks_;
  if (lost) rate_.forget();
  v.usable = (v.fresh || stale) && !(active_ & (bit(FaultClass::measurement_range) | bit(FaultClass::measurement_rate) |
                                                 bit(FaultClass::measurement_stuck)));
  settle_state();
  return v;
}

void Supervisor::check_control(const control::ControlTelemetry& tm, double u_command,
                               const control::ConditionedOutput& cond, Drive drove) {
  const bool primary = drove == Drive::primary;
  bool nonfinite = primary && !std::isfinite(u_command);
  for (int i = 0; primary && i < tm.n_theta; ++i) nonfinite = nonfinite || !std::isfinite(tm.theta[static_cast<std::size_t>(i)]);
  for (int i = 0; primary && i < tm.n_estimates; ++i)
    nonfinite = nonfinite || !std::isfinite(tm.estimates[static_cast<std::size_t>(i)]);
  condition(FaultClass::control_nonfinite, config_.control_nonfinite.response.enabled && nonfinite, u_command);
  const bool pinned = primary && pinned_p_.update(k_, (tm.flags & control::kProjected) != 0);
  condition(FaultClass::control_pinned, config_.control_pinned.response.enabled && pinned, tm.theta[0]);
  const bool guarded = primary && identifier_p_.update(k_, (tm.flags & control::kIdentifierSkipped) != 0);
  condition(FaultClass::control_identifier, config_.control_identifier.response.enabled && guarded, tm.e_i);
  const bool off_band = primary && std::isfinite(tm.e_c) && std::abs(tm.e_c) > tracking_band_;
  condition(FaultClass::control_tracking, config_.control_tracking.response.enabled && tracking_p_.update(off_band),
            tm.e_c);
  const bool latched = primary && !blending_ && latch_.update(cond.saturated, tm.e_c, tm.e_c + tm.ym);
  condition(FaultClass::control_latch, config_.control_latch.response.enabled && latched, tm.e_c);
  settle_state();
}

double Supervisor::output(double u_conditioned, double u_applied_prev, double dt_s) {
  const Plan p = plan();
  blending_ = false;
  double u = b_.safe_output;
  if (p.drive != Drive::none && std::isfinite(u_conditioned)) {
    u = u_conditioned;
    if (blend_left_ > 0) {
      if (blend_left_ == blend_ticks_) blend_from_ = u_applied_prev;
      const double j = static_cast<double>(blend_ticks_ - blend_left_ + 1);
      u = blend_from_ + (u_conditioned - blend_from_) * j / static_cast<double>(blend_ticks_);
      blending_ = --blend_left_ > 0;
    }
    if (refill_left_ > 0) --refill_left_;
  } else if (state_ == State::hold) {
    u = hold_u_;
  } else if ((state_ == State::tripped || state_ == State::fault) && reaction() == Reaction::ramp) {
    if (!ramp_started_) {
      ramp_u_ = std::isfinite(u_applied_prev) ? u_applied_prev : b_.safe_output;
      ramp_started_ = true;
    }
    const double step = ramp_rate_ * dt_s;
    ramp_u_ = ramp_u_ > b_.safe_output ? std::max(b_.safe_output, ramp_u_ - step) : std::min(b_.safe_output, ramp_u_ + step);
    u = ramp_u_;
  }
  if (state_ != State::hold) hold_u_ = u;
  last_u_drive_ = u;
  return u;
}

double Supervisor::watchdog_level() {
  // Healthy: anything but a latched fault. A stalled loop stops toggling by itself.
  if (state_ != State::fault && ++wd_count_ >= watchdog_ticks_) {
    wd_count_ = 0;
    wd_high_ = !wd_high_;
  }
  return wd_high_ ? config_.watchdog.high : config_.watchdog.low;
}

bool Supervisor::check_write(hal::HalStatus write_status, const hal::OutputRecord& actuator) {
  const bool refused = write_status == hal::HalStatus::fault || write_status == hal::HalStatus::inactive ||
                       actuator.status == hal::ChannelStatus::fault;
  const bool was = (active_ & bit(FaultClass::hal_write)) != 0;
  condition(FaultClass::hal_write, config_.hal_write.response.enabled && refused, actuator.commanded);
  settle_state();
  return refused && !was && (active_ & bit(FaultClass::hal_write));
}

bool Supervisor::command(Command c) {
  bool ok = false;
  switch (c) {
    case Command::arm:
      ok = state_ == State::ready && latched_ == 0;
      if (ok) {
        enter(State::running);
        reenter();
      }
      break;
    case Command::disarm:
      ok = state_ == State::running || state_ == State::hold || state_ == State::tripped;
      if (ok) enter(State::ready);
      break;
    case Command::hold:
      ok = state_ == State::running;
      if (ok) enter(State::hold);
      break;
    case Command::resume:
      ok = state_ == State::hold;
      if (ok) {
        enter(State::running);
        reenter();
      }
      break;
    case Command::acknowledge:
      ok = state_ == State::fault;
      if (ok) {
        for (int i = 0; i < kFaultClassCount; ++i)
          if (latched_ & (1u << i)) clear(static_cast<FaultClass>(i));
        latched_ = 0;
        enter(State::ready);
      }
      break;
  }
  if (events_) {
    Event e;
    e.kind = ok ? EventKind::command_applied : EventKind::command_refused;
    e.tick = k_;
    e.t_s = t_s_;
    e.from = e.to = state_;
    e.command = c;
    (void)events_->try_push(e);
  }
  return ok;
}

void Supervisor::condition_changed(FaultClass c, bool holds, double value) {
  const auto i = static_cast<std::size_t>(c);
  Detector& d = det_[i];
  const std::uint32_t b = bit(c);
  if (holds) {
    d.clear_run = 0;
    if (!(active_ & b)) raise(c, value);
  } else if ((active_ & b) && !(latched_ & b) && ++d.clear_run >= clear_ticks_) {
    clear(c);
  }
  if (active_ & b) ++tally_.active_ticks[i];
}

void Supervisor::raise(FaultClass c, double value) {
  const auto i = static_cast<std::size_t>(c);
  const Response& r = det_[i].response;
  if (tally_.raised[i]++ == 0) {
    tally_.first_tick[i] = k_;
    tally_.first_t_s[i] = t_s_;
  }
  active_ |= bit(c);
  if (r.latched) {
    latched_ |= bit(c);
    ++tally_.latched_raised;
  }
  reaction_of_[i] = r.reaction;
  update_reaction();
  det_[i].clear_run = 0;
  emit(EventKind::fault_raised, c, value);
}

void Supervisor::clear(FaultClass c) {
  active_ &= ~bit(c);
  update_reaction();
  det_[static_cast<std::size_t>(c)].clear_run = 0;
  emit(EventKind::fault_cleared, c, 0.0);
}

Reaction Supervisor::reaction() const { return reaction_; }

void Supervisor::update_reaction() {
  Reaction worst = Reaction::safe;
  bool any = false;
  for (int i = 0; i < kFaultClassCount; ++i) {
    if (!(active_ & (1u << i))) continue;
    const Reaction r = reaction_of_[static_cast<std::size_t>(i)];
    if (!any || severity(r) > severity(worst)) worst = r;
    any = true;
  }
  reaction_ = worst;
}

void Supervisor::settle_state_changed() {
  const bool in_loop = state_ == State::running || state_ == State::hold || state_ == State::tripped;
  if (latched_ && (in_loop || state_ == State::ready)) {
    const bool was_driving = state_ == State::running;
    enter(State::fault);
    // Entering a fallback is a re-entry of the fallback controller.
    if (was_driving && reaction() == Reaction::fallback) reenter();
    ramp_started_ = false;
    return;
  }
  if (active_ && in_loop && state_ != State::tripped) {
    const bool was_driving = state_ == State::running;
    enter(State::tripped);
    if (was_driving && reaction() == Reaction::fallback) reenter();
    ramp_started_ = false;
    return;
  }
  if (!active_ && state_ == State::tripped) {
    enter(State::running);
    reenter();
  }
}

}  // namespace cmracd::daemon::supervisor
