#pragma once
// One file descriptor that carries whole `struct can_frame` records, used
// non-blocking: receive one frame or learn that none is pending, send one
// frame or learn that it would block. Nothing here waits, allocates or logs:
// it is called from the tick (hal/hal_driver.hpp).
//
// The same code serves a real CAN_RAW socket and one end of a
// socketpair(AF_UNIX, SOCK_SEQPACKET) that carries can_frame records: both
// keep record boundaries, so one recvmsg() is one frame and one send() is
// one frame. The tests use the socketpair (the CI kernel has no CAN).
#include <linux/can.h>

namespace cmracd::hal::socketcan {

enum class ReceiveStatus { frame, nothing_pending, error };
enum class SendStatus { sent, would_block, error };

class CanTransport {
 public:
  CanTransport() = default;
  // Takes ownership of `fd` (closed by close() or the destructor).
  explicit CanTransport(int fd) : fd_(fd) {}
  ~CanTransport() { close(); }
  CanTransport(const CanTransport&) = delete;
  CanTransport& operator=(const CanTransport&) = delete;
  CanTransport(CanTransport&& o) noexcept : fd_(o.fd_), last_errno_(o.last_errno_) { o.fd_ = -1; }
  CanTransport& operator=(CanTransport&& o) noexcept;

  bool is_open() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  void close();

  // Reads at most one frame without waiting. error: the read failed (errno
  // in last_errno()), the peer closed (0 bytes, last_errno() 0), or the
  // record was not exactly one classic CAN frame (truncated, short, a CAN FD
  // frame, or a DLC above 8; last_errno() EMSGSIZE).
  ReceiveStatus receive(can_frame& out);

  // Queues one frame without waiting. would_block: the socket's send buffer
  // or the CAN interface's tx queue is full (EAGAIN, ENOBUFS); the frame was
  // not sent. error: anything else (EPIPE when the peer closed: no SIGPIPE).
  SendStatus send(const can_frame& frame);

  // errno of the last failed receive() or send().
  int last_errno() const { return last_errno_; }

 private:
  int fd_ = -1;
  int last_errno_ = 0;
};

}  // namespace cmracd::hal::socketcan
