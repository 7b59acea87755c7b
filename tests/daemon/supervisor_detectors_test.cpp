// The supervisor's detectors on hand-worked sequences: each threshold is
// met exactly at the tick the comment computes, and not one tick earlier.
#include <gtest/gtest.h>

#include <cmath>

#include "daemon/supervisor/control_detectors.hpp"
#include "daemon/supervisor/measurement_detectors.hpp"
#include "daemon/supervisor/persistence.hpp"

namespace cmracd::daemon::supervisor {
namespace {

TEST(Persistence, TripsAfterNConsecutiveTicksAndResets) {
  Persistence p(3);
  EXPECT_FALSE(p.update(true));
  EXPECT_FALSE(p.update(true));
  EXPECT_TRUE(p.update(true));   // third in a row
  EXPECT_FALSE(p.update(false)); // the run is broken
  EXPECT_FALSE(p.update(true));
  Persistence at_once(0);
  EXPECT_TRUE(at_once.update(true));
}

TEST(SparsePersistence, AFlagSeenEveryMTicksCountsAsHolding) {
  // Seen on ticks 0, 20, 40, ... (an update every 20 ticks), gap 25: a run
  // from tick 0; 100 ticks needed, so tick 100 (the 6th sighting) trips.
  SparsePersistence p(101, 25);
  bool tripped = false;
  std::int64_t at = -1;
  for (std::int64_t k = 0; k <= 200 && !tripped; ++k) {
    tripped = p.update(k, k % 20 == 0);
    if (tripped) at = k;
  }
  EXPECT_EQ(at, 100);
  // Silence longer than the gap ends the run: seen at 0, then at 30 (gap 25) starts anew.
  SparsePersistence q(20, 25);
  EXPECT_FALSE(q.update(0, true));
  EXPECT_FALSE(q.update(30, true));
  EXPECT_FALSE(q.update(48, true));  // 48 - 30 + 1 = 19 < 20
  EXPECT_TRUE(q.update(49, true));
}

TEST(RateDetector, AJumpBeyondTheLimitBetweenFreshSamples) {
  RateDetector r(100.0);  // units per second
  EXPECT_FALSE(r.update(0.0, 0.0, true));    // no previous sample
  EXPECT_FALSE(r.update(0.01, 1.0, true));   // 100 /s: at the limit, not beyond
  EXPECT_TRUE(r.update(0.02, 2.01, true));   // 101 /s
  EXPECT_FALSE(r.update(0.03, 50.0, false)); // a stale sample is not judged
  r.forget();
  EXPECT_FALSE(r.update(0.04, 500.0, true)); // after a gap the first sample only re-seats
}

TEST(StuckDetector, FrozenOutputWhileTheActuatorMoves) {
  // Window 10 ticks, std floor 0.01, actuator move 1.
  StuckDetector s(10, 0.01, 1.0);
  for (int k = 0; k < 9; ++k) EXPECT_FALSE(s.update(5.0, true, 0.2 * k));  // u moves 1.6 over the window
  EXPECT_TRUE(s.update(5.0, true, 2.0)) << "judged at the window's end";
  // The next window: y moves (std 0.5), no longer stuck.
  for (int k = 0; k < 9; ++k) EXPECT_TRUE(s.update(k % 2 ? 5.5 : 4.5, true, 0.0));  // verdict held until the end
  EXPECT_FALSE(s.update(5.5, true, 2.0));
  // Frozen y with a still actuator is a plant at rest, not a stuck sensor.
  for (int k = 0; k < 10; ++k) EXPECT_FALSE(s.update(5.0, true, 1.0));
}

TEST(LatchDetector, AnErrorThatDoesNotShrinkAtTheRail) {
  LatchDetector l(4, 10.0, 0.1);  // judge every 4 ticks at the rail; errors above 10 only
  // y = 200 above y_m = 100 (e = +100), y not coming down: 100 -> 85 shrinks 15 %
  // (> 10 %): not latched; then 85 -> 84 with y still: latched.
  EXPECT_FALSE(l.update(true, 100.0, 200.0));
  EXPECT_FALSE(l.update(true, 95.0, 200.0));
  EXPECT_FALSE(l.update(true, 90.0, 200.0));
  EXPECT_FALSE(l.update(true, 85.0, 200.0));
  EXPECT_FALSE(l.update(true, 85.0, 200.0));
  EXPECT_FALSE(l.update(true, 84.5, 200.0));
  EXPECT_FALSE(l.update(true, 84.2, 200.0));
  EXPECT_TRUE(l.update(true, 84.0, 200.0));
  // Off the rail, or a small error, never.
  LatchDetector m(2, 10.0, 0.1);
  EXPECT_FALSE(m.update(false, 100.0, 0.0));
  EXPECT_FALSE(m.update(true, 5.0, 0.0));
  EXPECT_FALSE(m.update(true, 5.0, 0.0));
}

TEST(LatchDetector, ASlewingActuatorWorkingTheErrorOffIsNoLatch) {
  // A step the actuator cannot follow at the model's pace: e = y - y_m stays
  // at -1000 while y climbs 0 -> 300 (30 % of the error) in the stretch.
  LatchDetector l(4, 10.0, 0.1);
  const double y[] = {0.0, 100.0, 200.0, 300.0};
  for (int i = 0; i < 4; ++i) EXPECT_FALSE(l.update(true, -1000.0, y[i]));
  // The same plateau with y moving away from y_m (falling while below it): latched.
  LatchDetector m(4, 10.0, 0.1);
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(m.update(true, -1000.0, -y[i]));
  EXPECT_TRUE(m.update(true, -1000.0, -y[3]));
}

TEST(OverrunDetector, MissedDeadlinesInARowOrInAWindow) {
  OverrunDetector a(3, 10, 1000);
  EXPECT_FALSE(a.update(10, 2));
  EXPECT_TRUE(a.update(11, 1));   // 2 + 1 consecutive misses
  OverrunDetector stall(3, 10, 1000);
  EXPECT_TRUE(stall.update(400, 299));  // one tick after a 300 ms stall at 1 ms
  OverrunDetector w(100, 3, 50);  // 3 misses within 50 ticks
  EXPECT_FALSE(w.update(10, 1));
  EXPECT_FALSE(w.update(20, 0));
  EXPECT_FALSE(w.update(30, 1));
  EXPECT_TRUE(w.update(59, 1));   // misses at ticks 9, 29, 58: within 50
  OverrunDetector x(100, 3, 50);
  EXPECT_FALSE(x.update(10, 1));
  EXPECT_FALSE(x.update(40, 1));
  EXPECT_FALSE(x.update(70, 1));  // 9, 39, 69: 60 apart
}

}  // namespace
}  // namespace cmracd::daemon::supervisor
