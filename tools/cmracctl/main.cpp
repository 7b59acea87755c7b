// cmracctl: the operator's client of a running cmracd (daemon/operator/).
// One subcommand per io.cmracd.Control method; `shell` runs many over one
// connection, since control belongs to a connection.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>

#include "tools/cmracctl/command_line.hpp"
#include "tools/cmracctl/human_output.hpp"
#include "tools/cmracctl/varlink_client.hpp"

#ifndef CMRACD_VERSION
#define CMRACD_VERSION "unknown"
#endif

namespace cmracd::ctl {
namespace {

using nlohmann::json;

constexpr int kOk = 0, kFailed = 1, kUsage = 2;

struct Session {
  const GlobalOptions& g;
  VarlinkClient client;

  std::chrono::milliseconds timeout() const {
    return std::chrono::milliseconds(static_cast<long long>(g.timeout_s * 1000.0));
  }

  void print_error(const Request& r, const json& reply) {
    const std::string error = reply["error"].is_string() ? reply["error"].get<std::string>() : "error";
    const json params = reply.contains("parameters") ? reply["parameters"] : json::object();
    std::cerr << "cmracctl: " << r.label << ": " << format_error(error, params) << "\n";
    if (g.json) std::cout << reply.dump(-1, ' ', false, json::error_handler_t::replace) << std::endl;
  }

  void print(const Request& r, const json& reply) {
    const json params = reply.contains("parameters") ? reply["parameters"] : json::object();
    if (g.json) std::cout << params.dump(-1, ' ', false, json::error_handler_t::replace) << std::endl;
    else std::cout << format_reply(r, params) << std::flush;
  }

  // Streams Watch updates until the daemon ends the stream or the
  // connection goes (Ctrl-C ends cmracctl itself).
  int watch(const Request& r) {
    client.send({{"method", r.method}, {"parameters", r.parameters}, {"more", true}});
    // Updates come every 1/rate s: wait a few of those before giving up.
    const auto wait = std::max(timeout(), std::chrono::milliseconds(static_cast<long long>(3000.0 / std::max(r.rate_hz, 0.01))));
    const bool live = !g.json && isatty(STDOUT_FILENO);
    for (;;) {
      const json reply = client.receive(wait);
      if (reply.contains("error")) {
        if (live) std::cout << "\n";
        print_error(r, reply);
        return kFailed;
      }
      if (live) {
        std::cout << "\r\033[K" << format_watch_line(reply["parameters"].value("status", json::object())) << std::flush;
      } else {
        print(r, reply);
      }
      if (reply.value("continues", false) != true) {
        if (live) std::cout << "\n";
        return kOk;
      }
    }
  }

  int run(Request r, bool take_control_first) {
    // take-control without --name: the name cmracctl takes control under.
    if (r.method == "io.cmracd.Control.TakeControl" && !r.parameters.contains("name")) r.parameters["name"] = g.name;
    bool took = false;
    if (take_control_first && r.changing) {
      const json reply = client.call("io.cmracd.Control.TakeControl", {{"name", g.name}}, timeout());
      if (reply.contains("error")) {
        print_error(r, reply);
        return kFailed;
      }
      took = true;
    }
    int rc = kOk;
    if (r.more) {
      rc = watch(r);
    } else {
      const json reply = client.call(r.method, r.parameters, timeout());
      if (reply.contains("error")) {
        print_error(r, reply);
        rc = kFailed;
      } else {
        print(r, reply);
      }
    }
    if (took) {
      // Closing the connection releases too; saying so is tidier in the journal.
      try {
        client.call("io.cmracd.Control.ReleaseControl", json::object(), timeout());
      } catch (const ClientError&) {
      }
    }
    return rc;
  }
};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

// One shell line into words; set-program's and call's JSON is the raw rest
// of the line so it may hold spaces and quotes.
std::optional<UsageError> parse_shell_line(const std::string& line, Request& r) {
  std::istringstream in(line);
  std::string cmd;
  in >> cmd;
  if (cmd == "watch" || cmd == "shell") return UsageError{cmd + " is not available in a shell"};
  std::vector<std::string> words{cmd};
  std::optional<std::string> json_text;
  if (cmd == "set-program" || cmd == "call") {
    if (cmd == "call") {
      std::string method;
      in >> method;
      if (!method.empty()) words.push_back(method);
    }
    std::string rest;
    std::getline(in, rest);
    rest = trim(rest);
    if (cmd == "set-program" || !rest.empty()) json_text = rest;
  } else {
    for (std::string w; in >> w;) words.push_back(w);
  }
  return parse_request(words, r, json_text);
}

int run_shell(Session& s) {
  int worst = kOk;
  std::string line;
  for (int number = 1; std::getline(std::cin, line); ++number) {
    line = trim(line);
    if (line.empty() || line[0] == '#') continue;
    if (line == "quit" || line == "exit") break;
    Request r;
    int rc = kOk;
    if (const auto e = parse_shell_line(line, r)) {
      std::cerr << "cmracctl: line " << number << ": " << e->message << "\n";
      rc = kUsage;
    } else {
      rc = s.run(r, false);
      if (rc != kOk) std::cerr << "cmracctl: line " << number << " failed: " << line << "\n";
    }
    worst = std::max(worst, rc);
    if (rc != kOk && !s.g.keep_going) return rc;
  }
  return worst;
}

int main_impl(int argc, char** argv) {
  GlobalOptions g;
  if (const auto e = parse_global(argc, argv, g)) {
    std::cerr << "cmracctl: " << e->message << "\n";
    return kUsage;
  }
  if (g.help) {
    std::cout << usage_text();
    return kOk;
  }
  if (g.version) {
    std::cout << "cmracctl " << CMRACD_VERSION << "\n";
    return kOk;
  }
  if (g.words.empty()) {
    std::cerr << "cmracctl: no subcommand\n" << usage_text();
    return kUsage;
  }
  const bool shell = g.words[0] == "shell";
  Request request;
  if (shell) {
    if (g.words.size() > 1) {
      std::cerr << "cmracctl: shell: unexpected argument '" << g.words[1] << "'\n";
      return kUsage;
    }
  } else if (const auto e = parse_request(g.words, request)) {
    std::cerr << "cmracctl: " << e->message << "\n";
    return kUsage;
  }
  std::string why;
  const auto path = socket_path(g, why);
  if (!path) {
    std::cerr << "cmracctl: " << why << "\n";
    return kUsage;
  }
  Session session{g, {}};
  try {
    session.client.connect(*path, session.timeout());
    return shell ? run_shell(session) : session.run(request, true);
  } catch (const ClientError& e) {
    std::cerr << "cmracctl: " << e.what() << "\n";
    return kFailed;
  }
}

}  // namespace
}  // namespace cmracd::ctl

int main(int argc, char** argv) {
  try {
    return cmracd::ctl::main_impl(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "cmracctl: " << e.what() << "\n";
    return 1;
  }
}
