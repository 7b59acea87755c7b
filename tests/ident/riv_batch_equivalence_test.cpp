// Recursive IV (ident/riv.hpp, seed eq. 2.72-2.74) against batch IV
// (ident/batch_iv.hpp, eq. 2.71) on the same data and the same instruments.
// With lambda = 1 the recursion computes exactly
//   theta_N = (P0^-1 + sum v phi^T)^-1 (P0^-1 theta0 + sum v y),     (*)
// i.e. the batch solution (sum v phi^T)^-1 sum v y up to the prior's weight.
// Two checks: the recursion against (*) summed in the test (the algebra of
// eq. 2.72-2.74, to rounding), and against the product's batch IV, within the
// bias the prior P0^-1 = I leaves against sum v phi^T ~ N = 5000.
// P0 = I, not a large P0: one IV update from P0 = p I with p large leaves P
// a scaled oblique projector and the next lambda + phi^T P v near zero or
// below, so the guard skips (see ident/riv.hpp); that is a property of the
// recursion, not of the data.
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "ident/batch_iv.hpp"
#include "ident/instrument_builder.hpp"
#include "ident/riv.hpp"
#include "testing/test_signals.hpp"

namespace cmracd::ident {
namespace {

TEST(RivBatchEquivalence, RecursiveIvEqualsBatchIvOnTheSameData) {
  const ArxOrders orders{2, 2, 1};
  const Eigen::Vector4d truth(1.5, -0.7, 1.0, 0.5);  // Söderström & Stoica's classic plant
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const std::size_t n = 5000;
    const std::vector<double> u = test::prbs(n, 3, static_cast<std::uint32_t>(seed));
    const std::vector<double> noise = test::white_noise(n, 1.0, seed + 10);
    const std::vector<double> y = test::simulate_arx(truth, 2, 2, 1, u, {}, noise);
    // Instruments: the noise-free output of an auxiliary model (off the truth) and u.
    const Eigen::Vector4d aux(1.4, -0.6, 1.1, 0.4);
    const std::vector<double> zy = test::simulate_arx(aux, 2, 2, 1, u);
    const BatchIvResult batch = estimate_iv_external(u, y, zy, u, orders);

    RivConfig<4> rc;
    rc.forgetting = Forgetting::none;  // lambda = 1
    rc.p0 = Matrix<4>::Identity();
    rc.guard.trace_max = 1e12;
    const Riv<4> riv(rc);
    const ArxRegressor<2, 2> reg(1);
    InstrumentConfig ic;
    ic.source = InstrumentSource::external;
    const InstrumentBuilder<2, 2> instruments(ic, 1);
    auto s = riv.initial_state();
    auto h = reg.steady_history(0.0, 0.0);
    auto is = instruments.initial_state();
    const auto t0 = static_cast<std::size_t>(batch.first_sample);
    Matrix<4> information = rc.p0.inverse();  // P0^-1 + sum v phi^T
    Vector<4> moment = information * rc.theta0;  // P0^-1 theta0 + sum v y
    for (std::size_t t = 0; t < n; ++t) {
      if (t >= t0) {
        const Vector<4> phi = reg.phi(h);
        const Vector<4> v = instruments.instrument(is);
        ASSERT_EQ(riv.update(s, phi, v, y[t]).status, UpdateStatus::applied) << "t " << t;
        information += v * phi.transpose();
        moment += v * y[t];
      }
      reg.push(h, y[t], u[t]);
      instruments.push(is, y[t], u[t], s.theta, zy[t], u[t]);
    }
    const Vector<4> regularized = information.partialPivLu().solve(moment);
    const double algebra = (s.theta - regularized).norm() / regularized.norm();
    const double diff = (s.theta - batch.theta).norm() / batch.theta.norm();
    std::printf("seed %llu: |RIV - (*)| %.3g, |RIV - batch IV| %.3g (relative; batch IV vs truth %.3g)\n",
                static_cast<unsigned long long>(seed), algebra, diff, (batch.theta - truth).norm() / truth.norm());
    EXPECT_LE(algebra, 1e-9);
    // The prior's pull: |P0^-1 (theta0 - theta)| / lambda_min(sum v phi^T) ~ 1.9 / 5000.
    EXPECT_LE(diff, 1e-3);
    EXPECT_EQ(s.counters.applied, n - t0);
  }
}

}  // namespace
}  // namespace cmracd::ident
