// The tick path allocates nothing while the whole service runs around it
// (issue 12 acceptance): the control socket's thread serving a client that
// sends commands as fast as it is answered, the service thread pinging a
// watchdog, the saver writing the adapted state. The tick's own thread's
// allocations are counted (tests/support/allocation_counter.hpp); the
// other threads allocate as they please.
#include <gtest/gtest.h>

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include "config/profile.hpp"
#include "daemon/adaptation_saver.hpp"
#include "daemon/adaptation_setup.hpp"
#include "daemon/bench_factory.hpp"
#include "daemon/loop_clock.hpp"
#include "daemon/loop_runner.hpp"
#include "daemon/operator/control_server.hpp"
#include "daemon/operator_program.hpp"
#include "daemon/service_thread.hpp"
#include "tests/support/allocation_counter.hpp"

namespace cmracd::daemon {
namespace {

// One NUL-framed varlink call and its reply.
class Client {
 public:
  explicit Client(const std::string& path) {
    fd_ = ::socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    path.copy(a.sun_path, sizeof a.sun_path - 1);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  ~Client() { ::close(fd_); }
  bool connected() const { return connected_; }
  nlohmann::json call(const std::string& method, nlohmann::json params = nlohmann::json::object()) {
    const std::string msg = nlohmann::json{{"method", method}, {"parameters", params}}.dump() + '\0';
    if (::send(fd_, msg.data(), msg.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(msg.size())) return {};
    std::string buf;
    char c;
    while (::recv(fd_, &c, 1, 0) == 1) {
      if (c == '\0') return nlohmann::json::parse(buf, nullptr, false);
      buf += c;
    }
    return {};
  }

 private:
  int fd_ = -1;
  bool connected_ = false;
};

TEST(ServiceAllocation, TheTickAllocatesNothingWithTheSocketTheWatchdogAndTheSaverRunning) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("cmracd-svc-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  // A watchdog to ping (nobody listens on the notify socket: sd_notify's send fails and is logged).
  ::setenv("NOTIFY_SOCKET", (dir / "notify").c_str(), 1);
  ::setenv("WATCHDOG_USEC", "100000", 1);

  const double period = 0.005;
  config::Profile profile = config::load_profile(
      std::string(CMRACD_PROFILES) + "/air_heater_sim.yaml",
      {"loop.period_s=" + std::to_string(period), "supervisor.arm=operator",
       "supervisor.fallback={type: pi, kp: 0.5, ki_per_s: 0.0167, reference_model: {order: 1, time_constant_s: 30}}"});
  Bench bench = make_bench(profile);
  auto controller = make_controller(profile.controller);
  auto fallback = make_controller(*profile.supervisor.fallback);
  ASSERT_EQ(bench.driver->activate(), hal::HalStatus::ok);
  auto log = std::make_shared<spdlog::logger>("test", std::make_shared<spdlog::sinks::null_sink_mt>());

  op::LoopPort port;
  AdaptationExport exports(controller->adapted_size());
  AdaptationSaver saver(exports, adaptation_path(dir.string()), adaptation_record(profile, *controller), log);
  ServiceThread service(port, period, log, nullptr);
  op::ServiceInfo info;
  info.profile = profile.name;
  info.period_s = period;
  info.controllers = {"primary", "fallback"};
  info.parameter_names_of = {controller->names().parameters, fallback->names().parameters};
  info.estimate_names_of = {controller->names().estimates, fallback->names().estimates};
  op::ControlServerOptions o;
  o.socket_path = (dir / "control.sock").string();
  o.parse_program = [period](const nlohmann::json& j) { return parse_operator_program(j, period); };
  o.log = [](const std::string&) {};
  op::ControlServer server(port, info, o);
  server.start();
  service.start();
  saver.start();

  TickPipeline pipeline(make_pipeline_config(profile, *bench.driver), *bench.driver, *controller, fallback.get(),
                        nullptr, nullptr, bench.truth);
  pipeline.attach_operator(&port, &exports, 50);

  std::atomic<bool> done{false};
  std::atomic<int> applied{0}, answered{0};
  std::thread client([&] {
    Client c(o.socket_path);
    if (!c.connected() || c.call("io.cmracd.Control.TakeControl").contains("error")) return;
    const char* methods[] = {"io.cmracd.Control.Arm",        "io.cmracd.Control.Freeze",
                             "io.cmracd.Control.Unfreeze",   "io.cmracd.Control.SaveParameters",
                             "io.cmracd.Control.GetStatus",  "io.cmracd.Control.Hold",
                             "io.cmracd.Control.Resume",     "io.cmracd.Control.ResetAdaptation"};
    for (int i = 0; !done.load(); ++i) {
      const std::string m = methods[i % 8];
      nlohmann::json r = m == "io.cmracd.Control.SetSetpoint" ? c.call(m, {{"value", 36.0}}) : c.call(m);
      if (r.is_discarded() || r.is_null()) break;
      ++answered;
      if (r.contains("parameters") && r["parameters"].value("outcome", "") == "applied") ++applied;
      r = c.call("io.cmracd.Control.SetSetpoint", {{"value", 30.0 + (i % 10)}, {"ramp_per_s", 1.0}});
      if (r.contains("parameters") && r["parameters"].value("outcome", "") == "applied") ++applied;
    }
  });

  RealClock clock(nullptr);
  std::int64_t tick_allocations = 0;
  {
    const test::ThreadAllocationScope scope;
    (void)run_loop(pipeline, clock, period, 600, nullptr);  // 3 s
    tick_allocations = static_cast<std::int64_t>(scope.allocations());
  }
  done.store(true);
  server.stop();  // closes the client's connection: its recv returns
  client.join();
  service.stop();
  saver.stop();
  (void)bench.driver->deactivate();

  EXPECT_EQ(tick_allocations, 0);
  EXPECT_GT(applied.load(), 50) << "commands applied at tick boundaries while the tick ran";
  EXPECT_GT(answered.load(), 50);
  EXPECT_GT(exports.saved.load(), 0u) << "the saver wrote the adapted state";
  EXPECT_GT(service.watchdog_pings(), 5u) << "the watchdog was pinged while the loop ticked";
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cmracd::daemon
