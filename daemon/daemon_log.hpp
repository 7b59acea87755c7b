#pragma once
// The daemon's log (DESIGN.md "Operating it"): spdlog, to the journal with
// structured fields when cmracd runs under systemd (its stderr is a journal
// stream: $JOURNAL_STREAM), to stderr otherwise. Never written from the
// tick: the supervisor's events reach it through the event logger's thread
// (daemon/event_logger.hpp), the operator's and the service's messages from
// their own threads.
//
// Journal fields besides MESSAGE and PRIORITY: CMRACD_PROFILE on every entry;
// CMRACD_STATE, CMRACD_FAULT and CMRACD_TICK when the entry is about one
// (set for the calling thread by a LogFields scope), so that
//   journalctl -u cmracd@water_brake CMRACD_FAULT=measurement_lost
// finds every raise and clear of that fault.
#include <cstdint>
#include <memory>
#include <string>

#include <spdlog/logger.h>

namespace cmracd::daemon {

enum class LogTarget { automatic, console, journal };

// Made once at start; the returned logger is safe to use from any thread.
std::shared_ptr<spdlog::logger> make_daemon_logger(const std::string& profile, LogTarget target = LogTarget::automatic);

// True when stderr is the journal ($JOURNAL_STREAM names stderr's device and inode).
bool stderr_is_journal();

// Structured fields for the entries the calling thread logs while it lives.
class LogFields {
 public:
  LogFields(const char* state, const char* fault, std::int64_t tick);
  ~LogFields();
  LogFields(const LogFields&) = delete;
  LogFields& operator=(const LogFields&) = delete;
};

}  // namespace cmracd::daemon
