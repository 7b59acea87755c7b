// Seeded random input through framing + dispatcher, with a fake loop that
// applies, refuses or stalls at random and a clock that jumps: nothing may
// crash or throw, and every reply must be one JSON object with a
// "parameters" object (and, for an error, an "error" string).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <random>

#include "daemon/operator/dispatcher.hpp"
#include "daemon/operator/message_framing.hpp"
#include "daemon/operator/protocol.hpp"
#include "tests/daemon/operator/operator_test_support.hpp"

#if defined(__SANITIZE_ADDRESS__)
// This binary only: allocation stacks are not recorded (a report still
// names the faulting access and its stack). Recording them is most of the
// ASan cost of 2 x 10^5 JSON round trips, and the suite runs on 2 cores.
extern "C" const char* __asan_default_options() { return "malloc_context_size=0"; }
#endif

namespace cmracd::daemon::op {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

constexpr int kClients = 4;

// 10^5 of each kind by default; CMRACD_FUZZ_ITERATIONS for a longer soak.
int iterations() {
  const char* env = std::getenv("CMRACD_FUZZ_ITERATIONS");
  const int n = env != nullptr ? std::atoi(env) : 0;
  return n > 0 ? n : 100000;
}
constexpr std::size_t kMaxMessage = 2048;

class FuzzHarness {
 public:
  explicit FuzzHarness(std::uint64_t seed) : rng_(seed), loop_{port_, {}} {
    DispatcherOptions o;
    o.parse_program = test::fake_program_parser;
    o.identity = {1000, 1000};
    o.reply_timeout = 50ms;
    dispatcher_ = std::make_unique<Dispatcher>(port_, test::two_controller_service(), o);
    for (int i = 0; i < kClients; ++i) framers_.emplace_back(kMaxMessage);
    StatusSnapshot s;
    s.n_theta = 2;
    port_.status.store(s);
  }

  // Bytes from one client, cut into random reads.
  void feed(int client, const std::string& bytes) {
    std::size_t i = 0;
    while (i < bytes.size()) {
      const std::size_t n = std::min<std::size_t>(bytes.size() - i, 1 + rng_() % 64);
      framers_[client].append(std::string_view(bytes).substr(i, n));
      i += n;
      std::string m;
      for (;;) {
        const FrameStatus s = framers_[client].next(m);
        if (s == FrameStatus::need_more) break;
        if (s == FrameStatus::overflow) {
          dispatcher_->message_too_long(id(client), kMaxMessage, out_);
          disconnect(client);
          break;
        }
        dispatcher_->handle(id(client), peer(client), m, now_, out_);
        ++messages_;
      }
    }
    background();
  }

  // What the rest of the system does meanwhile.
  void background() {
    now_ += std::chrono::milliseconds(rng_() % 30);
    const auto r = rng_() % 10;
    if (r < 6) {  // the loop answers (or, otherwise, stalls this round)
      loop_.answer_all(r < 4 ? Outcome::applied : Outcome::refused, rng_() % 1000, "random refusal \xff");
    }
    if (rng_() % 50 == 0) disconnect(static_cast<int>(rng_() % kClients));
    dispatcher_->drain_replies(now_, out_);
    dispatcher_->tick(now_, out_);
    check_replies();
  }

  std::mt19937_64& rng() { return rng_; }
  std::uint64_t replies() const { return replies_; }
  std::uint64_t errors() const { return errors_; }
  std::uint64_t applied() const { return applied_; }
  std::uint64_t messages() const { return messages_; }

 private:
  ClientId id(int client) const { return static_cast<ClientId>(client) + generation_[client] * 100; }
  // Clients 0, 1 may change things; 2 is a stranger; 3 changes identity.
  PeerCredentials peer(int client) const {
    if (client == 2) return {42, 5000, 5000};
    if (client == 3) return {43, generation_[3] % 2 ? 5000 : 0, 5000};
    return {40 + client, 1000, 1000};
  }
  void disconnect(int client) {
    dispatcher_->on_disconnect(id(client));
    ++generation_[client];
    framers_[client] = MessageFramer(kMaxMessage);
  }
  void check_replies() {
    for (const Outgoing& o : out_) {
      ++replies_;
      ReplyShape shape;
      ASSERT_TRUE(json::sax_parse(o.message, &shape)) << o.message;
      ASSERT_TRUE(shape.well_formed()) << o.message;
      ASSERT_NE(shape.error, protocol::kInternalError) << o.message;
      if (shape.has_error) ++errors_;
      else if (shape.applied) ++applied_;
    }
    out_.clear();
  }

