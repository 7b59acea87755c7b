#pragma once
// Which controller a profile runs, with its law's configuration, as read
// from the `controller:` section (controller_section.cpp; the adaptive laws'
// keys in first_order_controller_section.cpp and second_order_controller_section.cpp). The daemon builds the law from
// this once, at configure time (daemon/bench_factory.cpp).
//
// Adding a law: one alternative in LawConfig, one parse function called from
// parse_controller, one describe overload, one branch in make_controller.
#include <string>
#include <variant>

#include "control/first_order/cmrac.hpp"
#include "control/second_order/cmrac.hpp"
#include "control/first_order/mrac.hpp"
#include "control/second_order/mrac.hpp"
#include "control/common/pi_controller.hpp"

namespace cmracd::config {

enum class ControllerType { pi, mrac, cmrac };

const char* to_string(ControllerType t);

// MRAC-1's configuration is control::FirstOrderLawConfig (MracFirstOrder<H>::Config);
// the bool is HasOffset (`offset:` in the profile).
using LawConfig = std::variant<control::PiConfig, control::MracSecondOrderConfig<false>,
                               control::CmracSecondOrderConfig<false>, control::FirstOrderLawConfig<false>,
                               control::FirstOrderLawConfig<true>, control::CmracFirstOrderConfig<false>,
                               control::CmracFirstOrderConfig<true>, control::MracSecondOrderConfig<true>,
                               control::CmracSecondOrderConfig<true>>;

struct ControllerSpec {
  ControllerType type = ControllerType::pi;
  int order = 0;  // mrac / cmrac: the plant order the law is for (1 or 2); 0 for pi
  LawConfig law = control::PiConfig{};
};

class YamlSection;
// Reads `controller:`; period_s is the loop period (the laws run at it).
ControllerSpec parse_controller(const YamlSection& controller, double period_s);
std::string describe(const ControllerSpec& spec);

}  // namespace cmracd::config
