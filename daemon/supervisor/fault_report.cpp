#include "daemon/supervisor/fault_report.hpp"

#include <cstdio>

#include "daemon/json_number.hpp"

namespace cmracd::daemon::supervisor {

namespace {

std::string faults_list(std::uint32_t mask) {
  std::string s;
  for (int i = 0; i < kFaultClassCount; ++i)
    if (mask & (1u << i)) s += std::string(s.empty() ? "" : ", ") + to_string(static_cast<FaultClass>(i));
  return s.empty() ? "none" : s;
}

std::string event_json(const Event& e) {
  std::string j = "{\"tick\": " + std::to_string(e.tick) + ", \"t_s\": " + json_number(e.t_s) + ", \"kind\": \"" +
                  to_string(e.kind) + "\"";
  switch (e.kind) {
    case EventKind::transition:
      j += std::string(", \"from\": \"") + to_string(e.from) + "\", \"to\": \"" + to_string(e.to) + "\"";
      break;
    case EventKind::fault_raised:
      j += std::string(", \"class\": \"") + to_string(e.fault) + "\", \"value\": " + json_number(e.value) +
           ", \"reaction\": \"" + to_string(e.reaction) + "\", \"latched\": " + (e.latched ? "true" : "false");
      break;
    case EventKind::fault_cleared: j += std::string(", \"class\": \"") + to_string(e.fault) + "\""; break;
    case EventKind::command_applied:
    case EventKind::command_refused:
      j += std::string(", \"command\": \"") + to_string(e.command) + "\", \"state\": \"" + to_string(e.to) + "\"";
      break;
  }
  return j + "}";
}

std::string event_text(const Event& e) {
  char b[256];
  switch (e.kind) {
    case EventKind::transition:
      std::snprintf(b, sizeof b, "  %.3f s (tick %lld): %s -> %s\n", e.t_s, static_cast<long long>(e.tick),
                    to_string(e.from), to_string(e.to));
      break;
    case EventKind::fault_raised:
      std::snprintf(b, sizeof b, "  %.3f s (tick %lld): fault %s (value %.6g), reaction %s, %s\n", e.t_s,
                    static_cast<long long>(e.tick), to_string(e.fault), e.value, to_string(e.reaction),
                    e.latched ? "latched" : "self-clearing");
      break;
    case EventKind::fault_cleared:
      std::snprintf(b, sizeof b, "  %.3f s (tick %lld): %s cleared\n", e.t_s, static_cast<long long>(e.tick),
                    to_string(e.fault));
      break;
    case EventKind::command_applied:
    case EventKind::command_refused:
      std::snprintf(b, sizeof b, "  %.3f s (tick %lld): command %s %s in %s\n", e.t_s, static_cast<long long>(e.tick),
                    to_string(e.command), e.kind == EventKind::command_applied ? "applied" : "refused",
                    to_string(e.to));
      break;
  }
  return b;
}

}  // namespace

std::string FaultReport::to_json() const {
  std::string j = std::string("{\"ended_by\": \"") + ended_by + "\", \"stop_latency_ms\": " +
                  (stop_latency_s >= 0 ? json_number(1e3 * stop_latency_s) : std::string("null")) +
                  ", \"safe_state_confirmed\": " +
                  (safe_state_confirmed ? "true" : "false") + ", \"final_state\": \"" + to_string(final_state) +
                  "\", \"faults_raised\": " +
                  std::to_string(tally.total_raised()) + ", \"latched_faults\": " + std::to_string(tally.latched_raised) +
                  ", \"missed_deadlines\": " + std::to_string(missed_deadlines) + ", \"active_at_end\": [";
  bool first = true;
  for (int i = 0; i < kFaultClassCount; ++i) {
    if (!(active_at_end & (1u << i))) continue;
    j += std::string(first ? "" : ", ") + "\"" + to_string(static_cast<FaultClass>(i)) + "\"";
    first = false;
  }
  j += "], \"classes\": {";
  first = true;
  for (int i = 0; i < kFaultClassCount; ++i) {
    if (tally.raised[i] == 0 && tally.active_ticks[i] == 0) continue;
    j += std::string(first ? "" : ", ") + "\"" + to_string(static_cast<FaultClass>(i)) + "\": {\"raised\": " +
         std::to_string(tally.raised[i]) + ", \"first_t_s\": " + json_number(tally.first_t_s[i]) +
         ", \"first_tick\": " + std::to_string(tally.first_tick[i]) + ", \"active_ticks\": " +
         std::to_string(tally.active_ticks[i]) + "}";
    first = false;
  }
  j += "}, \"events\": [";
  for (std::size_t i = 0; i < events.size(); ++i) j += std::string(i ? ",\n    " : "\n    ") + event_json(events[i]);
  j += std::string(events.empty() ? "" : "\n  ") + "], \"events_dropped\": " + std::to_string(events_dropped) + "}";
  return j;
}

std::string FaultReport::to_text() const {
  char latency[64] = "";
  if (stop_latency_s >= 0) std::snprintf(latency, sizeof latency, " (safe %.1f ms after it)", 1e3 * stop_latency_s);
  std::string t = std::string("ended by ") + ended_by + latency + "; safe state " +
                  (safe_state_confirmed ? "confirmed by the driver" : "NOT CONFIRMED by the driver") + "\n" +
                  "supervisor: ended in " + to_string(final_state) + ", " +
                  std::to_string(tally.total_raised()) + " faults raised (" + std::to_string(tally.latched_raised) +
                  " latched), active at the end: " + faults_list(active_at_end) + "; missed deadlines " +
                  std::to_string(missed_deadlines) + "\n";
  for (int i = 0; i < kFaultClassCount; ++i) {
    if (tally.raised[i] == 0) continue;
    char b[200];
    std::snprintf(b, sizeof b, "  %s: raised %llu times, first at %.3f s, active %llu ticks\n",
                  to_string(static_cast<FaultClass>(i)), static_cast<unsigned long long>(tally.raised[i]),
                  tally.first_t_s[i], static_cast<unsigned long long>(tally.active_ticks[i]));
    t += b;
  }
  // Commands and transitions only matter with faults or commands; the normal start is INIT -> READY -> RUNNING.
  if (went_wrong() || events.size() > 2) {
    const std::size_t shown = events.size() < 40 ? events.size() : 40;
    for (std::size_t i = 0; i < shown; ++i) t += event_text(events[i]);
    if (shown < events.size()) t += "  ... " + std::to_string(events.size() - shown) + " more events in the JSON summary\n";
  }
  if (events_dropped) t += "  " + std::to_string(events_dropped) + " events dropped (the event ring was full)\n";
  return t;
}

}  // namespace cmracd::daemon::supervisor
