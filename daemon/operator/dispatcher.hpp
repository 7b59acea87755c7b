#pragma once
// The operator interface's logic, without sockets: one message in, replies
// out, plus the bookkeeping between them: who holds control, which
// connection waits for which command's LoopReply, when that wait times out,
// and which connections Watch at what rate. The socket's thread
// (control_server.hpp) is its only user; the tests drive it directly with
// a fake loop on the other end of the LoopPort.
//
// Calls on one connection are answered in order (varlink): while a command
// waits for the loop, later calls on that connection wait behind it. Watch
// updates are the exception: they interleave with the answers to later calls.
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "daemon/operator/command_parameters.hpp"
#include "daemon/operator/control_ownership.hpp"
#include "daemon/operator/loop_port.hpp"
#include "daemon/operator/peer_credentials.hpp"
#include "daemon/operator/service_info.hpp"

namespace cmracd::daemon::op {

// One reply for one connection (the NUL terminator is the sender's job).
struct Outgoing {
  ClientId client = 0;
  std::string message;
  bool close_after = false;  // the connection is closed once this is sent
};

struct DispatcherOptions {
  ProgramParser parse_program;              // SetProgram; empty: SetProgram refused
  DaemonIdentity identity;                  // whose peers may change things
  std::chrono::nanoseconds reply_timeout{0};  // 0: max(1 s, 5 loop periods)
  std::string vendor = "cmracd";
  std::string url;
  std::size_t max_queued_calls = 32;        // per connection, behind a pending command
  std::uint64_t first_command_id = 1;       // ids must not repeat while old replies may arrive
  std::function<void(const std::string&)> log;  // ownership and commands (the journal)
};

class Dispatcher {
 public:
  using Clock = std::chrono::steady_clock;

  static constexpr double kMinWatchRateHz = 0.1;
  static constexpr double kMaxWatchRateHz = 100.0;
  static constexpr double kDefaultWatchRateHz = 2.0;
  static constexpr int kMaxNesting = 64;          // deeper JSON is refused unparsed
  static constexpr std::size_t kMaxNameBytes = 128;  // TakeControl's name

  Dispatcher(LoopPort& port, ServiceInfo info, DispatcherOptions options);

  // One complete message from `client` (framing already removed).
  void handle(ClientId client, const PeerCredentials& peer, std::string_view message, Clock::time_point now,
              std::vector<Outgoing>& out);

  // The framer overflowed: an error reply, then the connection closes.
  void message_too_long(ClientId client, std::size_t max_bytes, std::vector<Outgoing>& out);

  // One answer from the loop. A reply nobody waits for (timed out, or its
  // connection closed) is discarded.
  void on_reply(const LoopReply& reply, Clock::time_point now, std::vector<Outgoing>& out);

  // Pops every reply the loop has pushed and handles it.
  void drain_replies(Clock::time_point now, std::vector<Outgoing>& out);

  // The connection closed: its control, its pending command's reply and
  // its Watch go with it.
  void on_disconnect(ClientId client);

  // Timeouts of pending commands and due Watch updates.
  void tick(Clock::time_point now, std::vector<Outgoing>& out);

  // A command waits for the loop: the caller must poll the reply ring.
  bool has_pending() const { return !pending_by_id_.empty(); }

  // The connection still expects something: a command's reply, a queued
  // call's, or Watch updates (the server keeps a half-closed one open).
  bool expects_replies(ClientId client) const;

  // When tick() next has something to do (a Watch due or a timeout).
  std::optional<Clock::time_point> next_deadline() const;

  std::chrono::nanoseconds reply_timeout() const { return reply_timeout_; }
  const ControlOwnership& ownership() const { return ownership_; }

 private:
  struct Pending {
    std::uint64_t id = 0;
    Clock::time_point deadline;
    bool oneway = false;
    std::string method;
  };
  struct WatchStream {
    Clock::duration interval{};
    Clock::time_point next_due;
  };
  struct ClientState {
    PeerCredentials peer;
    std::optional<Pending> pending;
    std::deque<std::string> queued;  // calls waiting behind `pending`
    std::optional<WatchStream> watch;
  };
  struct Call;

  ClientState& client_state(ClientId client, const PeerCredentials& peer);
  void process(ClientId client, ClientState& state, std::string_view message, Clock::time_point now,
               std::vector<Outgoing>& out);
  void process_queued(ClientId client, Clock::time_point now, std::vector<Outgoing>& out);
  void dispatch(const Call& call, ClientState& state, Clock::time_point now, std::vector<Outgoing>& out);
  void take_control(const Call& call, ClientState& state, std::vector<Outgoing>& out);
  void release_control(const Call& call, std::vector<Outgoing>& out);
  void command(const Call& call, ClientState& state, Clock::time_point now, std::vector<Outgoing>& out);
  void watch(const Call& call, ClientState& state, Clock::time_point now, std::vector<Outgoing>& out);
  std::string status_reply(bool continues) const;
  void log(const std::string& line) const;

  LoopPort& port_;
  ServiceInfo info_;
  DispatcherOptions options_;
  std::chrono::nanoseconds reply_timeout_;
  ControlOwnership ownership_;
  std::map<ClientId, ClientState> clients_;
  std::map<std::uint64_t, ClientId> pending_by_id_;
  std::uint64_t next_command_id_;
};

}  // namespace cmracd::daemon::op
