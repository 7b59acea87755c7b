#include "hal/socketcan/can_transport.hpp"

#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <cerrno>

namespace cmracd::hal::socketcan {

CanTransport& CanTransport::operator=(CanTransport&& o) noexcept {
  if (this != &o) {
    close();
    fd_ = o.fd_;
    last_errno_ = o.last_errno_;
    o.fd_ = -1;
  }
  return *this;
}

void CanTransport::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

ReceiveStatus CanTransport::receive(can_frame& out) {
  // recvmsg, not read: MSG_TRUNC in msg_flags tells a record longer than a
  // can_frame (a CAN FD frame, garbage on the socketpair) from a good one,
  // where read() would silently cut it to size.
  iovec iov{&out, sizeof out};
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  ssize_t n = 0;
  do {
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
  if (static_cast<std::size_t>(n) != sizeof out || (msg.msg_flags & MSG_TRUNC) != 0 || out.len > CAN_MAX_DLEN) {
    last_errno_ = EMSGSIZE;
    return ReceiveStatus::error;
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

}  // namespace cmracd::hal::socketcan
