// cmracd-ident-generate: writes a synthetic "bench run" CSV (t, u, y) from
// the seed's water-brake ARX model (§3.1.4), the data behind
// data/water_brake_prbs.csv:
//   A(q) y(t) = B(q) u(t) + e(t),  A = 1 - 1.699 q^-1 + 0.6996 q^-2,
//   B = 1.597 q^-1 - 1.292 q^-2,   e white N(0, sigma^2) (the seed's loss
//   0.000896 is sigma ~ 0.03),
// u a PRBS valve command u0 +- du, starting at the steady state of u0 (so
// that the record looks like a run that was already at its operating point).
// The signals come from testing/test_signals.hpp, the generators the
// unit tests use, so the file and the tests agree on what "PRBS" means.
//
//   cmracd-ident-generate [--samples N] [--sigma S] [--hold H] [--u0 V] [--du V]
//                         [--period S] [--seed K] [--output FILE]
// Regenerate the bundled file with the defaults:
//   cmracd-ident-generate --output data/water_brake_prbs.csv
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "ident/transfer_forms.hpp"
#include "testing/test_signals.hpp"

namespace {

struct Spec {
  std::size_t samples = 8000;  // 8 s at 1 ms: 16 time constants of the 0.998 pole
  double sigma = 0.03;
  // PRBS clock ~ the fast time constant (pole 0.70: -1/ln 0.70 = 2.8 samples),
  // the usual choice: the input then has power where both poles act.
  int hold = 3;
  double u0 = 5.0;  // V, mid-range valve command
  double du = 1.0;  // V
  double period = 0.001;  // s, the water-brake loop period
  std::uint64_t seed = 1;
  std::string output;  // empty: stdout
};

template <typename T>
bool parse(const std::string& text, T& v) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  return ec == std::errc() && ptr == end && !text.empty();
}

int usage(const std::string& problem) {
  if (!problem.empty()) std::cerr << "cmracd-ident-generate: " << problem << "\n";
  std::cerr << "usage: cmracd-ident-generate [--samples N] [--sigma S] [--hold H] [--u0 V] [--du V]\n"
               "                             [--period S] [--seed K] [--output FILE]\n";
  return problem.empty() ? 0 : 2;
}

}  // namespace

int main(int argc, char** argv) {
  Spec s;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help") return usage("");
    if (i + 1 >= argc) return usage(a + " needs a value");
    const std::string v = argv[++i];
    bool ok = true;
    if (a == "--samples") ok = parse(v, s.samples) && s.samples > 10;
    else if (a == "--sigma") ok = parse(v, s.sigma) && s.sigma >= 0.0;
    else if (a == "--hold") ok = parse(v, s.hold) && s.hold >= 1;
    else if (a == "--u0") ok = parse(v, s.u0);
    else if (a == "--du") ok = parse(v, s.du);
    else if (a == "--period") ok = parse(v, s.period) && s.period > 0.0;
    else if (a == "--seed") ok = parse(v, s.seed);
    else if (a == "--output") s.output = v;
    else return usage("unknown option '" + a + "'");
    if (!ok) return usage("bad value '" + v + "' for " + a);
  }

  const Eigen::Vector4d theta = cmracd::test::seed_water_brake_theta();
  std::vector<double> du = cmracd::test::prbs(s.samples, s.hold, static_cast<std::uint32_t>(s.seed));
  for (auto& x : du) x *= s.du;
  const std::vector<double> e = cmracd::test::white_noise(s.samples, s.sigma, s.seed + 1);
  // Linear and offset-free: deviations from the steady state (u0, G u0)
  // obey the same difference equation, started from zero.
  const std::vector<double> dy = cmracd::test::simulate_arx(theta, 2, 2, 1, du, e);
  const double y0 = cmracd::ident::arx_dc_gain(theta, 2, 2) * s.u0;

  FILE* f = s.output.empty() ? stdout : std::fopen(s.output.c_str(), "w");
  if (f == nullptr) {
    std::cerr << "cmracd-ident-generate: " << s.output << ": cannot open: " << std::strerror(errno) << "\n";
    return 1;
  }
  std::fprintf(f,
               "# Synthetic water-brake run (cmracd-ident-generate --samples %zu --sigma %g --hold %d --u0 %g"
               " --du %g --period %g --seed %llu)\n"
               "# model (seed 3.1.4): A(q) y = B(q) u + e, A = 1 - 1.699 q^-1 + 0.6996 q^-2,"
               " B = 1.597 q^-1 - 1.292 q^-2\n"
               "# e white N(0, %g^2); u = PRBS valve command %g +- %g V held %d samples; y torque (model units),"
               " started at the steady state %.4f\n"
               "t,u,y\n",
               s.samples, s.sigma, s.hold, s.u0, s.du, s.period, static_cast<unsigned long long>(s.seed), s.sigma,
               s.u0, s.du, s.hold, y0);
  for (std::size_t k = 0; k < s.samples; ++k)
    std::fprintf(f, "%.9g,%.4f,%.4f\n", static_cast<double>(k) * s.period, s.u0 + du[k], y0 + dy[k]);
  if (f != stdout && std::fclose(f) != 0) {
    std::cerr << "cmracd-ident-generate: " << s.output << ": write failed\n";
    return 1;
  }
  return 0;
}
