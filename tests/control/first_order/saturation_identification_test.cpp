// Identification goes on while the actuator saturates (issue 10): the
// identifier is told the applied u, so a saturated run still moves (and
// improves) the estimates; only the direct step freezes (kFrozenSaturation).
// The heater with a set-point it cannot reach (60 degC > 50 degC at 5 V):
// the command sits at 5 V from the start and y rises from the ambient.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tests/control/first_order/first_order_configs.hpp"

namespace cmracd::test {
namespace {

TEST(FirstOrderSaturation, IdentificationContinuesWhileTheDirectStepFreezes) {
  for (const IdentifierKind kind : {IdentifierKind::rls, IdentifierKind::riv}) {
    auto c = heater_cmrac<true>(kind);
    const control::CmracFirstOrder<true> ctrl(c);
    auto s = ctrl.initial_state(20.0);
    auto plant = heater();
    const auto est0 = ctrl.estimates(s);
    LoopSignals sig;
    sig.reference = [](std::uint64_t) { return 60.0; };
    std::uint64_t limited = 0, frozen = 0, updates_while_limited = 0;
    std::uint64_t updates_before = 0;
    run_loop(ctrl, s, plant, heater_output_chain(), sig, 2000, [&](const LoopSample& x, const auto& st) {
      limited += x.limited ? 1 : 0;
      if (st.telemetry.flags & control::kFrozenSaturation) ++frozen;
      if (st.identifier_updates > updates_before && x.t > 0) ++updates_while_limited;
      updates_before = st.identifier_updates;
    });
    const auto est = ctrl.estimates(s);
    const double pole_err0 = std::fabs(est0(0) - 0.991701), pole_err = std::fabs(est(0) - 0.991701);
    std::printf("[first-order] saturated 2000 ticks, CMRAC-%s: limited %llu, direct step frozen %llu, identifier "
                "updates %llu; pole estimate %.5f -> %.5f (true 0.99170)\n",
                control::to_string(kind), static_cast<unsigned long long>(limited),
                static_cast<unsigned long long>(frozen), static_cast<unsigned long long>(updates_while_limited),
                est0(0), est(0));
    EXPECT_GT(limited, 1900u);                      // the loop was saturated nearly throughout
    EXPECT_GT(frozen, 1900u);                       // and the direct step held
    EXPECT_GT(updates_while_limited, 1900u);        // while the identifier updated every tick
    EXPECT_LT(pole_err, 0.1 * pole_err0);           // and learned: the step response fixes the pole
  }
}

TEST(FirstOrderSaturation, MracFreezesOnlyItsOwnStep) {
  // MRAC has no identifier: while limited its parameters stay exactly put.
  const control::MracFirstOrder<true> ctrl(heater_law<true>());
  auto s = ctrl.initial_state(20.0);
  auto plant = heater();
  LoopSignals sig;
  sig.reference = [](std::uint64_t) { return 60.0; };
  const auto p0 = ctrl.parameters(s);
  std::uint64_t limited = 0;
  run_loop(ctrl, s, plant, heater_output_chain(), sig, 2000,
           [&](const LoopSample& x, const auto&) { limited += x.limited ? 1 : 0; });
  EXPECT_GT(limited, 1900u);
  // u = 0.1 V/degC * 60 degC = 6 V is limited from the first tick on: every
  // update is frozen, and leakage does not act while frozen.
  EXPECT_EQ((ctrl.parameters(s) - p0).cwiseAbs().maxCoeff(), 0.0);
}

}  // namespace
}  // namespace cmracd::test
