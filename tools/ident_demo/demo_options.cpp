// Argument parsing of cmracd-ident; see demo_options.hpp.
#include "tools/ident_demo/demo_options.hpp"

#include <charconv>
#include <cmath>

namespace cmracd::tools {
namespace {

int parse_int(const std::string& flag, const std::string& text, int lo, int hi) {
  int v = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end || text.empty())
    throw UsageError(flag + " expects an integer, got '" + text + "'");
  if (v < lo || v > hi)
    throw UsageError(flag + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + text);
  return v;
}

double parse_double(const std::string& flag, const std::string& text) {
  double v = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end || text.empty() || !std::isfinite(v))
    throw UsageError(flag + " expects a number, got '" + text + "'");
  return v;
}

// "MIN,MAX" of --output-range / --input-range.
void parse_range(const std::string& flag, const std::string& text, double& lo, double& hi) {
  const auto comma = text.find(',');
  if (comma == std::string::npos) throw UsageError(flag + " expects MIN,MAX, got '" + text + "'");
  lo = parse_double(flag, text.substr(0, comma));
  hi = parse_double(flag, text.substr(comma + 1));
  if (!(hi > lo)) throw UsageError(flag + " needs MIN < MAX, got '" + text + "'");
}

double parse_positive(const std::string& flag, const std::string& text) {
  const double v = parse_double(flag, text);
  if (!(v > 0.0)) throw UsageError(flag + " must be > 0, got " + text);
  return v;
}

}  // namespace

std::string usage_text() {
  return "usage: cmracd-ident [options] [--input] FILE\n"
         "\n"
         "Identifies an ARX model A(q) y(t) = B(q) u(t) + e(t) from a recorded run, with\n"
         "A(q) = 1 + a1 q^-1 + ... + a_na q^-na and B(q) = b1 q^-nk + ... + b_nb q^-(nk+nb-1)\n"
         "(MATLAB arx conventions), and prints:\n"
         "  - the batch least-squares model (seed eq. 2.62): coefficients (+- sd), loss, FPE,\n"
         "    poles, DC gain\n"
         "  - the batch instrumental-variables model (seed eq. 2.71)\n"
         "  - the final estimates of the online identifiers run sample by sample over the\n"
         "    same data: RLS (directional forgetting), RLS (exponential), RIV, SL\n"
         "    (orders (na, nb) in {(1,1), (1,2), (2,1), (2,2)}, nk <= 32; others are batch-only)\n"
         "\n"
         "FILE is CSV with a header line; the columns t (s), u and y are found by name,\n"
         "other columns are ignored, lines starting with '#' are comments.\n"
         "\n"
         "options:\n"
         "  --input FILE      the CSV file (or give it as the only positional argument)\n"
         "  --na N            number of A coefficients (default 2)\n"
         "  --nb N            number of B coefficients (default 2)\n"
         "  --nk N            input delay in samples (default 1)\n"
         "  --lambda L        forgetting factor of the online RLS and RIV, in (0, 1] (default 0.999)\n"
         "  --iv-iterations K batch IV solves, each using the previous estimate as auxiliary\n"
         "                    model (default 1: the two-step IV on the LS estimate)\n"
         "  --t-column NAME, --u-column NAME, --y-column NAME\n"
         "                    header names of the columns (defaults t, u, y)\n"
         "  --help            this text\n"
         "\n"
         "profile prior (docs/identification.md, \"Commissioning a profile's prior\"):\n"
         "  --profile-prior   print the robust CMRAC-2 identifier's theta0 and p0 (matrix) as\n"
         "                    profile YAML, from batch LS on the per-unit regression averaged\n"
         "                    over --decimation ticks; orders are 2, 2, 1\n"
         "  --output-range MIN,MAX, --input-range MIN,MAX\n"
         "                    the profile's scaling: output_min/max, input_min/max (required;\n"
         "                    MIN must be 0)\n"
         "  --decimation M    the profile's robust.adaptation_period_ticks (default 1)\n"
         "  --gain-sigma S    floor: prior sd of the relative gain (default 1: x2 is one sd)\n"
         "  --pole-sigma S    floor: prior sd of each pole, absolute (default 0.01)\n"
         "  --other-sigma S   floor: isotropic remainder (default 1e-7)\n"
         "  --equation-noise-sigma S\n"
         "                    sd of one update's equation error, per unit (default: the data's\n"
         "                    residual; give the target loop's when the record is quieter)\n"
         "  --skip-s T        leave out the first T seconds of the record (default 0)\n"
         "\n"
         "exit status: 0 done, 2 bad arguments or a malformed or unusable file, 1 other failure\n";
}

