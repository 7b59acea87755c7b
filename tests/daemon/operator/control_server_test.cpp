// The socket server end to end: a real AF_UNIX socket in a temporary
// directory, a fake loop thread on the LoopPort, raw clients.
#include "daemon/operator/control_server.hpp"

#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <thread>

#include "tests/daemon/operator/fake_loop_thread.hpp"
#include "tests/daemon/operator/operator_test_support.hpp"

namespace cmracd::daemon::op {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

class RawClient {
 public:
  explicit RawClient(const std::string& path) {
    fd_ = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::strncpy(addr.sun_path, path.c_str(), sizeof(addr.sun_path) - 1);
    connected_ = connect(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) == 0;
  }
  ~RawClient() { close_now(); }
  void close_now() {
    if (fd_ >= 0) close(fd_);
    fd_ = -1;
  }
  bool connected() const { return connected_; }
  int fd() const { return fd_; }

  void send_raw(const std::string& bytes) {
    ASSERT_EQ(::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL), static_cast<ssize_t>(bytes.size()));
  }
  void send_call(const std::string& message) { send_raw(message + '\0'); }

  // The next NUL-terminated message; nullopt on timeout or EOF (eof() tells).
  std::optional<json> receive(std::chrono::milliseconds timeout = 3000ms) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      const auto nul = buffer_.find('\0');
      if (nul != std::string::npos) {
        const std::string m = buffer_.substr(0, nul);
        buffer_.erase(0, nul + 1);
        return test::parse_reply(m);
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return std::nullopt;
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, static_cast<int>(left.count())) <= 0) return std::nullopt;
      char buf[4096];
      const ssize_t r = recv(fd_, buf, sizeof(buf), 0);
      if (r <= 0) {
        eof_ = true;
        return std::nullopt;
      }
      buffer_.append(buf, static_cast<std::size_t>(r));
    }
  }
  json call(const std::string& method, const json& params = json::object()) {
    send_call(test::call(method, params));
    auto r = receive();
    EXPECT_TRUE(r.has_value()) << method;
    return r.value_or(json::object());
  }
  bool eof() const { return eof_; }

 private:
  int fd_ = -1;
  bool connected_ = false;
  bool eof_ = false;
  std::string buffer_;
};

class ControlServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/cmracd-op-test-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    path_ = dir_ + "/control.sock";
  }
  void TearDown() override {
    server_.reset();
    fs::remove_all(dir_);
  }
  ControlServerOptions options() {
    ControlServerOptions o;
    o.socket_path = path_;
    o.parse_program = test::fake_program_parser;
    o.log = [this](const std::string& line) {
      std::lock_guard<std::mutex> lock(log_mutex_);
      log_.push_back(line);
    };
    return o;
  }
  void start(ControlServerOptions o) {
    server_ = std::make_unique<ControlServer>(port_, test::two_controller_service(), std::move(o));
    server_->start();
  }

  std::string dir_, path_;
  LoopPort port_;
  std::unique_ptr<ControlServer> server_;
  std::mutex log_mutex_;
  std::vector<std::string> log_;
};

