#include "control/common/reference_program.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace cmracd::control {
namespace {

double at(const ReferenceProgramConfig& c, double t) {
  auto s = initial_state(c);
  return program_value(c, s, t);
}

TEST(ReferenceProgram, StepSquareRampAndSine) {
  ReferenceProgramConfig c;
  c.kind = ProgramKind::step;
  c.offset = 20.0;
  c.amplitude = 10.0;
  c.start_s = 5.0;
  EXPECT_DOUBLE_EQ(at(c, 4.99), 20.0);
  EXPECT_DOUBLE_EQ(at(c, 5.0), 30.0);
  c.kind = ProgramKind::square;
  c.period_s = 100.0;
  EXPECT_DOUBLE_EQ(at(c, 5.0 + 49.0), 30.0);  // first half high
  EXPECT_DOUBLE_EQ(at(c, 5.0 + 51.0), 10.0);  // second half low
  c.kind = ProgramKind::ramp;
  EXPECT_DOUBLE_EQ(at(c, 5.0 + 25.0), 22.5);
  EXPECT_DOUBLE_EQ(at(c, 500.0), 30.0);  // held after one period
  c.kind = ProgramKind::sine;
  EXPECT_NEAR(at(c, 5.0 + 25.0), 30.0, 1e-12);  // quarter period: peak
}

TEST(ReferenceProgram, StaircaseHoldsItsLastLevel) {
  ReferenceProgramConfig c;
  c.kind = ProgramKind::staircase;
  c.period_s = 2.0;
  c.levels = {100.0, 200.0, 300.0};
  c.n_levels = 3;
  EXPECT_DOUBLE_EQ(at(c, 1.9), 100.0);
  EXPECT_DOUBLE_EQ(at(c, 2.0), 200.0);
  EXPECT_DOUBLE_EQ(at(c, 99.0), 300.0);
}

TEST(ReferenceProgram, PrbsIsTwoLevelAndHeldPerBit) {
  ReferenceProgramConfig c;
  c.kind = ProgramKind::prbs;
  c.amplitude = 1.0;
  c.hold_s = 0.5;
  auto s = initial_state(c);
  int changes = 0, highs = 0;
  double prev = program_value(c, s, 0.0);
  for (int k = 1; k < 20000; ++k) {
    const double t = 0.05 * k;
    const double v = program_value(c, s, t);
    ASSERT_TRUE(v == 1.0 || v == -1.0);
    if (v != prev) {
      ++changes;
      // Levels only change on bit boundaries (multiples of 0.5 s).
      EXPECT_NEAR(std::fmod(t + 1e-9, 0.5), 0.0, 1e-6) << t;
    }
    highs += v > 0;
    prev = v;
  }
  // 2000 bits of a maximal-length sequence: about half change, half are high.
  EXPECT_NEAR(changes, 1000, 100);
  EXPECT_NEAR(highs, 10000, 1000);
}

TEST(ReferenceProgram, ChirpInstantaneousFrequencySweeps) {
  ReferenceProgramConfig c;
  c.kind = ProgramKind::chirp;
  c.f0_hz = 1.0;
  c.f1_hz = 3.0;
  c.period_s = 10.0;
  // Phase 2 pi (f0 t + (f1 - f0) t^2 / (2 T)): at t = T the value is sin(2 pi 20) = 0.
  EXPECT_NEAR(at(c, 10.0), 0.0, 1e-9);
  EXPECT_NEAR(at(c, 0.25), std::sin(2 * std::numbers::pi * (0.25 + 2.0 * 0.0625 / 20.0)), 1e-12);
}

TEST(ReferenceProgram, PropellerLawFollowsSpeedSquared) {
  ReferenceProgramConfig c;
  c.kind = ProgramKind::propeller;
  c.propeller_k = 1e-3;  // Nm / rpm^2: 1550 rpm -> 2402.5 Nm
  auto s = initial_state(c);
  EXPECT_NEAR(program_value(c, s, 0.0, 1550.0), 2402.5, 1e-9);
}

TEST(ReferenceProgram, ValidationAndNames) {
  ReferenceProgramConfig c;
  c.kind = ProgramKind::staircase;
  EXPECT_THROW(c.validate(), std::invalid_argument);  // no levels
  c.kind = ProgramKind::square;
  c.period_s = 0.0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  EXPECT_EQ(program_kind_from_string("chirp"), ProgramKind::chirp);
  EXPECT_THROW(program_kind_from_string("triangle"), std::invalid_argument);
}

}  // namespace
}  // namespace cmracd::control
