#pragma once
// Shared by the operator tests: a service with two controllers, a stand-in
// for the profile's program parser, a fake loop on the other end of the
// LoopPort, and reply parsing.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "daemon/operator/command_parameters.hpp"
#include "daemon/operator/dispatcher.hpp"
#include "daemon/operator/loop_port.hpp"
#include "daemon/operator/service_info.hpp"

namespace cmracd::daemon::op::test {

inline ServiceInfo two_controller_service() {
  ServiceInfo info;
  info.version = "0.1.0";
  info.profile = "brake_sim";
  info.period_s = 0.01;
  info.controllers = {"cmrac", "pi"};
  info.parameter_names_of = {{"k_r", "k_y"}, {"kp", "ki"}};
  info.estimate_names_of = {{"a", "b"}, {}};
  info.units_y = "Nm";
  info.units_u = "V";
  return info;
}

// Accepts {"kind": "constant"|"square", "offset": number, ...}; anything
// else is refused with a message, "explode" makes it throw.
inline ProgramParse fake_program_parser(const nlohmann::json& j) {
  ProgramParse p;
  if (j.contains("explode")) throw std::runtime_error("parser blew up");
  const auto kind = j.find("kind");
  if (kind == j.end() || !kind->is_string()) {
    p.error = "program.kind: required";
    return p;
  }
  control::ReferenceProgramConfig c;
  if (*kind == "constant") c.kind = control::ProgramKind::constant;
  else if (*kind == "square") c.kind = control::ProgramKind::square;
  else {
    p.error = "program.kind: unknown kind";
    return p;
  }
  if (j.contains("offset") && j["offset"].is_number()) c.offset = j["offset"].get<double>();
  p.program = c;
  return p;
}

// The loop's side of the LoopPort, driven by the test.
struct FakeLoop {
  LoopPort& port;
  std::vector<LoopCommand> received;

  // Pops every command and answers each with `outcome` at `tick`.
  std::size_t answer_all(Outcome outcome, std::uint64_t tick, const char* reason = "") {
    LoopCommand c;
    std::size_t n = 0;
    while (port.commands.try_pop(c)) {
      received.push_back(c);
      LoopReply r;
      r.id = c.id;
      r.outcome = outcome;
      r.tick = tick;
      std::strncpy(r.reason.data(), reason, r.reason.size() - 1);
      EXPECT_TRUE(port.replies.try_push(r));
      ++n;
    }
    return n;
  }
};

inline nlohmann::json parse_reply(const std::string& text) {
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << text;
  EXPECT_TRUE(j.is_object()) << text;
  return j;
}

inline std::string call(const std::string& method, const nlohmann::json& parameters = nlohmann::json::object(),
                        bool more = false, bool oneway = false) {
  nlohmann::json j = {{"method", method}, {"parameters", parameters}};
  if (more) j["more"] = true;
  if (oneway) j["oneway"] = true;
  return j.dump();
}

inline std::string control(const std::string& method) { return "io.cmracd.Control." + method; }

}  // namespace cmracd::daemon::op::test
