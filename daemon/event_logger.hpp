#pragma once
// The supervisor's events, from the tick's ring to the daemon's log
// (daemon/daemon_log.hpp) as they happen: a thread of normal priority pops
// them, logs each one with its journal fields and keeps them for the run's
// summary. The tick only pushes into the ring (full: dropped and counted).
#include <memory>
#include <vector>

#include <spdlog/logger.h>

#include "daemon/polling_thread.hpp"
#include "daemon/spsc_ring.hpp"
#include "daemon/supervisor/supervisor_event.hpp"

namespace cmracd::daemon {

class EventLogger {
 public:
  EventLogger(SpscRing<supervisor::Event>& ring, std::shared_ptr<spdlog::logger> log);
  ~EventLogger();
  EventLogger(const EventLogger&) = delete;
  EventLogger& operator=(const EventLogger&) = delete;

  void start();
  // Joins the thread after logging what is left in the ring.
  void stop();
  // Every event popped, in order (after stop()).
  std::vector<supervisor::Event> take_events() { return std::move(events_); }

 private:
  void drain();

  SpscRing<supervisor::Event>& ring_;
  std::shared_ptr<spdlog::logger> log_;
  std::vector<supervisor::Event> events_;
  PollingThread thread_;
};

// One line for an event ("fault raised: measurement_lost ...").
std::string describe_event(const supervisor::Event& e);

}  // namespace cmracd::daemon
