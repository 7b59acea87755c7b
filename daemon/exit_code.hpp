#pragma once
// cmracd's exit codes (DESIGN.md "Exit codes", docs/supervisor.md): what a
// script or systemd learns of a run without reading its summary. A run
// that went wrong never exits 0; when several things went wrong, the most
// severe one is the code (a fault before lost data before an odd signal).
namespace cmracd::daemon {

enum ExitCode : int {
  kExitOk = 0,                // finished its duration, or stopped as asked (SIGTERM, SIGINT); nothing went wrong
  kExitRuntime = 1,           // could not run: the HAL would not activate, real-time refused, an output unwritable
  kExitConfig = 2,            // bad configuration or arguments (file, line, key path, rule)
  kExitFault = 3,             // a fault was raised during the run, it ended in FAULT, or the safe state was not confirmed
  kExitDataLost = 4,          // log rows or the summary were lost (I/O error, full ring on the real clock)
  kExitUnexpectedSignal = 5,  // stopped by a signal that is no stop request (QUIT, USR1, USR2, ALRM; HUP reloads)
};

struct RunOutcome {
  bool faults = false;               // supervisor: any fault raised, or ended in FAULT
  bool safe_state_confirmed = true;  // the driver confirmed the safe value at the stop
  bool data_lost = false;
  bool unexpected_signal = false;
};

inline int exit_code(const RunOutcome& o) {
  if (o.faults || !o.safe_state_confirmed) return kExitFault;
  if (o.data_lost) return kExitDataLost;
  if (o.unexpected_signal) return kExitUnexpectedSignal;
  return kExitOk;
}

}  // namespace cmracd::daemon
