#include "config/reference_model_section.hpp"

#include <string>

#include "config/yaml_section.hpp"

namespace cmracd::config {

ReferenceModelChoice parse_reference_model(const YamlSection& controller, double period_s) {
  const YamlSection m = controller.section("reference_model");
  ReferenceModelChoice out;
  const long order = m.integer("order", 1, 2);
  try {
    if (order == 1) {
      out.order = control::ReferenceModelOrder::first;
      if (m.has("time_constant_s")) {
        out.first = control::FirstOrderReferenceModel::from_time_constant(m.number("time_constant_s", Range::positive()),
                                                                          period_s);
      } else {
        out.first.a_m = m.number("a_m", Range::open(-1.0, 1.0));
        out.first.b_m = m.number("b_m", Range::any());
        out.first.validate();
      }
    } else {
      out.order = control::ReferenceModelOrder::second;
      const double b_m0 = m.number_or("b_m0", 0.0, Range::open(-1.0, 1.0));
      if (m.has("poles")) {
        // Two real poles inside the unit circle, unity DC gain: y_m = r in steady state.
        const auto poles = m.numbers("poles", 2, 2);
        for (double p : poles)
          if (!(p > -1.0 && p < 1.0))
            m.fail("poles", "each pole must be in (-1, 1) (a stable model), got " + std::to_string(p));
        out.second.a_m1 = -(poles[0] + poles[1]);
        out.second.a_m2 = poles[0] * poles[1];
        out.second.b_m0 = b_m0;
        out.second.k_m = (1.0 + out.second.a_m1 + out.second.a_m2) / (1.0 + b_m0);
        out.second.validate();
      } else if (m.has("natural_frequency_rad_s")) {
        out.second = control::SecondOrderReferenceModel::from_natural_frequency(
            m.number("natural_frequency_rad_s", Range::positive()), m.number("damping", Range::positive()), period_s,
            b_m0);
      } else {
        out.second.a_m1 = m.number("a_m1", Range::any());
        out.second.a_m2 = m.number("a_m2", Range::open(-1.0, 1.0));
        out.second.k_m = m.number("k_m", Range::any());
        out.second.b_m0 = b_m0;
        out.second.validate();
      }
    }
  } catch (const std::invalid_argument& e) {
    m.fail("", e.what());
  }
  m.finish();
  return out;
}

void describe_reference_model(std::ostream& os, const control::FirstOrderReferenceModel& m) {
  os << "  reference_model: {order: 1, a_m: " << m.a_m << ", b_m: " << m.b_m << "}\n";
}

void describe_reference_model(std::ostream& os, const control::SecondOrderReferenceModel& m) {
  os << "  reference_model: {order: 2, a_m1: " << m.a_m1 << ", a_m2: " << m.a_m2 << ", k_m: " << m.k_m
     << ", b_m0: " << m.b_m0 << "}\n";
}

}  // namespace cmracd::config
