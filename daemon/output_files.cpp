#include "daemon/output_files.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

namespace cmracd::daemon {

namespace {

std::string errno_text(int e) { return std::strerror(e); }

std::string dir_of(const std::string& p) {
  const auto k = p.find_last_of('/');
  if (k == std::string::npos) return ".";
  return k == 0 ? "/" : p.substr(0, k);
}

std::string base_of(const std::string& p) {
  const auto k = p.find_last_of('/');
  return k == std::string::npos ? p : p.substr(k + 1);
}

std::string real_path(const std::string& p, bool& ok) {
  char* r = ::realpath(p.c_str(), nullptr);
  ok = r != nullptr;
  if (!r) return {};
  std::string s = r;
  std::free(r);
  return s;
}

// The absolute path that opening `path` for writing with O_CREAT would
// create or open: realpath when it exists; else the resolved directory plus
// the name, dangling symlinks followed (opening one creates its target).
std::string resolve(const std::string& path) {
  std::string p = path;
  for (int depth = 0; depth < 40; ++depth) {
    bool ok = false;
    std::string r = real_path(p, ok);
    if (ok) return r;
    struct stat ls {};
    if (::lstat(p.c_str(), &ls) == 0 && S_ISLNK(ls.st_mode)) {
      std::vector<char> link(static_cast<std::size_t>(ls.st_size > 0 ? ls.st_size : 255) + 2);
      const ssize_t n = ::readlink(p.c_str(), link.data(), link.size() - 1);
      if (n <= 0) return p;
      const std::string target(link.data(), static_cast<std::size_t>(n));
      p = target.front() == '/' ? target : dir_of(p) + "/" + target;
      continue;
    }
    std::string dir = real_path(dir_of(p), ok);
    if (!ok) return p;  // a missing directory: opening it fails and says so
    return (dir == "/" ? "" : dir) + "/" + base_of(p);
  }
  return p;
}

struct Identity {
  bool exists = false;
  dev_t dev = 0;
  ino_t ino = 0;
  std::string resolved;
};

Identity identify(const std::string& path) {
  Identity id;
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    id.exists = true;
    id.dev = st.st_dev;
    id.ino = st.st_ino;
  }
  id.resolved = resolve(path);
  return id;
}

// Blocks SIGPIPE and SIGXFSZ in this thread while the summary is written, so
// that a closed pipe or the file-size limit comes back as EPIPE or EFBIG,
// and consumes what the writes raised (nothing else: a signal that was
// already pending, or already blocked by the caller, is left as it was).
class IoSignalsBlocked {
 public:
  IoSignalsBlocked() {
    sigemptyset(&set_);
    sigaddset(&set_, SIGPIPE);
    sigaddset(&set_, SIGXFSZ);
    sigemptyset(&pending_before_);
    sigpending(&pending_before_);
    pthread_sigmask(SIG_BLOCK, &set_, &old_);
  }
  ~IoSignalsBlocked() {
    sigset_t pending;
    sigemptyset(&pending);
    sigpending(&pending);
    for (const int sig : {SIGPIPE, SIGXFSZ}) {
      if (!sigismember(&pending, sig) || sigismember(&pending_before_, sig) || sigismember(&old_, sig)) continue;
      sigset_t one;
      sigemptyset(&one);
      sigaddset(&one, sig);
      const timespec zero{};
      sigtimedwait(&one, nullptr, &zero);
    }
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }
  IoSignalsBlocked(const IoSignalsBlocked&) = delete;
  IoSignalsBlocked& operator=(const IoSignalsBlocked&) = delete;

 private:
  sigset_t set_{}, old_{}, pending_before_{};
};

// Every byte, or the errno of the write that failed (0: all written).
int write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      return n < 0 ? errno : EIO;  // a write of 0 bytes to a file: treat as an I/O error
    }
  }
  return 0;
}

// A new file next to the target, created with O_EXCL and 0666 so that the
// umask applies as it would to the target itself; -1 and errno on failure.
int create_temp(const std::string& target, std::string& temp) {
  static std::atomic<unsigned> counter{0};
  const std::string stem = dir_of(target) + "/." + base_of(target) + ".cmracd-";
  int e = 0;
  for (int attempt = 0; attempt < 100; ++attempt) {
    const unsigned salt = static_cast<unsigned>(::getpid()) * 2654435761u ^
                          static_cast<unsigned>(std::time(nullptr)) ^ (counter.fetch_add(1) * 40503u);
    char tail[16];
    std::snprintf(tail, sizeof tail, "%08x", salt);
    temp = stem + tail;
    const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) return fd;
    e = errno;
    if (e != EEXIST) break;
  }
  temp.clear();
  errno = e;
  return -1;
}

}  // namespace

LogOutput::~LogOutput() {
  if (fd_ >= 0) ::close(fd_);
}

LogOutput::LogOutput(LogOutput&& o) noexcept : fd_(o.fd_), path_(std::move(o.path_)), regular_(o.regular_) {
  o.fd_ = -1;
}

LogOutput& LogOutput::operator=(LogOutput&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = o.fd_;
    path_ = std::move(o.path_);
    regular_ = o.regular_;
    o.fd_ = -1;
  }
  return *this;
}

int LogOutput::release() {
  const int fd = fd_;
  fd_ = -1;
  return fd;
}