TEST_F(ControlServerTest, ServesCallsOwnershipAndCommandsOverTheSocket) {
  test::FakeLoopThread loop(port_);
  start(options());
  struct stat st{};
  ASSERT_EQ(stat(path_.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0660u);
  EXPECT_TRUE(S_ISSOCK(st.st_mode));

  RawClient a(path_), b(path_);
  ASSERT_TRUE(a.connected());
  ASSERT_TRUE(b.connected());
  EXPECT_EQ(a.call("org.varlink.service.GetInfo")["parameters"]["product"], "cmracd");
  // The test runs as the daemon's own user: allowed to take control.
  EXPECT_FALSE(a.call("io.cmracd.Control.TakeControl", {{"name", "a"}}).contains("error"));
  const json busy = b.call("io.cmracd.Control.TakeControl");
  EXPECT_EQ(busy["error"], "io.cmracd.Control.Busy");
  EXPECT_EQ(busy["parameters"]["owner"].get<std::string>().rfind("a (pid ", 0), 0u);
  const json armed = a.call("io.cmracd.Control.Arm");
  EXPECT_EQ(armed["parameters"]["outcome"], "applied");
  EXPECT_GT(armed["parameters"]["tick"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(a.call("io.cmracd.Control.Resume")["error"], "io.cmracd.Control.Refused");
  // Two calls in one write, answered in order.
  a.send_raw(test::call("io.cmracd.Control.Freeze") + '\0' + test::call("io.cmracd.Control.GetStatus") + '\0');
  EXPECT_EQ(a.receive().value_or(json())["parameters"]["outcome"], "applied");
  EXPECT_EQ(a.receive().value_or(json())["parameters"]["status"]["state"], "RUNNING");
  // Malformed JSON: an error, and the connection still answers.
  a.send_raw(std::string("{nope") + '\0');
  EXPECT_EQ(a.receive().value_or(json())["error"], "io.cmracd.Control.MalformedMessage");
  EXPECT_FALSE(a.call("io.cmracd.Control.GetTiming").contains("error"));

  a.close_now();  // the owner goes: control is free
  bool taken = false;
  for (int i = 0; i < 100 && !taken; ++i) {
    taken = !b.call("io.cmracd.Control.TakeControl").contains("error");
    if (!taken) std::this_thread::sleep_for(10ms);
  }
  EXPECT_TRUE(taken);
}

TEST_F(ControlServerTest, AStalledLoopTimesOut) {
  test::FakeLoopThread loop(port_);
  loop.stall = true;
  ControlServerOptions o = options();
  o.reply_timeout = 200ms;
  start(o);
  RawClient a(path_);
  a.call("io.cmracd.Control.TakeControl");
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(a.call("io.cmracd.Control.Hold")["error"], "io.cmracd.Control.Timeout");
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 190ms);
  loop.stall = false;  // the late reply is dropped; the next command is answered
  EXPECT_EQ(a.call("io.cmracd.Control.Hold")["parameters"]["outcome"], "applied");
}

TEST_F(ControlServerTest, WatchStreamsAtTheAskedRate) {
  test::FakeLoopThread loop(port_);
  start(options());
  RawClient w(path_);
  w.send_call(test::call("io.cmracd.Control.Watch", {{"rate_hz", 20}}, true));
  const auto t0 = std::chrono::steady_clock::now();
  std::uint64_t last_tick = 0;
  for (int i = 0; i < 6; ++i) {
    auto r = w.receive(2000ms);
    ASSERT_TRUE(r.has_value()) << i;
    EXPECT_EQ((*r)["continues"], true);
    const std::uint64_t tick = (*r)["parameters"]["status"]["tick"];
    EXPECT_GE(tick, last_tick);
    last_tick = tick;
  }
  // Six updates at 20 Hz: the first at once, then five 50 ms apart.
  const auto elapsed = std::chrono::steady_clock::now() - t0;
  EXPECT_GE(elapsed, 240ms);
  EXPECT_LT(elapsed, 2000ms);
}

TEST_F(ControlServerTest, AnOverLongMessageIsAnsweredThenTheConnectionClosed) {
  ControlServerOptions o = options();
  o.max_message_bytes = 1024;
  start(o);
  RawClient a(path_);
  a.send_raw(std::string(5000, 'x'));
  auto r = a.receive();
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ((*r)["error"], "io.cmracd.Control.MessageTooLong");
  EXPECT_FALSE(a.receive(2000ms).has_value());
  EXPECT_TRUE(a.eof());
  RawClient b(path_);  // the server itself is fine
  EXPECT_FALSE(b.call("io.cmracd.Control.GetStatus").contains("error"));
}

TEST_F(ControlServerTest, AClientThatDoesNotReadIsDroppedWithoutStallingOthers) {
  test::FakeLoopThread loop(port_);
  ControlServerOptions o = options();
  o.max_output_bytes = 16 * 1024;
  start(o);
  RawClient lazy(path_);
  const int small = 4096;
  setsockopt(lazy.fd(), SOL_SOCKET, SO_RCVBUF, &small, sizeof(small));
  lazy.send_call(test::call("io.cmracd.Control.Watch", {{"rate_hz", 100}}, true));
  RawClient busy(path_);
  const auto t0 = std::chrono::steady_clock::now();
  bool dropped = false;
  while (!dropped && std::chrono::steady_clock::now() - t0 < 20s) {
    const auto c0 = std::chrono::steady_clock::now();
    EXPECT_FALSE(busy.call("io.cmracd.Control.GetTiming").contains("error"));
    EXPECT_LT(std::chrono::steady_clock::now() - c0, 500ms);  // never blocked by the lazy one
    std::lock_guard<std::mutex> lock(log_mutex_);
    for (const auto& l : log_) dropped = dropped || l.find("does not read") != std::string::npos;
  }
  EXPECT_TRUE(dropped);
  // What the kernel still held reaches the lazy client, then EOF.
  while (lazy.receive(1000ms).has_value()) {
  }
  EXPECT_TRUE(lazy.eof());
}

TEST_F(ControlServerTest, RefusesALiveSocketReplacesAStaleOneAndUnlinksOnStop) {
  start(options());
  LoopPort other_port;
  ControlServer second(other_port, test::two_controller_service(), options());
  try {
    second.start();
    FAIL() << "a second server replaced a live socket";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path_), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("another daemon"), std::string::npos) << e.what();
  }
  server_->stop();
  EXPECT_FALSE(fs::exists(path_));

  // A stale socket file (its daemon died without unlinking): replaced.
  const int fd = socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, path_.c_str(), sizeof(addr.sun_path) - 1);
  ASSERT_EQ(bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)), 0);
  close(fd);
  ASSERT_TRUE(fs::exists(path_));
  ControlServer third(other_port, test::two_controller_service(), options());
  EXPECT_NO_THROW(third.start());
  RawClient c(path_);
  EXPECT_TRUE(c.connected());
  third.stop();

  // Not a socket: never removed.
  std::ofstream(path_) << "precious";
  ControlServer fourth(other_port, test::two_controller_service(), options());
  EXPECT_THROW(fourth.start(), std::runtime_error);
  EXPECT_TRUE(fs::exists(path_));
  // A directory that does not exist: the errno text is in the message.
  ControlServerOptions bad = options();
  bad.socket_path = dir_ + "/missing/control.sock";
  ControlServer fifth(other_port, test::two_controller_service(), bad);
  try {
    fifth.start();
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos) << e.what();
  }
}

