#include "daemon/operator/control_server.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <map>
#include <stdexcept>
#include <vector>

#include "daemon/operator/dispatcher.hpp"
#include "daemon/operator/message_framing.hpp"

namespace cmracd::daemon::op {

namespace {

using Clock = Dispatcher::Clock;

std::string errno_text(int e) { return std::strerror(e); }

[[noreturn]] void fail(const std::string& what, const std::string& path, int e) {
  throw std::runtime_error("control socket " + path + ": " + what + ": " + errno_text(e));
}

sockaddr_un address_of(const std::string& path) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof(addr.sun_path)) {
    throw std::runtime_error("control socket " + path + ": path empty or longer than " +
                             std::to_string(sizeof(addr.sun_path) - 1) + " bytes");
  }
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  return addr;
}

// A socket file already at `path`: a live daemon's (refuse: two daemons on
// one instance would fight over the bench) or a dead one's (remove it).
void clear_stale_socket(const std::string& path, const sockaddr_un& addr) {
  struct stat st{};
  if (lstat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return;
    fail("cannot inspect", path, errno);
  }
  if (!S_ISSOCK(st.st_mode)) throw std::runtime_error("control socket " + path + ": exists and is not a socket");
  const int probe = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (probe < 0) fail("socket()", path, errno);
  const int rc = connect(probe, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr));
  const int e = errno;
  close(probe);
  if (rc == 0) throw std::runtime_error("control socket " + path + ": another daemon is listening on it");
  if (e != ECONNREFUSED) fail("cannot probe the existing socket", path, e);
  if (unlink(path.c_str()) != 0 && errno != ENOENT) fail("cannot remove the stale socket", path, errno);
}

struct Connection {
  int fd = -1;
  PeerCredentials peer;
  MessageFramer framer;
  std::string output;            // bytes not yet accepted by the kernel
  std::size_t output_start = 0;
  bool read_closed = false;      // the peer sent EOF: answer what it asked, then close
  bool closing = false;          // stop reading; close once `output` is sent
  Clock::time_point close_by{};  // ... or at this time regardless
  bool dead = false;             // to be closed now

  explicit Connection(std::size_t max_message) : framer(max_message) {}
  std::size_t pending_output() const { return output.size() - output_start; }
};

// The state of one run of the server's thread.
class ServerLoop {
 public:
  ServerLoop(LoopPort& port, const ServiceInfo& info, const ControlServerOptions& options, int listen_fd, int wake_fd,
             std::atomic<bool>& stop, std::function<void(const std::string&)> log)
      : options_(options), listen_fd_(listen_fd), wake_fd_(wake_fd), stop_(stop), log_(std::move(log)),
        dispatcher_(port, info, dispatcher_options(options)) {}

  ~ServerLoop() {
    for (auto& [id, c] : connections_) close(c.fd);
  }

  void run() {
    std::vector<pollfd> fds;
    std::vector<ClientId> ids;
    while (!stop_.load(std::memory_order_acquire)) {
      fds.clear();
      ids.clear();
      fds.push_back({wake_fd_, POLLIN, 0});
      fds.push_back({listen_fd_, POLLIN, 0});
      for (auto& [id, c] : connections_) {
        short events = c.closing || c.read_closed ? 0 : POLLIN;
        if (c.pending_output() > 0) events = static_cast<short>(events | POLLOUT);
        fds.push_back({c.fd, events, 0});
        ids.push_back(id);
      }
      const int n = poll(fds.data(), fds.size(), poll_timeout_ms());
      if (n < 0 && errno != EINTR) {
        log_("control socket: poll failed: " + errno_text(errno));
        usleep(100000);  // do not spin on a persistent failure
        continue;
      }
      const Clock::time_point now = Clock::now();
      if (n > 0) {
        if (fds[0].revents != 0) drain_wake_fd();
        if (fds[1].revents & POLLIN) accept_clients();
        for (std::size_t i = 0; i < ids.size(); ++i) {
          if (fds[i + 2].revents != 0) on_ready(ids[i], fds[i + 2].revents, now);
        }
      }
      dispatcher_.drain_replies(now, out_);
      dispatcher_.tick(now, out_);
      route_replies(now);
      flush_and_reap(now);
    }
  }

 private:
  static DispatcherOptions dispatcher_options(const ControlServerOptions& o) {
    DispatcherOptions d;
    d.parse_program = o.parse_program;
    d.identity = {static_cast<std::int64_t>(geteuid()), static_cast<std::int64_t>(getegid())};
    d.reply_timeout = o.reply_timeout;
    d.vendor = o.vendor;
    d.url = o.url;
    d.log = o.log;
    // A loop rebuilt after an internal error must not reuse the ids of
    // commands whose replies may still arrive: start past them (ns clock).
    d.first_command_id = static_cast<std::uint64_t>(Clock::now().time_since_epoch().count());
    return d;
  }

