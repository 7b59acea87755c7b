#include "daemon/operator/interface_description.hpp"

namespace cmracd::daemon::op {

// Kept by hand beside the dispatcher: the tests check that every method the
// dispatcher knows and every error it can send appear here.
std::string_view control_interface_description() {
  return R"IDL(# The operator interface of cmracd, the adaptive load-control daemon.
# Any client may read (GetStatus, Watch, GetTiming). Every other method needs
# the caller to hold control (TakeControl) and a peer uid of 0 or the daemon's
# euid, or a peer gid equal to the daemon's egid. Commands take effect at a
# tick boundary; their reply says at which tick.
interface io.cmracd.Control

type Timing (
  period_s: ?float,
  last_latency_ns: int,
  max_latency_ns: int,
  mean_latency_ns: ?float,
  overruns: int,
  skipped_ticks: int,
  last_tick_work_ns: int,
  max_tick_work_ns: int
)

type Counters (
  fault_ticks: int,
  commands_applied: int,
  commands_refused: int,
  log_rows_dropped: int,
  events_dropped: int,
  parameters_saved: int
)

type Units (y: string, u: string)

# Signals are null when not finite. Fault classes by name
# (docs/supervisor.md); parameters and estimates by the driving
# controller's names.
type Status (
  tick: int,
  t_s: ?float,
  state: (INIT, READY, RUNNING, HOLD, TRIPPED, FAULT),
  active_faults: []string,
  latched_faults: []string,
  setpoint: ?float,
  setpoint_target: ?float,
  operator_setpoint: bool,
  r: ?float,
  y: ?float,
  u: ?float,
  e_c: ?float,
  controller: string,
  driving: (none, controller, fallback, unknown),
  frozen: bool,
  parameters: [string]?float,
  estimates: [string]?float,
  timing: Timing,
  counters: Counters,
  profile: string,
  units: Units,
  owner: ?string
)

# The latest published status.
method GetStatus() -> (status: Status)

# The status at rate_hz (0.1 to 100, default 2) until the client
# disconnects; needs "more": true.
method Watch(rate_hz: ?float) -> (status: Status)

# The loop's timing figures.
method GetTiming() -> (tick: int, timing: Timing)

# Takes control for this connection (idempotent for the owner). It is
# released by ReleaseControl or when the connection closes.
method TakeControl(name: ?string) -> (owner: string)

method ReleaseControl() -> ()

# The supervisor's commands (docs/supervisor.md).
method Arm() -> (outcome: (applied), tick: int)
method Disarm() -> (outcome: (applied), tick: int)
method Hold() -> (outcome: (applied), tick: int)
method Resume() -> (outcome: (applied), tick: int)
method AcknowledgeFaults() -> (outcome: (applied), tick: int)

# Replaces the program by a set-point: a step, or a ramp at ramp_per_s
# (engineering units per second, >= 0; 0 is a step).
method SetSetpoint(value: float, ramp_per_s: ?float) -> (outcome: (applied), tick: int)

# A new reference program, written like a profile's reference.program,
# e.g. {"kind": "square", "offset": 35, "amplitude": 5, "period_s": 400}.
method SetProgram(program: object) -> (outcome: (applied), tick: int)

# Switches to one of the profile's controllers, by name.
method SwitchController(to: string) -> (outcome: (applied), tick: int)

# Adaptation frozen (the laws step without adapting) or resumed.
method Freeze() -> (outcome: (applied), tick: int)
method Unfreeze() -> (outcome: (applied), tick: int)

# The driving law restarts from its initial parameters.
method ResetAdaptation() -> (outcome: (applied), tick: int)

# The adapted state is written to the state directory.
method SaveParameters() -> (outcome: (applied), tick: int)

# Another connection holds control.
error Busy (owner: string)

# This connection does not hold control (owner: who does, if anyone).
error NotOwner (owner: ?string)

# The peer's credentials do not allow changing anything.
error PermissionDenied (uid: int, gid: int)

# The loop's command queue is full; try again.
error QueueFull ()

# The loop refused the command at a tick boundary.
error Refused (reason: string, tick: int)

# The loop did not answer in time; the command may still take effect.
error Timeout (timeout_s: float)

# The message was not a JSON object with a method; the connection stays open.
error MalformedMessage (reason: string)

# No NUL within max_bytes: the connection is closed.
error MessageTooLong (max_bytes: int)

# Too many calls queued on one connection behind a pending command: closed.
error TooManyCalls (max_calls: int)

# A bug in the daemon; the call had no effect.
error InternalError (reason: string)
)IDL";
}

std::string_view service_interface_description() {
  return R"IDL(# The Varlink Service Interface is provided by every varlink service. It
# describes the service and the interfaces it implements.
interface org.varlink.service

# Get a list of all the interfaces a service provides and information
# about the implementation.
method GetInfo() -> (
  vendor: string,
  product: string,
  version: string,
  url: string,
  interfaces: []string
)

# Get the description of an interface that is implemented by this service.
method GetInterfaceDescription(interface: string) -> (description: string)

# The requested interface was not found.
error InterfaceNotFound (interface: string)

# The requested method was not found
error MethodNotFound (method: string)

# The interface defines the requested method, but the service does not
# implement it.
error MethodNotImplemented (method: string)

# One of the passed parameters is invalid.
error InvalidParameter (parameter: string)

# Client is denied access
error PermissionDenied ()

# Method is expected to be called with 'more' set to true, but wasn't
error ExpectedMore ()
)IDL";
}

}  // namespace cmracd::daemon::op
