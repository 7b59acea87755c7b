// cmracd-ident: identifies the ARX model of a recorded bench run (CSV of t,
// u, y) by batch LS and IV, and shows where the online identifiers end up on
// the same data. Usage: see demo_options.cpp or --help.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "ident/batch_arx.hpp"
#include "ident/batch_iv.hpp"
#include "tools/ident_demo/csv_series.hpp"
#include "tools/ident_demo/demo_options.hpp"
#include "tools/ident_demo/model_printing.hpp"
#include "tools/ident_demo/online_estimates.hpp"
#include "tools/ident_demo/profile_prior.hpp"

namespace {

using namespace cmracd;

constexpr int kExitBadInput = 2;
constexpr int kExitFailure = 1;

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// Median sample interval; ARX assumes uniform sampling, so a spread of
// more than 1 % is worth a warning (a logger that dropped samples).
double sample_time(const tools::CsvSeries& s, std::ostream& out) {
  if (s.t.size() < 2) return 0.0;
  std::vector<double> dt(s.t.size() - 1);
  for (std::size_t i = 0; i + 1 < s.t.size(); ++i) dt[i] = s.t[i + 1] - s.t[i];
  std::vector<double> sorted = dt;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const double ts = sorted[sorted.size() / 2];
  for (std::size_t i = 0; i < dt.size(); ++i) {
    if (std::fabs(dt[i] - ts) > 0.01 * ts) {
      out << "warning: sampling is not uniform: t steps by " << fmt("%.6g", dt[i]) << " s at line " << s.line[i + 1]
          << " (median step " << fmt("%.6g", ts) << " s); ARX assumes a fixed interval\n";
      break;
    }
  }
  return ts;
}

void print_online(std::ostream& out, const tools::OnlineRun& run, const ident::ArxOrders& orders,
                  const Eigen::VectorXd& theta_ls, double ts) {
  out << "\n== Online identifiers over the same data: final estimates ==\n";
  if (!run.supported) {
    out << "not run: " << run.reason << "\n";
    return;
  }
  const Eigen::VectorXd no_sd;
  for (const auto& e : run.estimates) {
    out << "\n" << e.name << "\n";
    out << "  A(q) = " << tools::format_a_polynomial(e.theta, no_sd, orders) << "\n";
    out << "  B(q) = " << tools::format_b_polynomial(e.theta, no_sd, orders) << "\n";
    out << "  poles " << tools::format_poles(e.theta, orders.na, ts) << "; DC gain "
        << tools::format_dc_gain(e.theta, orders) << "\n";
    out << "  |theta - theta_LS| / |theta_LS| = " << fmt("%.3g", (e.theta - theta_ls).norm() / theta_ls.norm())
        << "; updates applied " << e.counters.applied << ", skipped by guard " << e.counters.guard_skips
        << ", rejected inputs " << e.counters.rejected_inputs << "; excitation ratio "
        << fmt("%.3g", e.excitation_ratio) << "\n";
    if (!e.note.empty()) out << "  " << e.note << "\n";
  }
}

// --profile-prior: only the YAML (and its comments) on stdout, so that it can
// be pasted into a profile, or compared with one (tests/tools).
int run_profile_prior(const tools::DemoOptions& o, const std::string& command) {
  const tools::CsvSeries s = tools::read_csv_series(o.input, o.columns);
  std::ostringstream warnings;
  sample_time(s, warnings);
  std::cerr << warnings.str();
  const tools::ProfilePrior p = tools::identify_profile_prior(s.t, s.u, s.y, o.prior);
  std::cout << tools::format_profile_prior(p, o.prior, s.source, command);
  return 0;
}

int run(const tools::DemoOptions& o) {
  const tools::CsvSeries s = tools::read_csv_series(o.input, o.columns);
  std::cout << "Data set " << s.source << ": " << s.t.size() << " samples, t = " << fmt("%.6g", s.t.front())
            << " .. " << fmt("%.6g", s.t.back()) << " s\n";
  const double ts = sample_time(s, std::cout);
  const ident::ArxOrders& orders = o.orders;
  std::cout << "Orders na=" << orders.na << ", nb=" << orders.nb << ", nk=" << orders.nk << "\n";

  std::cout << "\n== Batch least squares (seed eq. 2.62) ==\n";
  const ident::BatchArxResult ls = ident::estimate_arx(s.u, s.y, orders);
  tools::print_model(std::cout, {orders, ls.theta, ls.std_errors, "ARX", s.source, ls.loss, ls.fpe, ts});
  std::cout << "(" << ls.rows << " regression rows from sample " << ls.first_sample
            << "; reciprocal condition of the scaled regression matrix " << fmt("%.3g", ls.reciprocal_condition)
            << ")\n";

  std::cout << "\n== Batch instrumental variables (seed eq. 2.71), " << o.iv_iterations
            << (o.iv_iterations == 1 ? " solve, auxiliary model = LS estimate ==\n"
                                     : " solves, each on the previous estimate ==\n");
  try {
    ident::BatchIvOptions iv_options;
    iv_options.iterations = o.iv_iterations;
    const ident::BatchIvResult iv = ident::estimate_iv(s.u, s.y, orders, iv_options);
    tools::print_model(std::cout, {orders, iv.theta, iv.std_errors, "IV", s.source, iv.loss, iv.fpe, ts});
    std::cout << "|theta_IV - theta_LS| / |theta_LS| = " << fmt("%.3g", (iv.theta - ls.theta).norm() / ls.theta.norm())
              << "\n";
  } catch (const std::invalid_argument& e) {
    // LS already stands; IV can fail on its own (an unstable auxiliary model).
    std::cout << "not available: " << e.what() << "\n";
  }

  print_online(std::cout, tools::run_online_identifiers(s.u, s.y, orders, o.lambda), orders, ls.theta, ts);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  tools::DemoOptions options;
  try {
    options = tools::parse_demo_options(std::vector<std::string>(argv + 1, argv + argc));
    if (options.help) {
      std::cout << tools::usage_text();
      return 0;
    }
    ident::validate(options.orders);
  } catch (const std::exception& e) {
    std::cerr << "cmracd-ident: " << e.what() << "\n";
    return kExitBadInput;
  }
  std::string command = "cmracd-ident";
  for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
  try {
    return options.profile_prior ? run_profile_prior(options, command) : run(options);
  } catch (const tools::CsvError& e) {
    std::cerr << "cmracd-ident: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {  // data unusable for the orders (too short, not exciting)
    std::cerr << "cmracd-ident: " << options.input << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "cmracd-ident: " << e.what() << "\n";
    return kExitFailure;
  }
}
