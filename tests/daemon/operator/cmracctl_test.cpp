// cmracctl against a real ControlServer (in this process, with a fake loop
// thread): subcommands, output, exit codes, the shell's one connection.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "daemon/operator/control_server.hpp"
#include "tests/daemon/operator/fake_loop_thread.hpp"
#include "tests/daemon/operator/operator_test_support.hpp"

#ifndef CMRACCTL_PATH
#error "CMRACCTL_PATH: the cmracctl binary under test"
#endif

namespace cmracd::daemon::op {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

struct CtlRun {
  int rc = -1;
  std::string out, err;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class CmracctlTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/cmracctl-test-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    path_ = dir_ + "/control.sock";
    ControlServerOptions o;
    o.socket_path = path_;
    o.parse_program = test::fake_program_parser;
    server_ = std::make_unique<ControlServer>(port_, test::two_controller_service(), o);
    server_->start();
  }
  void TearDown() override {
    server_.reset();
    fs::remove_all(dir_);
  }
  // Runs cmracctl with `args` (shell words), stdin from `input`.
  CtlRun run(const std::string& args, const std::string& input = "", const std::string& env = "") {
    const std::string in = dir_ + "/in", out = dir_ + "/out", err = dir_ + "/err";
    std::ofstream(in) << input;
    const std::string cmd = env + " " CMRACCTL_PATH " " + args + " <" + in + " >" + out + " 2>" + err;
    const int status = std::system(cmd.c_str());
    CtlRun r;
    r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }
  std::string sock() const { return "--socket " + path_; }

  std::string dir_, path_;
  LoopPort port_;
  test::FakeLoopThread loop_{port_};
  std::unique_ptr<ControlServer> server_;
};

TEST_F(CmracctlTest, StatusHumanAndJson) {
  const CtlRun human = run(sock() + " status");
  EXPECT_EQ(human.rc, 0) << human.err;
  EXPECT_NE(human.out.find("state       INIT"), std::string::npos) << human.out;
  EXPECT_NE(human.out.find("controller  cmrac"), std::string::npos) << human.out;
  const CtlRun j = run("--json status", "", "CMRACD_SOCKET=" + path_);
  ASSERT_EQ(j.rc, 0) << j.err;
  const json parsed = json::parse(j.out);
  EXPECT_GT(parsed["status"]["tick"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(run(sock() + " --json info").rc, 0);
  EXPECT_NE(run(sock() + " describe").out.find("interface io.cmracd.Control"), std::string::npos);
}

TEST_F(CmracctlTest, ChangingSubcommandsTakeControlAndReportAppliedOrRefused) {
  const CtlRun arm = run(sock() + " arm");
  EXPECT_EQ(arm.rc, 0) << arm.err;
  EXPECT_NE(arm.out.find("arm: applied at tick "), std::string::npos) << arm.out;
  const CtlRun resume = run(sock() + " resume");
  EXPECT_EQ(resume.rc, 1);
  EXPECT_NE(resume.err.find("io.cmracd.Control.Refused: not in HOLD"), std::string::npos) << resume.err;
  const CtlRun bad = run(sock() + " switch-controller lqr");
  EXPECT_EQ(bad.rc, 1);
  EXPECT_NE(bad.err.find("must be one of: cmrac, pi"), std::string::npos) << bad.err;
  const auto got = loop_.received();
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].kind, CommandKind::arm);
  EXPECT_EQ(got[1].kind, CommandKind::resume);
}

TEST_F(CmracctlTest, AnotherOwnerMakesItBusy) {
  // A shell holding control while a second cmracctl tries.
  const std::string fifo = dir_ + "/fifo";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const std::string holder = std::string(CMRACCTL_PATH) + " " + sock() + " --as holder shell <" + fifo + " >/dev/null 2>&1 &";
  ASSERT_EQ(std::system(holder.c_str()), 0);
  std::ofstream feed(fifo);
  feed << "take-control\n" << std::flush;
  // Wait, reading only, until the holder has control: a `hold` of ours sent
  // earlier would take control itself, the holder's take-control would then
  // be busy, and its shell would end (under ASan the holder starts late).
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  bool held = false;
  while (!held && std::chrono::steady_clock::now() < give_up) {
    held = run(sock() + " --json status").out.find("holder (pid") != std::string::npos;
    if (!held) usleep(20000);
  }
  ASSERT_TRUE(held) << "the holder never took control";
  const CtlRun busy = run(sock() + " hold");
  EXPECT_EQ(busy.rc, 1);
  EXPECT_NE(busy.err.find("control is held by holder (pid "), std::string::npos) << busy.err;
  feed.close();  // the shell ends, control is free again
  CtlRun hold;
  const auto give_up_free = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < give_up_free) {
    hold = run(sock() + " hold");
    if (hold.rc == 0) break;
    usleep(20000);
  }
  EXPECT_EQ(hold.rc, 0) << hold.err;
}

