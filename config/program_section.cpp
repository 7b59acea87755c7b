#include "config/program_section.hpp"

#include "config/yaml_section.hpp"

namespace cmracd::config {

namespace {

control::ReferenceProgramConfig parse_program(const YamlSection& p) {
  using control::ProgramKind;
  control::ReferenceProgramConfig c;
  const std::string kind =
      p.choice("kind", {"constant", "step", "staircase", "square", "sine", "prbs", "chirp", "ramp", "propeller"});
  c.kind = control::program_kind_from_string(kind);
  c.offset = p.number_or("offset", 0.0, Range::any());
  const bool shaped = c.kind != ProgramKind::constant && c.kind != ProgramKind::staircase &&
                      c.kind != ProgramKind::propeller;
  if (shaped) c.amplitude = p.number("amplitude", Range::any());
  c.start_s = p.number_or("start_s", 0.0, Range::non_negative());
  switch (c.kind) {
    case ProgramKind::square:
    case ProgramKind::sine:
    case ProgramKind::ramp:
    case ProgramKind::chirp: c.period_s = p.number("period_s", Range::positive()); break;
    case ProgramKind::staircase: {
      c.period_s = p.number("period_s", Range::positive());
      const auto levels = p.numbers("levels", 1, control::kMaxStaircaseLevels);
      c.n_levels = static_cast<int>(levels.size());
      for (std::size_t i = 0; i < levels.size(); ++i) c.levels[i] = levels[i];
      break;
    }
    default: break;
  }
  if (c.kind == ProgramKind::prbs) {
    c.hold_s = p.number("hold_s", Range::positive());
    c.seed = static_cast<std::uint32_t>(p.integer_or("seed", 1, 1, 2147483647L));
  }
  if (c.kind == ProgramKind::chirp) {
    c.f0_hz = p.number("f0_hz", Range::positive());
    c.f1_hz = p.number("f1_hz", Range::positive());
  }
  if (c.kind == ProgramKind::propeller) c.propeller_k = p.number("k_nm_per_rpm2", Range::positive());
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    p.fail("", e.what());
  }
  p.finish();
  return c;
}

}  // namespace

ReferenceSettings parse_reference(const YamlSection& r, double period_s) {
  ReferenceSettings s;
  s.program = parse_program(r.section("program"));
  s.prefilter.period_s = period_s;
  s.prefilter.time_constant_s = r.number_or("prefilter_time_constant_s", 0.0, Range::non_negative());
  r.finish();
  return s;
}

void describe_reference(std::ostream& os, const control::ReferenceProgramConfig& c,
                        const control::PrefilterConfig& prefilter) {
  using control::ProgramKind;
  os << "reference:\n  program:\n    kind: " << control::to_string(c.kind) << "\n    offset: " << c.offset << "\n";
  if (c.kind != ProgramKind::constant && c.kind != ProgramKind::staircase && c.kind != ProgramKind::propeller)
    os << "    amplitude: " << c.amplitude << "\n";
  os << "    start_s: " << c.start_s << "\n";
  switch (c.kind) {
    case ProgramKind::square:
    case ProgramKind::sine:
    case ProgramKind::ramp:
    case ProgramKind::chirp: os << "    period_s: " << c.period_s << "\n"; break;
    case ProgramKind::staircase:
      os << "    period_s: " << c.period_s << "\n    levels: [";
      for (int i = 0; i < c.n_levels; ++i) os << (i ? ", " : "") << c.levels[static_cast<std::size_t>(i)];
      os << "]\n";
      break;
    default: break;
  }
  if (c.kind == ProgramKind::prbs) os << "    hold_s: " << c.hold_s << "\n    seed: " << c.seed << "\n";
  if (c.kind == ProgramKind::chirp) os << "    f0_hz: " << c.f0_hz << "\n    f1_hz: " << c.f1_hz << "\n";
  if (c.kind == ProgramKind::propeller) os << "    k_nm_per_rpm2: " << c.propeller_k << "\n";
  os << "  prefilter_time_constant_s: " << prefilter.time_constant_s << "\n";
}

}  // namespace cmracd::config
