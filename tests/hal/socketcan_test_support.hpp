#pragma once
// A SocketCAN driver on one end of a socketpair(AF_UNIX, SOCK_SEQPACKET)
// that carries struct can_frame records, the test holding the other end (the
// "bus"): the CI kernel has no CAN (hal/socketcan/can_transport.hpp).
#include <linux/can/error.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <initializer_list>
#include <optional>

#include <gtest/gtest.h>

#include "hal/socketcan/socketcan_driver.hpp"

namespace cmracd::hal::socketcan::test {

// The peer end of the pair: sends frames "from the module", reads the driver's.
class FakeBus {
 public:
  FakeBus() {
    int fds[2] = {-1, -1};
    EXPECT_EQ(::socketpair(AF_UNIX, SOCK_SEQPACKET, 0, fds), 0) << errno;
    driver_fd_ = fds[0];
    peer_fd_ = fds[1];
  }
  ~FakeBus() {
    close_peer();
    if (driver_fd_ >= 0) {
      EXPECT_EQ(::close(driver_fd_), 0) << errno;
    }
  }
  FakeBus(const FakeBus&) = delete;
  FakeBus& operator=(const FakeBus&) = delete;

  // An opener handing the driver its end once (the driver then owns it).
  CanOpener opener() {
    return [this] {
      const int fd = driver_fd_;
      driver_fd_ = -1;
      return fd >= 0 ? OpenResult{fd, ""} : OpenResult{-1, "FakeBus: already opened"};
    };
  }

  void send(canid_t id, std::initializer_list<std::uint8_t> bytes) {
    can_frame f{};
    f.can_id = id;
    f.len = static_cast<std::uint8_t>(bytes.size());
    std::size_t k = 0;
    for (std::uint8_t b : bytes) f.data[k++] = b;
    send_frame(f);
  }

  // An error frame as the kernel's CAN driver makes it: CAN_ERR_FLAG and the
  // classes in can_id, CAN_ERR_DLC bytes, the controller's detail in data[1].
  void send_error(canid_t classes, std::uint8_t controller = 0) {
    can_frame f{};
    f.can_id = CAN_ERR_FLAG | classes;
    f.len = CAN_ERR_DLC;
    f.data[1] = controller;
    send_frame(f);
  }

  void send_frame(const can_frame& f) {
    ASSERT_EQ(::send(peer_fd_, &f, sizeof f, MSG_DONTWAIT), static_cast<ssize_t>(sizeof f)) << errno;
  }

  // The next frame the driver sent, if any (never waits).
  std::optional<can_frame> receive() {
    can_frame f{};
    const ssize_t n = ::recv(peer_fd_, &f, sizeof f, MSG_DONTWAIT);
    if (n != static_cast<ssize_t>(sizeof f)) return std::nullopt;
    return f;
  }

  // Reads every frame the driver sent until it closes its end (EOF) or
  // `timeout` passes without one; the last frame, if any. For a reader thread.
  std::optional<can_frame> read_until_eof(std::chrono::milliseconds timeout, int* count = nullptr) {
    std::optional<can_frame> last;
    for (;;) {
      pollfd p{peer_fd_, POLLIN, 0};
      const int r = ::poll(&p, 1, static_cast<int>(timeout.count()));
      if (r <= 0) break;  // timed out (or failed): nothing more is coming
      can_frame f{};
      const ssize_t n = ::recv(peer_fd_, &f, sizeof f, MSG_DONTWAIT);
      if (n == 0) break;  // the driver closed its end
      if (n != static_cast<ssize_t>(sizeof f)) continue;
      last = f;
      if (count) ++*count;
    }
    return last;
  }

  int peer_fd() const { return peer_fd_; }
  void close_peer() {
    if (peer_fd_ >= 0) {
      EXPECT_EQ(::close(peer_fd_), 0) << errno;
    }
    peer_fd_ = -1;
  }

