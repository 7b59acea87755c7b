#include "daemon/operator/status_json.hpp"

#include <cmath>
#include <string>

#include "daemon/supervisor/fault_class.hpp"
#include "daemon/supervisor/supervisor_state.hpp"

namespace cmracd::daemon::op {

namespace {

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

// {name: value} for the first n values; a name the profile did not give
// (or a controller index out of range) falls back to "<prefix>[i]" so the
// numbers are never lost.
template <std::size_t N>
nlohmann::json named_values(const std::array<double, N>& values, std::uint8_t n,
                            const std::vector<std::vector<std::string>>& names_of, int controller,
                            const char* prefix) {
  nlohmann::json out = nlohmann::json::object();
  const std::size_t count = std::min<std::size_t>(n, N);
  const std::vector<std::string>* names = nullptr;
  if (controller >= 0 && static_cast<std::size_t>(controller) < names_of.size()) names = &names_of[controller];
  for (std::size_t i = 0; i < count; ++i) {
    std::string key = names != nullptr && i < names->size() && !(*names)[i].empty()
                          ? (*names)[i]
                          : std::string(prefix) + "[" + std::to_string(i) + "]";
    out[key] = number(values[i]);
  }
  return out;
}

}  // namespace

nlohmann::json fault_names(std::uint32_t mask) {
  nlohmann::json out = nlohmann::json::array();
  for (int i = 0; i < supervisor::kFaultClassCount; ++i) {
    if ((mask >> i) & 1u) out.push_back(supervisor::to_string(static_cast<supervisor::FaultClass>(i)));
  }
  return out;
}

const char* driving_name(int driving) {
  switch (driving) {
    case 0: return "none";
    case 1: return "controller";
    case 2: return "fallback";
    default: return "unknown";
  }
}

nlohmann::json timing_json(const TimingFigures& t) {
  return {
      {"period_s", number(t.period_s)},
      {"last_latency_ns", t.last_latency_ns},
      {"max_latency_ns", t.max_latency_ns},
      {"mean_latency_ns", number(t.mean_latency_ns)},
      {"overruns", t.overruns},
      {"skipped_ticks", t.skipped_ticks},
      {"last_tick_work_ns", t.last_tick_work_ns},
      {"max_tick_work_ns", t.max_tick_work_ns},
  };
}

nlohmann::json status_json(const StatusSnapshot& s, const ServiceInfo& info) {
  const bool known_controller = s.controller >= 0 && static_cast<std::size_t>(s.controller) < info.controllers.size();
  nlohmann::json j = nlohmann::json::object();
  j["tick"] = s.tick;
  j["t_s"] = number(s.t_s);
  j["state"] = supervisor::to_string(s.state);
  j["active_faults"] = fault_names(s.active_faults);
  j["latched_faults"] = fault_names(s.latched_faults);
  j["setpoint"] = number(s.setpoint);
  j["setpoint_target"] = number(s.setpoint_target);
  j["operator_setpoint"] = s.operator_setpoint;
  j["r"] = number(s.r);
  j["y"] = number(s.y);
  j["u"] = number(s.u);
  j["e_c"] = number(s.e_c);
  j["controller"] = known_controller ? info.controllers[s.controller] : "controller[" + std::to_string(s.controller) + "]";
  j["driving"] = driving_name(s.driving);
  j["frozen"] = s.frozen;
  j["parameters"] = named_values(s.theta, s.n_theta, info.parameter_names_of, s.controller, "theta");
  j["estimates"] = named_values(s.estimates, s.n_estimates, info.estimate_names_of, s.controller, "estimate");
  j["timing"] = timing_json(s.timing);
  j["counters"] = {
      {"fault_ticks", s.fault_ticks},
      {"commands_applied", s.commands_applied},
      {"commands_refused", s.commands_refused},
      {"log_rows_dropped", s.log_rows_dropped},
      {"events_dropped", s.events_dropped},
      {"parameters_saved", s.parameters_saved},
  };
  j["profile"] = info.profile;
  j["units"] = {{"y", info.units_y}, {"u", info.units_u}};
  return j;
}

}  // namespace cmracd::daemon::op
