#include "tools/cmracctl/human_output.hpp"

#include <cstdio>
#include <sstream>

namespace cmracd::ctl {

namespace {

using nlohmann::json;

std::string num(const json& v, int precision = 4) {
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  if (!v.is_number()) return "-";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*g", precision + 2, v.get<double>());
  return buf;
}

std::string text(const json& v, const char* fallback = "-") {
  return v.is_string() ? v.get<std::string>() : std::string(fallback);
}

std::string list(const json& v) {
  if (!v.is_array() || v.empty()) return "none";
  std::string out;
  for (const auto& e : v) out += (out.empty() ? "" : ", ") + text(e, "?");
  return out;
}

std::string named(const json& v) {
  if (!v.is_object() || v.empty()) return "none";
  std::string out;
  for (const auto& [k, x] : v.items()) out += (out.empty() ? "" : "  ") + k + "=" + num(x);
  return out;
}

std::string ms(const json& ns) { return ns.is_number() ? num(json(ns.get<double>() / 1e6), 3) + " ms" : "-"; }

std::string field(const json& o, const char* key) { return o.is_object() && o.contains(key) ? num(o[key]) : "-"; }

const json& member(const json& o, const char* key) {
  static const json null;
  return o.is_object() && o.contains(key) ? o[key] : null;
}

std::string format_timing(const json& t) {
  std::ostringstream s;
  s << "period      " << ms(json(member(t, "period_s").is_number() ? member(t, "period_s").get<double>() * 1e9 : 0.0)) << "\n"
    << "latency     last " << ms(member(t, "last_latency_ns")) << ", mean " << ms(member(t, "mean_latency_ns"))
    << ", max " << ms(member(t, "max_latency_ns")) << "\n"
    << "tick work   last " << ms(member(t, "last_tick_work_ns")) << ", max " << ms(member(t, "max_tick_work_ns")) << "\n"
    << "overruns    " << field(t, "overruns") << " (skipped ticks " << field(t, "skipped_ticks") << ")\n";
  return s.str();
}

std::string format_status(const json& st) {
  const json& units = member(st, "units");
  const std::string uy = text(member(units, "y"), ""), uu = text(member(units, "u"), "");
  const auto with = [](const std::string& v, const std::string& unit) { return unit.empty() ? v : v + " " + unit; };
  std::ostringstream s;
  s << "state       " << text(member(st, "state")) << "  (driving: " << text(member(st, "driving"))
    << (member(st, "frozen") == true ? ", adaptation frozen" : "") << ")\n"
    << "faults      active: " << list(member(st, "active_faults")) << "; latched: " << list(member(st, "latched_faults")) << "\n"
    << "set-point   " << with(num(member(st, "setpoint")), uy);
  if (member(st, "setpoint_target") != member(st, "setpoint")) s << " -> " << with(num(member(st, "setpoint_target")), uy);
  s << (member(st, "operator_setpoint") == true ? " (operator)" : " (program)") << "\n"
    << "signals     r=" << num(member(st, "r")) << "  y=" << with(num(member(st, "y")), uy)
    << "  u=" << with(num(member(st, "u")), uu) << "  e_c=" << num(member(st, "e_c")) << "\n"
    << "controller  " << text(member(st, "controller")) << "\n"
    << "parameters  " << named(member(st, "parameters")) << "\n"
    << "estimates   " << named(member(st, "estimates")) << "\n"
    << format_timing(member(st, "timing"));
  const json& c = member(st, "counters");
  s << "counters    commands applied " << field(c, "commands_applied") << ", refused " << field(c, "commands_refused")
    << "; fault ticks " << field(c, "fault_ticks") << "; log rows dropped " << field(c, "log_rows_dropped")
    << "; events dropped " << field(c, "events_dropped") << "; saves " << field(c, "parameters_saved") << "\n"
    << "control     " << text(member(st, "owner"), "nobody") << "\n"
    << "tick        " << num(member(st, "tick")) << " at t=" << num(member(st, "t_s")) << " s"
    << (member(st, "profile").is_string() ? "  (profile " + member(st, "profile").get<std::string>() + ")" : "") << "\n";
  return s.str();
}

}  // namespace

std::string format_watch_line(const json& st) {
  std::ostringstream s;
  s << "t=" << num(member(st, "t_s")) << "s " << text(member(st, "state")) << " r=" << num(member(st, "r"))
    << " y=" << num(member(st, "y")) << " u=" << num(member(st, "u")) << " e_c=" << num(member(st, "e_c"))
    << " " << text(member(st, "controller")) << (member(st, "frozen") == true ? " frozen" : "")
    << " faults=" << list(member(st, "active_faults"));
  if (!member(st, "latched_faults").empty()) s << " latched=" << list(member(st, "latched_faults"));
  return s.str();
}

std::string format_reply(const Request& r, const json& p) {
  switch (r.presentation) {
    case Presentation::status: return format_status(member(p, "status"));
    case Presentation::watch: return format_watch_line(member(p, "status")) + "\n";
    case Presentation::timing: return "tick        " + num(member(p, "tick")) + "\n" + format_timing(member(p, "timing"));
    case Presentation::info:
      return text(member(p, "product")) + " " + text(member(p, "version")) + " (" + text(member(p, "vendor")) + ")\n" +
             "interfaces  " + list(member(p, "interfaces")) + "\n";
    case Presentation::describe: return text(member(p, "description"), "");
    case Presentation::applied: return r.label + ": applied at tick " + num(member(p, "tick")) + "\n";
    case Presentation::take: return "control held by " + text(member(p, "owner")) + "\n";
    case Presentation::release: return "control released\n";
    case Presentation::raw: break;
  }
  return p.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

std::string format_error(const std::string& error, const json& p) {
  const std::string e = error.substr(error.rfind('.') == std::string::npos ? 0 : error.rfind('.') + 1);
  if (e == "Busy") return error + ": control is held by " + text(member(p, "owner"), "another client");
  if (e == "NotOwner") return error + ": this connection does not hold control (held by " + text(member(p, "owner"), "nobody") + ")";
  if (e == "PermissionDenied") {
    return error + ": uid " + num(member(p, "uid")) + " may not change this daemon (root, its user or its group may)";
  }
  if (e == "Refused") return error + ": " + text(member(p, "reason")) + " (tick " + num(member(p, "tick")) + ")";
  if (e == "InvalidParameter") {
    std::string m = error + ": " + text(member(p, "parameter"));
    if (member(p, "reason").is_string()) m += ": " + member(p, "reason").get<std::string>();
    return m;
  }
  if (e == "Timeout") return error + ": the loop did not answer within " + num(member(p, "timeout_s")) + " s (the command may still take effect)";
  if (e == "QueueFull") return error + ": the loop's command queue is full; try again";
  if (e == "MethodNotFound") return error + ": " + text(member(p, "method"));
  if (member(p, "reason").is_string()) return error + ": " + member(p, "reason").get<std::string>();
  return p.empty() ? error : error + " " + p.dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace cmracd::ctl
