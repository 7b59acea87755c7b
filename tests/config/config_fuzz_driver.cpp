// cmracd-config-fuzz: runs the mutants scripts/fuzz_config.py generates
// through the loader in-process, as `cmracd --check-config` does (parse the
// profile with its --set overrides, then build the daemon's configure-time
// parts, which resolve the channels against the driver), and checks:
//
//   - no crash (the sanitizer build), no hang: a watchdog aborts when one
//     mutant takes longer than --timeout seconds;
//   - every refusal is a ConfigError naming file:line:key: the source is the
//     mutant's file with a line >= 1, or a --set (line 0) -- and its text is
//     "<file>:<line>: <key path or (top level)>: <rule>". Anything else that
//     escapes (std::invalid_argument, a YAML exception) is a failure;
//   - every accepted profile round-trips: describe(p) parses again, is
//     accepted by the daemon's checks too, and describes to the same text;
//   - what the generator knows: a duplicate key or section, a second
//     document, a tag, an alias... must be refused, at the line it says and
//     with the rule it names; a mutant that only moved comments or sections
//     must describe exactly like its base; a --set on a valid base is blamed
//     on a --set if it is refused.
//
// Input (stdin or a file): see scripts/fuzz_config.py, write_stream().
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <typeinfo>
#include <vector>

#include "config/config_error.hpp"
#include "config/profile.hpp"
#include "daemon/profile_run.hpp"

namespace {

using cmracd::config::ConfigError;
using cmracd::config::Profile;

struct Mutant {
  long id = 0;
  std::string base;
  std::string kind;
  std::string expect;  // any | refuse | accept | same | set
  int line = 0;        // refuse: the line the error must name (0: any)
  std::string need;    // refuse: a text the rule must contain ("" : any)
  std::string text;
  std::vector<std::string> sets;
};

std::string read_bytes(std::istream& in, std::size_t n) {
  std::string s(n, '\0');
  in.read(s.data(), static_cast<std::streamsize>(n));
  if (static_cast<std::size_t>(in.gcount()) != n) throw std::runtime_error("truncated fuzz stream");
  if (in.get() != '\n') throw std::runtime_error("fuzz stream: a record does not end in a newline");
  return s;
}

// The configure-time part of --check-config: every name resolved against the driver.
Profile checked(const std::string& text, const std::string& file, const std::vector<std::string>& sets) {
  return cmracd::config::parse_profile(text, file, sets, [](const Profile& p) {
    const cmracd::daemon::ProfileRun run(p);
    (void)run;
  });
}

// Why a refusal does not name file:line:key, or "" when it does.
std::string badly_located(const ConfigError& e, const std::string& file) {
  const bool from_set = e.file().rfind("--set ", 0) == 0;
  if (!from_set && e.file() != file) return "names file '" + e.file() + "', not '" + file + "'";
  if (!from_set && e.line() < 1) return "has no line";
  if (e.rule().empty()) return "has no rule";
  std::string expected = ConfigError::printable(e.file());
  if (e.line() > 0) expected += ":" + std::to_string(e.line());
  expected += ": " + (e.key_path().empty() ? std::string("(top level)") : ConfigError::printable(e.key_path())) + ": " +
              ConfigError::printable(e.rule());
  if (expected != e.what()) return "does not read file:line: key: rule";
  return "";
}

struct Stats {
  long run = 0, refused = 0, accepted = 0, failed = 0;
  std::map<std::string, std::pair<long, long>> by_kind;  // kind -> (refused, accepted)
};

std::atomic<long> g_current{-1};
std::atomic<long long> g_started_ms{0};

long long now_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

int main(int argc, char** argv) {
  std::string input = "-";
  double timeout_s = 10.0;
  int max_reports = 20;
  std::string trace_file;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--timeout" && i + 1 < argc) timeout_s = std::atof(argv[++i]);
    else if (a == "--trace" && i + 1 < argc) trace_file = argv[++i];
    else if (a == "--max-reports" && i + 1 < argc) max_reports = std::atoi(argv[++i]);
    else input = a;
  }
  std::ifstream file_in;
  if (input != "-") {
    file_in.open(input, std::ios::binary);
    if (!file_in) {
      std::cerr << "cmracd-config-fuzz: cannot open " << input << "\n";
      return 2;
    }
  }
  std::istream& in = input == "-" ? std::cin : file_in;
  std::FILE* trace = trace_file.empty() ? nullptr : std::fopen(trace_file.c_str(), "w");

  // No hang: one mutant may take at most timeout_s.
  std::atomic<bool> done{false};
  std::thread watchdog([&] {
    while (!done.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      const long id = g_current.load();
      if (id >= 0 && now_ms() - g_started_ms.load() > static_cast<long long>(timeout_s * 1000)) {
        std::fprintf(stderr, "cmracd-config-fuzz: mutant %ld takes longer than %g s: a hang\n", id, timeout_s);
        std::abort();
      }
    }
  });