TEST_F(ControlServerTest, AHalfClosedClientStillGetsItsRepliesAndPastTheLimitConnectionsAreClosed) {
  test::FakeLoopThread loop(port_);
  ControlServerOptions o = options();
  o.max_clients = 2;
  start(o);
  RawClient a(path_);
  a.send_raw(test::call("io.cmracd.Control.TakeControl") + '\0' + test::call("io.cmracd.Control.Arm") + '\0');
  ASSERT_EQ(shutdown(a.fd(), SHUT_WR), 0);  // nothing more to say, still listening
  EXPECT_FALSE(a.receive().value_or(json{{"error", "none"}}).contains("error"));
  EXPECT_EQ(a.receive().value_or(json())["parameters"]["outcome"], "applied");
  EXPECT_FALSE(a.receive().has_value());
  EXPECT_TRUE(a.eof());  // then the server closes it

  RawClient b(path_), c(path_);
  EXPECT_FALSE(b.call("io.cmracd.Control.GetTiming").contains("error"));
  EXPECT_FALSE(c.call("io.cmracd.Control.GetTiming").contains("error"));
  RawClient d(path_);  // the third: closed at once
  EXPECT_FALSE(d.receive(2000ms).has_value());
  EXPECT_TRUE(d.eof());
  EXPECT_FALSE(b.call("io.cmracd.Control.GetTiming").contains("error"));
}

// The peer-credential rule on a real connection: a peer of another uid and
// gid (nobody) may read but not take control. Needs root to become nobody.
TEST_F(ControlServerTest, APeerOfAnotherUserMayReadButNotChange) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root to connect as another user";
  start(options());
  ASSERT_EQ(chmod(dir_.c_str(), 0755), 0);
  ASSERT_EQ(chmod(path_.c_str(), 0666), 0);  // let nobody reach the socket at all
  const std::string take = test::call("io.cmracd.Control.TakeControl") + '\0';
  const std::string status = test::call("io.cmracd.Control.GetTiming") + '\0';
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // Only async-signal-safe calls after fork() in a threaded process.
    if (setgid(65534) != 0 || setuid(65534) != 0) _exit(10);
    const int fd = socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::strncpy(addr.sun_path, path_.c_str(), sizeof(addr.sun_path) - 1);
    if (connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0) _exit(11);
    const auto ask = [fd](const std::string& m, const char* expect) {
      if (send(fd, m.data(), m.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(m.size())) return false;
      char buf[4096] = {};
      std::size_t got = 0;
      while (got < sizeof(buf) - 1) {
        const ssize_t r = recv(fd, buf + got, sizeof(buf) - 1 - got, 0);
        if (r <= 0) return false;
        got += static_cast<std::size_t>(r);
        if (std::memchr(buf, '\0', got) != nullptr) break;
      }
      return std::strstr(buf, expect) != nullptr;
    };
    if (!ask(take, "\"io.cmracd.Control.PermissionDenied\"")) _exit(12);
    if (!ask(status, "\"timing\"")) _exit(13);
    _exit(0);
  }
  int wstatus = 0;
  ASSERT_EQ(waitpid(child, &wstatus, 0), child);
  ASSERT_TRUE(WIFEXITED(wstatus));
  EXPECT_EQ(WEXITSTATUS(wstatus), 0) << "10 setuid, 11 connect, 12 not PermissionDenied, 13 read refused";
  // And root itself may (uid 0).
  RawClient root(path_);
  EXPECT_FALSE(root.call("io.cmracd.Control.TakeControl").contains("error"));
}

// How many of this process's threads block SIGTERM (from /proc).
int threads_blocking_sigterm() {
  int n = 0;
  for (const auto& task : fs::directory_iterator("/proc/self/task")) {
    std::ifstream status(task.path() / "status");
    std::string line;
    while (std::getline(status, line)) {
      if (line.rfind("SigBlk:", 0) != 0) continue;
      const unsigned long long mask = std::strtoull(line.c_str() + 7, nullptr, 16);
      if (mask & (1ull << (SIGTERM - 1))) ++n;
    }
  }
  return n;
}

TEST_F(ControlServerTest, TheServerThreadBlocksSignals) {
  const int before = threads_blocking_sigterm();
  start(options());
  EXPECT_EQ(threads_blocking_sigterm(), before + 1);
  sigset_t mine;
  pthread_sigmask(SIG_SETMASK, nullptr, &mine);
  EXPECT_FALSE(sigismember(&mine, SIGTERM));  // the caller's mask is restored
}

}  // namespace
}  // namespace cmracd::daemon::op
