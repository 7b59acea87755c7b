#pragma once
// A changing call's parameters checked and turned into the LoopCommand the
// loop applies. Everything a client can get wrong is caught here, before
// the command takes a slot in the loop's queue: wrong types, unknown
// parameters, non-finite numbers, unknown controller names, programs the
// profile's parser rejects.
#include <functional>
#include <initializer_list>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "control/common/reference_program.hpp"
#include "daemon/operator/loop_command.hpp"
#include "daemon/operator/service_info.hpp"

namespace cmracd::daemon::op {

// What the injected program parser returns: a program, or why not.
struct ProgramParse {
  std::optional<control::ReferenceProgramConfig> program;
  std::string error;  // set when !program
};

using ProgramParser = std::function<ProgramParse(const nlohmann::json&)>;

// An org.varlink.service.InvalidParameter reply's content.
struct ParameterProblem {
  std::string parameter;
  std::string reason;
  nlohmann::json extra = nlohmann::json::object();  // e.g. "valid": [names]
};

struct CommandBuild {
  std::optional<LoopCommand> command;  // id left 0: the dispatcher picks it
  ParameterProblem problem;            // set when !command
};

CommandBuild build_command(CommandKind kind, const nlohmann::json& parameters, const ServiceInfo& info,
                           const ProgramParser& parse_program);

// Rejects any member of `parameters` not in `allowed` (varlink: unknown
// fields are an InvalidParameter). Returns the first offender.
std::optional<std::string> unknown_parameter(const nlohmann::json& parameters,
                                             std::initializer_list<const char*> allowed);

// A finite number, or nullopt (a missing value is the caller's concern).
std::optional<double> finite_number(const nlohmann::json& v);

}  // namespace cmracd::daemon::op
