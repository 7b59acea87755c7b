#include "daemon/command_line.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

namespace cmracd::daemon {

const char* usage_text() {
  return "usage: cmracd --config FILE [--set key.path=value ...] [--clock real|virtual]\n"
         "              [--duration S] [--log FILE] [--summary FILE] [--socket PATH]\n"
         "              [--state-dir DIR] [--save-period S] [--check-config]\n"
         "  --config FILE     YAML profile (config/profiles/*.yaml)\n"
         "  --set K=V         override one key of the profile (repeatable), e.g. --set loop.period_s=0.001\n"
         "  --clock C         real (default: absolute clock_nanosleep deadlines) or virtual (no sleeping)\n"
         "  --duration S      run S seconds of loop time (a decimal number, at least one loop period),\n"
         "                    then stop (required with --clock virtual; without it the real clock\n"
         "                    runs until SIGTERM or SIGINT)\n"
         "  --log FILE        write the CSV log (t, r, ym, y, u, ...) to FILE\n"
         "  --summary FILE    also write the run summary as JSON to FILE\n"
         "  --socket PATH     serve the operator interface (cmracctl, varlink JSON) on this AF_UNIX socket\n"
         "  --state-dir DIR   keep the adapted parameters in DIR/adaptation.json: restored at the start\n"
         "                    when they match the profile, saved every --save-period and at the stop\n"
         "  --save-period S   seconds between periodic saves (default 60; 0: only at the stop and on request)\n"
         "  --check-config    validate, print the resolved profile and exit\n"
         "SIGHUP reloads the profile (applied only while disarmed; a bad one is refused, the old one runs on)\n"
         "  --help, --version\n"
         "exit codes: 0 done (or stopped by SIGTERM/SIGINT), 1 could not run, 2 bad configuration or\n"
         "  arguments, 3 a fault was raised (or the safe state was not confirmed), 4 data lost,\n"
         "  5 stopped by another signal (docs/supervisor.md)\n";
}

namespace {

// A decimal number as a person writes one: digits, an optional fraction and
// exponent, no sign, no hex (0x10), no inf or nan, no spaces.
bool decimal_number(const std::string& v) {
  std::size_t i = 0, digits = 0;
  const auto is_digit = [&](std::size_t k) { return k < v.size() && v[k] >= '0' && v[k] <= '9'; };
  while (is_digit(i)) ++i, ++digits;
  if (i < v.size() && v[i] == '.') {
    ++i;
    while (is_digit(i)) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < v.size() && (v[i] == 'e' || v[i] == 'E')) {
    ++i;
    if (i < v.size() && (v[i] == '+' || v[i] == '-')) ++i;
    if (!is_digit(i)) return false;
    while (is_digit(i)) ++i;
  }
  return i == v.size();
}

double parse_duration(const std::string& v) {
  if (!decimal_number(v))
    throw UsageError("--duration must be a decimal number of seconds > 0 (e.g. 600 or 0.5), got '" + v + "'");
  const double d = std::strtod(v.c_str(), nullptr);
  if (!std::isfinite(d)) throw UsageError("--duration " + v + " is too large to be a number of seconds");
  if (!(d > 0.0)) throw UsageError("--duration must be > 0 seconds, got '" + v + "'");
  return d;
}

std::string shortest(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  for (int digits = 1; digits <= 17; ++digits) {
    char b[32];
    std::snprintf(b, sizeof b, "%.*g", digits, v);
    if (std::strtod(b, nullptr) == v) return b;
  }
  return buf;
}

}  // namespace

std::int64_t duration_ticks(double duration_s, double period_s) {
  const double ticks = duration_s / period_s;
  const std::string what = "--duration " + shortest(duration_s) + " s at loop.period_s " + shortest(period_s) + " s";
  if (!(ticks <= static_cast<double>(kMaxRunTicks)))  // also keeps llround below defined
    throw UsageError(what + " is " + shortest(ticks) + " ticks, more than the " + std::to_string(kMaxRunTicks) +
                     " (2^53) a run may have");
  const std::int64_t n = std::llround(ticks);  // as daemon::ProfileRun counts them
  if (n < 1) throw UsageError(what + " rounds to 0 ticks: a run needs at least one");
  return n;
}

void check_duration(const CommandLine& cli, double period_s) {
  if (cli.duration_s) (void)duration_ticks(*cli.duration_s, period_s);
}

CommandLine parse_command_line(int argc, const char* const* argv) {
  CommandLine c;
  std::set<std::string> seen;
  auto value = [&](int& i, const std::string& flag) -> std::string {
    if (i + 1 >= argc) throw UsageError(flag + " needs a value");
    return argv[++i];
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    // Every flag but --set once: a second --config or --log silently replacing the first runs something else.
    if (a.rfind("--", 0) == 0 && a != "--set" && !seen.insert(a).second)
      throw UsageError(a + " is given twice; give it once");
    if (a == "--config") c.config_file = value(i, a);
    else if (a == "--set") c.overrides.push_back(value(i, a));
    else if (a == "--clock") {
      const std::string v = value(i, a);
      if (v == "virtual") c.virtual_clock = true;
      else if (v == "real") c.virtual_clock = false;
      else throw UsageError("--clock must be real or virtual, got '" + v + "'");
    } else if (a == "--duration") {
      c.duration_s = parse_duration(value(i, a));
    } else if (a == "--log") c.log_file = value(i, a);
    else if (a == "--summary") c.summary_file = value(i, a);
    else if (a == "--socket") {
      c.socket_path = value(i, a);
      if (c.socket_path.empty()) throw UsageError("--socket needs a path");
    } else if (a == "--state-dir") {
      c.state_dir = value(i, a);
      if (c.state_dir.empty()) throw UsageError("--state-dir needs a directory");
    } else if (a == "--save-period") {
      const std::string v = value(i, a);
      if (!decimal_number(v)) throw UsageError("--save-period must be a decimal number of seconds >= 0, got '" + v + "'");
      c.save_period_s = std::strtod(v.c_str(), nullptr);
    }
    else if (a == "--check-config") c.check_config = true;
    else if (a == "--help" || a == "-h") c.help = true;
    else if (a == "--version") c.version = true;
    else throw UsageError("unknown argument '" + a + "'");
  }
  if (c.help || c.version) return c;
  if (c.config_file.empty()) throw UsageError("--config FILE is required");
  if (c.virtual_clock && !c.duration_s && !c.check_config)
    throw UsageError("--clock virtual needs --duration (a virtual clock never waits, so it would never stop)");
  return c;
}

}  // namespace cmracd::daemon
