#include "daemon/operator/status_json.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "daemon/supervisor/fault_class.hpp"
#include "tests/daemon/operator/operator_test_support.hpp"

namespace cmracd::daemon::op {
namespace {

using nlohmann::json;
namespace sv = supervisor;

TEST(StatusJson, NamesFaultsParametersAndStateNullsNonFinite) {
  StatusSnapshot s;
  s.tick = 1234;
  s.t_s = 12.34;
  s.state = sv::State::tripped;
  s.active_faults = sv::bit(sv::FaultClass::measurement_rate) | sv::bit(sv::FaultClass::timing_overrun);
  s.latched_faults = sv::bit(sv::FaultClass::operator_estop);
  s.setpoint = 35.0;
  s.setpoint_target = 40.0;
  s.y = std::numeric_limits<double>::quiet_NaN();
  s.u = std::numeric_limits<double>::infinity();
  s.controller = 0;
  s.driving = 2;
  s.n_theta = 3;  // the profile named two: the third keeps its number
  s.theta = {0.5, -1.25, 7.0};
  s.n_estimates = 1;
  s.estimates = {0.9};
  s.timing.period_s = 0.01;
  s.timing.max_latency_ns = 41000;
  s.commands_refused = 2;
  const json j = status_json(s, test::two_controller_service());
  EXPECT_EQ(j["tick"], 1234);
  EXPECT_EQ(j["state"], "TRIPPED");
  EXPECT_EQ(j["active_faults"], json({"measurement_rate", "overrun"}));
  EXPECT_EQ(j["latched_faults"], json({"estop"}));
  EXPECT_EQ(j["setpoint_target"], 40.0);
  EXPECT_TRUE(j["y"].is_null());
  EXPECT_TRUE(j["u"].is_null());
  EXPECT_EQ(j["controller"], "cmrac");
  EXPECT_EQ(j["driving"], "fallback");
  EXPECT_EQ(j["parameters"], json({{"k_r", 0.5}, {"k_y", -1.25}, {"theta[2]", 7.0}}));
  EXPECT_EQ(j["estimates"], json({{"a", 0.9}}));
  EXPECT_EQ(j["timing"]["max_latency_ns"], 41000);
  EXPECT_EQ(j["counters"]["commands_refused"], 2);
  EXPECT_EQ(j["units"]["y"], "Nm");
}

TEST(StatusJson, AControllerIndexOutOfRangeKeepsItsNumbers) {
  StatusSnapshot s;
  s.controller = 7;
  s.n_theta = 1;
  s.theta = {3.0};
  s.n_estimates = 200;  // corrupt: capped at the array size
  const json j = status_json(s, test::two_controller_service());
  EXPECT_EQ(j["controller"], "controller[7]");
  EXPECT_EQ(j["parameters"], json({{"theta[0]", 3.0}}));
  EXPECT_EQ(j["estimates"].size(), static_cast<std::size_t>(control::kMaxTelemetryParameters));
  EXPECT_EQ(j["state"], "INIT");
}

TEST(StatusJson, EveryFaultClassHasItsName) {
  const json all = fault_names(0xffffffffu);
  EXPECT_EQ(all.size(), static_cast<std::size_t>(sv::kFaultClassCount));
  for (const auto& n : all) EXPECT_NE(n, "?");
}

}  // namespace
}  // namespace cmracd::daemon::op
