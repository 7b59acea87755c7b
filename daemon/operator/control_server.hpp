#pragma once
// The control socket's thread: an AF_UNIX stream socket in the runtime
// directory, poll() over it and its clients, bytes framed into messages and
// handed to the Dispatcher, replies written back without ever blocking.
// It talks to the loop only through LoopPort; it never touches the tick's
// data and the tick never waits for it. All signals are blocked on this
// thread so SIGTERM/SIGINT/SIGHUP reach the loop thread's handlers.
#include <atomic>
#include <chrono>
#include <cstddef>
#include <functional>
#include <string>
#include <thread>

#include "daemon/operator/command_parameters.hpp"
#include "daemon/operator/loop_port.hpp"
#include "daemon/operator/service_info.hpp"

namespace cmracd::daemon::op {

struct ControlServerOptions {
  std::string socket_path;
  ProgramParser parse_program;                  // SetProgram (the profile's parser)
  std::function<void(const std::string&)> log;  // non-RT journal sink, called on the server's thread
  std::size_t max_clients = 32;
  std::size_t max_message_bytes = 64 * 1024;    // no NUL within this: error reply, then closed
  std::size_t max_output_bytes = 1024 * 1024;   // a client that does not read is dropped past this
  std::chrono::milliseconds pending_poll{2};    // reply-ring poll period while a command is pending
  std::chrono::nanoseconds reply_timeout{0};    // 0: max(1 s, 5 loop periods)
  std::string vendor = "cmracd";
  std::string url;
};

class ControlServer {
 public:
  ControlServer(LoopPort& port, ServiceInfo info, ControlServerOptions options);
  ~ControlServer();  // stop()
  ControlServer(const ControlServer&) = delete;
  ControlServer& operator=(const ControlServer&) = delete;

  // Binds the socket (mode 0660) and starts the thread. A socket file left
  // by a dead daemon is replaced; one a live daemon answers on is not.
  // Throws std::runtime_error naming the path and the errno text.
  void start();

  // Closes every connection, joins the thread and removes the socket file
  // (if it is still the one this server bound). Idempotent.
  void stop();

  bool running() const { return thread_.joinable(); }
  const std::string& socket_path() const { return options_.socket_path; }

 private:
  void run() noexcept;
  void log(const std::string& line) const noexcept;

  LoopPort& port_;
  ServiceInfo info_;
  ControlServerOptions options_;
  int listen_fd_ = -1;
  int wake_fd_ = -1;  // eventfd: stop() wakes poll() at once
  unsigned long socket_inode_ = 0;
  std::atomic<bool> stop_requested_{false};
  std::thread thread_;
};

}  // namespace cmracd::daemon::op
