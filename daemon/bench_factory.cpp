#include "daemon/bench_factory.hpp"

#include "config/config_error.hpp"
#include "control/cmrac_first_order.hpp"
#include "control/cmrac_second_order.hpp"
#include "control/mrac_first_order.hpp"
#include "control/mrac_second_order.hpp"
#include "control/pi_controller.hpp"
#include "hal/null_driver.hpp"
#include "hal/sim/sim_driver.hpp"
#include "hal/socketcan/socketcan_driver.hpp"

namespace cmracd::daemon {

Bench make_bench(const config::Profile& p) {
  Bench b;
  switch (p.hal.driver) {
    case config::DriverKind::sim: {
      auto sim = std::make_unique<hal::sim::SimDriver>(p.hal.sim);
      b.truth = &sim->truth();
      b.driver = std::move(sim);
      break;
    }
    case config::DriverKind::null: b.driver = std::make_unique<hal::NullDriver>(p.hal.null_driver); break;
    case config::DriverKind::socketcan:
      // Opens nothing here: activate() opens the interface (or says why not).
      b.driver = std::make_unique<hal::socketcan::SocketCanDriver>(p.hal.socketcan);
      break;
  }
  return b;
}

std::unique_ptr<ControllerSlot> make_controller(const config::ControllerSpec& spec) {
  return std::visit([](const auto& law_config) -> std::unique_ptr<ControllerSlot> {
    using C = std::decay_t<decltype(law_config)>;
    if constexpr (std::is_same_v<C, control::PiConfig>)
      return make_slot(control::PiController(law_config), {{"kp", "ki_per_s", "integral"}, {}, {}});
    // The second-order laws fill theta [k, theta1, theta2, theta0]; CMRAC also the
    // identifier's ARX estimates [-a_p1, -a_p2, k_p, k_p b_p0] and e_cl (same order as theta).
    else if constexpr (std::is_same_v<C, control::MracSecondOrderConfig<false>>)
      return make_slot(control::MracSecondOrder<false>(law_config), {{"k", "theta1", "theta2", "theta0"}, {}, {}});
    else if constexpr (std::is_same_v<C, control::CmracSecondOrderConfig<false>>)
      return make_slot(control::CmracSecondOrder<false>(law_config),
                       {{"k", "theta1", "theta2", "theta0"},
                        {"est_neg_a_p1", "est_neg_a_p2", "est_k_p", "est_k_p_b_p0"},
                        {"e_k", "e_theta1", "e_theta2", "e_theta0"}});
    // The first-order laws fill theta [theta, k (, d)]; CMRAC also the identifier's
    // ARX estimates [-a_p, b_p (, c)] and e_cl [e_theta, e_k (, e_d)], engineering units.
    else if constexpr (std::is_same_v<C, control::FirstOrderLawConfig<false>>)
      return make_slot(control::MracFirstOrder<false>(law_config), {{"theta", "k"}, {}, {}});
    else if constexpr (std::is_same_v<C, control::FirstOrderLawConfig<true>>)
      return make_slot(control::MracFirstOrder<true>(law_config), {{"theta", "k", "d"}, {}, {}});
    else if constexpr (std::is_same_v<C, control::CmracFirstOrderConfig<false>>)
      return make_slot(control::CmracFirstOrder<false>(law_config),
                       {{"theta", "k"}, {"est_neg_a_p", "est_b_p"}, {"e_theta", "e_k"}});
    else if constexpr (std::is_same_v<C, control::CmracFirstOrderConfig<true>>)
      return make_slot(control::CmracFirstOrder<true>(law_config),
                       {{"theta", "k", "d"}, {"est_neg_a_p", "est_b_p", "est_c"}, {"e_theta", "e_k", "e_d"}});
    else
      static_assert(sizeof(C) == 0, "make_controller: a LawConfig alternative without a law");
  }, spec.law);
}

namespace {

// The supervisor's channels by name, the ranges its thresholds are fractions
// of, and the rule that the control range lies inside the actuator channel's.
void resolve_supervisor(const config::Profile& p, const hal::HalDriver& driver, PipelineConfig& c) {
  namespace sup = supervisor;
  const sup::SupervisorConfig& s = p.supervisor.config;
  c.supervisor = s;
  sup::Bindings& b = c.bindings;  // the rest the pipeline fills from the driver and the controllers
  const hal::LinearScaling& us = driver.output_config(c.actuator_output).scaling;
  if (p.output.u_min < us.eng_low() || p.output.u_max > us.eng_high())
    config::fail_at(p, p.output.u_max > us.eng_high() ? "output.max" : "output.min", "the output range [" + std::to_string(p.output.u_min) + ", " +
                                                       std::to_string(p.output.u_max) + "] must lie inside the actuator channel '" +
                                                       p.actuator_channel + "' range [" + std::to_string(us.eng_low()) +
                                                       ", " + std::to_string(us.eng_high()) + "]");
  const auto input = [&](const std::string& name, const std::string& key) {
    const auto i = driver.find_input(name);
    if (!i) config::fail_at(p, key, "the driver has no input named '" + name + "'");
    return static_cast<int>(*i);
  };
  if (!s.estop.channel.empty()) b.estop_input = input(s.estop.channel, "supervisor.estop.channel");
  for (std::size_t i = 0; i < s.plant_limits.size(); ++i)
    b.plant_limit_inputs[i] = input(s.plant_limits[i].channel, "supervisor.plant_limits[" + std::to_string(i) + "].channel");
  if (!s.watchdog.channel.empty()) {
    const auto w = driver.find_output(s.watchdog.channel);
    if (!w) config::fail_at(p, "supervisor.watchdog.channel", "the driver has no output named '" + s.watchdog.channel + "'");
    if (*w == c.actuator_output) config::fail_at(p, "supervisor.watchdog.channel", "must not be the actuator channel");
    c.watchdog_output = *w;
    b.watchdog_output = static_cast<int>(*w);
  }
}

}  // namespace

PipelineConfig make_pipeline_config(const config::Profile& p, const hal::HalDriver& driver) {
  PipelineConfig c;
  c.period_s = p.period_s;
  // A name the driver lacks: at its line (or its --set), with the names it has.
  const auto no_channel = [&](const char* key, const std::string& name, bool input) {
    const std::size_t n = input ? driver.input_count() : driver.output_count();
    std::string names;
    for (std::size_t i = 0; i < n; ++i)
      names += (i ? ", " : "") + (input ? driver.input_config(i).name : driver.output_config(i).name);
    const std::string kind = input ? "input" : "output";
    config::fail_at(p, key, "the driver has no " + kind + " named '" + name + "'; " +
                                (n ? "its " + kind + "s: " + names : "it has no " + kind + "s"));
  };
  const auto in = driver.find_input(p.measured_channel);
  if (!in) no_channel("loop.measured_channel", p.measured_channel, true);
  c.measured_input = *in;
  const auto out = driver.find_output(p.actuator_channel);
  if (!out) no_channel("loop.actuator_channel", p.actuator_channel, false);
  c.actuator_output = *out;
  if (!p.speed_channel.empty()) {
    const auto sp = driver.find_input(p.speed_channel);
    if (!sp) no_channel("loop.speed_channel", p.speed_channel, true);
    c.speed_input = *sp;
  }
  c.program = p.program;
  c.prefilter = p.prefilter;
  c.output = p.output;
  c.safe_output = driver.output_config(c.actuator_output).safe_value;
  c.log_decimation = p.log.decimation;
  resolve_supervisor(p, driver, c);
  c.summary.warmup_s = p.summary.warmup_s;
  c.summary.settling_band = p.summary.settling_band;
  return c;
}

}  // namespace cmracd::daemon
