#include "daemon/operator_program.hpp"

#include <exception>

#include <yaml-cpp/yaml.h>

#include "config/program_section.hpp"
#include "config/yaml_section.hpp"

namespace cmracd::daemon {

op::ProgramParse parse_operator_program(const nlohmann::json& program, double period_s) {
  op::ProgramParse out;
  if (!program.is_object()) {
    out.error = "program must be an object, e.g. {\"kind\": \"square\", \"offset\": 35, \"amplitude\": 5, \"period_s\": 400}";
    return out;
  }
  try {
    // JSON is YAML's flow style: the profile's reader takes it as it is.
    YAML::Node doc = YAML::Load("{program: " + program.dump() + "}");
    const config::YamlSection reference(doc, "SetProgram", "reference");
    const config::ReferenceSettings s = config::parse_reference(reference, period_s);
    s.program.validate();
    out.program = s.program;
  } catch (const std::exception& e) {
    out.error = e.what();
  }
  return out;
}

}  // namespace cmracd::daemon
