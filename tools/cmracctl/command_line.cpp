#include "tools/cmracctl/command_line.hpp"

#include <cmath>
#include <cstdlib>
#include <cstring>

namespace cmracd::ctl {

namespace {

constexpr const char* kPrefix = "io.cmracd.Control.";

struct Simple {
  const char* word;
  const char* method;
  bool changing;
  Presentation presentation;
};

// The subcommands that take no arguments.
constexpr Simple kSimple[] = {
    {"status", "GetStatus", false, Presentation::status},
    {"timing", "GetTiming", false, Presentation::timing},
    {"release-control", "ReleaseControl", false, Presentation::release},
    {"arm", "Arm", true, Presentation::applied},
    {"disarm", "Disarm", true, Presentation::applied},
    {"hold", "Hold", true, Presentation::applied},
    {"resume", "Resume", true, Presentation::applied},
    {"freeze", "Freeze", true, Presentation::applied},
    {"unfreeze", "Unfreeze", true, Presentation::applied},
    {"reset-adaptation", "ResetAdaptation", true, Presentation::applied},
    {"acknowledge-faults", "AcknowledgeFaults", true, Presentation::applied},
    {"save-parameters", "SaveParameters", true, Presentation::applied},
};

std::optional<double> number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == nullptr || *end != '\0' || !std::isfinite(v)) return std::nullopt;
  return v;
}

UsageError usage(const std::string& m) { return {m}; }

}  // namespace

bool is_changing_method(const std::string& qualified) {
  for (const Simple& s : kSimple) {
    if (s.changing && qualified == std::string(kPrefix) + s.method) return true;
  }
  for (const char* m : {"SetSetpoint", "SetProgram", "SwitchController"}) {
    if (qualified == std::string(kPrefix) + m) return true;
  }
  return false;
}

std::optional<UsageError> parse_global(int argc, char** argv, GlobalOptions& g) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&](const char* opt) -> std::optional<std::string> {
      if (i + 1 >= argc) return std::nullopt;
      (void)opt;
      return std::string(argv[++i]);
    };
    if (a == "--help" || a == "-h") g.help = true;
    else if (a == "--version") g.version = true;
    else if (a == "--json") g.json = true;
    else if (a == "--keep-going") g.keep_going = true;
    else if (a == "--socket" || a == "--instance" || a == "--timeout" || a == "--as") {
      const auto v = value(a.c_str());
      if (!v) return usage(a + " needs a value");
      if (a == "--socket") g.socket = *v;
      else if (a == "--instance") g.instance = *v;
      else if (a == "--as") g.name = *v;
      else {
        const auto t = number(*v);
        if (!t || *t <= 0.0) return usage("--timeout needs a positive number of seconds");
        g.timeout_s = *t;
      }
    } else {
      g.words.push_back(a);
    }
  }
  return std::nullopt;
}

std::optional<std::string> socket_path(const GlobalOptions& g, std::string& error) {
  if (g.socket) return *g.socket;
  if (const char* env = std::getenv("CMRACD_SOCKET"); env != nullptr && *env != '\0') return std::string(env);
  if (g.instance) {
    if (g.instance->empty() || g.instance->find('/') != std::string::npos) {
      error = "--instance needs a name without '/'";
      return std::nullopt;
    }
    return "/run/cmracd/" + *g.instance + "/control.sock";
  }
  error = "no socket: give --socket PATH, --instance NAME or set CMRACD_SOCKET";
  return std::nullopt;
}