  std::map<std::string, std::string> base_text, base_describe;
  Stats st;
  int reports = 0;
  const auto fail = [&](const Mutant& m, const std::string& why) {
    ++st.failed;
    if (reports++ < max_reports)
      std::cerr << "FAIL mutant " << m.id << " (" << m.kind << ", from " << m.base << "): " << why << "\n";
  };
  const auto t0 = std::chrono::steady_clock::now();
  std::string word;
  try {
    std::string header;
    std::getline(in, header);
    if (header != "CMRACD-FUZZ 1") throw std::runtime_error("not a cmracd fuzz stream");
    while (in >> word) {
      if (word == "END") break;
      if (word == "BASE") {
        std::string name;
        std::size_t n = 0;
        in >> name >> n;
        in.get();
        base_text[name] = read_bytes(in, n);
        base_describe[name] = cmracd::config::describe(checked(base_text[name], name, {}));
        continue;
      }
      if (word != "MUTANT") throw std::runtime_error("fuzz stream: unexpected record '" + word + "'");
      Mutant m;
      std::size_t nsets = 0, nbytes = 0;
      in >> m.id >> m.base >> m.kind >> m.expect >> m.line >> m.need >> nsets >> nbytes;
      in.get();
      if (m.need == "-") m.need.clear();
      for (char& c : m.need)
        if (c == '_') c = ' ';
      m.text = read_bytes(in, nbytes);
      for (std::size_t i = 0; i < nsets; ++i) {
        std::string set_word;
        std::size_t n = 0;
        in >> set_word >> n;
        in.get();
        m.sets.push_back(read_bytes(in, n));
      }
      if (!base_text.count(m.base)) throw std::runtime_error("fuzz stream: unknown base " + m.base);
      if (trace) {
        std::fprintf(trace, "%ld\n", m.id);
        std::fflush(trace);
      }
      g_started_ms.store(now_ms());
      g_current.store(m.id);
      ++st.run;
      auto& kind = st.by_kind[m.kind];
      const std::string& file = m.base;  // the mutant is loaded under its base's name
      try {
        const Profile p = checked(m.text, file, m.sets);
        ++st.accepted;
        ++kind.second;
        if (m.expect == "refuse") fail(m, "accepted, but must be refused" + (m.need.empty() ? "" : " (" + m.need + ")"));
        const std::string d1 = cmracd::config::describe(p);
        std::string d2;
        try {
          d2 = cmracd::config::describe(checked(d1, file, {}));
        } catch (const std::exception& e) {
          fail(m, std::string("its describe() does not load again: ") + e.what() + "\n--- describe:\n" + d1);
          continue;
        }
        if (d1 != d2) fail(m, "describe(parse(describe(p))) != describe(p)\n--- first:\n" + d1 + "--- second:\n" + d2);
        if (m.expect == "same" && d1 != base_describe[m.base])
          fail(m, "describes differently from its base, but only comments, blank lines or the order changed");
      } catch (const ConfigError& e) {
        ++st.refused;
        ++kind.first;
        const std::string where = badly_located(e, file);
        if (!where.empty()) fail(m, "the refusal " + where + ": " + e.what());
        if (m.expect == "accept" || m.expect == "same") fail(m, std::string("refused, but must be accepted: ") + e.what());
        if (m.expect == "set" && e.file().rfind("--set ", 0) != 0)
          fail(m, std::string("an override on a valid profile is refused, but not blamed on a --set: ") + e.what());
        if (m.expect == "refuse") {
          if (m.line > 0 && e.line() != m.line)
            fail(m, "refused at line " + std::to_string(e.line()) + ", not " + std::to_string(m.line) + ": " + e.what());
          if (!m.need.empty() && e.rule().find(m.need) == std::string::npos)
            fail(m, "refused, but the rule does not say '" + m.need + "': " + e.what());
        }
      } catch (const std::exception& e) {
        fail(m, std::string("escaped as a ") + typeid(e).name() + ", not a ConfigError: " + e.what());
      }
      g_current.store(-1);
    }
  } catch (const std::exception& e) {
    std::cerr << "cmracd-config-fuzz: " << e.what() << "\n";
    done.store(true);
    watchdog.join();
    return 2;
  }
  g_current.store(-1);
  done.store(true);
  watchdog.join();
  if (trace) std::fclose(trace);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // For scripts/fuzz_config.py, which adds up the drivers it runs side by side.
  std::printf("TOTAL %ld %ld %ld %ld %.3f\n", st.run, st.refused, st.accepted, st.failed, secs);
  for (const auto& [k, n] : st.by_kind) std::printf("KIND %s %ld %ld\n", k.c_str(), n.first, n.second);
  if (word != "END") {
    std::cerr << "cmracd-config-fuzz: the stream ended without END\n";
    return 2;
  }
  return st.failed == 0 ? 0 : 1;
}
