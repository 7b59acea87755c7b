#pragma once
// What the operator interface knows of the run that does not change while
// it runs: names for the numbers of StatusSnapshot, the controllers one may
// switch to, and the identity GetInfo reports. Built at start (may allocate).
#include <string>
#include <vector>

namespace cmracd::daemon::op {

struct ServiceInfo {
  std::string version;                      // cmracd's
  std::string profile;                      // the profile's name
  std::string profile_file;
  double period_s = 0.0;
  std::vector<std::string> controllers;     // switchable: index = LoopCommand::controller
  std::vector<std::vector<std::string>> parameter_names_of;  // [controller][i]
  std::vector<std::vector<std::string>> estimate_names_of;   // [controller][i]
  std::string units_y, units_u;             // engineering units of y and u (may be empty)
};

}  // namespace cmracd::daemon::op
