// Saved and restored adaptation (issue 12, item 6): every law's adapted vector
// (control/law_snapshot.hpp) survives export -> import bit for bit, and a slot
// warm-started from it steps exactly as the original does after resume(); a
// bad vector is refused whole; the file (daemon/adaptation_store.hpp) round-trips
// bit-exactly, is written atomically, and every corrupt or foreign file is
// reported and ignored; the tick path still allocates nothing.
#include "daemon/adaptation_store.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "control/law_snapshot.hpp"
#include "daemon/controller_slot.hpp"
#include "testing/water_brake_configs.hpp"
#include "testing/water_brake_plant.hpp"
#include "tests/control/first_order/first_order_configs.hpp"
#include "tests/support/allocation_counter.hpp"

namespace cmracd::daemon {
namespace {

using control::AdaptationForm;
using control::IdentifierKind;

// ---------------------------------------------------------------- closed loops
// First order: a square reference between lo and hi (period 400 ticks), the
// plant of first_order_plants.hpp, the command clipped to [u_min, u_max].
struct FirstOrderLoop {
  test::FirstOrderPlantSim plant;
  double lo, hi, u_min, u_max;
  double u_prev = 0.0;
  bool limited_prev = false;
  std::uint64_t t = 0;

  double r() const { return test::square(t, 400, lo, hi); }
  double y() const { return plant.y; }
  double tick(ControllerSlot& slot) {
    const double u = slot.step({r(), plant.y, u_prev, limited_prev, true});
    const double ua = std::clamp(u, u_min, u_max);
    limited_prev = ua != u;
    plant.step(ua);
    u_prev = ua;
    ++t;
    return u;
  }
};

FirstOrderLoop heater_loop() { return {test::heater(), 25.0, 45.0, 0.0, 5.0, 0.0, false, 0}; }
FirstOrderLoop literature_loop() { return {test::literature_plant(), -1.0, 1.0, -1e9, 1e9, 0.0, false, 0}; }

// Second order: the seed's water brake at 1 ms, set-points 1500 / 3000 Nm every 1000 ticks.
struct WaterBrakeLoop {
  WaterBrakeLoop() : plant(test::WaterBrakeOptions{}) {
    u_prev = 1500.0 / test::seed_water_brake_nm_per_v().dc_gain();
    plant.reset_steady(u_prev);
  }
  test::WaterBrakePlant plant;
  double u_prev = 0.0;
  bool limited_prev = false;
  std::uint64_t t = 0;

