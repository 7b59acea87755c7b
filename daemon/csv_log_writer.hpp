#pragma once
// The logger thread: drains the telemetry ring and writes the CSV of
// DESIGN.md — a header row, `t, r, ym, y, u` first (y measured, u applied),
// `y_true` under the sim HAL, then the errors, the controller parameters, the
// identifier's estimates, the closed-loop errors and the flags. It loads as
// it is in pandas, PlotJuggler and MATLAB readtable. The tick only pushes;
// formatting and I/O happen here.
//
// I/O failures are a reported condition, never silent and never a stall
// (issue 9 item 3). Rows are formatted into a buffer and written with
// write(2), every result checked, so the writer knows exactly which rows the
// output accepted whole: written() counts those. The first error (ENOSPC as
// on /dev/full, EFBIG past RLIMIT_FSIZE, EPIPE from a closed pipe, EIO, a
// stalled stream at stop) is recorded with the path (error()), failed()
// turns true, and from then on the writer keeps draining the ring without
// writing, counting every row it drops: lost_rows() counts each row not
// wholly written — the half row at the failure, the rest of that batch, and
// every row still in the ring or pushed later. A regular file is truncated
// back to its last whole row, so the log that stays is whole (every row has
// every field); a stream cannot be, and the half row is counted lost.
// Nothing is written after a failure (no silent gap in the middle of a log).
//
// All I/O (the header, the rows, the final flush, fdatasync and close) runs
// on the writer thread, which blocks every asynchronous signal: SIGPIPE and
// SIGXFSZ raised by its writes stay pending on it and the write returns
// EPIPE or EFBIG, whatever the process's dispositions; stop signals reach
// the loop thread. The descriptor is made non-blocking: a stream that
// accepts nothing keeps the writer waiting (the ring fills; the real clock
// drops and counts, the virtual clock's lossless tick waits for it) but
// never past flush_timeout_s once stop() was called. written() counts what
// the output accepted: rows a pipe took and its reader never read are not
// known lost.
//
// A failure of fdatasync or close after every row was accepted sets
// failed() with lost_rows() 0: the rows may not be on the disk.
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "daemon/output_files.hpp"
#include "daemon/run_summary.hpp"
#include "daemon/spsc_ring.hpp"
#include "daemon/telemetry_record.hpp"

namespace cmracd::daemon {

struct CsvColumns {
  bool with_y_true = false;
  std::vector<std::string> theta_names;          // e.g. {"theta", "k"}
  std::vector<std::string> estimate_names;       // e.g. {"neg_a_p", "b_p"}
  std::vector<std::string> closed_loop_names;    // e.g. {"e_theta", "e_k"}
};

std::string csv_header(const CsvColumns& columns);
// Formats one record as a CSV line (with '\n') into buf; returns its length.
int format_csv_line(const CsvColumns& columns, const TelemetryRecord& r, char* buf, int size);

class CsvLogWriter {
 public:
  static constexpr double kDefaultFlushTimeoutS = 1.0;

  // Opens the file (open_log_output); throws OutputFileError naming the path.
  CsvLogWriter(const std::string& path, CsvColumns columns, SpscRing<TelemetryRecord>& ring);
  // Takes over an output opened before the run (open_output_files).
  CsvLogWriter(LogOutput output, CsvColumns columns, SpscRing<TelemetryRecord>& ring);
  ~CsvLogWriter();  // stop()
  CsvLogWriter(const CsvLogWriter&) = delete;
  CsvLogWriter& operator=(const CsvLogWriter&) = delete;

  // How long stop() lets a stream (pipe, FIFO, terminal) take the rest of
  // the log before the rows left are counted lost. Set before start().
  void set_flush_timeout(double seconds) { flush_timeout_s_ = seconds; }

  // Starts the thread, which writes the header first.
  void start();
  // Drains what is left in the ring, flushes, syncs a regular file and
  // closes; returns when the thread has ended. Starts the thread first if
  // start() was never called, so the header is written then. Idempotent.
  void stop();

  std::uint64_t written() const { return written_.load(std::memory_order_relaxed); }  // rows wholly written
  std::uint64_t lost_rows() const { return lost_.load(std::memory_order_relaxed); }   // rows not wholly written
  bool failed() const { return failed_.load(std::memory_order_acquire); }
  std::string error() const { return failed() ? error_ : std::string(); }  // the first error, with the path
  // For RunSummary::Extra::log, after stop().
  LogOutcome outcome() const { return LogOutcome{written(), lost_rows(), error()}; }

 private:
  void run();
  bool drain_batch();
  void send(std::size_t length, const char* what);
  bool wait_writable();
  void fail(const std::string& what, int err);
  void finish();

  CsvColumns columns_;
  SpscRing<TelemetryRecord>& ring_;
  int fd_ = -1;
  bool regular_ = false;
  std::string path_;
  double flush_timeout_s_ = kDefaultFlushTimeoutS;
  std::vector<char> buf_;
  std::vector<std::size_t> row_ends_;  // end offset in buf_ of each row of the batch
  std::uint64_t file_bytes_ = 0;       // bytes the output accepted
  std::uint64_t whole_bytes_ = 0;      // ... up to the end of the last whole row (or the header)
  std::int64_t stop_deadline_ns_ = 0;  // steady clock; set when the thread sees the stop
  std::thread thread_;
  bool started_ = false;
  std::atomic<bool> running_{false};
  std::atomic<bool> failed_{false};
  std::string error_;  // set once by the thread before failed_
  std::atomic<std::uint64_t> written_{0}, lost_{0};
};

}  // namespace cmracd::daemon
