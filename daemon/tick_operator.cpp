// The operator's commands at a tick boundary and the status the tick
// publishes (DESIGN.md: "Commands from outside ... enter through a wait-free
// queue and take effect at a tick boundary"). Everything here runs in the
// tick: it allocates nothing, locks nothing, logs nothing; a refusal's
// reason is written into the reply's fixed buffer.
#include <cmath>
#include <cstdio>

#include "daemon/monotonic_ns.hpp"
#include "daemon/tick_pipeline.hpp"

namespace cmracd::daemon {

namespace {

constexpr int kMaxCommandsPerTick = 8;  // the rest wait for the next tick: a tick's work stays bounded

void set_reason(op::LoopReply& reply, const char* what, supervisor::State s) {
  std::snprintf(reply.reason.data(), reply.reason.size(), "%s (the supervisor is %s)", what, supervisor::to_string(s));
}

void set_reason(op::LoopReply& reply, const char* what) {
  std::snprintf(reply.reason.data(), reply.reason.size(), "%s", what);
}

supervisor::Command supervisor_command(op::CommandKind k) {
  switch (k) {
    case op::CommandKind::arm: return supervisor::Command::arm;
    case op::CommandKind::disarm: return supervisor::Command::disarm;
    case op::CommandKind::hold: return supervisor::Command::hold;
    case op::CommandKind::resume: return supervisor::Command::resume;
    default: return supervisor::Command::acknowledge;
  }
}

}  // namespace

void TickPipeline::attach_operator(op::LoopPort* port, AdaptationExport* exports, std::int64_t save_period_ticks) {
  port_ = port;
  exports_ = exports;
  save_period_ticks_ = save_period_ticks;
}

void TickPipeline::apply_operator_commands(std::int64_t k, double y) {
  // SIGHUP's reload: only while disarmed (a new profile must not take over a running bench).
  if (port_->reload.load(std::memory_order_acquire) == op::LoopPort::reload_pending) {
    const supervisor::State s = supervisor_.state();
    if (s == supervisor::State::ready || s == supervisor::State::init) {
      end_requested_ = true;
      port_->reload.store(op::LoopPort::reload_accepted, std::memory_order_release);
    } else {
      port_->reload_refused_in.store(static_cast<int>(s), std::memory_order_relaxed);
      port_->reload.store(op::LoopPort::reload_refused, std::memory_order_release);
    }
  }
  op::LoopCommand c;
  for (int n = 0; n < kMaxCommandsPerTick && port_->commands.try_pop(c); ++n) {
    op::LoopReply reply;
    reply.id = c.id;
    reply.tick = static_cast<std::uint64_t>(k);
    const bool ok = apply(c, y, reply);
    reply.outcome = ok ? op::Outcome::applied : op::Outcome::refused;
    if (ok) {
      reply.reason[0] = '\0';
      ++commands_applied_;
    } else {
      ++commands_refused_;
    }
    // The socket's thread drains the replies as it pushes commands (same
    // capacity), so this is full only if that thread is gone: then nobody waits.
    (void)port_->replies.try_push(reply);
  }
}

bool TickPipeline::apply(const op::LoopCommand& c, double y, op::LoopReply& reply) {
  const supervisor::State s = supervisor_.state();
  switch (c.kind) {
    case op::CommandKind::arm:
    case op::CommandKind::disarm:
    case op::CommandKind::hold:
    case op::CommandKind::resume:
    case op::CommandKind::acknowledge_faults:
      if (supervisor_.command(supervisor_command(c.kind))) return true;
      if (c.kind == op::CommandKind::arm && s == supervisor::State::fault)
        set_reason(reply, "a latched fault must be acknowledged first", s);
      else
        set_reason(reply, "not allowed in this state", s);
      return false;
    case op::CommandKind::set_setpoint: {
      const hal::LinearScaling& ys = hal_.input_config(config_.measured_input).scaling;
      if (!std::isfinite(c.value) || c.value < ys.eng_low() || c.value > ys.eng_high()) {
        std::snprintf(reply.reason.data(), reply.reason.size(),
                      "set-point outside the measured channel's range [%.6g, %.6g]", ys.eng_low(), ys.eng_high());
        return false;
      }
      if (!std::isfinite(c.ramp_per_s) || c.ramp_per_s < 0.0) {
        set_reason(reply, "ramp_per_s must be a finite number >= 0");
        return false;
      }
      // The ramp starts from the set-point in force (the program's, or the last operator value).
      if (!operator_sp_.active) operator_sp_.value = std::isfinite(setpoint_) ? setpoint_ : y;
      operator_sp_.active = true;
      operator_sp_.target = c.value;
      operator_sp_.rate_per_s = c.ramp_per_s;
      return true;
    }
    case op::CommandKind::set_program:
      config_.program = c.program;  // validated by the socket's thread (the profile's parser)
      program_state_ = control::initial_state(config_.program);
      program_t0_ = static_cast<double>(k_) * config_.period_s;
      operator_sp_.active = false;
      return true;
    case op::CommandKind::switch_controller: {
      ControllerSlot* to = c.controller == 0 ? &controller_ : c.controller == 1 ? fallback_ : nullptr;
      if (!to) {
        set_reason(reply, "no such controller");
        return false;
      }
      if (to != selected_) {
        selected_ = to;
        supervisor_.request_reentry();  // bumpless: re-seated at the operating point, the command blended
      }
      return true;
    }
    case op::CommandKind::freeze:
      frozen_ = true;
      return true;
    case op::CommandKind::unfreeze:
      frozen_ = false;
      return true;
    case op::CommandKind::reset_adaptation:
      controller_.clear_warm_start();
      if (fallback_) fallback_->clear_warm_start();
      supervisor_.request_reset();
      return true;
    case op::CommandKind::save_parameters:
      if (!exports_) {
        set_reason(reply, "no state directory: cmracd runs without --state-dir");
        return false;
      }
      save_requested_ = true;  // offered at the end of this tick (or the next, while the saver is busy)
      return true;
    case op::CommandKind::reload:
      set_reason(reply, "reload is SIGHUP's, not a socket command");
      return false;
  }
  set_reason(reply, "unknown command");
  return false;
}

double TickPipeline::operator_setpoint(double, double dt) {
  OperatorSetpoint& o = operator_sp_;
  if (o.rate_per_s <= 0.0) {
    o.value = o.target;
  } else {
    const double step = o.rate_per_s * dt;
    o.value = std::fabs(o.target - o.value) <= step ? o.target : o.value + std::copysign(step, o.target - o.value);
  }
  return o.value;
}

void TickPipeline::publish_status(const op::TimingFigures& timing) {
  if (!port_) return;
  op::StatusSnapshot st;
  st.tick = static_cast<std::uint64_t>(k_);
  st.t_s = record_.t_s;
  st.state = supervisor_.state();
  st.active_faults = supervisor_.active_faults();
  st.latched_faults = supervisor_.latched_faults();
  st.setpoint = setpoint_;
  st.setpoint_target = operator_sp_.active ? operator_sp_.target : setpoint_;
  st.operator_setpoint = operator_sp_.active;
  st.r = record_.r;
  st.y = record_.y;
  st.u = record_.u;
  st.e_c = record_.e_c;
  st.controller = selected_ == &controller_ ? 0 : 1;
  st.driving = driving_;
  st.frozen = frozen_;
  const control::ControlTelemetry& tm = selected_->telemetry();
  st.n_theta = tm.n_theta;
  st.n_estimates = tm.n_estimates;
  st.theta = tm.theta;
  st.estimates = tm.estimates;
  st.timing = timing;
  st.fault_ticks = fault_ticks_;
  st.commands_applied = commands_applied_;
  st.commands_refused = commands_refused_;
  st.log_rows_dropped = log_ ? log_->dropped() : 0;
  st.events_dropped = events_ ? events_->dropped() : 0;
  st.parameters_saved = exports_ ? exports_->saved.load(std::memory_order_relaxed) : 0;
  port_->status.store(st);
  port_->ticks.store(static_cast<std::uint64_t>(k_) + 1, std::memory_order_release);
}

}  // namespace cmracd::daemon