LogOutput open_log_output(const std::string& path) {
  if (path.empty()) throw OutputFileError("the log file's path is empty");
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NONBLOCK | O_CLOEXEC, 0666);
  if (fd < 0) {
    const int e = errno;
    if (e == ENXIO)
      throw OutputFileError("cannot open log file '" + path +
                            "': it is a FIFO that no process has open for reading (start the reader first)");
    throw OutputFileError("cannot open log file '" + path + "': " + errno_text(e));
  }
  struct stat st {};
  const bool regular = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
  return LogOutput(fd, path, regular);
}

SummaryOutput::~SummaryOutput() { discard(); }

SummaryOutput::SummaryOutput(SummaryOutput&& o) noexcept
    : fd_(o.fd_), mode_(o.mode_), path_(std::move(o.path_)), target_(std::move(o.target_)), temp_(std::move(o.temp_)) {
  o.fd_ = -1;
  o.temp_.clear();
}

SummaryOutput& SummaryOutput::operator=(SummaryOutput&& o) noexcept {
  if (this != &o) {
    discard();
    fd_ = o.fd_;
    mode_ = o.mode_;
    path_ = std::move(o.path_);
    target_ = std::move(o.target_);
    temp_ = std::move(o.temp_);
    o.fd_ = -1;
    o.temp_.clear();
  }
  return *this;
}

void SummaryOutput::discard() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!temp_.empty()) ::unlink(temp_.c_str());
  temp_.clear();
}

std::string SummaryOutput::commit(const std::string& text) {
  const std::string what = "writing the summary to '" + path_ + "': ";
  if (fd_ < 0) return what + "it was already written, or never opened";
  IoSignalsBlocked blocked;
  std::string err;
  if (mode_ == Mode::in_place && ::ftruncate(fd_, 0) != 0) err = what + errno_text(errno);
  if (err.empty()) {
    const int e = write_all(fd_, text);
    if (e) err = what + errno_text(e);
  }
  if (err.empty() && mode_ != Mode::stream && ::fsync(fd_) != 0) err = what + "fsync: " + errno_text(errno);
  const int closed = ::close(fd_);
  const int close_errno = errno;
  fd_ = -1;
  if (err.empty() && closed != 0) err = what + "close: " + errno_text(close_errno);
  if (mode_ == Mode::replace) {
    if (err.empty() && ::rename(temp_.c_str(), target_.c_str()) != 0)
      err = what + "renaming '" + temp_ + "' onto it: " + errno_text(errno);
    if (!err.empty()) ::unlink(temp_.c_str());
    temp_.clear();
  }
  return err;
}

SummaryOutput open_summary_output(const std::string& path) {
  const std::string what = "cannot write the summary to '" + path + "': ";
  if (path.empty()) throw OutputFileError("the summary file's path is empty");
  SummaryOutput s;
  s.path_ = path;
  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0;
  if (!exists && errno != ENOENT) throw OutputFileError(what + errno_text(errno));
  if (exists && S_ISDIR(st.st_mode)) throw OutputFileError(what + errno_text(EISDIR));
  if (exists && !S_ISREG(st.st_mode)) {
    // A FIFO, a terminal, /dev/stdout: nothing to leave empty; open it now, write it at the end.
    const int fd = ::open(path.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
      const int e = errno;
      throw OutputFileError(what + (e == ENXIO ? "it is a FIFO that no process has open for reading" : errno_text(e)));
    }
    const int flags = ::fcntl(fd, F_GETFL);
    if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);  // the one write at the end may wait for its reader
    s.fd_ = fd;
    s.mode_ = SummaryOutput::Mode::stream;
    return s;
  }
  if (exists && ::access(path.c_str(), W_OK) != 0) throw OutputFileError(what + errno_text(errno));
  s.target_ = resolve(path);
  const int fd = create_temp(s.target_, s.temp_);
  if (fd >= 0) {
    if (exists) ::fchmod(fd, st.st_mode & 07777);  // the replaced file's permissions
    s.fd_ = fd;
    s.mode_ = SummaryOutput::Mode::replace;
    return s;
  }
  const int e = errno;
  if (exists) {
    // A writable file in a directory we may not create in: rewrite it in place at the end.
    const int in_place = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
    if (in_place >= 0) {
      s.fd_ = in_place;
      s.mode_ = SummaryOutput::Mode::in_place;
      return s;
    }
  }
  throw OutputFileError(what + "cannot create a file in '" + dir_of(s.target_) + "': " + errno_text(e));
}

void check_distinct_outputs(const std::string& log_path, const std::string& summary_path) {
  if (log_path.empty() || summary_path.empty()) return;
  const Identity a = identify(log_path), b = identify(summary_path);
  const bool same = a.exists && b.exists ? (a.dev == b.dev && a.ino == b.ino)
                                         : (!a.exists && !b.exists && a.resolved == b.resolved);
  if (same)
    throw OutputConflictError("--log '" + log_path + "' and --summary '" + summary_path + "' are the same file (" +
                              (a.resolved.empty() ? log_path : a.resolved) +
                              "): the summary would overwrite the log; give them different paths");
}

OutputFiles open_output_files(const std::string& log_path, const std::string& summary_path) {
  check_distinct_outputs(log_path, summary_path);
  OutputFiles files;
  if (!summary_path.empty()) files.summary = open_summary_output(summary_path);
  if (!log_path.empty()) files.log = open_log_output(log_path);  // a throw here discards the summary's temp file
  return files;
}

}  // namespace cmracd::daemon
