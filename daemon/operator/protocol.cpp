#include "daemon/operator/protocol.hpp"

#include <vector>

namespace cmracd::daemon::op::protocol {

namespace {

std::vector<MethodSpec> make_methods() {
  using MC = MethodClass;
  using CK = CommandKind;
  return {
      {"org.varlink.service.GetInfo", MC::get_info, CK::arm},
      {"org.varlink.service.GetInterfaceDescription", MC::get_interface_description, CK::arm},
      {"io.cmracd.Control.GetStatus", MC::get_status, CK::arm},
      {"io.cmracd.Control.Watch", MC::watch, CK::arm},
      {"io.cmracd.Control.GetTiming", MC::get_timing, CK::arm},
      {"io.cmracd.Control.TakeControl", MC::take_control, CK::arm},
      {"io.cmracd.Control.ReleaseControl", MC::release_control, CK::arm},
      {"io.cmracd.Control.Arm", MC::command, CK::arm},
      {"io.cmracd.Control.Disarm", MC::command, CK::disarm},
      {"io.cmracd.Control.Hold", MC::command, CK::hold},
      {"io.cmracd.Control.Resume", MC::command, CK::resume},
      {"io.cmracd.Control.SetSetpoint", MC::command, CK::set_setpoint},
      {"io.cmracd.Control.SetProgram", MC::command, CK::set_program},
      {"io.cmracd.Control.SwitchController", MC::command, CK::switch_controller},
      {"io.cmracd.Control.Freeze", MC::command, CK::freeze},
      {"io.cmracd.Control.Unfreeze", MC::command, CK::unfreeze},
      {"io.cmracd.Control.ResetAdaptation", MC::command, CK::reset_adaptation},
      {"io.cmracd.Control.AcknowledgeFaults", MC::command, CK::acknowledge_faults},
      {"io.cmracd.Control.SaveParameters", MC::command, CK::save_parameters},
  };
}

}  // namespace

const std::vector<MethodSpec>& all_methods() {
  static const std::vector<MethodSpec> methods = make_methods();
  return methods;
}

std::optional<MethodSpec> find_method(std::string_view qualified_name) {
  for (const MethodSpec& m : all_methods()) {
    if (qualified_name == m.name) return m;
  }
  return std::nullopt;
}

std::string dump(const nlohmann::json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string reply(const nlohmann::json& parameters, bool continues) {
  nlohmann::json r = nlohmann::json::object();
  r["parameters"] = parameters.is_object() ? parameters : nlohmann::json::object();
  if (continues) r["continues"] = true;
  return dump(r);
}

std::string error(std::string_view name, const nlohmann::json& parameters) {
  nlohmann::json r = nlohmann::json::object();
  r["error"] = std::string(name);
  r["parameters"] = parameters.is_object() ? parameters : nlohmann::json::object();
  return dump(r);
}

}  // namespace cmracd::daemon::op::protocol
