#include "daemon/operator/dispatcher.hpp"

#include <gtest/gtest.h>

#include <regex>

#include "daemon/operator/interface_description.hpp"
#include "daemon/operator/protocol.hpp"
#include "tests/daemon/operator/operator_test_support.hpp"

namespace cmracd::daemon::op {
namespace {

using nlohmann::json;
using test::call;
using test::control;
using namespace std::chrono_literals;

constexpr PeerCredentials kRoot{100, 0, 0};
constexpr PeerCredentials kAlice{200, 1000, 1000};  // the daemon's own user
constexpr PeerCredentials kBob{300, 1001, 1001};    // uid 1001 but in the daemon's group below
constexpr PeerCredentials kStranger{400, 2000, 2000};

class DispatcherTest : public ::testing::Test {
 protected:
  explicit DispatcherTest(std::chrono::nanoseconds timeout = 100ms) : loop{port, {}} {
    DispatcherOptions o;
    o.parse_program = test::fake_program_parser;
    o.identity = {1000, 1001};
    o.reply_timeout = timeout;
    o.url = "https://example.org/cmracd";
    o.log = [this](const std::string& line) { journal.push_back(line); };
    dispatcher = std::make_unique<Dispatcher>(port, test::two_controller_service(), o);
  }

  // Sends one message and returns the replies it produced at once.
  std::vector<Outgoing> send(ClientId client, const PeerCredentials& peer, const std::string& message) {
    std::vector<Outgoing> out;
    dispatcher->handle(client, peer, message, now, out);
    return out;
  }
  json one_reply(ClientId client, const PeerCredentials& peer, const std::string& message) {
    const auto out = send(client, peer, message);
    EXPECT_EQ(out.size(), 1u) << message;
    if (out.size() != 1) return json::object();
    EXPECT_EQ(out[0].client, client);
    return test::parse_reply(out[0].message);
  }
  // Lets the fake loop answer and collects what the dispatcher sends then.
  std::vector<Outgoing> loop_answers(Outcome outcome, std::uint64_t tick, const char* reason = "") {
    loop.answer_all(outcome, tick, reason);
    std::vector<Outgoing> out;
    dispatcher->drain_replies(now, out);
    return out;
  }
  void take(ClientId client, const PeerCredentials& peer, const std::string& name = "") {
    const json r = one_reply(client, peer, call(control("TakeControl"), name.empty() ? json::object() : json{{"name", name}}));
    ASSERT_FALSE(r.contains("error")) << r.dump();
  }

