// The real-clock loop's latency histogram (percentiles worked out by hand)
// and loop.realtime's refusals, which must name the key and the reason.
#include <pthread.h>
#include <sched.h>

#include <gtest/gtest.h>

#include <string>
#include <thread>

#include "daemon/latency_histogram.hpp"
#include "daemon/realtime_setup.hpp"
#include "tests/support/allocation_counter.hpp"

namespace cmracd::daemon {
namespace {

TEST(LatencyHistogram, PercentilesMeanAndMaxOfKnownSamples) {
  LatencyHistogram h;
  // 90 samples at 10.2 µs (bin 10), 9 at 50.9 µs (bin 50), 1 at 2.5 ms (bin 2500),
  // and one early wake-up (-300 ns), which counts in bin 0: 101 samples.
  for (int i = 0; i < 90; ++i) h.add(10'200);
  for (int i = 0; i < 9; ++i) h.add(50'900);
  h.add(2'500'000);
  h.add(-300);
  EXPECT_EQ(h.samples(), 101u);
  EXPECT_EQ(h.count(0), 1u);
  EXPECT_EQ(h.count(10), 90u);
  // p50: 50.5 samples needed; bins 0 + 10 hold 91 -> bin 10.
  EXPECT_EQ(h.percentile_us(0.5), 10);
  // p95: 95.95 needed; 91 through bin 10, 100 through bin 50 -> bin 50.
  EXPECT_EQ(h.percentile_us(0.95), 50);
  // p99.9: 100.899 needed; 100 through bin 50, 101 through bin 2500.
  EXPECT_EQ(h.percentile_us(0.999), 2500);
  EXPECT_EQ(h.max_ns(), 2'500'000);
  // mean = (90 * 10200 + 9 * 50900 + 2500000 - 300) / 101 = (918000 + 458100 + 2499700) / 101 = 3875800 / 101 ns.
  EXPECT_NEAR(h.mean_ns(), 3875800.0 / 101.0, 1e-9);
  h.add(20'000'000);  // beyond the last bin: overflow, and the top percentile says so
  EXPECT_EQ(h.overflow(), 1u);
  EXPECT_EQ(h.percentile_us(1.0), -1);
  EXPECT_EQ(h.max_ns(), 20'000'000);
}

TEST(LatencyHistogram, AddAllocatesNothing) {
  LatencyHistogram h;
  const auto before = test::allocation_count();
  for (int i = 0; i < 100000; ++i) h.add(i * 37);
  EXPECT_EQ(test::allocation_count(), before);
}

TEST(Realtime, NoRequestChangesNothing) {
  std::thread t([] {
    const RealtimeSession session = apply_realtime(config::RealtimeSettings{});
    EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER);
  });
  t.join();
}

TEST(Realtime, AnImpossibleCpuIsRefusedWithTheKeyAndTheReason) {
  config::RealtimeSettings s;
  s.cpu = 1023;  // CPU_SETSIZE - 1: valid for the mask, absent on any test machine
  std::thread t([&] {
    try {
      const RealtimeSession session = apply_realtime(s);
      ADD_FAILURE() << "pinning to CPU 1023 succeeded";
    } catch (const RealtimeError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("loop.realtime.cpu"), std::string::npos) << m;
      EXPECT_NE(m.find("CPU 1023"), std::string::npos) << m;
      EXPECT_NE(m.find("errno"), std::string::npos) << m;
    }
  });
  t.join();
}

TEST(Realtime, DmaLatencyRequestIsHeldWhileTheSessionLivesOrRefusedWithWhatToDo) {
  config::RealtimeSettings s;
  s.cpu_dma_latency_us = 100;  // a mild request: leaves the machine's idle states alone after the test
  try {
    RealtimeSession session = apply_realtime(s);
    EXPECT_TRUE(session.holds_dma_latency());
    RealtimeSession moved = std::move(session);  // the request moves with the descriptor
    EXPECT_TRUE(moved.holds_dma_latency());
    EXPECT_FALSE(session.holds_dma_latency());  // NOLINT(bugprone-use-after-move): the moved-from state is defined
  } catch (const RealtimeError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("loop.realtime.cpu_dma_latency_us"), std::string::npos) << m;
    EXPECT_NE(m.find("/dev/cpu_dma_latency"), std::string::npos) << m;
  }
  EXPECT_FALSE(apply_realtime(config::RealtimeSettings{}).holds_dma_latency());
}

TEST(Realtime, FifoPriorityIsAppliedOrRefusedWithWhatToDo) {
  // CI runs as root, where SCHED_FIFO is granted; without CAP_SYS_NICE the
  // refusal must say what to grant. Either way on a thread of its own, so the
  // test runner keeps its scheduler.
  config::RealtimeSettings s;
  s.priority = 10;
  std::thread t([&] {
    try {
      const RealtimeSession session = apply_realtime(s);
      int policy = 0;
      sched_param p{};
      ASSERT_EQ(pthread_getschedparam(pthread_self(), &policy, &p), 0);
      EXPECT_EQ(policy, SCHED_FIFO);
      EXPECT_EQ(p.sched_priority, 10);
    } catch (const RealtimeError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("loop.realtime.priority"), std::string::npos) << m;
      EXPECT_NE(m.find("CAP_SYS_NICE"), std::string::npos) << m;
    }
  });
  t.join();
}

}  // namespace
}  // namespace cmracd::daemon
