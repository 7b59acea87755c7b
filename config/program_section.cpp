#include "config/program_section.hpp"

#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "config/yaml_section.hpp"

namespace cmracd::config {

namespace {

using control::ProgramKind;
using P = control::ReferenceProgramConfig;

// A key that only some kinds read: elsewhere it is an unknown key.
auto for_kinds(std::initializer_list<ProgramKind> kinds) {
  return [set = std::vector<ProgramKind>(kinds)](const P& p) {
    for (ProgramKind k : set)
      if (p.kind == k) return true;
    return false;
  };
}

const KeyTable<P>& program_keys() {
  static const KeyTable<P> t = [] {
    using K = ProgramKind;
    std::vector<std::pair<std::string, ProgramKind>> kinds;
    for (K k : {K::constant, K::step, K::staircase, K::square, K::sine, K::prbs, K::chirp, K::ramp, K::propeller})
      kinds.emplace_back(control::to_string(k), k);
    KeyTable<P> k;
    k.choice("kind", &P::kind, kinds, "the shape; every program is `offset + amplitude × shape`", Presence::required);
    k.number("offset", &P::offset, Range::any(), "output unit", "added to the shape (all kinds)");
    k.number("amplitude", &P::amplitude, Range::any(), "output unit", "the shape's size (step, square, sine, prbs, chirp, ramp)",
             Presence::required)
        .applies_if(for_kinds({K::step, K::square, K::sine, K::prbs, K::chirp, K::ramp}));
    k.number("start_s", &P::start_s, Range::non_negative(), "s", "when the shape starts (all kinds)");
    k.number("period_s", &P::period_s, Range::positive(), "s",
             "period: square, sine; sweep duration: chirp; rise time: ramp; dwell: staircase", Presence::required)
        .applies_if(for_kinds({K::square, K::sine, K::chirp, K::ramp, K::staircase}));
    k.custom(
         "levels",
         [](const YamlSection& s, P& p, Over) {
           const std::vector<double> levels = s.numbers("levels", 1, control::kMaxStaircaseLevels);
           p.n_levels = static_cast<int>(levels.size());
           for (std::size_t i = 0; i < levels.size(); ++i) p.levels[i] = levels[i];
         },
         [](std::ostream& os, const P& p, int indent) {
           os << std::string(static_cast<std::size_t>(indent), ' ') << "levels: [";
           for (int i = 0; i < p.n_levels; ++i) os << (i ? ", " : "") << p.levels[static_cast<std::size_t>(i)];
           os << "]\n";
         },
         {{"levels", "list of numbers", "output unit", "required", "1 .. 32 finite numbers", "the levels, in turn (staircase)"}})
        .applies_if(for_kinds({K::staircase}));
    k.number("hold_s", &P::hold_s, Range::positive(), "s", "bit time (prbs)", Presence::required)
        .applies_if(for_kinds({K::prbs}));
    k.integer("seed", &P::seed, 1, 2147483647L, "", "the sequence's seed (prbs)").applies_if(for_kinds({K::prbs})).allowed("1 .. 2³¹−1");
    k.number("f0_hz", &P::f0_hz, Range::positive(), "Hz", "chirp: start frequency", Presence::required)
        .applies_if(for_kinds({K::chirp}));
    k.number("f1_hz", &P::f1_hz, Range::positive(), "Hz", "chirp: end frequency", Presence::required)
        .applies_if(for_kinds({K::chirp}));
    k.number("k_nm_per_rpm2", &P::propeller_k, Range::positive(), "Nm/rpm²",
             "propeller: set-point = offset + k n² from `loop.speed_channel`", Presence::required)
        .applies_if(for_kinds({K::propeller}));
    return k;
  }();
  return t;
}

}  // namespace

const KeyTable<ReferenceSettings>& reference_keys() {
  static const KeyTable<ReferenceSettings> t = [] {
    KeyTable<ReferenceSettings> k;
    k.custom(
        "program",
        [](const YamlSection& r, ReferenceSettings& s, Over) {
          const YamlSection p = r.section("program");
          program_keys().read(p, s.program);
          try {
            s.program.validate();
          } catch (const std::invalid_argument& e) {
            p.fail("", e.what());
          }
        },
        [](std::ostream& os, const ReferenceSettings& s, int indent) {
          os << std::string(static_cast<std::size_t>(indent), ' ') << "program:\n";
          program_keys().write(os, s.program, indent + 2);
        },
        {{"program", "mapping", "—", "required", "below", "the set-point program"}});
    KeyTable<control::PrefilterConfig> prefilter;  // its period_s is the loop's, not a key
    prefilter.number("prefilter_time_constant_s", &control::PrefilterConfig::time_constant_s, Range::non_negative(),
                     "s", "first-order set-point prefilter, seed §5.1.1")
        .default_means("off");
    k.merge(&ReferenceSettings::prefilter, prefilter);
    return k;
  }();
  return t;
}

std::vector<KeyRow> program_rows() { return program_keys().rows(); }

ReferenceSettings parse_reference(const YamlSection& r, double period_s) {
  ReferenceSettings s;
  reference_keys().read(r, s);
  s.prefilter.period_s = period_s;
  return s;
}

void describe_reference(std::ostream& os, const control::ReferenceProgramConfig& program,
                        const control::PrefilterConfig& prefilter) {
  ReferenceSettings s;
  s.program = program;
  s.prefilter = prefilter;
  os << "reference:\n";
  reference_keys().write(os, s, 2);
}

}  // namespace cmracd::config
