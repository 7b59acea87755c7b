#pragma once
// Opening the CAN interface: what the driver does in activate(), never on
// the tick. An opener returns a file descriptor carrying can_frame records,
// or a message for the operator; the driver takes an injectable opener so
// that tests hand it one end of a socketpair instead (can_transport.hpp).
#include <linux/can.h>
#include <linux/can/error.h>

#include <functional>
#include <span>
#include <string>

namespace cmracd::hal::socketcan {

struct OpenResult {
  int fd = -1;        // >= 0: an open, non-blocking descriptor the caller owns
  std::string error;  // fd < 0: what failed, naming the interface, the step and errno (may be empty)
  int err = 0;        // fd < 0: errno of the failed step, when known
};

using CanOpener = std::function<OpenResult()>;

// The error frames the real socket subscribes to (CAN_RAW_ERR_FILTER): tx
// timeout, controller problems (error warning / passive / active again, rx
// and tx overflow), no ACK (most controllers report it only with
// `ip link set can0 type can berr-reporting on`), bus-off, restarted.
// Protocol violations and lost arbitration are not subscribed: they come
// with every bus error and say nothing the controller state does not.
inline constexpr can_err_mask_t kErrorFrameMask =
    CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_ACK | CAN_ERR_BUSOFF | CAN_ERR_RESTARTED;

// The real path: socket(PF_CAN, SOCK_RAW, CAN_RAW), if_nametoindex,
// CAN_RAW_FILTER on `filter` (only these ids reach the socket; empty: no
// data frame at all is wanted, so none is received), CAN_RAW_ERR_FILTER on
// kErrorFrameMask, SO_TIMESTAMPNS, bind, O_NONBLOCK; the options are set
// before bind, so that no frame arrives unfiltered or without its time.
// Messages look like
//   SocketCAN: socket(AF_CAN, SOCK_RAW, CAN_RAW) failed: Address family not supported by protocol
//   (errno 97): this kernel has no CAN support (load can and can_raw, check 'ip link show can0')
// describe == false: a failure gives only `err`, no message, and allocates
// nothing (a reopen attempt on the tick, hal/socketcan/socketcan_driver.hpp).
OpenResult open_can_raw(const std::string& interface, std::span<const can_filter> filter, bool describe = true);

}  // namespace cmracd::hal::socketcan
