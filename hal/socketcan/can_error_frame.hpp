#pragma once
// SocketCAN error frames (linux/can/error.h): what the kernel's CAN driver
// reports about the controller and the bus, as a frame with CAN_ERR_FLAG in
// can_id, the error classes in the id's low bits and details in data[].
// decode_error_frame() reads one; the driver (socketcan_driver.hpp) turns
// the result into its link state and counters. Runs on the tick: plain data.
#include <linux/can.h>
#include <linux/can/error.h>

#include <cstdint>

namespace cmracd::hal::socketcan {

inline bool is_error_frame(const can_frame& f) { return (f.can_id & CAN_ERR_FLAG) != 0; }

// What one error frame says. The controller's error state, when the frame
// reports one (CAN_ERR_CRTL data[1]): error_passive over warning over active.
struct ErrorFrameInfo {
  bool tx_timeout = false;           // CAN_ERR_TX_TIMEOUT
  bool controller_overflow = false;  // CAN_ERR_CRTL_RX_OVERFLOW or _TX_OVERFLOW: frames were lost
  bool error_warning = false;        // CAN_ERR_CRTL_RX_WARNING or _TX_WARNING (an error counter >= 96)
  bool error_passive = false;        // CAN_ERR_CRTL_RX_PASSIVE or _TX_PASSIVE (an error counter >= 128)
  bool error_active = false;         // CAN_ERR_CRTL_ACTIVE: back to error-active
  bool no_ack = false;               // CAN_ERR_ACK: a frame we sent got no acknowledgement
  bool bus_off = false;              // CAN_ERR_BUSOFF
  bool restarted = false;            // CAN_ERR_RESTARTED: the controller was restarted after bus-off
};

// Precondition: is_error_frame(f). Classes other than the above (lost
// arbitration, protocol, transceiver, bus error, counters) give no flag.
ErrorFrameInfo decode_error_frame(const can_frame& f);

}  // namespace cmracd::hal::socketcan
