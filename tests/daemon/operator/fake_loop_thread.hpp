#pragma once
// A thread standing in for the tick behind a LoopPort: every millisecond it
// applies the queued commands (Resume is refused "not in HOLD"; Arm makes
// the state RUNNING), records them, and publishes a status.
#include <atomic>
#include <chrono>
#include <cstring>
#include <mutex>
#include <thread>
#include <vector>

#include "daemon/operator/loop_port.hpp"

namespace cmracd::daemon::op::test {

using namespace std::chrono_literals;

// Stands in for the tick: applies every command, publishes a status.
class FakeLoopThread {
 public:
  explicit FakeLoopThread(LoopPort& port) : port_(port), thread_([this]() { run(); }) {}
  ~FakeLoopThread() {
    stop_ = true;
    thread_.join();
  }
  std::atomic<bool> stall{false};

  std::vector<LoopCommand> received() {
    std::lock_guard<std::mutex> lock(mutex_);
    return received_;
  }

 private:
  void run() {
    StatusSnapshot s;
    while (!stop_) {
      ++s.tick;
      s.t_s = static_cast<double>(s.tick) * 0.001;
      LoopCommand c;
      while (!stall && port_.commands.try_pop(c)) {
        if (c.kind == CommandKind::arm) s.state = supervisor::State::running;
        {
          std::lock_guard<std::mutex> lock(mutex_);
          received_.push_back(c);
        }
        LoopReply r;
        r.id = c.id;
        r.outcome = c.kind == CommandKind::resume ? Outcome::refused : Outcome::applied;
        r.tick = s.tick;
        std::strncpy(r.reason.data(), "not in HOLD", r.reason.size() - 1);
        port_.replies.try_push(r);
      }
      port_.status.store(s);
      port_.ticks.fetch_add(1);
      std::this_thread::sleep_for(1ms);
    }
  }
  LoopPort& port_;
  std::mutex mutex_;
  std::vector<LoopCommand> received_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace cmracd::daemon::op::test
