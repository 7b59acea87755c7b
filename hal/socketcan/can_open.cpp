#include "hal/socketcan/can_open.hpp"

#include <fcntl.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace cmracd::hal::socketcan {

namespace {

// What an operator can do about the errno of each step; the raw errno text
// alone ("No such device") does not say that the interface is missing.
std::string hint(int err, const std::string& iface) {
  const std::string show = "check 'ip link show " + iface + "'";
  switch (err) {
    case EAFNOSUPPORT:
    case EPROTONOSUPPORT: return "this kernel has no CAN support (load can and can_raw, " + show + ")";
    case ENODEV:
    case ENXIO: return "no CAN interface named '" + iface + "' (" + show + "; for a test bus: ip link add dev vcan0 type vcan)";
    case ENETDOWN: return "the interface is down (ip link set " + iface + " up type can bitrate ...)";
    case EACCES:
    case EPERM: return "permission denied";
    default: return show;
  }
}

// The step is a function so that a quiet failure (describe == false) builds
// no string at all.
template <class Step>
OpenResult failure(const std::string& iface, bool describe, Step&& step, int err, int fd) {
  // A close failure here changes nothing: the descriptor is released either
  // way and the step's errno is what the operator needs.
  if (fd >= 0) (void)::close(fd);
  if (!describe) return OpenResult{-1, {}, err};
  return OpenResult{-1,
                    "SocketCAN: " + std::string(step()) + " failed: " + std::strerror(err) + " (errno " +
                        std::to_string(err) + "): " + hint(err, iface),
                    err};
}

}  // namespace

OpenResult open_can_raw(const std::string& interface, std::span<const can_filter> filter, bool describe) {
  const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  // errno is saved first at every step: building the message may change it.
  if (fd < 0) {
    const int e = errno;
    return failure(interface, describe, [] { return "socket(AF_CAN, SOCK_RAW, CAN_RAW)"; }, e, -1);
  }

  if (interface.empty() || interface.size() >= IFNAMSIZ)
    return failure(interface, describe, [&] { return "interface name '" + interface + "'"; }, EINVAL, fd);
  const unsigned index = ::if_nametoindex(interface.c_str());
  if (index == 0) {
    const int e = errno;
    return failure(interface, describe, [&] { return "if_nametoindex(\"" + interface + "\")"; }, e, fd);
  }

  // Set before bind, so that no frame of another id is ever queued.
  const auto filter_bytes = static_cast<socklen_t>(filter.size() * sizeof(can_filter));
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filter.empty() ? nullptr : filter.data(), filter_bytes) != 0) {
    const int e = errno;
    return failure(interface, describe, [&] { return "setsockopt(CAN_RAW_FILTER) on " + interface; }, e, fd);
  }
  const can_err_mask_t err_mask = kErrorFrameMask;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0) {
    const int e = errno;
    return failure(interface, describe, [&] { return "setsockopt(CAN_RAW_ERR_FILTER) on " + interface; }, e, fd);
  }
  const int on = 1;
  if (::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0) {
    const int e = errno;
    return failure(interface, describe, [&] { return "setsockopt(SO_TIMESTAMPNS) on " + interface; }, e, fd);
  }

  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int e = errno;
    return failure(interface, describe, [&] { return "bind to " + interface; }, e, fd);
  }

  const int flags = ::fcntl(fd, F_GETFL, 0);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags | O_NONBLOCK) != 0) {
    const int e = errno;
    return failure(interface, describe, [&] { return "fcntl(O_NONBLOCK) on " + interface; }, e, fd);
  }
  return OpenResult{fd, {}, 0};
}

}  // namespace cmracd::hal::socketcan
