// hal_to_yaml(): the resolved hal: section, for --check-config.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "config/hal_section.hpp"

namespace cmracd::config {

namespace sim = hal::sim;

namespace {

// The shortest decimal that reads back as the same double: 0.004, not
// yaml-cpp's 17 digits (0.0040000000000000001), which nobody can review.
YAML::Node num(double v) {
  char buf[32];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return YAML::Node(std::string(buf));
}

// A list on one line, as a profile writes it.
YAML::Node flow_list(const std::vector<double>& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (double x : v) n.push_back(num(x));
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

// The word parse_hal reads for a lifted limit (hal_field_mapping.hpp).
YAML::Node bound(double v) { return std::isinf(v) ? YAML::Node("none") : num(v); }

YAML::Node scaling(const hal::LinearScaling& s) {
  YAML::Node n;
  n["raw_min"] = num(s.raw_min);
  n["raw_max"] = num(s.raw_max);
  n["eng_min"] = num(s.eng_min);
  n["eng_max"] = num(s.eng_max);
  n["tolerance_raw"] = num(s.tolerance_raw);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

YAML::Node input_channel(const hal::InputChannelConfig& c) {
  YAML::Node n;
  n["name"] = c.name;
  n["scaling"] = scaling(c.scaling);
  n["stale_timeout_s"] = num(c.stale_timeout_s);
  return n;
}

YAML::Node output_channel(const hal::OutputChannelConfig& c) {
  YAML::Node n;
  n["name"] = c.name;
  n["scaling"] = scaling(c.scaling);
  n["safe_value"] = num(c.safe_value);
  return n;
}

YAML::Node plant(const sim::PlantConfig& p) {
  YAML::Node n;
  n["kind"] = sim::to_string(p.kind);
  switch (p.kind) {
    case sim::PlantKind::arx:
      n["a"] = flow_list(p.arx.a);
      n["b"] = flow_list(p.arx.b);
      n["nk"] = p.arx.nk;
      n["offset"] = num(p.arx.offset);
      n["equation_noise_sigma"] = num(p.arx.equation_noise_sigma);
      break;
    case sim::PlantKind::transfer_function:
      n["numerator"] = flow_list(p.transfer_function.numerator);
      n["denominator"] = flow_list(p.transfer_function.denominator);
      break;
    case sim::PlantKind::first_order_thermal:
      n["time_constant_s"] = num(p.first_order_thermal.time_constant_s);
      n["gain_degc_per_v"] = num(p.first_order_thermal.gain_degc_per_v);
      n["ambient_degc"] = num(p.first_order_thermal.ambient_degc);
      break;
    case sim::PlantKind::water_brake: {
      const auto& w = p.water_brake;
      n["torque_coefficient_nm_per_rpm2"] = num(w.torque_coefficient_nm_per_rpm2);
      n["speed_rpm"] = num(w.speed_rpm);
      n["valve_time_constant_s"] = num(w.valve_time_constant_s);
      n["fill_time_constant_s"] = num(w.fill_time_constant_s);
      n["drain_time_constant_s"] = num(w.drain_time_constant_s);
      n["throughput_torque_fraction"] = num(w.throughput_torque_fraction);
      n["valve_empty_v"] = num(w.valve_empty_v);
      n["valve_full_v"] = num(w.valve_full_v);
      break;
    }
  }
  return n;
}

YAML::Node sim_section(const sim::SimDriverConfig& c) {
  YAML::Node n;
  n["seed"] = static_cast<long>(c.seed);
  n["initial_input"] = num(c.initial_input);
  n["input_delay_samples"] = c.input_delay_samples;
  n["max_catch_up_ticks"] = c.max_catch_up_ticks;
  n["plant"] = plant(c.plant);
  YAML::Node a;
  a["lut_input"] = flow_list(c.actuator.lut_input);
  a["lut_output"] = flow_list(c.actuator.lut_output);
  a["lag_time_constant_s"] = num(c.actuator.lag_time_constant_s);
  a["rate_limit_per_s"] = bound(c.actuator.rate_limit_per_s);
  a["dead_band"] = num(c.actuator.dead_band);
  a["min"] = bound(c.actuator.min);
  a["max"] = bound(c.actuator.max);
  n["actuator"] = a;
  YAML::Node s;
  s["lag_time_constant_s"] = num(c.sensor.lag_time_constant_s);
  s["bias_raw"] = num(c.sensor.bias_raw);
  s["white_sigma_raw"] = num(c.sensor.white_sigma_raw);
  s["coloured_sigma_raw"] = num(c.sensor.coloured_sigma_raw);
  s["coloured_pole"] = num(c.sensor.coloured_pole);
  s["clip_min_raw"] = bound(c.sensor.clip_min_raw);
  s["clip_max_raw"] = bound(c.sensor.clip_max_raw);
  s["adc_bits"] = c.sensor.adc_bits;
  s["adc_min_raw"] = num(c.sensor.adc_min_raw);
  s["adc_max_raw"] = num(c.sensor.adc_max_raw);
  n["sensor"] = s;
  n["schedule"] = YAML::Node(YAML::NodeType::Sequence);
  for (const auto& e : c.schedule) {
    YAML::Node m;
    m["time_s"] = num(e.time_s);
    m["parameter"] = sim::to_string(e.parameter);
    m["value"] = num(e.value);
    m.SetStyle(YAML::EmitterStyle::Flow);
    n["schedule"].push_back(m);
  }
  n["faults"] = YAML::Node(YAML::NodeType::Sequence);
  for (const auto& f : c.faults) {
    YAML::Node m;
    m["kind"] = sim::to_string(f.kind);
    m["start_s"] = num(f.start_s);
    m["duration_s"] = bound(f.duration_s);
    if (!std::isnan(f.value)) m["value"] = num(f.value);  // NaN: a stuck fault holds its first sample
    m.SetStyle(YAML::EmitterStyle::Flow);
    n["faults"].push_back(m);
  }
  for (const char* list : {"schedule", "faults"})
    if (n[list].size() == 0) n[list].SetStyle(YAML::EmitterStyle::Flow);  // "faults: []", not a dangling []
  n["measurement"] = input_channel(c.measurement);
  n["command"] = output_channel(c.command);
  if (c.estop) n["estop"] = input_channel(*c.estop);
  if (c.watchdog) n["watchdog"] = output_channel(*c.watchdog);
  if (c.actuator_transducer) n["actuator_transducer"] = scaling(*c.actuator_transducer);
  if (c.sensor_transducer) n["sensor_transducer"] = scaling(*c.sensor_transducer);
  return n;
}

YAML::Node null_section(const hal::NullDriverConfig& c) {
  YAML::Node n;
  n["inputs"] = YAML::Node(YAML::NodeType::Sequence);
  for (const auto& in : c.inputs) {
    YAML::Node m = input_channel(in.channel);
    m["value"] = num(in.value);
    n["inputs"].push_back(m);
  }
  n["outputs"] = YAML::Node(YAML::NodeType::Sequence);
  for (const auto& out : c.outputs) n["outputs"].push_back(output_channel(out));
  return n;
}

// A frame: as the profile writes it, on one line, the id in hex as a CAN
// database lists it (0x181 reads back as the same integer).
YAML::Node can_frame_node(const hal::socketcan::CanSignal& s) {
  char id[16];
  std::snprintf(id, sizeof id, "0x%X", static_cast<unsigned>(s.id));
  YAML::Node n;
  n["id"] = std::string(id);
  n["extended"] = s.extended;
  n["dlc"] = static_cast<int>(s.dlc);
  n["start_byte"] = static_cast<int>(s.start_byte);
  n["length"] = static_cast<int>(s.length);
  n["endian"] = hal::socketcan::to_string(s.endian);
  n["signed"] = s.is_signed;
  YAML::Node c;
  c["factor"] = num(s.factor);
  c["offset"] = num(s.offset);
  n["counts_to_raw"] = c;
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

YAML::Node socketcan_section(const hal::socketcan::SocketCanDriverConfig& c) {
  YAML::Node n;
  n["interface"] = c.interface;
  n["max_frames_per_tick"] = c.max_frames_per_tick;
  YAML::Node safe;
  safe["tick_budget_s"] = num(c.safe_state.tick_budget_s);
  safe["exit_budget_s"] = num(c.safe_state.exit_budget_s);
  safe.SetStyle(YAML::EmitterStyle::Flow);
  n["safe_state"] = safe;
  YAML::Node reopen;
  reopen["max_attempts"] = c.reopen.max_attempts;
  reopen["initial_backoff_s"] = num(c.reopen.initial_backoff_s);
  reopen["max_backoff_s"] = num(c.reopen.max_backoff_s);
  reopen.SetStyle(YAML::EmitterStyle::Flow);
  n["reopen"] = reopen;
  n["inputs"] = YAML::Node(YAML::NodeType::Sequence);
  for (const auto& in : c.inputs) {
    YAML::Node m = input_channel(in.channel);
    m["frame"] = can_frame_node(in.frame);
    n["inputs"].push_back(m);
  }
  n["outputs"] = YAML::Node(YAML::NodeType::Sequence);
  for (const auto& out : c.outputs) {
    YAML::Node m = output_channel(out.channel);
    m["frame"] = can_frame_node(out.frame);
    n["outputs"].push_back(m);
  }
  for (const char* list : {"inputs", "outputs"})
    if (n[list].size() == 0) n[list].SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

}  // namespace

YAML::Node hal_to_yaml(const HalSelection& h) {
  YAML::Node n;
  n["driver"] = to_string(h.driver);
  if (h.driver == DriverKind::sim) n["sim"] = sim_section(h.sim);
  if (h.driver == DriverKind::null) n["null_driver"] = null_section(h.null_driver);
  if (h.driver == DriverKind::socketcan) n["socketcan"] = socketcan_section(h.socketcan);
  return n;
}

}  // namespace cmracd::config
