#pragma once
// The daemon's housekeeping thread (normal priority, never the tick's):
//  - systemd's notify protocol (libsystemd sd_notify; nothing is sent when
//    $NOTIFY_SOCKET is unset): STATUS= lines with the supervisor's state as
//    it changes, and WATCHDOG=1 every half $WATCHDOG_USEC — but only while
//    the loop's tick counter advances (LoopPort::ticks). A loop that stalls
//    (a driver blocked, the tick stuck) stops the pings, systemd kills and
//    restarts cmracd, and the supervisor's hardware-watchdog output stops
//    toggling at the same time, since it is the tick that toggles it.
//  - SIGHUP's reload: the new profile is loaded and checked here (the loop
//    runs on); a bad one is refused with its error in the log and the old
//    one keeps running; a good one is offered to the tick, which accepts it
//    only while disarmed (op::LoopPort::reload).
// "The loop advances": a tick was seen within period + half the watchdog
// interval (+ 100 ms), so a slow profile (a 10 s period) is not a stall.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include <spdlog/logger.h>

#include "daemon/operator/loop_port.hpp"
#include "daemon/polling_thread.hpp"

namespace cmracd::daemon {

class ServiceThread {
 public:
  // check_reload: loads and checks the profile again; "" when it is good
  // (the caller keeps it for the next run), else the error to log.
  ServiceThread(op::LoopPort& port, double period_s, std::shared_ptr<spdlog::logger> log,
                std::function<std::string()> check_reload);
  ~ServiceThread();
  ServiceThread(const ServiceThread&) = delete;
  ServiceThread& operator=(const ServiceThread&) = delete;

  void start();
  void stop();

  // READY=1 (the HAL is active), STOPPING=1 (the orderly stop began),
  // RELOADING=1 (a reload was accepted; READY=1 follows with the new run).
  void notify_ready();
  void notify_stopping();
  void notify_reloading();

  bool watchdog_enabled() const { return watchdog_ns_ > 0; }
  std::uint64_t watchdog_pings() const { return pings_.load(); }

 private:
  void step();
  void watch_loop(std::int64_t now);
  void update_status();
  void handle_reload();
  void follow_reload();

  op::LoopPort& port_;
  std::int64_t period_ns_;
  std::shared_ptr<spdlog::logger> log_;
  std::function<std::string()> check_reload_;
  std::int64_t watchdog_ns_ = 0;  // WATCHDOG_USEC in ns; 0: no watchdog
  std::int64_t last_ping_ns_ = 0, last_advance_ns_ = 0;
  std::uint64_t last_ticks_ = 0;
  bool stalled_ = false;
  int last_state_ = -1;
  std::uint32_t last_faults_ = 0;
  bool reload_waiting_ = false;
  std::atomic<std::uint64_t> pings_{0};
  PollingThread thread_;
};

}  // namespace cmracd::daemon