  LoopPort port;
  test::FakeLoop loop;
  std::vector<std::string> journal;
  std::unique_ptr<Dispatcher> dispatcher;
  Dispatcher::Clock::time_point now{std::chrono::seconds(1000)};
};

TEST_F(DispatcherTest, GetInfoNamesTheServiceAndBothInterfaces) {
  const json r = one_reply(1, kStranger, call("org.varlink.service.GetInfo"));
  EXPECT_EQ(r["parameters"]["product"], "cmracd");
  EXPECT_EQ(r["parameters"]["version"], "0.1.0");
  EXPECT_EQ(r["parameters"]["url"], "https://example.org/cmracd");
  EXPECT_EQ(r["parameters"]["interfaces"], json({"org.varlink.service", "io.cmracd.Control"}));
}

TEST_F(DispatcherTest, InterfaceDescriptionHasEveryMethodAndError) {
  const json r = one_reply(1, kStranger, call("org.varlink.service.GetInterfaceDescription", {{"interface", "io.cmracd.Control"}}));
  const std::string idl = r["parameters"]["description"];
  EXPECT_NE(idl.find("\ninterface io.cmracd.Control\n"), std::string::npos);
  for (const auto& m : protocol::all_methods()) {
    const std::string name = m.name;
    if (name.rfind("io.cmracd.Control.", 0) != 0) continue;
    EXPECT_NE(idl.find("method " + name.substr(18) + "("), std::string::npos) << name;
  }
  for (const char* e : {protocol::kMalformedMessage, protocol::kMessageTooLong, protocol::kBusy, protocol::kNotOwner,
                        protocol::kPermissionDenied, protocol::kQueueFull, protocol::kRefused, protocol::kTimeout,
                        protocol::kTooManyCalls, protocol::kInternalError}) {
    EXPECT_NE(idl.find("error " + std::string(e).substr(18) + " ("), std::string::npos) << e;
  }
  // Every member line of the IDL is "name: type" with a varlink field name.
  const std::regex member(R"(^  [A-Za-z](_?[A-Za-z0-9])*: .+$)");
  std::size_t members = 0, pos = 0;
  while (pos < idl.size()) {
    const std::size_t end = idl.find('\n', pos);
    const std::string line = idl.substr(pos, end - pos);
    if (line.rfind("  ", 0) == 0) {
      EXPECT_TRUE(std::regex_match(line, member)) << line;
      ++members;
    }
    pos = end == std::string::npos ? idl.size() : end + 1;
  }
  EXPECT_GT(members, 30u);

  const json service = one_reply(1, kStranger, call("org.varlink.service.GetInterfaceDescription", {{"interface", "org.varlink.service"}}));
  EXPECT_NE(service["parameters"]["description"].get<std::string>().find("method GetInfo()"), std::string::npos);
  const json unknown = one_reply(1, kStranger, call("org.varlink.service.GetInterfaceDescription", {{"interface", "io.other"}}));
  EXPECT_EQ(unknown["error"], "org.varlink.service.InterfaceNotFound");
  EXPECT_EQ(unknown["parameters"]["interface"], "io.other");
  const json missing = one_reply(1, kStranger, call("org.varlink.service.GetInterfaceDescription"));
  EXPECT_EQ(missing["error"], "org.varlink.service.InvalidParameter");
  EXPECT_EQ(missing["parameters"]["parameter"], "interface");
}

TEST_F(DispatcherTest, UnknownMethodMalformedAndBadParametersAreErrorsAndTheConnectionGoesOn) {
  const json unknown = one_reply(1, kRoot, call(control("Explode")));
  EXPECT_EQ(unknown["error"], "org.varlink.service.MethodNotFound");
  EXPECT_EQ(unknown["parameters"]["method"], "io.cmracd.Control.Explode");
  for (const char* bad : {"{", "[1,2]", "42", "{\"parameters\":{}}", "{\"method\":7}", "{\"method\":\"x\",\"more\":\"yes\"}", ""}) {
    const json r = one_reply(1, kRoot, bad);
    EXPECT_EQ(r["error"], "io.cmracd.Control.MalformedMessage") << bad;
    EXPECT_TRUE(r["parameters"]["reason"].is_string()) << bad;
  }
  const std::string deep = "{\"method\":\"io.cmracd.Control.GetStatus\",\"parameters\":" + std::string(100, '[') + std::string(100, ']') + "}";
  EXPECT_EQ(one_reply(1, kRoot, deep)["error"], "io.cmracd.Control.MalformedMessage");
  const json not_object = one_reply(1, kRoot, R"({"method":"io.cmracd.Control.GetStatus","parameters":[1]})");
  EXPECT_EQ(not_object["error"], "org.varlink.service.InvalidParameter");
  EXPECT_EQ(not_object["parameters"]["parameter"], "parameters");
  const json extra = one_reply(1, kRoot, call(control("GetStatus"), {{"verbose", true}}));
  EXPECT_EQ(extra["parameters"]["parameter"], "verbose");
  // Still usable after all of that.
  EXPECT_TRUE(one_reply(1, kRoot, call(control("GetStatus")))["parameters"].contains("status"));
}

TEST_F(DispatcherTest, InvalidUtf8InAParseErrorIsRepliedAsValidJson) {
  const json r = one_reply(1, kRoot, std::string("{\"method\": \"\xff\xfe\"}"));
  EXPECT_EQ(r["error"], "io.cmracd.Control.MalformedMessage");
}

TEST_F(DispatcherTest, OneOwnerAtATimeBusyNamesTheOwnerAndReleaseOnDisconnect) {
  take(1, kAlice, "alice");
  // Idempotent for the owner; its name stays.
  EXPECT_EQ(one_reply(1, kAlice, call(control("TakeControl")))["parameters"]["owner"], "alice (pid 200, uid 1000)");
  const json busy = one_reply(2, kRoot, call(control("TakeControl"), {{"name", "bob"}}));
  EXPECT_EQ(busy["error"], "io.cmracd.Control.Busy");
  EXPECT_EQ(busy["parameters"]["owner"], "alice (pid 200, uid 1000)");
  const json not_owner = one_reply(2, kRoot, call(control("Arm")));
  EXPECT_EQ(not_owner["error"], "io.cmracd.Control.NotOwner");
  EXPECT_EQ(not_owner["parameters"]["owner"], "alice (pid 200, uid 1000)");
  EXPECT_EQ(one_reply(2, kRoot, call(control("ReleaseControl")))["error"], "io.cmracd.Control.NotOwner");
  // Anyone may read, and sees who holds control.
  EXPECT_EQ(one_reply(3, kStranger, call(control("GetStatus")))["parameters"]["status"]["owner"], "alice (pid 200, uid 1000)");

  dispatcher->on_disconnect(1);
  EXPECT_FALSE(dispatcher->ownership().held());
  take(2, kRoot, "bob");
  EXPECT_TRUE(one_reply(2, kRoot, call(control("ReleaseControl")))["parameters"].is_object());
  EXPECT_FALSE(dispatcher->ownership().held());
  take(1, kAlice);
  EXPECT_EQ(dispatcher->ownership().owner_description(), "pid 200, uid 1000");
  ASSERT_GE(journal.size(), 3u);
  EXPECT_EQ(journal[0], "control taken by alice (pid 200, uid 1000)");
}

TEST_F(DispatcherTest, PeerCredentialRule) {
  // Root, the daemon's euid (1000) or its egid (1001) may change things.
  for (const PeerCredentials& p : {kRoot, kAlice, kBob}) {
    take(9, p);
    dispatcher->on_disconnect(9);
  }
  const json denied = one_reply(4, kStranger, call(control("TakeControl")));
  EXPECT_EQ(denied["error"], "io.cmracd.Control.PermissionDenied");
  EXPECT_EQ(denied["parameters"]["uid"], 2000);
  EXPECT_EQ(one_reply(4, kStranger, call(control("Arm")))["error"], "io.cmracd.Control.PermissionDenied");
  EXPECT_FALSE(one_reply(4, kStranger, call(control("GetTiming"))).contains("error"));
  EXPECT_FALSE(dispatcher->ownership().held());
}

TEST_F(DispatcherTest, AppliedAndRefusedRepliesCarryTheTick) {
  take(1, kAlice);
  EXPECT_TRUE(send(1, kAlice, call(control("Arm"))).empty());  // answered when the loop answers
  EXPECT_TRUE(dispatcher->has_pending());
  auto out = loop_answers(Outcome::applied, 77);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(test::parse_reply(out[0].message), json::parse(R"({"parameters":{"outcome":"applied","tick":77}})"));
  ASSERT_EQ(loop.received.size(), 1u);
  EXPECT_EQ(loop.received[0].kind, CommandKind::arm);

  EXPECT_TRUE(send(1, kAlice, call(control("Resume"))).empty());
  out = loop_answers(Outcome::refused, 78, "not in HOLD");
  ASSERT_EQ(out.size(), 1u);
  const json refused = test::parse_reply(out[0].message);
  EXPECT_EQ(refused["error"], "io.cmracd.Control.Refused");
  EXPECT_EQ(refused["parameters"]["reason"], "not in HOLD");
  EXPECT_EQ(refused["parameters"]["tick"], 78);
  EXPECT_FALSE(dispatcher->has_pending());
  EXPECT_NE(loop.received[1].id, loop.received[0].id);
}

TEST_F(DispatcherTest, NoAnswerInTimeIsATimeoutAndTheLateReplyIsDiscarded) {
  take(1, kAlice);
  EXPECT_TRUE(send(1, kAlice, call(control("Hold"))).empty());
  std::vector<Outgoing> out;
  now += 99ms;
  dispatcher->tick(now, out);
  EXPECT_TRUE(out.empty());
  ASSERT_TRUE(dispatcher->next_deadline().has_value());
  EXPECT_EQ(*dispatcher->next_deadline(), now + 1ms);
  now += 1ms;
  dispatcher->tick(now, out);
  ASSERT_EQ(out.size(), 1u);
  const json r = test::parse_reply(out[0].message);
  EXPECT_EQ(r["error"], "io.cmracd.Control.Timeout");
  EXPECT_DOUBLE_EQ(r["parameters"]["timeout_s"].get<double>(), 0.1);
  EXPECT_FALSE(dispatcher->has_pending());
  EXPECT_TRUE(loop_answers(Outcome::applied, 5).empty());  // late: dropped
  EXPECT_TRUE(send(1, kAlice, call(control("Hold"))).empty());
  EXPECT_EQ(loop_answers(Outcome::applied, 6).size(), 1u);
}

TEST(DispatcherTimeout, DefaultIsTheLongerOfOneSecondAndFivePeriods) {
  LoopPort port;
  ServiceInfo info = test::two_controller_service();
  info.period_s = 0.01;
  EXPECT_EQ(Dispatcher(port, info, {}).reply_timeout(), std::chrono::seconds(1));
  info.period_s = 0.5;  // 5 periods = 2.5 s
  EXPECT_EQ(Dispatcher(port, info, {}).reply_timeout(), std::chrono::milliseconds(2500));
}

TEST_F(DispatcherTest, AStalledLoopFillsTheQueueAndThenQueueFull) {
  take(1, kAlice);
  std::vector<Outgoing> out;
  // Each command times out (the loop never pops), so the next can be sent;
  // the ring holds 64 before the 65th is refused.
  for (std::size_t i = 0; i < LoopPort::kQueueCapacity; ++i) {
    ASSERT_TRUE(send(1, kAlice, call(control("Freeze"))).empty()) << i;
    now += 200ms;
    out.clear();
    dispatcher->tick(now, out);
    ASSERT_EQ(out.size(), 1u);
  }
  EXPECT_EQ(one_reply(1, kAlice, call(control("Freeze")))["error"], "io.cmracd.Control.QueueFull");
  EXPECT_EQ(port.commands.dropped(), 0u);  // refused before the push, not dropped by it
}

TEST_F(DispatcherTest, CallsBehindAPendingCommandAreAnsweredInOrder) {
  take(1, kAlice);
  EXPECT_TRUE(send(1, kAlice, call(control("Arm"))).empty());
  EXPECT_TRUE(send(1, kAlice, call(control("GetTiming"))).empty());
  EXPECT_TRUE(send(1, kAlice, call(control("Disarm"))).empty());
  // Another connection is not held up.
  EXPECT_FALSE(one_reply(2, kStranger, call(control("GetTiming"))).contains("error"));
  auto out = loop_answers(Outcome::applied, 10);
  ASSERT_EQ(out.size(), 2u);  // Arm's reply, then GetTiming; Disarm now pending
  EXPECT_EQ(test::parse_reply(out[0].message)["parameters"]["outcome"], "applied");
  EXPECT_TRUE(test::parse_reply(out[1].message)["parameters"].contains("timing"));
  out = loop_answers(Outcome::applied, 11);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(test::parse_reply(out[0].message)["parameters"]["tick"], 11);
  ASSERT_EQ(loop.received.size(), 2u);
  EXPECT_EQ(loop.received[1].kind, CommandKind::disarm);
}

TEST_F(DispatcherTest, TooManyCallsBehindAPendingCommandCloseTheConnection) {
  take(1, kAlice);
  EXPECT_TRUE(send(1, kAlice, call(control("Arm"))).empty());
  for (int i = 0; i < 32; ++i) EXPECT_TRUE(send(1, kAlice, call(control("GetStatus"))).empty());
  const auto out = send(1, kAlice, call(control("GetStatus")));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0].close_after);
  EXPECT_EQ(test::parse_reply(out[0].message)["error"], "io.cmracd.Control.TooManyCalls");
}