TEST_F(CmracctlTest, ShellRunsManyCommandsOverOneConnection) {
  const std::string script = R"(# a script
take-control --name script
arm
set-setpoint 40 --ramp 2
set-program {"kind": "square", "offset": 35}
switch-controller pi
freeze
release-control
)";
  const CtlRun r = run(sock() + " shell", script);
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("control held by script (pid "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("control released"), std::string::npos) << r.out;
  const auto got = loop_.received();
  ASSERT_EQ(got.size(), 5u);
  EXPECT_EQ(got[1].kind, CommandKind::set_setpoint);
  EXPECT_DOUBLE_EQ(got[1].value, 40.0);
  EXPECT_DOUBLE_EQ(got[1].ramp_per_s, 2.0);
  EXPECT_EQ(got[2].kind, CommandKind::set_program);
  EXPECT_DOUBLE_EQ(got[2].program.offset, 35.0);
  EXPECT_EQ(got[3].controller, 1);

  // Without take-control the shell does not take it: NotOwner, and it stops.
  const CtlRun stops = run(sock() + " shell", "arm\ndisarm\n");
  EXPECT_EQ(stops.rc, 1);
  EXPECT_NE(stops.err.find("NotOwner"), std::string::npos) << stops.err;
  EXPECT_NE(stops.err.find("line 1 failed"), std::string::npos) << stops.err;
  EXPECT_EQ(loop_.received().size(), 5u);
  const CtlRun goes_on = run(sock() + " --keep-going shell", "bogus\ntake-control\narm\n");
  EXPECT_EQ(goes_on.rc, 2);  // the worst line: a usage error
  EXPECT_EQ(loop_.received().size(), 6u);
}

TEST_F(CmracctlTest, WatchPrintsOneLinePerUpdate) {
  const CtlRun r = run("--json " + sock() + " watch --rate 20", "", "timeout 0.6");
  EXPECT_EQ(r.rc, 124);  // ended by timeout(1), not by an error
  std::istringstream lines(r.out);
  int n = 0;
  for (std::string line; std::getline(lines, line); ++n) EXPECT_TRUE(json::parse(line).contains("status")) << line;
  EXPECT_GE(n, 5);
  const CtlRun human = run(sock() + " watch --rate 20", "", "timeout 0.3");
  EXPECT_NE(human.out.find(" INIT r="), std::string::npos) << human.out;
}

TEST_F(CmracctlTest, UsageAndConnectionErrors) {
  EXPECT_EQ(run("").rc, 2);
  EXPECT_EQ(run(sock() + " frobnicate").rc, 2);
  EXPECT_EQ(run(sock() + " set-setpoint").rc, 2);
  EXPECT_EQ(run(sock() + " set-setpoint 40 --ramp -1").rc, 2);
  EXPECT_EQ(run(sock() + " set-program '{bad'").rc, 2);
  EXPECT_EQ(run(sock() + " watch --rate x").rc, 2);
  EXPECT_EQ(run("--help").rc, 0);
  const CtlRun missing = run("--socket " + dir_ + "/nothing.sock status");
  EXPECT_EQ(missing.rc, 1);
  EXPECT_NE(missing.err.find(dir_ + "/nothing.sock: No such file or directory"), std::string::npos) << missing.err;
  const CtlRun inst = run("--instance nosuchinstance status", "", "CMRACD_SOCKET=");
  EXPECT_EQ(inst.rc, 1);
  EXPECT_NE(inst.err.find("/run/cmracd/nosuchinstance/control.sock"), std::string::npos) << inst.err;
  const CtlRun raw = run(sock() + " call GetTiming");
  EXPECT_EQ(raw.rc, 0);
  EXPECT_NE(raw.out.find("\"timing\""), std::string::npos);
  EXPECT_EQ(run(sock() + " call io.cmracd.Control.Nope").rc, 1);
}

}  // namespace
}  // namespace cmracd::daemon::op
