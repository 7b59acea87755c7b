#pragma once
// `hal.socketcan:` onto hal::socketcan::SocketCanDriverConfig (every key:
// docs/configuration_hal.md "hal.socketcan"). Channels are read as every
// driver's are (channel_section.hpp), plus where each sits in a CAN frame:
//
//   socketcan:
//     interface: can0
//     max_frames_per_tick: 64
//     safe_state: {tick_budget_s: 0.0002, exit_budget_s: 0.05}     # optional
//     reopen: {max_attempts: 10, initial_backoff_s: 0.1, max_backoff_s: 5}   # optional
//     inputs:
//       - name: torque_nm
//         scaling: {kind: load_cell_0_10v, full_scale_nm: 5000}
//         stale_timeout_s: 0.005
//         frame: {id: 0x181, dlc: 8, start_byte: 0, length: 2, endian: little, signed: false,
//                 counts_to_raw: {factor: 0.001, offset: 0}}   # 1 mV per count
//     outputs:
//       - {name: valve_cmd_v, scaling: {...}, safe_value: 0, frame: {id: 0x201, ...}}
#include "config/key_table.hpp"
#include "config/yaml_section.hpp"
#include "hal/socketcan/socketcan_driver.hpp"

namespace cmracd::config {

// Reads and finishes the section, then validates the result with hal's own
// rules (the driver is constructed once, nothing is opened): a bad CAN
// layout (id range, bytes beyond the DLC, overlapping outputs) is reported
// at its YAML key. Throws ConfigError.
hal::socketcan::SocketCanDriverConfig parse_socketcan(const YamlSection& s);

// The section's keys: parse_socketcan reads them, --check-config writes
// them back, docs/configuration_hal.md's tables are generated from them.
const KeyTable<hal::socketcan::SocketCanDriverConfig>& socketcan_keys();
const KeyTable<hal::socketcan::CanSignal>& can_frame_keys();

}  // namespace cmracd::config