TEST_F(DispatcherTest, OnewayCallsGetNoReply) {
  EXPECT_TRUE(send(1, kAlice, call(control("GetStatus"), json::object(), false, true)).empty());
  EXPECT_TRUE(send(1, kAlice, call(control("Arm"), json::object(), false, true)).empty());  // NotOwner, unsaid
  take(1, kAlice);
  EXPECT_TRUE(send(1, kAlice, call(control("Arm"), json::object(), false, true)).empty());
  EXPECT_TRUE(loop_answers(Outcome::applied, 3).empty());
  EXPECT_EQ(loop.received.size(), 1u);
}

TEST_F(DispatcherTest, CommandParametersAreCheckedBeforeTheLoopSeesThem) {
  take(1, kAlice);
  const auto invalid = [&](const std::string& method, const json& params) {
    const json r = one_reply(1, kAlice, call(control(method), params));
    EXPECT_EQ(r["error"], "org.varlink.service.InvalidParameter") << method << params.dump();
    return r["parameters"];
  };
  EXPECT_EQ(invalid("SetSetpoint", json::object())["parameter"], "value");
  EXPECT_EQ(invalid("SetSetpoint", {{"value", "40"}})["parameter"], "value");
  EXPECT_EQ(invalid("SetSetpoint", {{"value", 40}, {"ramp_per_s", -1}})["parameter"], "ramp_per_s");
  EXPECT_EQ(invalid("SetSetpoint", {{"value", 40}, {"rate", 1}})["parameter"], "rate");
  EXPECT_EQ(invalid("Arm", {{"now", true}})["parameter"], "now");
  const json sw = invalid("SwitchController", {{"to", "lqr"}});
  EXPECT_EQ(sw["parameter"], "to");
  EXPECT_EQ(sw["valid"], json({"cmrac", "pi"}));
  EXPECT_NE(sw["reason"].get<std::string>().find("cmrac, pi"), std::string::npos);
  EXPECT_EQ(invalid("SetProgram", {{"program", {{"kind", "triangle"}}}})["reason"], "program.kind: unknown kind");
  EXPECT_EQ(invalid("SetProgram", {{"program", {{"explode", 1}}}})["reason"], "parser blew up");
  EXPECT_EQ(invalid("SetProgram", {{"program", "square"}})["parameter"], "program");
  EXPECT_TRUE(loop.received.empty());
  EXPECT_FALSE(dispatcher->has_pending());

  const auto applied = [&](const std::string& method, const json& params) {
    EXPECT_TRUE(send(1, kAlice, call(control(method), params)).empty()) << method;
    EXPECT_EQ(loop_answers(Outcome::applied, 1).size(), 1u) << method;
    return loop.received.back();
  };
  LoopCommand c = applied("SetSetpoint", {{"value", 40.5}, {"ramp_per_s", 2}});
  EXPECT_EQ(c.kind, CommandKind::set_setpoint);
  EXPECT_DOUBLE_EQ(c.value, 40.5);
  EXPECT_DOUBLE_EQ(c.ramp_per_s, 2.0);
  EXPECT_DOUBLE_EQ(applied("SetSetpoint", {{"value", -3}}).ramp_per_s, 0.0);  // a step
  EXPECT_EQ(applied("SwitchController", {{"to", "pi"}}).controller, 1);
  c = applied("SetProgram", {{"program", {{"kind", "square"}, {"offset", 35}}}});
  EXPECT_EQ(c.program.kind, control::ProgramKind::square);
  EXPECT_DOUBLE_EQ(c.program.offset, 35.0);
  const std::pair<const char*, CommandKind> simple[] = {
      {"Arm", CommandKind::arm}, {"Disarm", CommandKind::disarm}, {"Hold", CommandKind::hold},
      {"Resume", CommandKind::resume}, {"Freeze", CommandKind::freeze}, {"Unfreeze", CommandKind::unfreeze},
      {"ResetAdaptation", CommandKind::reset_adaptation}, {"AcknowledgeFaults", CommandKind::acknowledge_faults},
      {"SaveParameters", CommandKind::save_parameters}};
  for (const auto& [method, kind] : simple) EXPECT_EQ(applied(method, json::object()).kind, kind) << method;
}

