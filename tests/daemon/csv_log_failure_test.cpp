// The CSV log's I/O failures (issue 9 items 3 and 5): /dev/full, a file-size
// limit mid-run, a pipe closed before and during the run, a stalled stream at
// stop. Each is reported (failed(), error() with the path and the errno
// text), every row is either written whole or counted lost, the log that
// stays is whole, and the ring keeps draining so that the tick never waits.
// The limit and the pipes run in a forked child with SIGXFSZ and SIGPIPE at
// their default (fatal) dispositions: the writer must survive them itself.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <thread>

#include "daemon/csv_log_writer.hpp"

namespace cmracd::daemon {
namespace {

using Clock = std::chrono::steady_clock;

TelemetryRecord row(int i) {
  TelemetryRecord r;
  r.t_s = 0.01 * i;
  r.r = 1.0;
  r.y = i;
  r.u = 0.5 * i;
  return r;
}

// Pushes n rows the way the virtual clock's lossless log does (waiting while
// the ring is full); false if that took longer than 10 s (a stalled writer).
bool push_lossless(SpscRing<TelemetryRecord>& ring, int first, int n) {
  const auto give_up = Clock::now() + std::chrono::seconds(10);
  for (int i = first; i < first + n; ++i) {
    while (ring.full()) {
      if (Clock::now() > give_up) return false;
      std::this_thread::yield();
    }
    ring.try_push(row(i));
  }
  return true;
}

bool wait_for(const CsvLogWriter& w, std::uint64_t rows) {
  const auto give_up = Clock::now() + std::chrono::seconds(10);
  while (w.written() < rows && !w.failed()) {
    if (Clock::now() > give_up) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return w.written() >= rows;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// In the forked child: print why and exit 1 (the parent shows the message).
#define CHILD_CHECK(cond)                                                \
  do {                                                                   \
    if (!(cond)) {                                                       \
      std::fprintf(stderr, "child check failed: %s (line %d)\n", #cond, __LINE__); \
      std::_Exit(1);                                                     \
    }                                                                    \
  } while (0)

TEST(CsvLogFailure, DevFullLosesEveryRowAndSaysSo) {
  SpscRing<TelemetryRecord> ring(1024);
  CsvLogWriter w("/dev/full", {}, ring);
  w.start();
  ASSERT_TRUE(push_lossless(ring, 0, 500));
  w.stop();
  EXPECT_TRUE(w.failed());
  EXPECT_EQ(w.written(), 0u);
  EXPECT_EQ(w.lost_rows(), 500u);
  // The header is the first write that fails.
  EXPECT_TRUE(contains(w.error(), "header")) << w.error();
  EXPECT_TRUE(contains(w.error(), "'/dev/full'")) << w.error();
  EXPECT_TRUE(contains(w.error(), std::strerror(ENOSPC))) << w.error();
  const LogOutcome o = w.outcome();
  EXPECT_EQ(o.rows_written, 0u);
  EXPECT_EQ(o.rows_lost, 500u);
  EXPECT_EQ(o.error, w.error());
}

TEST(CsvLogFailure, AFailedLogKeepsDrainingSoALosslessTickNeverWaits) {
  // A ring of 256 and 20 000 rows pushed the lossless way: the failed writer
  // drops and counts them as fast as it drains a healthy log; nothing
  // stalls, none is dropped by the ring, every one is counted lost.
  SpscRing<TelemetryRecord> ring(256);
  CsvLogWriter w("/dev/full", {}, ring);
  w.start();
  ASSERT_TRUE(push_lossless(ring, 0, 20000)) << "the tick waited on a failed log";
  w.stop();
  EXPECT_EQ(ring.dropped(), 0u);
  EXPECT_EQ(w.written(), 0u);
  EXPECT_EQ(w.lost_rows(), 20000u);
}

void file_size_limit_mid_run(const std::string& path) {
  // 20 000 bytes allowed: the 2000 rows (about 36 bytes each after a header
  // of about 150) need about 72 000. SIGXFSZ stays at its default (it would
  // kill the process): the writer thread blocks it, so write(2) returns EFBIG.
  rlimit lim{20000, 20000};
  CHILD_CHECK(setrlimit(RLIMIT_FSIZE, &lim) == 0);
  SpscRing<TelemetryRecord> ring(256);
  CsvLogWriter w(path, {}, ring);
  w.start();
  CHILD_CHECK(push_lossless(ring, 0, 2000));
  w.stop();
  CHILD_CHECK(w.failed());
  CHILD_CHECK(contains(w.error(), std::strerror(EFBIG)));
  CHILD_CHECK(contains(w.error(), "'" + path + "'"));
  CHILD_CHECK(w.written() > 100);
  CHILD_CHECK(w.written() + w.lost_rows() == 2000);
  // The file holds the header and exactly the rows counted written, each
  // whole (as many fields as the header), ending on a newline: the half row
  // at the limit was truncated away and counted lost.
  std::ifstream in(path, std::ios::binary);
  const std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHILD_CHECK(!content.empty() && content.back() == '\n');
  CHILD_CHECK(content.size() <= 20000);
  std::size_t lines = 0, fields_first = 0, start = 0;
  bool whole = true;
  while (start < content.size()) {
    const std::size_t end = content.find('\n', start);
    const std::string line = content.substr(start, end - start);
    const std::size_t fields = 1 + static_cast<std::size_t>(std::count(line.begin(), line.end(), ','));
    if (lines == 0) fields_first = fields;
    whole = whole && fields == fields_first;
    ++lines;
    start = end + 1;
  }
  CHILD_CHECK(whole);
  CHILD_CHECK(lines == w.written() + 1);
  std::remove(path.c_str());
  std::_Exit(0);
}

TEST(CsvLogFailure, AFileSizeLimitMidRunKeepsAWholeLogAndCountsTheRest) {
  const std::string path = ::testing::TempDir() + "cmracd_fsize_limit.csv";
  EXPECT_EXIT(file_size_limit_mid_run(path), ::testing::ExitedWithCode(0), "");
}

void closed_pipe() {
  // SIGPIPE at its default (fatal) disposition: the writer blocks it.
  // Before the run: the reader is gone from the start; every row lost.
  {
    int p[2];
    CHILD_CHECK(::pipe(p) == 0);
    ::close(p[0]);
    SpscRing<TelemetryRecord> ring(512);
    CsvLogWriter w(LogOutput(p[1], "pipe:closed", false), {}, ring);
    w.start();
    CHILD_CHECK(push_lossless(ring, 0, 300));
    w.stop();
    CHILD_CHECK(w.failed());
    CHILD_CHECK(contains(w.error(), std::strerror(EPIPE)));
    CHILD_CHECK(contains(w.error(), "'pipe:closed'"));
    CHILD_CHECK(w.written() == 0);
    CHILD_CHECK(w.lost_rows() == 300);
  }
  // During the run: 100 rows reach the pipe, then the reader closes; the
  // next 100 are lost, counted, and the run goes on.
  {
    int p[2];
    CHILD_CHECK(::pipe(p) == 0);
    SpscRing<TelemetryRecord> ring(512);
    CsvLogWriter w(LogOutput(p[1], "pipe:reader-quits", false), {}, ring);
    w.start();
    CHILD_CHECK(push_lossless(ring, 0, 100));
    CHILD_CHECK(wait_for(w, 100));
    ::close(p[0]);
    CHILD_CHECK(push_lossless(ring, 100, 100));
    w.stop();
    CHILD_CHECK(w.failed());
    CHILD_CHECK(contains(w.error(), std::strerror(EPIPE)));
    CHILD_CHECK(w.written() == 100);
    CHILD_CHECK(w.lost_rows() == 100);
  }
  std::_Exit(0);
}

TEST(CsvLogFailure, AClosedPipeIsReportedNotFatal) { EXPECT_EXIT(closed_pipe(), ::testing::ExitedWithCode(0), ""); }

TEST(CsvLogFailure, AStalledStreamCannotHoldTheStopPastTheFlushTimeout) {
  // A reader that never reads: the pipe takes its 64 KiB, then nothing. 3000
  // rows (about 110 KB) are queued; stop() gives up after 0.2 s, counts the
  // rest lost and says why.
  int p[2];
  ASSERT_EQ(::pipe(p), 0);
  SpscRing<TelemetryRecord> ring(4096);
  CsvLogWriter w(LogOutput(p[1], "pipe:stalled", false), {}, ring);
  w.set_flush_timeout(0.2);
  w.start();
  for (int i = 0; i < 3000; ++i) ring.try_push(row(i));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto t0 = Clock::now();
  w.stop();
  const double stop_s = std::chrono::duration<double>(Clock::now() - t0).count();
  ::close(p[0]);
  EXPECT_LT(stop_s, 1.5);
  EXPECT_GE(stop_s, 0.15);
  EXPECT_TRUE(w.failed());
  EXPECT_TRUE(contains(w.error(), "within 0.2 s of the stop")) << w.error();
  EXPECT_GT(w.written(), 0u);
  EXPECT_GT(w.lost_rows(), 0u);
  EXPECT_EQ(w.written() + w.lost_rows(), 3000u);
  EXPECT_EQ(ring.dropped(), 0u);
}

TEST(CsvLogFailure, AWholeLogIsNoFailure) {
  const std::string path = ::testing::TempDir() + "cmracd_whole.csv";
  SpscRing<TelemetryRecord> ring(64);
  CsvLogWriter w(path, {}, ring);
  w.start();
  ASSERT_TRUE(push_lossless(ring, 0, 5000));
  w.stop();
  EXPECT_FALSE(w.failed());
  EXPECT_EQ(w.error(), "");
  EXPECT_EQ(w.written(), 5000u);
  EXPECT_EQ(w.lost_rows(), 0u);
  std::ifstream in(path);
  std::string line;
  int lines = 0;
  while (std::getline(in, line)) ++lines;
  EXPECT_EQ(lines, 5001);
  std::remove(path.c_str());
}

TEST(CsvLogFailure, StopWithoutStartStillWritesTheHeader) {
  const std::string path = ::testing::TempDir() + "cmracd_header_only.csv";
  SpscRing<TelemetryRecord> ring(4);
  {
    CsvLogWriter w(path, {}, ring);
    w.stop();
    EXPECT_FALSE(w.failed());
    EXPECT_EQ(w.written(), 0u);
  }
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.substr(0, 10), "t,r,ym,y,u");
  std::remove(path.c_str());
}

}  // namespace
}  // namespace cmracd::daemon
