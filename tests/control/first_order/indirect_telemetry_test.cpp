// telemetry.indirect (controller_io.hpp IndirectStep) on every law update of
// the robust CMRAC-1: taken, or skipped with its reason; not_due between law
// updates and for MRAC. An estimate with an unstable fitted pole never reaches
// the certainty-equivalence step (skipped_outside).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>

#include "tests/control/first_order/first_order_configs.hpp"

namespace cmracd::test {
namespace {

using control::IndirectStep;

std::array<std::uint64_t, control::kIndirectStepKinds> count_run(const control::CmracFirstOrder<true>& ctrl,
                                                                 std::uint64_t n) {
  auto s = ctrl.initial_state(20.0);
  auto plant = heater();
  LoopSignals sig;
  sig.reference = [](std::uint64_t t) { return square(t, 800, 30.0, 40.0); };
  std::array<std::uint64_t, control::kIndirectStepKinds> k{};
  run_loop(ctrl, s, plant, heater_output_chain(), sig, n, [&](const LoopSample&, const auto& st) {
    ++k[static_cast<std::size_t>(st.telemetry.indirect)];
    // kIndirectSkipped exactly when a due step was skipped.
    const bool skipped = st.telemetry.indirect != IndirectStep::taken && st.telemetry.indirect != IndirectStep::not_due;
    EXPECT_EQ(skipped, (st.telemetry.flags & control::kIndirectSkipped) != 0);
  });
  return k;
}

TEST(FirstOrderIndirectTelemetry, WarmupThenTakenOnEveryLawUpdate) {
  auto c = heater_cmrac<true>(IdentifierKind::rls);
  c.law.law_period_ticks = 10;
  const control::CmracFirstOrder<true> ctrl(c);
  const auto k = count_run(ctrl, 20000);
  for (int i = 0; i < control::kIndirectStepKinds; ++i)
    std::printf("[first-order] indirect %s: %llu\n", control::to_string(static_cast<IndirectStep>(i)),
                static_cast<unsigned long long>(k[static_cast<std::size_t>(i)]));
  // One law update per 10 ticks: 1999 (the first tick has no previous one).
  std::uint64_t due = 0;
  for (int i = 1; i < control::kIndirectStepKinds; ++i) due += k[static_cast<std::size_t>(i)];
  EXPECT_EQ(due, 1999u);
  EXPECT_EQ(k[static_cast<std::size_t>(IndirectStep::skipped_warmup)], 1u);  // updates 10 < 20 at the first block end
  EXPECT_GT(k[static_cast<std::size_t>(IndirectStep::taken)], 1900u);
}

TEST(FirstOrderIndirectTelemetry, UnstableFittedPoleIsSkippedOutside) {
  // The identifier starts at an unstable pole (-a^ = 1.05) with a tight prior
  // on it (P0 small), so it stays unstable for a while: no step may be taken then.
  auto c = heater_cmrac<true>(IdentifierKind::rls);
  c.identifier.rls.theta0(0) = 1.05;
  c.identifier.rls.p0(0, 0) = 1e-12;
  c.indirect_warmup_updates = 0;
  const control::CmracFirstOrder<true> ctrl(c);
  auto s = ctrl.initial_state(20.0);
  auto plant = heater();
  LoopSignals sig;
  sig.reference = [](std::uint64_t t) { return square(t, 800, 30.0, 40.0); };
  std::uint64_t unstable_ticks = 0, taken_while_unstable = 0, outside = 0;
  run_loop(ctrl, s, plant, heater_output_chain(), sig, 400, [&](const LoopSample&, const auto& st) {
    const bool unstable = std::fabs(ctrl.identifier().theta(st.identifier)(0)) >= 1.0;
    if (unstable) ++unstable_ticks;
    if (unstable && st.telemetry.indirect == IndirectStep::taken) ++taken_while_unstable;
    if (st.telemetry.indirect == IndirectStep::skipped_outside) ++outside;
  });
  std::printf("[first-order] unstable fitted pole: %llu ticks, %llu skipped_outside, %llu taken\n",
              static_cast<unsigned long long>(unstable_ticks), static_cast<unsigned long long>(outside),
              static_cast<unsigned long long>(taken_while_unstable));
  EXPECT_GT(unstable_ticks, 300u);
  EXPECT_EQ(taken_while_unstable, 0u);
  EXPECT_GE(outside, unstable_ticks - 1);  // every due tick while unstable (the first tick is not due)
}

TEST(FirstOrderIndirectTelemetry, MracNeverSetsIt) {
  const control::MracFirstOrder<true> ctrl(heater_law<true>());
  auto s = ctrl.initial_state(20.0);
  auto plant = heater();
  LoopSignals sig;
  sig.reference = [](std::uint64_t t) { return square(t, 800, 30.0, 40.0); };
  run_loop(ctrl, s, plant, heater_output_chain(), sig, 100,
           [&](const LoopSample&, const auto& st) { EXPECT_EQ(st.telemetry.indirect, IndirectStep::not_due); });
}

}  // namespace
}  // namespace cmracd::test