  // Checks a reply's shape while parsing it, without building the tree
  // (the fuzz test's budget under ASan): an object whose "parameters" is an
  // object and whose "error", if any, is a string.
  struct ReplyShape {
    int depth = 0;
    bool top_is_object = false, has_parameters = false, parameters_object = false;
    bool has_error = false, error_string = false, applied = false, bad = false;
    std::string error, top_key, parameters_key;
    bool well_formed() const {
      return !bad && top_is_object && has_parameters && parameters_object && (!has_error || error_string);
    }
    bool value_at_top(bool is_object, bool is_string, const std::string* text) {
      if (depth == 1 && top_key == "parameters") {
        has_parameters = true;
        parameters_object = is_object;
      }
      if (depth == 1 && top_key == "error") {
        has_error = true;
        error_string = is_string;
        if (text != nullptr) error = *text;
      }
      return true;
    }
    bool scalar(const std::string* text = nullptr) {
      if (depth == 0) bad = true;
      if (depth == 2 && parameters_key == "outcome" && text != nullptr && *text == "applied") applied = true;
      return value_at_top(false, text != nullptr, text);
    }
    bool null() { return scalar(); }
    bool boolean(bool) { return scalar(); }
    bool number_integer(json::number_integer_t) { return scalar(); }
    bool number_unsigned(json::number_unsigned_t) { return scalar(); }
    bool number_float(json::number_float_t, const json::string_t&) { return scalar(); }
    bool string(json::string_t& v) { return scalar(&v); }
    bool binary(json::binary_t&) { return scalar(); }
    bool start_object(std::size_t) {
      if (depth == 0) top_is_object = true;
      value_at_top(true, false, nullptr);
      ++depth;
      return true;
    }
    bool key(json::string_t& k) {
      if (depth == 1) top_key = k;
      if (depth == 2) parameters_key = k;
      return true;
    }
    bool end_object() {
      --depth;
      return true;
    }
    bool start_array(std::size_t) {
      if (depth == 0) bad = true;
      value_at_top(false, false, nullptr);
      ++depth;
      return true;
    }
    bool end_array() {
      --depth;
      return true;
    }
    bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) { return false; }
  };

  std::mt19937_64 rng_;
  LoopPort port_;
  test::FakeLoop loop_;
  std::unique_ptr<Dispatcher> dispatcher_;
  std::vector<MessageFramer> framers_;
  std::uint64_t generation_[kClients] = {};
  std::vector<Outgoing> out_;
  Dispatcher::Clock::time_point now_{std::chrono::seconds(1)};
  std::uint64_t replies_ = 0, errors_ = 0, applied_ = 0, messages_ = 0;
};

// Bytes biased towards what JSON and framing are made of.
std::string random_bytes(std::mt19937_64& rng) {
  static const std::string alphabet = std::string("{}[]\":,\\ntruefalsnul0123456789.-eE ") + '\0';
  const std::size_t n = rng() % 100;
  std::string s;
  for (std::size_t i = 0; i < n; ++i) {
    const auto r = rng() % 4;
    s.push_back(r == 0 ? static_cast<char>(rng() % 256) : alphabet[rng() % alphabet.size()]);
  }
  if (rng() % 20 == 0) s.append(kMaxMessage + 10, 'x');  // sometimes over-long
  return s;
}

std::string random_name(std::mt19937_64& rng) {
  static const char* names[] = {"value", "ramp_per_s", "program", "to", "name", "rate_hz", "interface", "kind",
                                "offset", "amplitude", "period_s", "parameters", "method", "more", "x", ""};
  if (rng() % 8 == 0) return std::string(1 + rng() % 5, static_cast<char>('a' + rng() % 26));
  return names[rng() % std::size(names)];
}