TEST_F(DispatcherTest, WatchStreamsAtItsRateUntilDisconnect) {
  EXPECT_EQ(one_reply(1, kStranger, call(control("Watch")))["error"], "org.varlink.service.ExpectedMore");
  EXPECT_EQ(one_reply(1, kStranger, call(control("Watch"), {{"rate_hz", 500}}, true))["error"],
            "org.varlink.service.InvalidParameter");
  EXPECT_EQ(one_reply(1, kStranger, call(control("Watch"), {{"rate_hz", 0.01}}, true))["error"],
            "org.varlink.service.InvalidParameter");
  StatusSnapshot s;
  s.tick = 5;
  port.status.store(s);
  const json first = one_reply(1, kStranger, call(control("Watch"), {{"rate_hz", 10}}, true));
  EXPECT_EQ(first["continues"], true);
  EXPECT_EQ(first["parameters"]["status"]["tick"], 5);

  std::vector<Outgoing> out;
  now += 50ms;
  dispatcher->tick(now, out);
  EXPECT_TRUE(out.empty());
  s.tick = 15;
  port.status.store(s);
  now += 50ms;
  dispatcher->tick(now, out);
  ASSERT_EQ(out.size(), 1u);
  const json update = test::parse_reply(out[0].message);
  EXPECT_EQ(update["continues"], true);
  EXPECT_EQ(update["parameters"]["status"]["tick"], 15);
  // Fallen behind by a second: one update, not ten.
  out.clear();
  now += 1s;
  dispatcher->tick(now, out);
  EXPECT_EQ(out.size(), 1u);
  // Default rate 2 Hz on a second connection.
  EXPECT_EQ(one_reply(2, kStranger, call(control("Watch"), json::object(), true))["continues"], true);
  out.clear();
  dispatcher->on_disconnect(1);
  now += 500ms;
  dispatcher->tick(now, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].client, 2u);
}

TEST_F(DispatcherTest, APendingCommandOfADisconnectedClientIsForgotten) {
  take(1, kAlice);
  EXPECT_TRUE(send(1, kAlice, call(control("Arm"))).empty());
  dispatcher->on_disconnect(1);
  EXPECT_FALSE(dispatcher->has_pending());
  EXPECT_TRUE(loop_answers(Outcome::applied, 2).empty());
}

TEST_F(DispatcherTest, MessageTooLongIsAnErrorThatClosesTheConnection) {
  std::vector<Outgoing> out;
  dispatcher->message_too_long(3, 65536, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0].close_after);
  const json r = test::parse_reply(out[0].message);
  EXPECT_EQ(r["error"], "io.cmracd.Control.MessageTooLong");
  EXPECT_EQ(r["parameters"]["max_bytes"], 65536);
}

}  // namespace
}  // namespace cmracd::daemon::op