std::optional<UsageError> parse_request(const std::vector<std::string>& words, Request& r,
                                        const std::optional<std::string>& json_text) {
  if (words.empty()) return usage("no subcommand (see --help)");
  const std::string& cmd = words[0];
  r = Request{};
  r.label = cmd;
  const auto no_more_args = [&](std::size_t n) -> std::optional<UsageError> {
    if (words.size() > n) return usage(cmd + ": unexpected argument '" + words[n] + "'");
    return std::nullopt;
  };
  for (const Simple& s : kSimple) {
    if (cmd == s.word) {
      r.method = std::string(kPrefix) + s.method;
      r.changing = s.changing;
      r.presentation = s.presentation;
      return no_more_args(1);
    }
  }
  if (cmd == "info") {
    r.method = "org.varlink.service.GetInfo";
    r.presentation = Presentation::info;
    return no_more_args(1);
  }
  if (cmd == "describe") {
    r.method = "org.varlink.service.GetInterfaceDescription";
    r.parameters["interface"] = words.size() > 1 ? words[1] : std::string("io.cmracd.Control");
    r.presentation = Presentation::describe;
    return no_more_args(2);
  }
  if (cmd == "watch") {
    r.method = std::string(kPrefix) + "Watch";
    r.more = true;
    r.presentation = Presentation::watch;
    for (std::size_t i = 1; i < words.size(); ++i) {
      if (words[i] != "--rate" || i + 1 >= words.size()) return usage("watch: usage: watch [--rate HZ]");
      const auto v = number(words[++i]);
      if (!v || *v <= 0.0) return usage("watch: --rate needs a positive number");
      r.rate_hz = *v;
      r.parameters["rate_hz"] = *v;
    }
    return std::nullopt;
  }
  if (cmd == "take-control") {
    r.method = std::string(kPrefix) + "TakeControl";
    r.presentation = Presentation::take;
    for (std::size_t i = 1; i < words.size(); ++i) {
      if (words[i] != "--name" || i + 1 >= words.size()) return usage("take-control: usage: take-control [--name N]");
      r.parameters["name"] = words[++i];
    }
    return std::nullopt;
  }
  if (cmd == "set-setpoint") {
    r.method = std::string(kPrefix) + "SetSetpoint";
    r.changing = true;
    r.presentation = Presentation::applied;
    std::optional<double> value;
    for (std::size_t i = 1; i < words.size(); ++i) {
      if (words[i] == "--ramp" && i + 1 < words.size()) {
        const auto ramp = number(words[++i]);
        if (!ramp || *ramp < 0.0) return usage("set-setpoint: --ramp needs a number >= 0 (units per second)");
        r.parameters["ramp_per_s"] = *ramp;
      } else if (!value) {
        value = number(words[i]);
        if (!value) return usage("set-setpoint: '" + words[i] + "' is not a number");
      } else {
        return usage("set-setpoint: usage: set-setpoint VALUE [--ramp R]");
      }
    }
    if (!value) return usage("set-setpoint: usage: set-setpoint VALUE [--ramp R]");
    r.parameters["value"] = *value;
    return std::nullopt;
  }
  if (cmd == "set-program") {
    r.method = std::string(kPrefix) + "SetProgram";
    r.changing = true;
    r.presentation = Presentation::applied;
    const std::string text = json_text ? *json_text : (words.size() == 2 ? words[1] : std::string());
    if (!json_text && words.size() != 2) return usage("set-program: usage: set-program JSON");
    const auto program = nlohmann::json::parse(text, nullptr, false);
    if (program.is_discarded() || !program.is_object()) {
      return usage("set-program: not a JSON object: " + text);
    }
    r.parameters["program"] = program;
    return std::nullopt;
  }
  if (cmd == "switch-controller") {
    r.method = std::string(kPrefix) + "SwitchController";
    r.changing = true;
    r.presentation = Presentation::applied;
    if (words.size() != 2) return usage("switch-controller: usage: switch-controller NAME");
    r.parameters["to"] = words[1];
    return std::nullopt;
  }
  if (cmd == "call") {
    if (words.size() < 2) return usage("call: usage: call METHOD [JSON]");
    r.method = words[1].find('.') == std::string::npos ? std::string(kPrefix) + words[1] : words[1];
    r.changing = is_changing_method(r.method);
    r.more = r.method == std::string(kPrefix) + "Watch";
    r.presentation = r.more ? Presentation::watch : Presentation::raw;
    const std::string text = json_text ? *json_text : (words.size() > 2 ? words[2] : std::string());
    if (!json_text && words.size() > 3) return usage("call: usage: call METHOD [JSON] (quote the JSON)");
    if (!text.empty()) {
      const auto params = nlohmann::json::parse(text, nullptr, false);
      if (params.is_discarded() || !params.is_object()) return usage("call: parameters are not a JSON object: " + text);
      r.parameters = params;
    }
    if (r.more && r.parameters.contains("rate_hz") && r.parameters["rate_hz"].is_number()) {
      r.rate_hz = r.parameters["rate_hz"].get<double>();
    }
    return std::nullopt;
  }
  return usage("unknown subcommand '" + cmd + "' (see --help)");
}

const char* usage_text() {
  return R"(usage: cmracctl [--socket PATH | --instance NAME] [--json] [--timeout S] [--as NAME] SUBCOMMAND [ARGS]

Talks to a running cmracd over its control socket (io.cmracd.Control).
The socket: --socket PATH, else $CMRACD_SOCKET, else --instance NAME
(/run/cmracd/NAME/control.sock).

Reading (any user who can open the socket):
  status                      the supervisor state, faults, signals, parameters, timing
  watch [--rate HZ]           one line per update (default 2 Hz, 0.1 to 100) until interrupted
  timing                      the loop's timing figures
  info                        the service's identity and interfaces
  describe [INTERFACE]        the varlink interface definition (default io.cmracd.Control)

Changing (root, the daemon's user or group; each takes control for its own
connection first, as --as NAME (default "cmracctl"), and releases it on exit):
  arm | disarm | hold | resume | acknowledge-faults
  set-setpoint VALUE [--ramp R]   R in units per second (0 or none: a step)
  set-program JSON                e.g. '{"kind":"square","offset":35,"amplitude":5,"period_s":400}'
  switch-controller NAME
  freeze | unfreeze | reset-adaptation | save-parameters

Control and raw calls:
  take-control [--name N]     hold control as N (default: --as); useful in a shell, since
                              control is released when the connection closes
  release-control
  call METHOD [JSON]          any method (short names are io.cmracd.Control's), raw reply
  shell [--keep-going]        subcommands line by line from stdin over ONE connection
                              (no automatic take-control: say take-control first);
                              stops at the first failure unless --keep-going

Options:
  --json        print each reply's parameters as JSON (one line per reply)
  --timeout S   connect and reply deadline in seconds (default 5)
  --help, --version

Exit codes: 0 done (applied), 1 refused, busy, an error reply or no connection,
2 usage error.
)";
}

}  // namespace cmracd::ctl
