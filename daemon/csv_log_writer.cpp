#include "daemon/csv_log_writer.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <csignal>
#include <cstring>
#include <stdexcept>

namespace cmracd::daemon {

std::string csv_header(const CsvColumns& c) {
  std::string h = "t,r,ym,y,u";
  if (c.with_y_true) h += ",y_true";
  h += ",u_command,e_c,e_i,adaptation_error";
  for (const auto& n : c.theta_names) h += "," + n;
  for (const auto& n : c.estimate_names) h += "," + n;
  for (const auto& n : c.closed_loop_names) h += "," + n;
  h += ",saturated,rate_limited,control_flags,supervisor_state,active_faults\n";
  return h;
}

namespace {

// std::to_chars with printf's %.9g / %.6f semantics, without printf's locale
// and format-string parsing: the writer thread formats 100 000 rows a second
// of the 1 kHz water brake, and snprintf was its bottleneck (1.0 s of the
// simulated hour's 1.7 s).
class LineBuilder {
 public:
  LineBuilder(char* buf, int size) : p_(buf), end_(buf + size - 1) {}  // one byte kept for safety
  void number(double v, std::chars_format f, int precision) {
    const auto r = std::to_chars(p_, end_, v, f, precision);
    if (r.ec == std::errc()) p_ = r.ptr;
  }
  void integer(unsigned v) {
    const auto r = std::to_chars(p_, end_, v);
    if (r.ec == std::errc()) p_ = r.ptr;
  }
  void put(char c) {
    if (p_ < end_) *p_++ = c;
  }
  void field(double v) {
    put(',');
    number(v, std::chars_format::general, 9);
  }
  char* end() const { return p_; }

