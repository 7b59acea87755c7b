#pragma once
// Command line of cmracd-ident (see usage_text()).
#include <stdexcept>
#include <string>
#include <vector>

#include "ident/arx_orders.hpp"
#include "tools/ident_demo/csv_series.hpp"
#include "tools/ident_demo/profile_prior.hpp"

namespace cmracd::tools {

struct DemoOptions {
  std::string input;  // CSV file
  ident::ArxOrders orders{2, 2, 1};
  // Forgetting factor of the online RLS (exponential: lambda, directional:
  // lambda') and RIV runs. 0.999 (window ~1000 samples = 1 s at 1 ms): the
  // lead's 0.99 default suits the 0.25 s heater, not 1 ms data.
  double lambda = 0.999;
  int iv_iterations = 1;  // batch IV solves; 1 = the classical two-step IV
  CsvColumnNames columns;
  bool help = false;
  // --profile-prior: print the robust CMRAC-2 identifier's theta0 and p0 as
  // profile YAML instead of the comparison (profile_prior.hpp).
  bool profile_prior = false;
  bool ranges_given = false;  // --output-range and --input-range both given
  PriorOptions prior;
};

// Bad arguments: the caller prints the message and exits 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

DemoOptions parse_demo_options(const std::vector<std::string>& args);

std::string usage_text();

}  // namespace cmracd::tools
