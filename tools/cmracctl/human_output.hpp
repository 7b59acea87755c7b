#pragma once
// How cmracctl shows replies to a person: the status as an aligned block,
// Watch as one line per update, errors as one sentence naming what to do.
#include <string>

#include <nlohmann/json.hpp>

#include "tools/cmracctl/command_line.hpp"

namespace cmracd::ctl {

// A successful reply's parameters, for the request's presentation.
std::string format_reply(const Request& request, const nlohmann::json& parameters);

// One line for a Watch update.
std::string format_watch_line(const nlohmann::json& status);

// An error reply: "<error>: <what it means>".
std::string format_error(const std::string& error, const nlohmann::json& parameters);

}  // namespace cmracd::ctl
