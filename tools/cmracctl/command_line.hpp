#pragma once
// cmracctl's command line: global options, the socket's path, and each
// subcommand turned into the io.cmracd.Control call it stands for.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace cmracd::ctl {

// How a reply is shown to a human.
enum class Presentation { status, watch, timing, info, describe, applied, take, release, raw };

struct Request {
  std::string method;                                  // fully qualified
  nlohmann::json parameters = nlohmann::json::object();
  bool changing = false;  // needs control: taken first when run alone
  bool more = false;      // a stream (Watch)
  double rate_hz = 2.0;   // Watch: for the reply deadline
  Presentation presentation = Presentation::raw;
  std::string label;      // the subcommand, for messages
};

// A usage error: exit code 2.
struct UsageError {
  std::string message;
};

struct GlobalOptions {
  std::optional<std::string> socket, instance;
  bool json = false;
  bool help = false;
  bool version = false;
  bool keep_going = false;  // shell: go on after a failed line
  std::string name = "cmracctl";
  double timeout_s = 5.0;
  std::vector<std::string> words;  // the subcommand and its arguments
};

// Global options may stand anywhere; what is left is the subcommand.
std::optional<UsageError> parse_global(int argc, char** argv, GlobalOptions& out);

// --socket, else $CMRACD_SOCKET, else --instance NAME's runtime path.
std::optional<std::string> socket_path(const GlobalOptions& g, std::string& error);

// A subcommand's words (e.g. {"set-setpoint", "40", "--ramp", "2"}).
// `rest_of_line`: for the shell, set-program's and call's JSON may hold
// spaces; the raw text after the method (or subcommand) is passed here.
std::optional<UsageError> parse_request(const std::vector<std::string>& words, Request& out,
                                        const std::optional<std::string>& json_text = std::nullopt);

// Whether a method of io.cmracd.Control needs control (for `call`).
bool is_changing_method(const std::string& qualified_method);

const char* usage_text();

}  // namespace cmracd::ctl
