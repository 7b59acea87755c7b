#pragma once
// SetProgram's parser: the operator sends a program as the profile writes
// one (`reference.program`), as JSON; it is read by the profile's own keys
// (config/program_section.hpp), so the same rules and the same messages
// apply, naming "SetProgram" and the key path.
#include "daemon/operator/command_parameters.hpp"

namespace cmracd::daemon {

op::ProgramParse parse_operator_program(const nlohmann::json& program, double period_s);

}  // namespace cmracd::daemon