 private:
  int driver_fd_ = -1;
  int peer_fd_ = -1;
};

// Writes until the driver's socket refuses a frame: its send buffer is full
// (nobody reads the peer). Returns the number of writes it took.
inline int fill_send_queue(SocketCanDriver& d, double value) {
  int k = 0;
  const std::uint64_t before = d.can_counters().send_would_block;
  for (; k < 200000 && d.can_counters().send_would_block == before; ++k) {
    d.set_output(0, value);
    (void)d.write(k * 1e-3, 1e-3);
  }
  EXPECT_GT(d.can_counters().send_would_block, before) << "the buffer never filled in " << k << " writes";
  return k;
}

// An opener for reopen tests: fails while told to (ENETDOWN, no message:
// what the quiet real path gives), otherwise opens a new socketpair and
// keeps the peer end as the current "bus". Allocates nothing per call.
class FlakyOpener {
 public:
  ~FlakyOpener() { close_peer(); }
  CanOpener opener() {
    return [this] {
      ++calls_;
      if (failures_left_ > 0) {
        --failures_left_;
        return OpenResult{-1, {}, ENETDOWN};
      }
      int fds[2] = {-1, -1};
      if (::socketpair(AF_UNIX, SOCK_SEQPACKET, 0, fds) != 0) return OpenResult{-1, {}, errno};
      close_peer();
      peer_fd_ = fds[1];
      return OpenResult{fds[0], {}, 0};
    };
  }
  void fail_next(int n) { failures_left_ = n; }
  int calls() const { return calls_; }

  void send(canid_t id, std::initializer_list<std::uint8_t> bytes) {
    can_frame f{};
    f.can_id = id;
    f.len = static_cast<std::uint8_t>(bytes.size());
    std::size_t k = 0;
    for (std::uint8_t b : bytes) f.data[k++] = b;
    send_frame(f);
  }
  void send_frame(const can_frame& f) {
    ASSERT_EQ(::send(peer_fd_, &f, sizeof f, MSG_DONTWAIT), static_cast<ssize_t>(sizeof f)) << errno;
  }
  std::optional<can_frame> receive() {
    can_frame f{};
    const ssize_t n = ::recv(peer_fd_, &f, sizeof f, MSG_DONTWAIT);
    if (n != static_cast<ssize_t>(sizeof f)) return std::nullopt;
    return f;
  }
  void close_peer() {
    if (peer_fd_ >= 0) {
      EXPECT_EQ(::close(peer_fd_), 0) << errno;
    }
    peer_fd_ = -1;
  }

 private:
  int calls_ = 0;
  int failures_left_ = 0;
  int peer_fd_ = -1;
};

inline CanSignal signal(std::uint32_t id, std::uint8_t start, std::uint8_t length, Endian endian, bool is_signed,
                        double factor, double offset = 0.0, std::uint8_t dlc = 8) {
  CanSignal s;
  s.id = id;
  s.dlc = dlc;
  s.start_byte = start;
  s.length = length;
  s.endian = endian;
  s.is_signed = is_signed;
  s.factor = factor;
  s.offset = offset;
  return s;
}

// The water brake's module as the tests use it:
//  in  0x181 bytes 0-1: torque, u16 little endian, 1 mV/count -> load cell 0-10 V = 0-5000 Nm
//  in  0x181 bytes 2-3: speed, i16 big endian, 1 rpm/count -> 0-4000 rpm
//  out 0x201 bytes 0-1: valve, u16 little endian, 1 mV/count, 0-10 V, safe 0 V
//  out 0x201 bytes 2-3: aux, i16 big endian, 10 mV/count, -5..5 V, safe 1 V
inline SocketCanDriverConfig brake_module() {
  SocketCanDriverConfig c;
  c.interface = "can0";
  c.inputs.push_back({{"torque_nm", LinearScaling::load_cell_0_10v(5000.0), 0.005},
                      signal(0x181, 0, 2, Endian::little, false, 0.001, 0.0, 4)});
  c.inputs.push_back({{"speed_rpm", LinearScaling{0.0, 4000.0, 0.0, 4000.0, 0.0}, 0.005},
                      signal(0x181, 2, 2, Endian::big, true, 1.0, 0.0, 4)});
  c.outputs.push_back({{"valve_cmd_v", LinearScaling::volts(0.0, 10.0), 0.0},
                       signal(0x201, 0, 2, Endian::little, false, 0.001, 0.0, 4)});
  c.outputs.push_back({{"aux_v", LinearScaling::volts(-5.0, 5.0), 1.0},
                       signal(0x201, 2, 2, Endian::big, true, 0.01, 0.0, 4)});
  return c;
}

}  // namespace cmracd::hal::socketcan::test
