// The tick path allocates nothing: every controller in every form and with every
// identifier kind, over enough ticks to cross many adaptation blocks, between the
// constructor (which may allocate, e.g. for error messages) and the state copy.
#include <gtest/gtest.h>

#include "control/second_order/cmrac.hpp"
#include "control/second_order/mrac.hpp"
#include "testing/water_brake_configs.hpp"
#include "tests/support/allocation_counter.hpp"

namespace cmracd::control {
namespace {

constexpr int kTicks = 20000;

// A tiny plant in the loop so the signals move (steps of the set-point every 500 ticks).
template <class Controller>
std::uint64_t allocations_over_ticks(const Controller& c) {
  auto s = c.initial_state(1000.0, 1.97, 1000.0);
  double y = 1000.0, y_prev = 1000.0, u_prev = 1.97, u_prev2 = 1.97;
  const test::AllocationScope scope;
  for (int t = 0; t < kTicks; ++t) {
    const double r = (t / 500) % 2 == 0 ? 1000.0 : 2500.0;
    double u = c.step(s, {r, y, u_prev, false, true});
    u = u < 0.0 ? 0.0 : (u > 10.0 ? 10.0 : u);
    const double next = 1.699 * y - 0.6996 * y_prev + 1.597 * u - 1.292 * u_prev2;
    y_prev = y;
    y = next;
    u_prev2 = u;
    u_prev = u;
  }
  return scope.allocations();
}

TEST(SecondOrderAllocation, MracStepsAllocateNothing) {
  for (const int m : {1, 20}) EXPECT_EQ(allocations_over_ticks(MracSecondOrder<false>(test::water_brake_mrac_robust(m))), 0u);
  auto seed = test::water_brake_mrac_robust();
  seed.form = AdaptationForm::seed;
  seed.seed.gamma = 1e-11;
  EXPECT_EQ(allocations_over_ticks(MracSecondOrder<false>(seed)), 0u);
  MracSecondOrderConfig<true> with_offset;
  with_offset.form = AdaptationForm::seed;
  with_offset.reference_model = test::water_brake_reference_model();
  with_offset.seed.gamma = 1e-11;
  EXPECT_EQ(allocations_over_ticks(MracSecondOrder<true>(with_offset)), 0u);
}

TEST(SecondOrderAllocation, CmracStepsAllocateNothing) {
  for (const auto kind : {IdentifierKind::rls, IdentifierKind::riv, IdentifierKind::sl}) {
    for (const int m : {1, 20}) {
      EXPECT_EQ(allocations_over_ticks(CmracSecondOrder<false>(test::water_brake_cmrac_robust(kind, m))), 0u)
          << to_string(kind) << " M = " << m;
    }
    if (kind != IdentifierKind::sl) {
      // As the profiles run it: the change detector on (the C++ default is off).
      auto detecting = test::water_brake_cmrac_robust(kind, 20);
      detecting.identifier.change.enabled = true;
      EXPECT_EQ(allocations_over_ticks(CmracSecondOrder<false>(detecting)), 0u) << to_string(kind) << " detecting";
    }
    auto seed = test::water_brake_cmrac_robust(kind);
    seed.form = AdaptationForm::seed;
    seed.start_at_certainty_equivalence = false;
    seed.seed.gamma = 1e-9;
    seed.seed.gamma_couple = 1e-6;
    EXPECT_EQ(allocations_over_ticks(CmracSecondOrder<false>(seed)), 0u) << to_string(kind) << " seed";
  }
}

}  // namespace
}  // namespace cmracd::control
