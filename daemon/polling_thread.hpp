#pragma once
// A service thread of normal priority (the logger, the saver, the systemd
// notifier): it does its work every `interval` until stopped and, if asked,
// once more after the stop so that nothing handed to it meanwhile is lost.
// The process's stop signals are blocked in it: they are the loop thread's,
// whose sleep they must interrupt (daemon/stop_signals.hpp).
#include <atomic>
#include <chrono>
#include <functional>
#include <thread>
#include <utility>

#include "daemon/stop_signals.hpp"

namespace cmracd::daemon {

class PollingThread {
 public:
  PollingThread() = default;
  ~PollingThread() { stop(); }
  PollingThread(const PollingThread&) = delete;
  PollingThread& operator=(const PollingThread&) = delete;

  void start(std::chrono::nanoseconds interval, std::function<void()> work, bool final_pass = true) {
    stop_.store(false);
    StopSignals::block();  // the new thread inherits the mask
    thread_ = std::thread([this, interval, final_pass, work = std::move(work)] {
      while (!stop_.load()) {
        work();
        std::this_thread::sleep_for(interval);
      }
      if (final_pass) work();
    });
    StopSignals::unblock();
  }

  // Joins the thread (after its final pass). Idempotent.
  void stop() {
    if (!thread_.joinable()) return;
    stop_.store(true);
    thread_.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace cmracd::daemon
