#pragma once
// The run's two output files, --log (CSV) and --summary (JSON), made ready
// before the run starts (issue 9 item 3): a path that cannot be written
// fails at start, before the driver is activated, and never after an hour on
// the bench; the same file named twice is refused before either is touched;
// and no empty or half-written summary is ever left at the summary's path.
//
// The summary is written once, at the end, to a temporary file created at
// start next to its target (`.NAME.cmracd-XXXXXX`, so creating it proves the
// directory writable) and renamed onto the target after every write, the
// fsync and the close succeeded: the target holds either its old content or
// the whole new summary. A run that ends before commit() (a configuration or
// activation error, an exception) removes the temporary file. Two fallbacks:
// a target that is not a regular file (a FIFO, /dev/stdout, a terminal) is
// opened at start and written at the end directly; an existing regular
// target in a directory we may not create files in is opened (not
// truncated) at start and truncated and rewritten at the end. Only SIGKILL
// or a crash between start and commit() can leave the temporary file.
//
// The log is opened (created or truncated) at start, non-blocking: a FIFO
// without a reader is refused at once instead of blocking the start (and
// SIGTERM with it), and a stalled pipe never blocks the writer thread past
// its flush timeout at stop (daemon/csv_log_writer.hpp).
#include <stdexcept>
#include <string>

namespace cmracd::daemon {

// An output file cannot be opened or written: exit code 1 (runtime failure).
class OutputFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// --log and --summary name the same file: an argument error (exit code 2).
class OutputConflictError : public OutputFileError {
 public:
  using OutputFileError::OutputFileError;
};

// An open log destination: the descriptor the CSV writer takes over.
class LogOutput {
 public:
  LogOutput() = default;
  LogOutput(int fd, std::string path, bool regular_file) : fd_(fd), path_(std::move(path)), regular_(regular_file) {}
  ~LogOutput();  // closes a descriptor nobody took
  LogOutput(LogOutput&& o) noexcept;
  LogOutput& operator=(LogOutput&& o) noexcept;
  LogOutput(const LogOutput&) = delete;
  LogOutput& operator=(const LogOutput&) = delete;

  bool is_open() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  const std::string& path() const { return path_; }
  bool regular_file() const { return regular_; }  // a regular file can be truncated back to a whole row
  int release();                                  // hands the descriptor over (the caller closes it)

 private:
  int fd_ = -1;
  std::string path_;
  bool regular_ = false;
};

// Creates or truncates the log at path (O_NONBLOCK, O_CLOEXEC). Throws
// OutputFileError naming the path and the reason (a directory, a missing
// directory, no permission, a FIFO nobody reads).
LogOutput open_log_output(const std::string& path);

// The summary's destination, ready since start, written once by commit().
class SummaryOutput {
 public:
  SummaryOutput() = default;
  ~SummaryOutput();  // discard()
  SummaryOutput(SummaryOutput&& o) noexcept;
  SummaryOutput& operator=(SummaryOutput&& o) noexcept;
  SummaryOutput(const SummaryOutput&) = delete;
  SummaryOutput& operator=(const SummaryOutput&) = delete;

  bool is_open() const { return fd_ >= 0; }
  const std::string& path() const { return path_; }

  // Writes text whole (every write checked), syncs, closes and renames onto
  // the target. Returns "" on success, else a message naming the path and
  // the errno text (the target is then left as it was, the temporary file
  // removed). SIGPIPE and SIGXFSZ raised by these writes are blocked and
  // consumed, so a closed pipe or the file-size limit is a returned error
  // whatever their dispositions. Once only: a second call returns an error.
  std::string commit(const std::string& text);
  // Removes the temporary file without touching the target. Idempotent.
  void discard();

 private:
  friend SummaryOutput open_summary_output(const std::string& path);
  enum class Mode { replace, in_place, stream };
  int fd_ = -1;
  Mode mode_ = Mode::replace;
  std::string path_;    // as given
  std::string target_;  // replace: the resolved final path
  std::string temp_;    // replace: the temporary file
};

// Makes the summary's path ready as described above. Throws OutputFileError.
SummaryOutput open_summary_output(const std::string& path);

// Throws OutputConflictError when the two paths name one file: the same
// device and inode if it exists (hard links, symlinks, /dev/stdout twice
// included), else the same resolved path (dangling symlinks followed).
// Touches nothing. An empty path conflicts with nothing.
void check_distinct_outputs(const std::string& log_path, const std::string& summary_path);

struct OutputFiles {
  LogOutput log;          // !is_open(): no --log
  SummaryOutput summary;  // !is_open(): no --summary
};

// check_distinct_outputs, then the summary, then the log (so that a refused
// log leaves no summary file behind, and a refused summary touches no log).
// Empty paths are skipped. Throws OutputConflictError or OutputFileError.
OutputFiles open_output_files(const std::string& log_path, const std::string& summary_path);

}  // namespace cmracd::daemon
