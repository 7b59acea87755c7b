#include "daemon/event_logger.hpp"

#include <chrono>
#include <cstdio>
#include <string>

#include "daemon/daemon_log.hpp"

namespace cmracd::daemon {

namespace {
constexpr auto kPollInterval = std::chrono::milliseconds(20);  // an event is in the journal within this
}

std::string describe_event(const supervisor::Event& e) {
  using namespace supervisor;
  char buf[256];
  switch (e.kind) {
    case EventKind::transition:
      std::snprintf(buf, sizeof buf, "state %s -> %s (tick %lld, t = %.3f s)", to_string(e.from), to_string(e.to),
                    static_cast<long long>(e.tick), e.t_s);
      break;
    case EventKind::fault_raised:
      std::snprintf(buf, sizeof buf, "fault raised: %s (value %.6g, reaction %s%s; tick %lld, t = %.3f s)",
                    to_string(e.fault), e.value, to_string(e.reaction), e.latched ? ", latched" : "",
                    static_cast<long long>(e.tick), e.t_s);
      break;
    case EventKind::fault_cleared:
      std::snprintf(buf, sizeof buf, "fault cleared: %s (tick %lld, t = %.3f s)", to_string(e.fault),
                    static_cast<long long>(e.tick), e.t_s);
      break;
    case EventKind::command_applied:
    case EventKind::command_refused:
      std::snprintf(buf, sizeof buf, "command %s %s in %s (tick %lld, t = %.3f s)", to_string(e.command),
                    e.kind == EventKind::command_applied ? "applied" : "refused", to_string(e.to),
                    static_cast<long long>(e.tick), e.t_s);
      break;
  }
  return buf;
}

EventLogger::EventLogger(SpscRing<supervisor::Event>& ring, std::shared_ptr<spdlog::logger> log)
    : ring_(ring), log_(std::move(log)) {}

EventLogger::~EventLogger() { stop(); }

void EventLogger::start() { thread_.start(kPollInterval, [this] { drain(); }); }

void EventLogger::stop() { thread_.stop(); }

void EventLogger::drain() {
  using namespace supervisor;
  Event e;
  while (ring_.try_pop(e)) {
    events_.push_back(e);
    const bool about_fault = e.kind == EventKind::fault_raised || e.kind == EventKind::fault_cleared;
    const LogFields fields(to_string(e.to), about_fault ? to_string(e.fault) : nullptr, e.tick);
    const auto level = e.kind == EventKind::fault_raised      ? spdlog::level::warn
                       : e.kind == EventKind::command_refused ? spdlog::level::warn
                                                              : spdlog::level::info;
    log_->log(level, "{}", describe_event(e));
  }
}

}  // namespace cmracd::daemon
