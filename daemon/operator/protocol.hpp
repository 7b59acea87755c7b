#pragma once
// The varlink wire vocabulary of the control socket: interface, method and
// error names, and the reply builders. Every reply leaves through here, so
// every reply is one JSON object with "parameters" (and "error" for an
// error), dumped so that bytes a client sent that are not UTF-8 (echoed in a
// parse error) cannot make dumping throw.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "daemon/operator/loop_command.hpp"

namespace cmracd::daemon::op::protocol {

inline constexpr std::string_view kServiceInterface = "org.varlink.service";
inline constexpr std::string_view kControlInterface = "io.cmracd.Control";

// org.varlink.service errors (the varlink specification's own).
inline constexpr const char* kInterfaceNotFound = "org.varlink.service.InterfaceNotFound";
inline constexpr const char* kMethodNotFound = "org.varlink.service.MethodNotFound";
inline constexpr const char* kInvalidParameter = "org.varlink.service.InvalidParameter";
inline constexpr const char* kExpectedMore = "org.varlink.service.ExpectedMore";

// io.cmracd.Control errors (described in interface_description.cpp).
inline constexpr const char* kMalformedMessage = "io.cmracd.Control.MalformedMessage";
inline constexpr const char* kMessageTooLong = "io.cmracd.Control.MessageTooLong";
inline constexpr const char* kBusy = "io.cmracd.Control.Busy";
inline constexpr const char* kNotOwner = "io.cmracd.Control.NotOwner";
inline constexpr const char* kPermissionDenied = "io.cmracd.Control.PermissionDenied";
inline constexpr const char* kQueueFull = "io.cmracd.Control.QueueFull";
inline constexpr const char* kRefused = "io.cmracd.Control.Refused";
inline constexpr const char* kTimeout = "io.cmracd.Control.Timeout";
inline constexpr const char* kTooManyCalls = "io.cmracd.Control.TooManyCalls";
inline constexpr const char* kInternalError = "io.cmracd.Control.InternalError";

// What a method of either interface does.
enum class MethodClass {
  get_info,
  get_interface_description,
  get_status,
  watch,
  get_timing,
  take_control,
  release_control,
  command,  // pushed to the loop as a LoopCommand of `kind`
};

struct MethodSpec {
  const char* name;  // fully qualified
  MethodClass cls;
  CommandKind kind;  // for MethodClass::command
};

// nullopt: no such method.
std::optional<MethodSpec> find_method(std::string_view qualified_name);

// Every method the service has, fully qualified (GetInfo, the fuzz test).
const std::vector<MethodSpec>& all_methods();

// Reply builders: the NUL terminator is not included.
std::string reply(const nlohmann::json& parameters, bool continues = false);
std::string error(std::string_view name, const nlohmann::json& parameters = nlohmann::json::object());

// Dumps without throwing on invalid UTF-8 (replaced by U+FFFD).
std::string dump(const nlohmann::json& j);

}  // namespace cmracd::daemon::op::protocol
