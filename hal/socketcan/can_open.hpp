#pragma once
// Opening the CAN interface: what the driver does in activate(), never on
// the tick. An opener returns a file descriptor carrying can_frame records,
// or a message for the operator; the driver takes an injectable opener so
// that tests hand it one end of a socketpair instead (can_transport.hpp).
#include <linux/can.h>

#include <functional>
#include <span>
#include <string>

namespace cmracd::hal::socketcan {

struct OpenResult {
  int fd = -1;        // >= 0: an open, non-blocking descriptor the caller owns
  std::string error;  // fd < 0: what failed, naming the interface, the step and errno
};

using CanOpener = std::function<OpenResult()>;

// The real path: socket(PF_CAN, SOCK_RAW, CAN_RAW), if_nametoindex,
// CAN_RAW_FILTER on `filter` (only these ids reach the socket; empty: no
// frame at all is wanted, so none is received), bind, O_NONBLOCK.
// Messages look like
//   SocketCAN: socket(AF_CAN, SOCK_RAW, CAN_RAW) failed: Address family not supported by protocol
//   (errno 97): this kernel has no CAN support (load can and can_raw, check 'ip link show can0')
OpenResult open_can_raw(const std::string& interface, std::span<const can_filter> filter);

}  // namespace cmracd::hal::socketcan
