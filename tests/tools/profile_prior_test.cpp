// The water-brake profiles' identifier prior is what `cmracd-ident
// --profile-prior` prints from the shipped data: each profile names the
// command in a comment ("#   cmracd-ident --profile-prior ..."), this test
// runs that command's computation and compares it with the profile's
// controller.identifier theta0 and p0.matrix (read with yaml-cpp; that the
// daemon loads them is the e2e tests' part). So the profiles, the recorded
// data and the tool cannot drift apart. Also: the prior's floor does what
// docs/identification.md says, the estimate is near the sim's model (the
// truth, which only a test may read), and bad input fails with a message
// naming the rule.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "tools/ident_demo/csv_series.hpp"
#include "tools/ident_demo/demo_options.hpp"
#include "tools/ident_demo/profile_prior.hpp"

namespace cmracd::tools {
namespace {

const std::string kRoot = CMRACD_SOURCE_DIR;

// The arguments of the "#   cmracd-ident --profile-prior" comment line.
std::vector<std::string> command_in(const std::string& profile) {
  std::ifstream in(profile);
  std::string line;
  const std::string marker = "#   cmracd-ident --profile-prior";
  while (std::getline(in, line)) {
    const auto at = line.find(marker);
    if (at == std::string::npos) continue;
    std::istringstream words(line.substr(at + std::string("#   cmracd-ident").size()));
    std::vector<std::string> args;
    for (std::string w; words >> w;) args.push_back(w);
    return args;
  }
  ADD_FAILURE() << profile << ": no '" << marker << "' comment naming the command that produced the prior";
  return {};
}

ProfilePrior run(const DemoOptions& o) {
  const CsvSeries s = read_csv_series(kRoot + "/" + o.input, o.columns);
  return identify_profile_prior(s.t, s.u, s.y, o.prior);
}

class ShippedProfile : public ::testing::TestWithParam<const char*> {};

TEST_P(ShippedProfile, PriorIsWhatTheCommandPrintsFromTheShippedData) {
  const std::string file = kRoot + "/config/profiles/" + GetParam();
  const std::vector<std::string> args = command_in(file);
  ASSERT_FALSE(args.empty());
  const DemoOptions o = parse_demo_options(args);
  ASSERT_TRUE(o.profile_prior);
  const ProfilePrior p = run(o);

  const YAML::Node controller = YAML::LoadFile(file)["controller"];
  ASSERT_EQ(controller["type"].as<std::string>(), "cmrac");
  ASSERT_EQ(controller["order"].as<int>(), 2);
  ASSERT_EQ(controller["form"].as<std::string>(), "robust");
  const YAML::Node id = controller["identifier"];
  ASSERT_EQ(id["kind"].as<std::string>(), "rls");
  // The scaling the prior was computed for is the profile's; the regression is
  // the record's finest (--decimation 1): the identifier's block means fit the
  // same 1-ms ARX, and a coarser batch smears the fast pole (docs/identification.md).
  const YAML::Node scaling = controller["scaling"];
  EXPECT_EQ(o.prior.scaling.output_min, scaling["output_min"].as<double>());
  EXPECT_EQ(o.prior.scaling.output_max, scaling["output_max"].as<double>());
  EXPECT_EQ(o.prior.scaling.input_min, scaling["input_min"].as<double>());
  EXPECT_EQ(o.prior.scaling.input_max, scaling["input_max"].as<double>());
  EXPECT_EQ(o.prior.decimation, 1);
  EXPECT_GE(controller["robust"]["adaptation_period_ticks"].as<int>(), 1);
  const std::vector<double> theta0 = id["theta0"].as<std::vector<double>>();
  const std::vector<double> matrix = id["p0"]["matrix"].as<std::vector<double>>();
  ASSERT_EQ(theta0.size(), 4u);
  ASSERT_EQ(matrix.size(), 16u);
  const auto p0 = [&](int r, int c) { return matrix[static_cast<std::size_t>(4 * r + c)]; };
  // Printed with 10 significant digits: equal to 1e-9 relative (P0's entries
  // relative to sqrt(P_ii P_jj), the scale of its row and column).
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(theta0[static_cast<std::size_t>(i)], p.theta0(i), 1e-9 * std::fabs(p.theta0(i))) << "theta0[" << i << "]";
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      EXPECT_NEAR(p0(r, c), p.p0(r, c), 1e-9 * std::sqrt(p.p0(r, r) * p.p0(c, c))) << "p0(" << r << ", " << c << ")";
}

INSTANTIATE_TEST_SUITE_P(WaterBrake, ShippedProfile,
                         ::testing::Values("water_brake_sim.yaml", "water_brake_sim_gain_change.yaml",
                                           "water_brake.yaml"));

// The floor's promise (docs/identification.md): the prior lets each pole move
// by pole_sigma (1 sd) and the gain by gain_sigma_rel, whatever the data say.
TEST(tools_profile_prior, FloorLetsPolesAndGainMove) {
  const DemoOptions o = parse_demo_options(command_in(kRoot + "/config/profiles/water_brake_sim.yaml"));
  const ProfilePrior p = run(o);
  const Eigen::Matrix4d c = p.p0 * (p.equation_noise_sigma * p.equation_noise_sigma);  // the prior covariance
  // dp1/dx for z^2 - x1 z - x2: p1 (p1 - p2)^-1 [p1, 1], 0 on B.
  const auto pole_sd = [&](double pa, double pb) {
    const Eigen::Vector4d g(pa / (pa - pb), 1.0 / (pa - pb), 0.0, 0.0);
    return std::sqrt(g.dot(c * g));
  };
  std::cout << "[ prior ] pole sd " << pole_sd(p.pole1, p.pole2) << ", " << pole_sd(p.pole2, p.pole1)
            << "; relative gain sd " << std::sqrt(c(2, 2)) / std::fabs(p.theta0(2)) << "\n";
  EXPECT_GE(pole_sd(p.pole1, p.pole2), o.prior.pole_sigma);
  EXPECT_GE(pole_sd(p.pole2, p.pole1), o.prior.pole_sigma);
  EXPECT_GE(std::sqrt(c(2, 2)) / std::fabs(p.theta0(2)), o.prior.gain_sigma_rel);
  EXPECT_GE(std::sqrt(c(3, 3)) / std::fabs(p.theta0(3)), o.prior.gain_sigma_rel);
}

// The shipped record, seen through the identifier's block means, gives the
// sim's plant (hal/sim/bench_presets.cpp, seed §3.1.4, per unit B / 500) up
// to what 20-tick means cannot resolve: a test may read the truth, the tool
// does not. Measured: poles 0.998005 (true 0.997990), 0.7296 (0.7000); DC gain
// 1.01612 (1.01667).
TEST(tools_profile_prior, ShippedRunGivesNearTheSimModel) {
  const DemoOptions o = parse_demo_options(command_in(kRoot + "/config/profiles/water_brake_sim.yaml"));
  const ProfilePrior p = run(o);
  const double true_dc = (1.597 - 1.292) / 500.0 / (1.0 - 1.699 + 0.6996);
  const double true_p1 = 0.5 * (1.699 + std::sqrt(1.699 * 1.699 - 4 * 0.6996));
  const double true_p2 = 1.699 - true_p1;
  std::cout << "[ prior ] theta0 " << p.theta0.transpose() << "; poles " << p.pole1 << ", " << p.pole2
            << " (true " << true_p1 << ", " << true_p2 << "); DC gain " << p.dc_gain << " (true " << true_dc
            << "); residual " << p.residual_sigma << "\n";
  // The dominant pole within 1e-4 (its time constant within 5 %), the fast
  // one within 5 %, the DC gain within 1 % (A(1) = 6e-4 makes it the
  // sensitive number): a record or fit that moved more would start the loop
  // somewhere else than the tracking figures in docs/identification.md.
  EXPECT_NEAR(p.pole1, true_p1, 1e-4);
  EXPECT_NEAR(p.pole2, true_p2, 0.05 * true_p2);
  EXPECT_NEAR(p.dc_gain, true_dc, 0.01 * true_dc);
}

TEST(tools_profile_prior, NonExcitingDataIsRefused) {
  std::vector<double> t, u, y;
  for (int i = 0; i < 2000; ++i) {
    t.push_back(1e-3 * i);
    u.push_back(5.0);      // constant valve command: B's two columns are equal
    y.push_back(2540.0);
  }
  PriorOptions o;
  o.scaling = {0.0, 5000.0, 0.0, 10.0};
  o.decimation = 20;
  try {
    identify_profile_prior(t, u, y, o);
    FAIL() << "constant data accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("does not excite"), std::string::npos) << e.what();
  }
}

TEST(tools_profile_prior, RangeNotFromZeroIsRefused) {
  std::vector<double> t{0.0}, u{1.0}, y{1.0};
  PriorOptions o;
  o.scaling = {1000.0, 5000.0, 0.0, 10.0};
  try {
    identify_profile_prior(t, u, y, o);
    FAIL() << "output range from 1000 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("must start at 0"), std::string::npos) << e.what();
  }
}

TEST(tools_profile_prior, TooShortIsRefused) {
  std::vector<double> t, u, y;
  for (int i = 0; i < 100; ++i) {
    t.push_back(1e-3 * i);
    u.push_back(i % 3 == 0 ? 4.0 : 6.0);
    y.push_back(100.0 * i);
  }
  PriorOptions o;
  o.scaling = {0.0, 5000.0, 0.0, 10.0};
  o.decimation = 20;
  try {
    identify_profile_prior(t, u, y, o);
    FAIL() << "4 blocks accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("too few samples"), std::string::npos) << e.what();
  }
}

TEST(tools_profile_prior, ArgumentsAreChecked) {
  const auto message = [](const std::vector<std::string>& args) {
    try {
      parse_demo_options(args);
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message({"--profile-prior", "run.csv"}).find("needs --output-range and --input-range"), std::string::npos);
  EXPECT_NE(message({"--profile-prior", "--output-range", "5000", "--input-range", "0,10", "run.csv"})
                .find("--output-range expects MIN,MAX"),
            std::string::npos);
  EXPECT_NE(message({"--profile-prior", "--output-range", "0,5000", "--input-range", "10,0", "run.csv"})
                .find("needs MIN < MAX"),
            std::string::npos);
  EXPECT_NE(message({"--profile-prior", "--output-range", "0,5000", "--input-range", "0,10", "--na", "1", "run.csv"})
                .find("na=2, nb=2, nk=1"),
            std::string::npos);
  EXPECT_NE(message({"--pole-sigma", "-1", "run.csv"}).find("--pole-sigma must be >= 0"), std::string::npos);
  EXPECT_NE(message({"--decimation", "0", "run.csv"}).find("--decimation must be in"), std::string::npos);
}

}  // namespace
}  // namespace cmracd::tools