DemoOptions parse_demo_options(const std::vector<std::string>& args) {
  DemoOptions o;
  bool output_range = false, input_range = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      o.help = true;
    } else if (a == "--input") {
      if (!o.input.empty()) throw UsageError("more than one input file given");
      o.input = value();
    } else if (a == "--na") {
      o.orders.na = parse_int(a, value(), 0, 50);
    } else if (a == "--nb") {
      o.orders.nb = parse_int(a, value(), 1, 50);
    } else if (a == "--nk") {
      o.orders.nk = parse_int(a, value(), 1, 1000);
    } else if (a == "--lambda") {
      o.lambda = parse_double(a, value());
      if (!(o.lambda > 0.0 && o.lambda <= 1.0)) throw UsageError("--lambda must be in (0, 1], got " + args[i]);
    } else if (a == "--iv-iterations") {
      o.iv_iterations = parse_int(a, value(), 1, 100);
    } else if (a == "--profile-prior") {
      o.profile_prior = true;
    } else if (a == "--output-range") {
      parse_range(a, value(), o.prior.scaling.output_min, o.prior.scaling.output_max);
      output_range = true;
    } else if (a == "--input-range") {
      parse_range(a, value(), o.prior.scaling.input_min, o.prior.scaling.input_max);
      input_range = true;
    } else if (a == "--decimation") {
      o.prior.decimation = parse_int(a, value(), 1, 100000);
    } else if (a == "--gain-sigma") {
      o.prior.gain_sigma_rel = parse_double(a, value());
      if (!(o.prior.gain_sigma_rel >= 0.0)) throw UsageError("--gain-sigma must be >= 0, got " + args[i]);
    } else if (a == "--pole-sigma") {
      o.prior.pole_sigma = parse_double(a, value());
      if (!(o.prior.pole_sigma >= 0.0)) throw UsageError("--pole-sigma must be >= 0, got " + args[i]);
    } else if (a == "--other-sigma") {
      o.prior.other_sigma = parse_positive(a, value());
    } else if (a == "--equation-noise-sigma") {
      o.prior.equation_noise_sigma = parse_positive(a, value());
    } else if (a == "--skip-s") {
      o.prior.skip_s = parse_double(a, value());
      if (!(o.prior.skip_s >= 0.0)) throw UsageError("--skip-s must be >= 0, got " + args[i]);
    } else if (a == "--t-column") {
      o.columns.t = value();
    } else if (a == "--u-column") {
      o.columns.u = value();
    } else if (a == "--y-column") {
      o.columns.y = value();
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError("unknown option '" + a + "' (see --help)");
    } else {
      if (!o.input.empty()) throw UsageError("more than one input file given ('" + o.input + "', '" + a + "')");
      o.input = a;
    }
  }
  if (!o.help && o.input.empty()) throw UsageError("no input file given (see --help)");
  o.ranges_given = output_range && input_range;
  if (o.profile_prior && !o.help && !o.ranges_given)
    throw UsageError("--profile-prior needs --output-range and --input-range (the profile's controller.scaling)");
  if (o.profile_prior && !(o.orders.na == 2 && o.orders.nb == 2 && o.orders.nk == 1))
    throw UsageError("--profile-prior is for the CMRAC-2 identifier: orders na=2, nb=2, nk=1");
  return o;
}

}  // namespace cmracd::tools
