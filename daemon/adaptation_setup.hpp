#pragma once
// Where the adapted state lives and what it must match (issue 12, item 6):
// DIR/adaptation.json, stamped with a fingerprint of the resolved controller
// section, the loop period and the channels it closes the loop on — the
// parts of a profile the adapted values depend on. A file saved under any
// other value of those is reported and ignored.
#include <string>

#include "config/profile.hpp"
#include "daemon/adaptation_store.hpp"
#include "daemon/controller_slot.hpp"

namespace cmracd::daemon {

std::string adaptation_path(const std::string& state_dir);

// The record's constant part (profile, fingerprint, law, names).
AdaptationRecord adaptation_record(const config::Profile& profile, const ControllerSlot& controller);

// Loads the file and, when it matches, sets it as the controller's warm
// start. Returns the line to log; *status says what happened (ignored also
// when the file matched but the law refused the values).
std::string restore_adaptation(const std::string& path, const AdaptationRecord& expected, ControllerSlot& controller,
                               AdaptationStatus* status);

}  // namespace cmracd::daemon
