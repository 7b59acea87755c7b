#include "daemon/operator/command_parameters.hpp"

#include <cmath>
#include <cstring>
#include <exception>

namespace cmracd::daemon::op {

std::optional<std::string> unknown_parameter(const nlohmann::json& parameters,
                                             std::initializer_list<const char*> allowed) {
  for (const auto& [key, value] : parameters.items()) {
    bool known = false;
    for (const char* a : allowed) known = known || key == a;
    if (!known) return key;
  }
  return std::nullopt;
}

std::optional<double> finite_number(const nlohmann::json& v) {
  if (!v.is_number()) return std::nullopt;
  const double d = v.get<double>();
  if (!std::isfinite(d)) return std::nullopt;
  return d;
}

namespace {

CommandBuild problem(std::string parameter, std::string reason, nlohmann::json extra = nlohmann::json::object()) {
  CommandBuild b;
  b.problem = {std::move(parameter), std::move(reason), std::move(extra)};
  return b;
}

CommandBuild ok(LoopCommand c) {
  CommandBuild b;
  b.command = c;
  return b;
}

CommandBuild build_set_setpoint(LoopCommand c, const nlohmann::json& p) {
  if (auto bad = unknown_parameter(p, {"value", "ramp_per_s"})) return problem(*bad, "unknown parameter");
  if (!p.contains("value")) return problem("value", "required");
  const auto value = finite_number(p["value"]);
  if (!value) return problem("value", "must be a finite number");
  c.value = *value;
  c.ramp_per_s = 0.0;
  if (p.contains("ramp_per_s") && !p["ramp_per_s"].is_null()) {
    const auto ramp = finite_number(p["ramp_per_s"]);
    if (!ramp || *ramp < 0.0) return problem("ramp_per_s", "must be a finite number >= 0 (0: a step)");
    c.ramp_per_s = *ramp;
  }
  return ok(c);
}

CommandBuild build_set_program(LoopCommand c, const nlohmann::json& p, const ProgramParser& parse_program) {
  if (auto bad = unknown_parameter(p, {"program"})) return problem(*bad, "unknown parameter");
  if (!p.contains("program") || !p["program"].is_object()) {
    return problem("program", "must be an object like a profile's reference.program");
  }
  if (!parse_program) return problem("program", "programs cannot be changed in this run");
  ProgramParse parsed;
  try {
    parsed = parse_program(p["program"]);
  } catch (const std::exception& e) {
    // The parser is the lead's/profile's; whatever it throws is the
    // client's bad program, never the end of the socket's thread.
    return problem("program", e.what());
  } catch (...) {
    return problem("program", "rejected");
  }
  if (!parsed.program) return problem("program", parsed.error.empty() ? "rejected" : parsed.error);
  c.program = *parsed.program;
  return ok(c);
}

CommandBuild build_switch_controller(LoopCommand c, const nlohmann::json& p, const ServiceInfo& info) {
  if (auto bad = unknown_parameter(p, {"to"})) return problem(*bad, "unknown parameter");
  nlohmann::json valid = info.controllers;
  std::string list;
  for (const std::string& name : info.controllers) list += (list.empty() ? "" : ", ") + name;
  const std::string reason = "must be one of: " + (list.empty() ? std::string("(none in this profile)") : list);
  if (!p.contains("to") || !p["to"].is_string()) return problem("to", reason, {{"valid", valid}});
  const std::string& to = p["to"].get_ref<const std::string&>();
  for (std::size_t i = 0; i < info.controllers.size(); ++i) {
    if (info.controllers[i] == to) {
      c.controller = static_cast<int>(i);
      return ok(c);
    }
  }
  return problem("to", reason, {{"valid", valid}});
}

}  // namespace

CommandBuild build_command(CommandKind kind, const nlohmann::json& parameters, const ServiceInfo& info,
                           const ProgramParser& parse_program) {
  LoopCommand c;
  c.kind = kind;
  switch (kind) {
    case CommandKind::set_setpoint: return build_set_setpoint(c, parameters);
    case CommandKind::set_program: return build_set_program(c, parameters, parse_program);
    case CommandKind::switch_controller: return build_switch_controller(c, parameters, info);
    default:
      if (auto bad = unknown_parameter(parameters, {})) return problem(*bad, "unknown parameter (this method takes none)");
      return ok(c);
  }
}

}  // namespace cmracd::daemon::op