json random_value(std::mt19937_64& rng, int depth) {
  switch (rng() % (depth > 3 ? 7 : 9)) {
    case 0: return nullptr;
    case 1: return rng() % 2 == 0;
    case 2: return static_cast<std::int64_t>(rng()) >> (rng() % 64);
    case 3: {
      const double special[] = {0.0, -0.0, 1e308, -1e308, 5e-324, 0.1, 40.0, 1e9};
      return rng() % 2 ? special[rng() % std::size(special)] : static_cast<double>(rng() % 2000) / 7.0 - 100.0;
    }
    case 4: {
      static const char* strings[] = {"cmrac", "pi", "square", "constant", "io.cmracd.Control", "org.varlink.service", "", "\xc3\xa9"};
      return strings[rng() % std::size(strings)];
    }
    case 5: return random_name(rng);
    case 6: return static_cast<std::uint64_t>(rng());
    case 7: {
      json a = json::array();
      for (int i = 0, n = static_cast<int>(rng() % 4); i < n; ++i) a.push_back(random_value(rng, depth + 1));
      return a;
    }
    default: {
      json o = json::object();
      for (int i = 0, n = static_cast<int>(rng() % 4); i < n; ++i) o[random_name(rng)] = random_value(rng, depth + 1);
      return o;
    }
  }
}

std::string random_method(std::mt19937_64& rng) {
  const auto& methods = protocol::all_methods();
  switch (rng() % 8) {
    case 0: return "io.cmracd.Control." + random_name(rng);
    case 1: return random_name(rng);
    default: return methods[rng() % methods.size()].name;
  }
}

json random_call(std::mt19937_64& rng) {
  if (rng() % 20 == 0) return random_value(rng, 0);  // not even an object, mostly
  json j = json::object();
  if (rng() % 30 != 0) j["method"] = rng() % 30 == 0 ? random_value(rng, 1) : json(random_method(rng));
  const auto p = rng() % 10;
  if (p < 7) {
    json params = json::object();
    for (int i = 0, n = static_cast<int>(rng() % 3); i < n; ++i) params[random_name(rng)] = random_value(rng, 1);
    if (rng() % 3 == 0) params["value"] = random_value(rng, 1);
    if (rng() % 4 == 0) params["program"] = json{{"kind", random_value(rng, 2)}, {"offset", random_value(rng, 2)}};
    j["parameters"] = params;
  } else if (p < 9) {
    j["parameters"] = random_value(rng, 1);
  }
  if (rng() % 4 == 0) j["more"] = rng() % 5 == 0 ? random_value(rng, 1) : json(true);
  if (rng() % 10 == 0) j["oneway"] = rng() % 5 == 0 ? random_value(rng, 1) : json(true);
  return j;
}

TEST(OperatorFuzz, RandomBytesThroughFramingAndDispatcher) {
  FuzzHarness h(20261221);
  const int n = iterations();
  for (int i = 0; i < n; ++i) {
    h.feed(static_cast<int>(h.rng()() % kClients), random_bytes(h.rng()));
    if (::testing::Test::HasFatalFailure()) return;
  }
  EXPECT_GT(h.replies(), static_cast<std::uint64_t>(n / 10));  // the inputs did reach the dispatcher
  EXPECT_EQ(h.replies(), h.errors());  // random bytes are never a valid call
}

TEST(OperatorFuzz, RandomJsonDocumentsThroughFramingAndDispatcher) {
  FuzzHarness h(4242);
  const int n = iterations();
  for (int i = 0; i < n; ++i) {
    const int client = static_cast<int>(h.rng()() % kClients);
    std::string text = random_call(h.rng()).dump(-1, ' ', false, json::error_handler_t::replace);
    if (h.rng()() % 16 == 0 && !text.empty()) text[h.rng()() % text.size()] = static_cast<char>(h.rng()() % 256);
    if (h.rng()() % 8 == 0) {
      // Take control first so changing calls get through to the loop.
      h.feed(client, test::call("io.cmracd.Control.TakeControl") + '\0');
    }
    h.feed(client, text + '\0');
    if (::testing::Test::HasFatalFailure()) return;
  }
  const auto un = static_cast<std::uint64_t>(n);
  EXPECT_GT(h.messages(), un);
  EXPECT_GT(h.replies(), un / 2);
  EXPECT_GT(h.applied(), un / 1000);          // commands made it to the loop and back
  EXPECT_GT(h.replies() - h.errors(), un / 20);  // and plenty of calls succeeded
}

}  // namespace
}  // namespace cmracd::daemon::op
