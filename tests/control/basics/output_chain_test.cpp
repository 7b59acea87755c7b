#include "control/common/output_chain.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "control/common/prefilter.hpp"

namespace cmracd::control {
namespace {

OutputChainConfig chain() {
  OutputChainConfig c;
  c.u_min = 0.0;
  c.u_max = 5.0;
  c.rate_limit_per_s = 2.0;  // 0.5 per tick at 0.25 s
  c.period_s = 0.25;
  return c;
}

TEST(OutputChain, SaturatesAndRateLimits) {
  const auto c = chain();
  OutputChainState s{1.0};
  auto o = condition(c, s, 1.2);  // within both limits
  EXPECT_DOUBLE_EQ(o.u, 1.2);
  EXPECT_FALSE(o.limited());
  o = condition(c, s, 4.0);  // rate: at most +0.5 per tick
  EXPECT_DOUBLE_EQ(o.u, 1.7);
  EXPECT_TRUE(o.rate_limited);
  EXPECT_FALSE(o.saturated);
  s.u_prev = 4.9;
  o = condition(c, s, 5.3);  // rate allows 5.3, saturation clips to 5
  EXPECT_DOUBLE_EQ(o.u, 5.0);
  EXPECT_TRUE(o.saturated);
  EXPECT_DOUBLE_EQ(s.u_prev, 5.0);
}

TEST(OutputChain, NonFiniteCommandHoldsLastValue) {
  const auto c = chain();
  OutputChainState s{2.0};
  const auto o = condition(c, s, std::nan(""));
  EXPECT_DOUBLE_EQ(o.u, 2.0);
  EXPECT_TRUE(o.saturated);
}

TEST(OutputChain, RejectsBadConfig) {
  auto c = chain();
  c.u_max = c.u_min;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = chain();
  c.rate_limit_per_s = 0.0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

TEST(Prefilter, FirstOrderLagWithUnityGain) {
  const Prefilter f({1.0, 0.25});
  auto s = f.steady_state(0.0);
  const double p = std::exp(-0.25);
  double r = 0.0;
  for (int t = 1; t <= 8; ++t) {
    r = f.step(s, 10.0);
    EXPECT_NEAR(r, 10.0 * (1.0 - std::pow(p, t)), 1e-12);
  }
  const Prefilter off({0.0, 0.25});
  auto so = off.steady_state(0.0);
  EXPECT_DOUBLE_EQ(off.step(so, 10.0), 10.0);
}

}  // namespace
}  // namespace cmracd::control
