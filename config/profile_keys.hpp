#pragma once
// The declarations (key_table.hpp) of the profile's plain sections: loop,
// output, log, summary. Each drives reading (profile_loader.cpp), the
// --check-config form (describe) and its table in docs/configuration.md.
#include "config/key_table.hpp"
#include "config/profile.hpp"

namespace cmracd::config {

const KeyTable<Profile>& loop_keys();                       // loop: (its fields live in Profile)
const KeyTable<control::OutputChainConfig>& output_keys();  // output:
const KeyTable<LogSettings>& log_keys();                    // log:
const KeyTable<SummarySettings>& summary_keys();            // summary:

}  // namespace cmracd::config
