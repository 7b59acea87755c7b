#pragma once
// One file descriptor that carries whole `struct can_frame` records, used
// non-blocking: receive one frame (with the kernel's receive time) or learn
// that none is pending, send one frame or learn that it would block, and a
// bounded wait until the descriptor can take a frame again. Nothing here
// allocates or logs; only wait_writable() waits, and only as long as told
// (it is for the safe-state delivery, hal/hal_driver.hpp).
//
// The same code serves a real CAN_RAW socket and one end of a
// socketpair(AF_UNIX, SOCK_SEQPACKET) that carries can_frame records: both
// keep record boundaries, so one recvmsg() is one frame and one send() is
// one frame, and both give SO_TIMESTAMPNS receive times (CAN_RAW: when the
// interface received the frame; the socketpair: when the peer sent it, if
// the option was set before). The tests use the socketpair (the CI kernel
// has no CAN).
#include <linux/can.h>

#include <cstdint>

namespace cmracd::hal::socketcan {

enum class ReceiveStatus { frame, nothing_pending, error };
enum class SendStatus { sent, would_block, error };

// A received frame. rx_time_ns: CLOCK_REALTIME nanoseconds at which the
// kernel received it (SO_TIMESTAMPNS), or -1 when the record came without one.
struct ReceivedFrame {
  can_frame frame{};
  std::int64_t rx_time_ns = -1;
};

class CanTransport {
 public:
  CanTransport() = default;
  // Takes ownership of `fd` (closed by close() or the destructor).
  explicit CanTransport(int fd) : fd_(fd) {}
  ~CanTransport() { (void)close(); }
  CanTransport(const CanTransport&) = delete;
  CanTransport& operator=(const CanTransport&) = delete;
  CanTransport(CanTransport&& o) noexcept : fd_(o.fd_), last_errno_(o.last_errno_) { o.fd_ = -1; }
  CanTransport& operator=(CanTransport&& o) noexcept;

  bool is_open() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  // Closes the descriptor (it is released even when close() reports an
  // error). false: close() failed (errno in last_errno()).
  bool close();

  // Asks the kernel for receive timestamps (SO_TIMESTAMPNS). Frames queued
  // before this get the time they are read instead, so set it before any
  // frame can arrive. false: refused (errno in last_errno()).
  bool enable_timestamps();

  // Reads at most one frame without waiting. error: the read failed (errno
  // in last_errno()), the peer closed (0 bytes, last_errno() 0), or the
  // record was not exactly one classic CAN frame (truncated, short, a CAN FD
  // frame, or a DLC above 8; last_errno() EMSGSIZE).
  ReceiveStatus receive(ReceivedFrame& out);

  // Queues one frame without waiting. would_block: the socket's send buffer
  // or the CAN interface's tx queue is full (EAGAIN, ENOBUFS); the frame was
  // not sent. error: anything else (EPIPE when the peer closed: no SIGPIPE).
  SendStatus send(const can_frame& frame);

  // Waits until the descriptor reports it can take a frame (POLLOUT), an
  // error, or `timeout_ns` has passed. false: the wait timed out or failed.
  bool wait_writable(std::int64_t timeout_ns);

  // errno of the last failed call above.
  int last_errno() const { return last_errno_; }

 private:
  int fd_ = -1;
  int last_errno_ = 0;
};

// CLOCK_REALTIME and CLOCK_MONOTONIC in nanoseconds (vDSO, no allocation).
std::int64_t realtime_ns();
std::int64_t monotonic_ns();

}  // namespace cmracd::hal::socketcan
