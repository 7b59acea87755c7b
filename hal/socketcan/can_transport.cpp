#include "hal/socketcan/can_transport.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace cmracd::hal::socketcan {

namespace {
std::int64_t clock_ns(clockid_t id) {
  timespec ts{};
  if (::clock_gettime(id, &ts) != 0) return 0;  // cannot fail for these clocks; 0 is a harmless answer
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}
}  // namespace

std::int64_t realtime_ns() { return clock_ns(CLOCK_REALTIME); }
std::int64_t monotonic_ns() { return clock_ns(CLOCK_MONOTONIC); }

CanTransport& CanTransport::operator=(CanTransport&& o) noexcept {
  if (this != &o) {
    (void)close();
    fd_ = o.fd_;
    last_errno_ = o.last_errno_;
    o.fd_ = -1;
  }
  return *this;
}

bool CanTransport::close() {
  if (fd_ < 0) return true;
  // Linux releases the descriptor even when close() fails (EINTR, EIO):
  // never retry, that could close a descriptor another thread just opened.
  const int r = ::close(fd_);
  fd_ = -1;
  if (r != 0) {
    last_errno_ = errno;
    return false;
  }
  return true;
}

bool CanTransport::enable_timestamps() {
  const int on = 1;
  if (::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0) {
    last_errno_ = errno;
    return false;
  }
  return true;
}

ReceiveStatus CanTransport::receive(ReceivedFrame& out) {
  // recvmsg, not read: MSG_TRUNC in msg_flags tells a record longer than a
  // can_frame (a CAN FD frame, garbage on the socketpair) from a good one,
  // where read() would silently cut it to size; and the ancillary data
  // carries the receive time.
  can_frame& frame = out.frame;
  iovec iov{&frame, sizeof frame};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  ssize_t n = 0;
  do {
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
  } while (n < 0 && errno == EINTR);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK) return ReceiveStatus::nothing_pending;
    last_errno_ = errno;
    return ReceiveStatus::error;
  }
  if (n == 0) {  // SOCK_SEQPACKET: the peer closed (a CAN_RAW socket never reads 0 bytes)
    last_errno_ = 0;
    return ReceiveStatus::error;
  }
  if (static_cast<std::size_t>(n) != sizeof frame || (msg.msg_flags & MSG_TRUNC) != 0 || frame.len > CAN_MAX_DLEN) {
    last_errno_ = EMSGSIZE;
    return ReceiveStatus::error;
  }
  out.rx_time_ns = -1;
  if ((msg.msg_flags & MSG_CTRUNC) == 0) {
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level != SOL_SOCKET || c->cmsg_type != SCM_TIMESTAMPNS || c->cmsg_len < CMSG_LEN(sizeof(timespec)))
        continue;
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
      out.rx_time_ns = static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
    }
  }
  return ReceiveStatus::frame;
}

SendStatus CanTransport::send(const can_frame& frame) {
  ssize_t n = 0;
  do {
    // MSG_NOSIGNAL: a closed peer is an EPIPE status, not a SIGPIPE that ends the daemon.
    n = ::send(fd_, &frame, sizeof frame, MSG_DONTWAIT | MSG_NOSIGNAL);
  } while (n < 0 && errno == EINTR);
  if (n == static_cast<ssize_t>(sizeof frame)) return SendStatus::sent;
  if (n < 0) {
    last_errno_ = errno;
    // ENOBUFS is how CAN_RAW says "the interface's tx queue is full".
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS) return SendStatus::would_block;
    return SendStatus::error;
  }
  last_errno_ = EMSGSIZE;  // a partial record: cannot happen on a record socket, refused anyway
  return SendStatus::error;
}

bool CanTransport::wait_writable(std::int64_t timeout_ns) {
  if (fd_ < 0 || timeout_ns <= 0) return false;
  pollfd p{fd_, POLLOUT, 0};
  const timespec timeout{static_cast<time_t>(timeout_ns / 1'000'000'000), static_cast<long>(timeout_ns % 1'000'000'000)};
  // ppoll, not poll: poll's timeout is whole milliseconds, the tick budget is less.
  const int r = ::ppoll(&p, 1, &timeout, nullptr);
  if (r < 0) {
    last_errno_ = errno;  // EINTR included: the caller's deadline decides whether to wait again
    return false;
  }
  return r > 0;
}

}  // namespace cmracd::hal::socketcan