 private:
  char* p_;
  char* end_;
};

}  // namespace

int format_csv_line(const CsvColumns& c, const TelemetryRecord& r, char* buf, int size) {
  LineBuilder b(buf, size);
  b.number(r.t_s, std::chars_format::fixed, 6);
  b.field(r.r);
  b.field(r.ym);
  b.field(r.y);
  b.field(r.u);
  if (c.with_y_true) b.field(r.y_true);
  b.field(r.u_command);
  b.field(r.e_c);
  b.field(r.e_i);
  b.field(r.adaptation_error);
  for (std::size_t i = 0; i < c.theta_names.size(); ++i) b.field(r.theta[i]);
  for (std::size_t i = 0; i < c.estimate_names.size(); ++i) b.field(r.estimates[i]);
  for (std::size_t i = 0; i < c.closed_loop_names.size(); ++i) b.field(r.closed_loop_errors[i]);
  b.put(',');
  b.integer(r.saturated ? 1u : 0u);
  b.put(',');
  b.integer(r.rate_limited ? 1u : 0u);
  b.put(',');
  b.integer(r.control_flags);
  b.put(',');
  b.integer(r.supervisor_state);
  b.put(',');
  b.integer(r.active_faults);
  b.put('\n');
  return static_cast<int>(b.end() - buf);
}

namespace {

constexpr std::size_t kBufferBytes = 64 * 1024;  // one write(2) per batch
constexpr std::size_t kMaxLine = 2048;           // room kept for one more row
constexpr int kPollMs = 50;                      // how often a blocked writer looks at the stop flag

std::int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

CsvLogWriter::CsvLogWriter(const std::string& path, CsvColumns columns, SpscRing<TelemetryRecord>& ring)
    : CsvLogWriter(open_log_output(path), std::move(columns), ring) {}

CsvLogWriter::CsvLogWriter(LogOutput output, CsvColumns columns, SpscRing<TelemetryRecord>& ring)
    : columns_(std::move(columns)), ring_(ring), regular_(output.regular_file()), path_(output.path()) {
  if (columns_.theta_names.size() > control::kMaxTelemetryParameters ||
      columns_.estimate_names.size() > control::kMaxTelemetryParameters ||
      columns_.closed_loop_names.size() > control::kMaxTelemetryParameters)
    throw std::invalid_argument("CSV log: more parameter columns than a telemetry record holds");
  if (!output.is_open()) throw std::invalid_argument("CSV log: no open output");
  fd_ = output.release();
  // Non-blocking whatever the caller opened (a pipe() end, say): a stalled
  // stream must not hold the thread past the flush timeout.
  const int flags = ::fcntl(fd_, F_GETFL);
  if (flags >= 0 && !(flags & O_NONBLOCK)) ::fcntl(fd_, F_SETFL, flags | O_NONBLOCK);
  buf_.resize(kBufferBytes);
  row_ends_.reserve(kBufferBytes / 16);
}

CsvLogWriter::~CsvLogWriter() { stop(); }

void CsvLogWriter::start() {
  if (started_) return;
  started_ = true;
  running_.store(true, std::memory_order_release);
  // The thread inherits this mask: every asynchronous signal blocked (see
  // the header); the synchronous ones stay deliverable for the sanitizers.
  sigset_t all, old;
  sigfillset(&all);
  for (const int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGTRAP, SIGABRT, SIGSYS}) sigdelset(&all, sig);
  pthread_sigmask(SIG_BLOCK, &all, &old);
  try {
    thread_ = std::thread([this] { run(); });
  } catch (...) {
    pthread_sigmask(SIG_SETMASK, &old, nullptr);
    throw;
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
}

void CsvLogWriter::stop() {
  if (!started_) start();  // the header, the drain and the close happen on the thread
  running_.store(false, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  if (fd_ >= 0) {  // only if the thread never ran
    ::close(fd_);
    fd_ = -1;
  }
}

void CsvLogWriter::fail(const std::string& message, int err) {
  if (failed_.load(std::memory_order_relaxed)) return;
  error_ = message + " '" + path_ + "': " + (err ? std::strerror(err) : "no error code");
  if (fd_ >= 0) {
    if (regular_ && file_bytes_ != whole_bytes_) {
      if (::ftruncate(fd_, static_cast<off_t>(whole_bytes_)) == 0)
        file_bytes_ = whole_bytes_;
      else
        error_ += std::string(" (a partial row remains at its end: ftruncate: ") + std::strerror(errno) + ")";
    }
    ::close(fd_);  // nothing more is written; this close cannot add to the first error
    fd_ = -1;
  }
  failed_.store(true, std::memory_order_release);
}

bool CsvLogWriter::wait_writable() {
  pollfd p{fd_, POLLOUT, 0};
  ::poll(&p, 1, kPollMs);  // POLLERR/POLLHUP too: the next write says what happened
  if (running_.load(std::memory_order_acquire)) return true;
  if (stop_deadline_ns_ == 0) stop_deadline_ns_ = steady_now_ns() + static_cast<std::int64_t>(flush_timeout_s_ * 1e9);
  return steady_now_ns() < stop_deadline_ns_;
}

void CsvLogWriter::send(std::size_t length, const char* what) {
  const std::uint64_t base = file_bytes_;
  std::size_t sent = 0, row = 0;
  while (sent < length) {
    const ssize_t n = ::write(fd_, buf_.data() + sent, length - sent);
    if (n > 0) {
      sent += static_cast<std::size_t>(n);
      file_bytes_ += static_cast<std::uint64_t>(n);
      std::size_t done = row;
      while (done < row_ends_.size() && row_ends_[done] <= sent) ++done;
      if (done > row) {
        written_.fetch_add(done - row, std::memory_order_relaxed);
        row = done;
        whole_bytes_ = base + row_ends_[row - 1];
      }
      continue;
    }
    const int e = n < 0 ? errno : EIO;  // write(2) of 0 bytes to a non-empty request: no progress, no code
    if (n < 0 && e == EINTR) continue;
    if (n < 0 && (e == EAGAIN || e == EWOULDBLOCK)) {
      if (wait_writable()) continue;
      char timeout[96];
      std::snprintf(timeout, sizeof timeout, "%s (the output took nothing more within %.3g s of the stop)", what,
                    flush_timeout_s_);
      fail(timeout, EAGAIN);
      break;
    }
    fail(what, e);
    break;
  }
  if (sent == length) whole_bytes_ = file_bytes_;
  if (failed()) lost_.fetch_add(row_ends_.size() - row, std::memory_order_relaxed);
}

bool CsvLogWriter::drain_batch() {
  TelemetryRecord rec;
  bool any = false;
  if (failed()) {  // keep the ring moving so that the tick never waits: every row is a lost row
    while (ring_.try_pop(rec)) {
      lost_.fetch_add(1, std::memory_order_relaxed);
      any = true;
    }
    return any;
  }
  row_ends_.clear();
  std::size_t length = 0;
  while (buf_.size() - length >= kMaxLine && ring_.try_pop(rec)) {
    length += static_cast<std::size_t>(format_csv_line(columns_, rec, buf_.data() + length, static_cast<int>(kMaxLine)));
    row_ends_.push_back(length);
    any = true;
  }
  if (length) send(length, "writing the log");
  return any;
}

void CsvLogWriter::finish() {
  if (fd_ < 0) return;
  // A regular file's delayed write errors (EIO, a quota, NFS's ENOSPC) come out here, not from write(2).
  if (regular_ && ::fdatasync(fd_) != 0 && errno != EINVAL && errno != EROFS) {
    fail("syncing the log", errno);
    return;
  }
  const int closed = ::close(fd_);
  const int e = errno;
  fd_ = -1;
  if (closed != 0) fail("closing the log", e);
}

void CsvLogWriter::run() {
  const std::string header = csv_header(columns_);
  if (header.size() > buf_.size()) buf_.resize(header.size());
  std::copy(header.begin(), header.end(), buf_.begin());
  row_ends_.clear();
  send(header.size(), "writing the header of the log");
  for (;;) {
    const bool stopping = !running_.load(std::memory_order_acquire);
    // After the stop, until the ring is empty: the producer pushes nothing more.
    if (!drain_batch()) {
      if (stopping) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  finish();
}

}  // namespace cmracd::daemon
