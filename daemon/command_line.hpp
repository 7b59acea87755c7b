#pragma once
// The stable command line of DESIGN.md (scripts depend on it):
//   cmracd --config FILE [--set key.path=value ...] [--clock real|virtual]
//          [--duration S] [--log FILE] [--summary FILE] [--socket PATH]
//          [--state-dir DIR] [--save-period S] [--check-config]
//          [--help] [--version]
// Every flag but --set may be given once; a second one is refused (exit 2)
// rather than silently taking the last.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace cmracd::daemon {

struct CommandLine {
  std::string config_file;
  std::vector<std::string> overrides;  // "key.path=value", in order
  bool virtual_clock = false;
  std::optional<double> duration_s;
  std::string log_file;      // empty: no log
  std::string summary_file;  // empty: summary printed only
  std::string socket_path;   // empty: no operator interface
  std::string state_dir;     // empty: nothing saved or restored
  double save_period_s = 60.0;
  bool check_config = false;
  bool help = false;
  bool version = false;
};

// A usage error: the message says which argument and why (exit code 2).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

CommandLine parse_command_line(int argc, const char* const* argv);
const char* usage_text();

// The most ticks a run may have: 2^53, so that every tick's time (ticks x
// period) and the tick count itself are exact in a double.
inline constexpr std::int64_t kMaxRunTicks = std::int64_t{1} << 53;

// The number of ticks `--duration S` gives at the profile's period, counted
// as the run counts them (S / period rounded to the nearest tick). Throws
// UsageError when that is less than one tick or more than kMaxRunTicks.
std::int64_t duration_ticks(double duration_s, double period_s);

// duration_ticks for the command line's --duration, if it has one: called
// once the profile (and with it loop.period_s, --set included) is known.
void check_duration(const CommandLine& cli, double period_s);

}  // namespace cmracd::daemon