  // Short only while the loop owes a reply (the reply ring has no fd to
  // wake us), otherwise until the next Watch update or timeout.
  int poll_timeout_ms() const {
    if (dispatcher_.has_pending()) return static_cast<int>(options_.pending_poll.count());
    int ms = 1000;
    if (const auto next = dispatcher_.next_deadline()) {
      const auto until = std::chrono::ceil<std::chrono::milliseconds>(*next - Clock::now()).count();
      ms = static_cast<int>(std::clamp<long long>(until, 0, 1000));
    }
    for (const auto& [id, c] : connections_) {
      if (c.closing) ms = std::min(ms, 50);
    }
    return ms;
  }

  void drain_wake_fd() {
    std::uint64_t v = 0;
    [[maybe_unused]] const ssize_t r = read(wake_fd_, &v, sizeof(v));
  }

  void accept_clients() {
    for (int round = 0; round < 64; ++round) {
      const int fd = accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (fd < 0) {
        if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR && errno != ECONNABORTED) {
          log_("control socket: accept failed: " + errno_text(errno));
        }
        return;
      }
      if (connections_.size() >= options_.max_clients) {
        // Closed at once rather than left in the backlog: the client hears
        // EOF now instead of waiting out its own timeout.
        log_("control socket: " + std::to_string(options_.max_clients) + " clients connected; refusing another");
        close(fd);
        continue;
      }
      ucred cred{};
      socklen_t len = sizeof(cred);
      Connection c(options_.max_message_bytes);
      c.fd = fd;
      if (getsockopt(fd, SOL_SOCKET, SO_PEERCRED, &cred, &len) == 0) {
        c.peer = {cred.pid, cred.uid, cred.gid};
      }  // else: uid -1 cannot pass may_change(); reading stays allowed
      connections_.emplace(next_id_++, std::move(c));
    }
  }

  void on_ready(ClientId id, short revents, Clock::time_point now) {
    auto it = connections_.find(id);
    if (it == connections_.end()) return;
    Connection& c = it->second;
    if (!c.closing && !c.read_closed && (revents & (POLLIN | POLLHUP | POLLERR))) read_from(id, c, now);
    if (revents & POLLOUT) flush(c);
    if ((revents & (POLLERR | POLLNVAL)) != 0) c.dead = true;
    if (c.read_closed && (revents & POLLHUP)) c.dead = true;  // both directions gone
  }

  void read_from(ClientId id, Connection& c, Clock::time_point now) {
    char buf[8192];
    // Bounded per round so one busy client cannot starve the others.
    for (int round = 0; round < 32 && !c.closing && !c.dead; ++round) {
      const ssize_t r = recv(c.fd, buf, sizeof(buf), 0);
      if (r == 0) {
        c.read_closed = true;
        break;
      }
      if (r < 0) {
        if (errno == EINTR) continue;
        if (errno != EAGAIN && errno != EWOULDBLOCK) c.dead = true;
        break;
      }
      c.framer.append(std::string_view(buf, static_cast<std::size_t>(r)));
      std::string message;
      for (;;) {
        const FrameStatus s = c.framer.next(message);
        if (s == FrameStatus::need_more) break;
        if (s == FrameStatus::overflow) {
          log_("control socket: a client (" + describe(c.peer) + ") sent a message over " +
               std::to_string(options_.max_message_bytes) + " bytes; closing it");
          dispatcher_.message_too_long(id, options_.max_message_bytes, out_);
          break;
        }
        dispatcher_.handle(id, c.peer, message, now, out_);
      }
      route_replies(now);  // a closing reply stops the reading at once
    }
  }

  void route_replies(Clock::time_point now) {
    for (Outgoing& o : out_) {
      auto it = connections_.find(o.client);
      if (it == connections_.end() || it->second.dead) continue;
      Connection& c = it->second;
      if (c.closing) continue;  // nothing after the last reply
      c.output.append(o.message);
      c.output.push_back('\0');
      if (o.close_after) {
        c.closing = true;
        c.close_by = now + std::chrono::seconds(1);
      }
    }
    out_.clear();
  }

  void flush(Connection& c) {
    while (c.pending_output() > 0) {
      const ssize_t w = send(c.fd, c.output.data() + c.output_start, c.pending_output(), MSG_NOSIGNAL | MSG_DONTWAIT);
      if (w < 0) {
        if (errno == EINTR) continue;
        if (errno != EAGAIN && errno != EWOULDBLOCK) c.dead = true;  // EPIPE, ECONNRESET: gone
        break;
      }
      c.output_start += static_cast<std::size_t>(w);
    }
    if (c.output_start == c.output.size()) {
      c.output.clear();
      c.output_start = 0;
    } else if (c.output_start > c.output.size() / 2) {
      c.output.erase(0, c.output_start);
      c.output_start = 0;
    }
  }

  void flush_and_reap(Clock::time_point now) {
    for (auto it = connections_.begin(); it != connections_.end();) {
      Connection& c = it->second;
      if (!c.dead && c.pending_output() > 0) flush(c);
      if (!c.dead && c.pending_output() > options_.max_output_bytes) {
        log_("control socket: a client (" + describe(c.peer) + ") does not read its replies; dropping it");
        c.dead = true;
      }
      if (c.closing && (c.pending_output() == 0 || now >= c.close_by)) c.dead = true;
      if (c.read_closed && c.pending_output() == 0 && !dispatcher_.expects_replies(it->first)) c.dead = true;
      if (c.dead) {
        dispatcher_.on_disconnect(it->first);
        close(c.fd);
        it = connections_.erase(it);
      } else {
        ++it;
      }
    }
  }

  const ControlServerOptions& options_;
  int listen_fd_;
  int wake_fd_;
  std::atomic<bool>& stop_;
  std::function<void(const std::string&)> log_;
  Dispatcher dispatcher_;
  std::map<ClientId, Connection> connections_;
  std::vector<Outgoing> out_;
  ClientId next_id_ = 1;
};

}  // namespace

