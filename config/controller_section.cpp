// The `controller:` section: type, then the law's keys.
#include <sstream>
#include <type_traits>

#include "config/controller_spec.hpp"
#include "config/exact_numbers.hpp"
#include "config/first_order_controller_section.hpp"
#include "config/law_check.hpp"
#include "config/reference_model_section.hpp"
#include "config/second_order_controller_section.hpp"
#include "config/yaml_section.hpp"

namespace cmracd::config {

const char* to_string(ControllerType t) {
  switch (t) {
    case ControllerType::pi: return "pi";
    case ControllerType::mrac: return "mrac";
    case ControllerType::cmrac: return "cmrac";
  }
  return "?";
}

namespace {

control::PiConfig parse_pi(const YamlSection& c, double period_s) {
  control::PiConfig pi;
  pi.period_s = period_s;
  if (const auto tuning = c.section_if("lambda_tuning")) {
    // From a first-order-plus-dead-time model of the plant (docs/configuration.md).
    const double k = tuning->number("plant_gain", Range::any());
    if (k == 0.0) tuning->fail("plant_gain", "must not be zero");
    const auto tuned = control::PiConfig::lambda_tuned(k, tuning->number("time_constant_s", Range::positive()),
                                                       tuning->number_or("dead_time_s", 0.0, Range::non_negative()),
                                                       tuning->number("lambda_s", Range::positive()), period_s);
    tuning->finish();
    pi.kp = tuned.kp;
    pi.ki_per_s = tuned.ki_per_s;
    if (c.has("kp") || c.has("ki_per_s")) c.fail("lambda_tuning", "give either lambda_tuning or kp and ki_per_s, not both");
  } else {
    pi.kp = c.number("kp", Range::any());
    pi.ki_per_s = c.number("ki_per_s", Range::any());
  }
  pi.tracking_time_s = c.number_or("tracking_time_s", 0.0, Range::non_negative());
  const auto rm = parse_reference_model(c, period_s);
  pi.reference_order = rm.order;
  pi.first = rm.first;
  pi.second = rm.second;
  check_law<control::PiController>(c, pi);
  return pi;
}

}  // namespace

ControllerSpec parse_controller(const YamlSection& c, double period_s) {
  ControllerSpec spec;
  const std::string type = c.choice("type", {"pi", "mrac", "cmrac"});
  if (type == "pi") {
    spec.type = ControllerType::pi;
    spec.law = parse_pi(c, period_s);
  } else {
    // The adaptive laws: one parse function per (type, order).
    spec.type = type == "mrac" ? ControllerType::mrac : ControllerType::cmrac;
    spec.order = static_cast<int>(c.integer("order", 1, 2));
    const bool mrac = spec.type == ControllerType::mrac;
    // HasOffset, both orders: a constant d in the law matches a plant with an
    // operating-point offset (and a per-unit range that does not start at 0).
    const bool offset = c.boolean_or("offset", false);
    if (spec.order == 1) {
      if (mrac)
        spec.law = offset ? LawConfig{parse_mrac_first_order<true>(c, period_s)}
                          : LawConfig{parse_mrac_first_order<false>(c, period_s)};
      else
        spec.law = offset ? LawConfig{parse_cmrac_first_order<true>(c, period_s)}
                          : LawConfig{parse_cmrac_first_order<false>(c, period_s)};
    } else if (mrac) {
      spec.law = offset ? LawConfig{parse_mrac_second_order<true>(c, period_s)}
                        : LawConfig{parse_mrac_second_order<false>(c, period_s)};
    } else {
      spec.law = offset ? LawConfig{parse_cmrac_second_order<true>(c, period_s)}
                        : LawConfig{parse_cmrac_second_order<false>(c, period_s)};
    }
  }
  c.finish();
  return spec;
}

std::string describe(const ControllerSpec& spec) {
  std::ostringstream os;
  use_exact_numbers(os);
  os << "controller:\n  type: " << to_string(spec.type) << "\n";
  std::visit(
      [&os](const auto& law) {
        using C = std::decay_t<decltype(law)>;
        if constexpr (std::is_same_v<C, control::PiConfig>) {
          os << "  kp: " << law.kp << "\n  ki_per_s: " << law.ki_per_s << "\n  tracking_time_s: " << law.tracking_time_s
             << "\n";
          if (law.reference_order == control::ReferenceModelOrder::first)
            describe_reference_model(os, law.first);
          else
            describe_reference_model(os, law.second);
        } else {
          describe_law(os, law);
        }
      },
      spec.law);
  return os.str();
}

}  // namespace cmracd::config
