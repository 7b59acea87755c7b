#include "daemon/adaptation_setup.hpp"

#include <cstdio>

#include "config/controller_spec.hpp"

namespace cmracd::daemon {

std::string adaptation_path(const std::string& state_dir) {
  return state_dir + (state_dir.back() == '/' ? "" : "/") + "adaptation.json";
}

AdaptationRecord adaptation_record(const config::Profile& profile, const ControllerSlot& controller) {
  char period[40];
  std::snprintf(period, sizeof period, "%.17g", profile.period_s);
  const std::string depends = config::describe(profile.controller) + "\nloop.period_s: " + period +
                              "\nmeasured: " + profile.measured_channel + "\nactuator: " + profile.actuator_channel +
                              "\nlaw: " + controller.law_description();
  AdaptationRecord r;
  r.profile = profile.name;
  r.fingerprint = fingerprint(depends);
  r.law = controller.law_description();
  r.names = controller.adapted_names();
  return r;
}

std::string restore_adaptation(const std::string& path, const AdaptationRecord& expected, ControllerSlot& controller,
                               AdaptationStatus* status) {
  const AdaptationLoad load = load_adaptation(path, expected.fingerprint, expected.names);
  *status = load.status;
  switch (load.status) {
    case AdaptationStatus::absent:
      return "no saved adaptation at " + path + ": a cold start from the profile's initial parameters";
    case AdaptationStatus::ignored:
      return "saved adaptation ignored, a cold start from the profile's initial parameters: " + load.message;
    case AdaptationStatus::restored: {
      std::string why;
      if (!controller.set_warm_start(load.values, &why)) {
        *status = AdaptationStatus::ignored;
        return "saved adaptation at " + path + " ignored, a cold start: " + why;
      }
      controller.reset(0.0, 0.0, 0.0);  // the slot's state holds it from now (the first arm re-seats it)
      return "warm start from " + path + " (saved at tick " + std::to_string(load.saved_at_tick) + ", " + load.law + ")";
    }
  }
  return {};
}

}  // namespace cmracd::daemon