  double r() const { return (t / 1000) % 2 == 0 ? 3000.0 : 1500.0; }
  double y() const { return plant.y_true(); }
  double tick(ControllerSlot& slot) {
    const double u = slot.step({r(), plant.measure(), u_prev, limited_prev, true});
    const double ua = plant.applicable(u);
    limited_prev = ua != u;
    plant.advance(ua);
    u_prev = ua;
    ++t;
    return u;
  }
};

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

::testing::AssertionResult bits_equal(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return ::testing::AssertionFailure() << "sizes " << a.size() << " vs " << b.size();
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!same_bits(a[i], b[i]))
      return ::testing::AssertionFailure() << "element " << i << ": " << a[i] << " vs " << b[i];
  return ::testing::AssertionSuccess();
}

std::vector<double> exported(const ControllerSlot& s) {
  std::vector<double> v(s.adapted_size());
  s.export_adapted(v.data());
  return v;
}

std::size_t index_of(const std::vector<std::string>& names, const std::string& n) {
  const auto it = std::find(names.begin(), names.end(), n);
  EXPECT_NE(it, names.end()) << n;
  return static_cast<std::size_t>(it - names.begin());
}

// ------------------------------------------------- export / import / warm start
// Run the law, export, import into a fresh state (bit-exact), then: the
// original resumes at the operating point while a new slot warm-started from
// the export resets there; both see the same plant from then on, so their
// commands must agree bit for bit for `after` ticks.
template <class Law, class Loop>
void expect_warm_start_equals_resume(const Law& law, Loop loop, int before, int after) {
  LawSlot<Law> a(law);
  a.reset(loop.y(), loop.u_prev, loop.r());
  const std::vector<double> at_start = exported(a);
  for (int k = 0; k < before; ++k) loop.tick(a);
  const std::vector<double> learned = exported(a);
  ASSERT_EQ(learned.size(), a.adapted_names().size());
  ASSERT_FALSE(bits_equal(learned, at_start)) << "the run adapted nothing: the test would prove nothing";
  for (double v : learned) ASSERT_TRUE(std::isfinite(v));

  // Into a fresh state of the same law: bit for bit.
  auto fresh = law.initial_state(loop.y(), loop.u_prev, loop.r());
  std::string why;
  ASSERT_TRUE(control::import_adapted(law, fresh, learned.data(), learned.size(), &why)) << why;
  std::vector<double> back(learned.size());
  control::export_adapted(law, fresh, back.data());
  EXPECT_TRUE(bits_equal(back, learned));

  Loop loop_b = loop;
  a.resume(loop.y(), loop.u_prev, loop.r());
  LawSlot<Law> b(law);
  ASSERT_TRUE(b.set_warm_start(learned, &why)) << why;
  b.reset(loop_b.y(), loop_b.u_prev, loop_b.r());
  EXPECT_TRUE(bits_equal(exported(b), learned));
  for (int k = 0; k < after; ++k) {
    const double ua = loop.tick(a), ub = loop_b.tick(b);
    ASSERT_TRUE(same_bits(ua, ub)) << "tick " << k << " after the restart: " << ua << " vs " << ub;
  }
  EXPECT_TRUE(bits_equal(exported(b), exported(a)));
  EXPECT_FALSE(bits_equal(exported(a), learned)) << "the law went on adapting after the restart";
}

TEST(LawSnapshot, Mrac1RobustHeater) {
  expect_warm_start_equals_resume(control::MracFirstOrder<true>(test::heater_law<true>()), heater_loop(), 3000, 1500);
}
TEST(LawSnapshot, Mrac1Literature) {
  expect_warm_start_equals_resume(control::MracFirstOrder<false>(test::literature_law()), literature_loop(), 2000, 1000);
}
TEST(LawSnapshot, Cmrac1HeaterEachIdentifier) {
  for (auto kind : {IdentifierKind::rls, IdentifierKind::riv, IdentifierKind::sl}) {
    SCOPED_TRACE(control::to_string(kind));
    expect_warm_start_equals_resume(control::CmracFirstOrder<true>(test::heater_cmrac<true>(kind)), heater_loop(),
                                    3000, 1500);
  }
}
TEST(LawSnapshot, Cmrac1SeedFormAndLiteraturePlant) {
  expect_warm_start_equals_resume(
      control::CmracFirstOrder<true>(test::heater_cmrac<true>(IdentifierKind::rls, AdaptationForm::seed)),
      heater_loop(), 2000, 1000);
  for (auto kind : {IdentifierKind::rls, IdentifierKind::riv, IdentifierKind::sl}) {
    SCOPED_TRACE(control::to_string(kind));
    expect_warm_start_equals_resume(control::CmracFirstOrder<false>(test::literature_cmrac(kind)), literature_loop(),
                                    2000, 1000);
  }
}
TEST(LawSnapshot, Mrac2WaterBrake) {
  expect_warm_start_equals_resume(control::MracSecondOrder<false>(test::water_brake_mrac_robust()), WaterBrakeLoop(),
                                  4000, 2000);
}
TEST(LawSnapshot, Cmrac2WaterBrakeEachIdentifier) {
  for (auto kind : {IdentifierKind::rls, IdentifierKind::riv, IdentifierKind::sl}) {
    SCOPED_TRACE(control::to_string(kind));
    expect_warm_start_equals_resume(control::CmracSecondOrder<false>(test::water_brake_cmrac_robust(kind)),
                                    WaterBrakeLoop(), 4000, 2000);
  }
}

TEST(LawSnapshot, NamesSayWhatEachValueIs) {
  const control::CmracSecondOrder<false> c2(test::water_brake_cmrac_robust(IdentifierKind::riv));
  const auto n = control::adapted_names(c2);
  // theta 4, updates, riv.theta 4, riv.P 16, riv.applied, riv.aux_theta 4, riv.have_aux = 31.
  ASSERT_EQ(n.size(), 31u);
  EXPECT_EQ(n[0], "theta[0]");
  EXPECT_EQ(n[4], "updates");
  EXPECT_EQ(n[5], "riv.theta[0]");
  EXPECT_EQ(n[9], "riv.P[0,0]");
  EXPECT_EQ(n[10], "riv.P[0,1]");
  EXPECT_EQ(n[25], "riv.applied");
  EXPECT_EQ(n[30], "riv.have_aux");
  const control::CmracFirstOrder<true> c1(test::heater_cmrac<true>(IdentifierKind::sl));
  // theta 3, identifier_updates, sl.theta 3, sl.applied = 8.
  EXPECT_EQ(control::adapted_names(c1),
            (std::vector<std::string>{"theta[0]", "theta[1]", "theta[2]", "identifier_updates", "sl.theta[0]",
                                      "sl.theta[1]", "sl.theta[2]", "sl.applied"}));
  EXPECT_EQ(control::adapted_names(control::MracSecondOrder<false>(test::water_brake_mrac_robust())).size(), 6u);
  auto pi_config = control::PiConfig::lambda_tuned(6.0, 30.0, 0.0, 10.0, 0.25);
  pi_config.first = control::FirstOrderReferenceModel::from_time_constant(10.0, 0.25);
  const control::PiController pi(pi_config);
  EXPECT_TRUE(control::adapted_names(pi).empty());
  control::PiState ps = pi.initial_state(0.0, 0.0, 0.0);
  const double one = 1.0;
  std::string why;
  EXPECT_TRUE(control::import_adapted(pi, ps, nullptr, 0, &why));
  EXPECT_FALSE(control::import_adapted(pi, ps, &one, 1, &why));
  EXPECT_EQ(control::law_description(c2), "CMRAC-2 robust riv");
  EXPECT_EQ(control::law_description(c1), "CMRAC-1 robust sl offset");
}

// ---------------------------------------------------------------- rejections
// A refused vector leaves the state exactly as it was: its export and its telemetry.
template <class Law>
void expect_refused(const Law& law, const typename Law::State& s, const std::vector<double>& v,
                    const std::string& reason) {
  auto t = s;
  std::string why;
  EXPECT_FALSE(control::import_adapted(law, t, v.data(), v.size(), &why)) << reason;
  EXPECT_NE(why.find(reason), std::string::npos) << "reason: '" << why << "', expected '" << reason << "'";
  const std::size_t n = control::adapted_names(law).size();
  std::vector<double> before(n), after(n);
  control::export_adapted(law, s, before.data());
  control::export_adapted(law, t, after.data());
  EXPECT_TRUE(bits_equal(before, after));
  EXPECT_EQ(std::memcmp(t.telemetry.theta.data(), s.telemetry.theta.data(), sizeof(double) * t.telemetry.theta.size()),
            0);
  EXPECT_EQ(std::memcmp(t.telemetry.estimates.data(), s.telemetry.estimates.data(),
                        sizeof(double) * t.telemetry.estimates.size()),
            0);
}

template <class Law, class Loop>
std::pair<typename Law::State, std::vector<double>> adapted(const Law& law, Loop loop, int ticks) {
  LawSlot<Law> slot(law);
  slot.reset(loop.y(), loop.u_prev, loop.r());
  for (int k = 0; k < ticks; ++k) loop.tick(slot);
  return {slot.state(), exported(slot)};
}

TEST(LawSnapshotRejects, Cmrac2Rls) {
  const control::CmracSecondOrder<false> law(test::water_brake_cmrac_robust(IdentifierKind::rls));
  const auto names = control::adapted_names(law);
  const auto [s, good] = adapted(law, WaterBrakeLoop(), 3000);
  {
    auto t = s;
    std::string why;
    ASSERT_TRUE(control::import_adapted(law, t, good.data(), good.size(), &why)) << why;  // the control case
  }
  auto v = good;
  v.pop_back();
  expect_refused(law, s, v, "expected 26 adapted values, got 25");
  v = good;
  v.push_back(0.0);
  expect_refused(law, s, v, "got 27");
  v = good;
  v[index_of(names, "rls.theta[2]")] = std::numeric_limits<double>::quiet_NaN();
  expect_refused(law, s, v, "not finite");
  v = good;
  v[index_of(names, "theta[1]")] = std::numeric_limits<double>::infinity();
  expect_refused(law, s, v, "not finite");
  v = good;  // symmetric but indefinite: P[0,0] < 0
  v[index_of(names, "rls.P[0,0]")] = -1e-3;
  expect_refused(law, s, v, "positive definite");
  v = good;
  v[index_of(names, "rls.P[0,1]")] += 1.0;
  expect_refused(law, s, v, "symmetric");
  v = good;  // k in water_brake_box() is [0.05, 20]
  v[index_of(names, "theta[0]")] = 25.0;
  expect_refused(law, s, v, "bounds");
  v = good;
  v[index_of(names, "rls.applied")] = -1.0;
  expect_refused(law, s, v, "count");
  v = good;
  v[index_of(names, "updates")] = 2.5;
  expect_refused(law, s, v, "count");
  v = good;  // trace beyond the guard's 1e9
  for (int i = 0; i < 4; ++i) v[index_of(names, "rls.P[" + std::to_string(i) + "," + std::to_string(i) + "]")] = 1e9;
  expect_refused(law, s, v, "trace");
}

TEST(LawSnapshotRejects, Cmrac2RivAuxiliaryModelAndCovariance) {
  auto c = test::water_brake_cmrac_robust(IdentifierKind::riv);
  const control::CmracSecondOrder<false> law(c);
  const auto names = control::adapted_names(law);
  const auto [s, good] = adapted(law, WaterBrakeLoop(), 2000);
  auto v = good;
  v[index_of(names, "riv.have_aux")] = 0.5;
  expect_refused(law, s, v, "have_aux");
  v = good;  // an unstable auxiliary model: A(q) = 1 - 3 q^-1 + ...
  v[index_of(names, "riv.have_aux")] = 1.0;
  v[index_of(names, "riv.aux_theta[0]")] = 3.0;
  expect_refused(law, s, v, "stable");
  v = good;
  v[index_of(names, "riv.P[0,0]")] = 2e9;
  expect_refused(law, s, v, "trace");
}

TEST(LawSnapshotRejects, FirstOrderBoundsAndCounts) {
  const control::CmracFirstOrder<true> law(test::heater_cmrac<true>(IdentifierKind::rls));
  const auto names = control::adapted_names(law);
  const auto [s, good] = adapted(law, heater_loop(), 2000);
  auto v = good;
  // theta is per unit here; heater_law's box is |theta| <= 5 in degC-per-V units.
  v[index_of(names, "theta[0]")] = 1e6;
  expect_refused(law, s, v, "bounds");
  v = good;  // k must stay > 1e-3
  v[index_of(names, "theta[1]")] = -1.0;
  expect_refused(law, s, v, "bounds");
  v = good;
  v[index_of(names, "identifier_updates")] = 1e300;
  expect_refused(law, s, v, "count");

  const control::MracFirstOrder<true> mrac(test::heater_law<true>());
  const auto [ms, mgood] = adapted(mrac, heater_loop(), 1000);
  auto mv = mgood;
  mv[0] = -1e6;
  expect_refused(mrac, ms, mv, "bounds");

  const control::MracSecondOrder<false> m2(test::water_brake_mrac_robust());
  const auto m2names = control::adapted_names(m2);
  const auto [m2s, m2good] = adapted(m2, WaterBrakeLoop(), 2000);
  auto m2v = m2good;
  m2v[index_of(m2names, "rho")] = 100.0;  // rho_max = 4
  expect_refused(m2, m2s, m2v, "rho");
  m2v = m2good;
  m2v[index_of(m2names, "rho")] = -0.5;  // the wrong sign
  expect_refused(m2, m2s, m2v, "rho");
}

// ---------------------------------------------------------------- the slot
TEST(SlotWarmStart, EveryResetAppliesItUntilCleared) {
  const control::CmracFirstOrder<true> law(test::heater_cmrac<true>(IdentifierKind::riv));
  LawSlot<control::CmracFirstOrder<true>> a(law);
  FirstOrderLoop loop = heater_loop();
  a.reset(loop.y(), 0.0, loop.r());
  const auto cold = exported(a);
  for (int k = 0; k < 2000; ++k) loop.tick(a);
  const auto learned = exported(a);

  auto slot = make_slot(law);
  EXPECT_FALSE(slot->has_warm_start());
  EXPECT_EQ(slot->law_description(), "CMRAC-1 robust riv offset");
  const auto before = exported(*slot);
  std::string why;
  ASSERT_TRUE(slot->set_warm_start(learned, &why)) << why;
  EXPECT_TRUE(slot->has_warm_start());
  EXPECT_TRUE(bits_equal(exported(*slot), before)) << "set_warm_start() must not touch the running state";
  slot->reset(loop.y(), 0.0, loop.r());
  EXPECT_TRUE(bits_equal(exported(*slot), learned));
  for (int k = 0; k < 500; ++k) loop.tick(*slot);
  slot->reset(loop.y(), 0.0, loop.r());  // again: the warm start, not what the run learned since
  EXPECT_TRUE(bits_equal(exported(*slot), learned));

  // A refused vector leaves the slot's warm start as it was.
  auto bad = learned;
  bad[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(slot->set_warm_start(bad, &why));
  EXPECT_FALSE(why.empty());
  EXPECT_FALSE(slot->set_warm_start({1.0, 2.0}, &why));
  EXPECT_TRUE(slot->has_warm_start());
  slot->reset(loop.y(), 0.0, loop.r());
  EXPECT_TRUE(bits_equal(exported(*slot), learned));

  slot->clear_warm_start();  // ResetAdaptation: the profile's initial parameters
  EXPECT_FALSE(slot->has_warm_start());
  slot->reset(loop.y(), 0.0, loop.r());
  EXPECT_TRUE(bits_equal(exported(*slot), cold));
}

// reset(), resume(), step() and export_adapted() allocate nothing, with a warm start set.
template <class Law, class Loop>
void expect_allocation_free(const Law& law, Loop loop) {
  auto slot = make_slot(law);
  for (int k = 0; k < 1500; ++k) loop.tick(*slot);
  std::vector<double> buf(slot->adapted_size());
  slot->export_adapted(buf.data());
  std::string why;
  ASSERT_TRUE(slot->set_warm_start(buf, &why)) << why;
  const test::AllocationScope scope;
  slot->reset(loop.y(), loop.u_prev, loop.r());
  for (int k = 0; k < 1500; ++k) loop.tick(*slot);
  slot->resume(loop.y(), loop.u_prev, loop.r());
  for (int k = 0; k < 500; ++k) loop.tick(*slot);
  slot->export_adapted(buf.data());
  slot->reset(loop.y(), loop.u_prev, loop.r());
  EXPECT_EQ(scope.allocations(), 0u);
}

TEST(SlotWarmStart, TickPathAllocatesNothing) {
  expect_allocation_free(control::CmracSecondOrder<false>(test::water_brake_cmrac_robust(IdentifierKind::riv)),
                         WaterBrakeLoop());
  expect_allocation_free(control::CmracSecondOrder<false>(test::water_brake_cmrac_robust(IdentifierKind::rls)),
                         WaterBrakeLoop());
  expect_allocation_free(control::MracSecondOrder<false>(test::water_brake_mrac_robust()), WaterBrakeLoop());
  expect_allocation_free(control::CmracFirstOrder<true>(test::heater_cmrac<true>(IdentifierKind::rls)), heater_loop());
  expect_allocation_free(control::MracFirstOrder<true>(test::heater_law<true>()), heater_loop());
}

TEST(SlotWarmStart, AllocationCounterSeesAnAllocation) {  // the proof above can fail
  const test::AllocationScope scope;
  std::vector<double> v(3);
  EXPECT_GT(scope.allocations(), 0u);
  EXPECT_EQ(v.size(), 3u);
}

// ---------------------------------------------------------------- the file
class AdaptationFile : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/cmracd-adaptation-XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    path_ = dir_ + "/adaptation.json";
  }
  void TearDown() override {
    ::chmod(dir_.c_str(), 0700);
    std::filesystem::remove_all(dir_);
  }
  static AdaptationRecord record() {
    AdaptationRecord r;
    r.profile = "heater-cmrac";
    r.fingerprint = fingerprint("controller: cmrac\nperiod_s: 0.25\n");
    r.law = "CMRAC-1 robust rls offset";
    r.saved_at_tick = 123456789012ull;
    r.names = {"theta[0]", "theta[1]", "a", "b", "c", "d", "e", "f", "g", "h"};
    // Values whose text form is not obvious: the round trip must still be exact.
    r.values = {1.0 / 3.0, -0.0, 5e-324, 2.2250738585072014e-308, 1e300, -1.7976931348623157e308,
                0.1, 3.141592653589793, 20.0, std::nextafter(1.0, 2.0)};
    return r;
  }
  std::string read() const {
    std::ifstream f(path_, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  }
  void write(const std::string& text, const std::string& p = "") const {
    std::ofstream f(p.empty() ? path_ : p, std::ios::binary | std::ios::trunc);
    f << text;
  }
  AdaptationLoad load() const { return load_adaptation(path_, record().fingerprint, record().names); }
  void expect_ignored(const std::string& reason) const {
    AdaptationLoad l;
    EXPECT_NO_THROW(l = load());
    EXPECT_EQ(l.status, AdaptationStatus::ignored) << to_string(l.status) << ": " << l.message;
    EXPECT_TRUE(l.values.empty());
    EXPECT_NE(l.message.find(path_), std::string::npos) << l.message;
    EXPECT_NE(l.message.find(reason), std::string::npos) << "message '" << l.message << "', expected '" << reason << "'";
  }
  std::string dir_, path_;
};

TEST_F(AdaptationFile, RoundTripIsBitExact) {
  ASSERT_EQ(save_adaptation(path_, record()), "");
  EXPECT_FALSE(std::filesystem::exists(path_ + ".tmp"));
  const AdaptationLoad l = load();
  ASSERT_EQ(l.status, AdaptationStatus::restored) << l.message;
  EXPECT_TRUE(bits_equal(l.values, record().values));
  EXPECT_EQ(l.saved_at_tick, 123456789012ull);
  EXPECT_EQ(l.law, "CMRAC-1 robust rls offset");
  EXPECT_NE(l.message.find(path_), std::string::npos);
  const std::string text = read();
  EXPECT_NE(text.find("\"format\": \"cmracd-adaptation\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"profile\": \"heater-cmrac\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"version\": 1"), std::string::npos) << text;
}

TEST_F(AdaptationFile, AbsentFileIsAColdStart) {
  const AdaptationLoad l = load();
  EXPECT_EQ(l.status, AdaptationStatus::absent);
  EXPECT_TRUE(l.values.empty());
  EXPECT_EQ(load_adaptation(dir_ + "/no/such/dir/a.json", 1, {}).status, AdaptationStatus::absent);
}

TEST_F(AdaptationFile, CorruptTruncatedAndEmptyFilesAreIgnored) {
  ASSERT_EQ(save_adaptation(path_, record()), "");
  const std::string good = read();
  std::string corrupt = good;
  corrupt[corrupt.size() / 2] = '\x07';
  corrupt[corrupt.size() / 2 + 1] = '\xff';
  write(corrupt);
  expect_ignored("not valid JSON");
  write(good.substr(0, good.size() / 2));
  expect_ignored("not valid JSON");
  write(good.substr(0, good.size() - 3));  // the closing bracket lost
  expect_ignored("not valid JSON");
  write("");
  expect_ignored("empty");
  write("[1, 2, 3]");
  expect_ignored("not a JSON object");
  write("{\"format\": 5}");
  expect_ignored("format");
}

// Edits one field of a valid file (text replacement) and expects it ignored with `reason`.
TEST_F(AdaptationFile, ForeignOrDamagedContentIsIgnored) {
  ASSERT_EQ(save_adaptation(path_, record()), "");
  const std::string good = read();
  const auto edited = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  write(edited("\"version\": 1", "\"version\": 2"));
  expect_ignored("format version 2");
  write(edited("\"cmracd-adaptation\"", "\"other\""));
  expect_ignored("format");
  write(edited("\"theta[1]\"", "\"theta[7]\""));
  expect_ignored("named \"theta[7]\"");
  write(edited("\"saved_at_tick\": 123456789012", "\"saved_at_tick\": -1"));
  expect_ignored("saved_at_tick");
  write(edited("20.0", "null"));
  expect_ignored("(g) is not a number");
  write(edited("20.0", "1e999"));  // overflows to infinity on reading
  expect_ignored("");               // unparsable or non-finite: either way ignored
  write(edited("20.0,", ""));
  expect_ignored("9 values for 10 names");
  write(good);
  EXPECT_EQ(load().status, AdaptationStatus::restored);  // the control case

  // Another profile (fingerprint), or this profile with another law (names).
  EXPECT_EQ(load_adaptation(path_, record().fingerprint ^ 1u, record().names).status, AdaptationStatus::ignored);
  const AdaptationLoad l = load_adaptation(path_, record().fingerprint + 1, record().names);
  EXPECT_NE(l.message.find("fingerprint"), std::string::npos) << l.message;
  EXPECT_NE(l.message.find(path_), std::string::npos) << l.message;
  auto fewer = record().names;
  fewer.pop_back();
  const AdaptationLoad m = load_adaptation(path_, record().fingerprint, fewer);
  EXPECT_EQ(m.status, AdaptationStatus::ignored);
  EXPECT_NE(m.message.find("holds 10 adapted values, this law has 9"), std::string::npos) << m.message;
}

TEST_F(AdaptationFile, DirectoryInPlaceOfTheFile) {
  std::filesystem::create_directory(path_);
  expect_ignored("directory");
  const std::string e = save_adaptation(path_, record());
  EXPECT_NE(e.find(path_), std::string::npos) << e;
  EXPECT_NE(e.find("rename"), std::string::npos) << e;
  EXPECT_FALSE(std::filesystem::exists(path_ + ".tmp")) << "a failed save leaves no .tmp behind";
}

TEST_F(AdaptationFile, UnwritableDirectoryIsReported) {
  const std::string missing = dir_ + "/missing/adaptation.json";
  const std::string e = save_adaptation(missing, record());
  EXPECT_NE(e.find(missing + ".tmp"), std::string::npos) << e;
  EXPECT_NE(e.find("open failed"), std::string::npos) << e;
  EXPECT_NE(e.find(std::strerror(ENOENT)), std::string::npos) << e;
  // /proc takes no new files, for root either.
  const std::string proc = save_adaptation("/proc/cmracd-adaptation.json", record());
  EXPECT_NE(proc.find("/proc/cmracd-adaptation.json.tmp: open failed"), std::string::npos) << proc;
}

TEST_F(AdaptationFile, ReadOnlyDirectoryIsReported) {
  ASSERT_EQ(::chmod(dir_.c_str(), 0500), 0);
  if (::access(dir_.c_str(), W_OK) == 0) GTEST_SKIP() << "running as root: directory permissions are not enforced";
  const std::string r = save_adaptation(path_, record());
  EXPECT_NE(r.find(path_ + ".tmp: open failed"), std::string::npos) << r;
}

TEST_F(AdaptationFile, NonFiniteValuesAreNotWritten) {
  auto r = record();
  r.values[3] = std::numeric_limits<double>::quiet_NaN();
  const std::string e = save_adaptation(path_, r);
  EXPECT_NE(e.find("value 3 (b) is not finite"), std::string::npos) << e;
  EXPECT_FALSE(std::filesystem::exists(path_));
  r = record();
  r.values.pop_back();
  EXPECT_NE(save_adaptation(path_, r), "");
}

// A crash between the write of path.tmp and the rename leaves a stale (here
// half-written) .tmp: the old file still loads, and the next save replaces both.
TEST_F(AdaptationFile, CrashBeforeRenameKeepsTheOldFile) {
  ASSERT_EQ(save_adaptation(path_, record()), "");
  write("{\"format\": \"cmracd-adapta", path_ + ".tmp");
  AdaptationLoad l = load();
  ASSERT_EQ(l.status, AdaptationStatus::restored) << l.message;
  EXPECT_TRUE(bits_equal(l.values, record().values));
  auto next = record();
  next.values[0] = 42.0;
  next.saved_at_tick = 7;
  ASSERT_EQ(save_adaptation(path_, next), "");
  EXPECT_FALSE(std::filesystem::exists(path_ + ".tmp"));
  l = load();
  ASSERT_EQ(l.status, AdaptationStatus::restored) << l.message;
  EXPECT_TRUE(bits_equal(l.values, next.values));
  EXPECT_EQ(l.saved_at_tick, 7u);
}

TEST(AdaptationFingerprint, Fnv1a64) {
  // Reference values of FNV-1a 64 (Fowler, Noll, Vo; the draft's test vectors).
  EXPECT_EQ(fingerprint(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(fingerprint("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(fingerprint("foobar"), 0x85944171f73967e8ull);
  EXPECT_NE(fingerprint("period_s: 0.25"), fingerprint("period_s: 0.5"));
}

// The whole way: slot -> file -> slot, bit for bit.
TEST_F(AdaptationFile, SlotToFileToSlot) {
  const control::CmracSecondOrder<false> law(test::water_brake_cmrac_robust(IdentifierKind::rls));
  auto a = make_slot(law);
  WaterBrakeLoop loop;
  for (int k = 0; k < 3000; ++k) loop.tick(*a);
  AdaptationRecord r;
  r.profile = "water-brake";
  r.fingerprint = fingerprint("cmrac2 rls|0.001");
  r.law = a->law_description();
  r.saved_at_tick = loop.t;
  r.names = a->adapted_names();
  r.values = exported(*a);
  ASSERT_EQ(save_adaptation(path_, r), "");
  const AdaptationLoad l = load_adaptation(path_, r.fingerprint, a->adapted_names());
  ASSERT_EQ(l.status, AdaptationStatus::restored) << l.message;
  auto b = make_slot(law);
  std::string why;
  ASSERT_TRUE(b->set_warm_start(l.values, &why)) << why;
  b->reset(loop.y(), loop.u_prev, loop.r());
  EXPECT_TRUE(bits_equal(exported(*b), r.values));
}

}  // namespace
}  // namespace cmracd::daemon