ControlServer::ControlServer(LoopPort& port, ServiceInfo info, ControlServerOptions options)
    : port_(port), info_(std::move(info)), options_(std::move(options)) {}

ControlServer::~ControlServer() { stop(); }

void ControlServer::log(const std::string& line) const noexcept {
  if (!options_.log) return;
  try {
    options_.log(line);
  } catch (...) {
  }
}

void ControlServer::start() {
  if (running()) return;
  const std::string& path = options_.socket_path;
  const sockaddr_un addr = address_of(path);
  clear_stale_socket(path, addr);
  listen_fd_ = socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) fail("socket()", path, errno);
  const auto close_all = [this]() {
    if (listen_fd_ >= 0) close(listen_fd_);
    if (wake_fd_ >= 0) close(wake_fd_);
    listen_fd_ = wake_fd_ = -1;
  };
  if (bind(listen_fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0) {
    const int e = errno;
    close_all();
    fail("cannot bind", path, e);
  }
  // After bind: the file is created under the umask for a moment; the
  // runtime directory (RuntimeDirectoryMode) is what keeps others out then.
  struct stat st{};
  if (chmod(path.c_str(), 0660) != 0 || stat(path.c_str(), &st) != 0 || listen(listen_fd_, 16) != 0) {
    const int e = errno;
    close_all();
    unlink(path.c_str());
    fail("cannot set up", path, e);
  }
  socket_inode_ = static_cast<unsigned long>(st.st_ino);
  wake_fd_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wake_fd_ < 0) {
    const int e = errno;
    close_all();
    unlink(path.c_str());
    fail("eventfd()", path, e);
  }
  stop_requested_.store(false, std::memory_order_release);
  // The thread inherits the mask in force when it is created: blocking here
  // (and restoring after) leaves no moment where it could take a signal.
  sigset_t all, previous;
  sigfillset(&all);
  pthread_sigmask(SIG_BLOCK, &all, &previous);
  try {
    thread_ = std::thread([this]() { run(); });
  } catch (...) {
    pthread_sigmask(SIG_SETMASK, &previous, nullptr);
    close_all();
    unlink(path.c_str());
    throw;
  }
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  log("control socket listening on " + path);
}

void ControlServer::stop() {
  if (!running()) return;
  stop_requested_.store(true, std::memory_order_release);
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t w = write(wake_fd_, &one, sizeof(one));
  thread_.join();
  close(listen_fd_);
  close(wake_fd_);
  listen_fd_ = wake_fd_ = -1;
  // Only our own file: a daemon started after us may have replaced it.
  struct stat st{};
  if (stat(options_.socket_path.c_str(), &st) == 0 && static_cast<unsigned long>(st.st_ino) == socket_inode_) {
    unlink(options_.socket_path.c_str());
  }
}

void ControlServer::run() noexcept {
  sigset_t all;
  sigfillset(&all);
  pthread_sigmask(SIG_BLOCK, &all, nullptr);
  const auto sink = [this](const std::string& line) { log(line); };
  // Nothing leaves this thread as an exception: a failure is logged and the
  // loop rebuilt (the connections are lost, the daemon is not).
  while (!stop_requested_.load(std::memory_order_acquire)) {
    try {
      ServerLoop loop(port_, info_, options_, listen_fd_, wake_fd_, stop_requested_, sink);
      loop.run();
    } catch (const std::exception& e) {
      log(std::string("control socket: internal error, connections reset: ") + e.what());
      usleep(100000);
    } catch (...) {
      log("control socket: internal error, connections reset");
      usleep(100000);
    }
  }
}

}  // namespace cmracd::daemon::op
