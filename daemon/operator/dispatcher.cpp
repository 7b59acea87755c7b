#include "daemon/operator/dispatcher.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>

#include "daemon/operator/interface_description.hpp"
#include "daemon/operator/protocol.hpp"
#include "daemon/operator/status_json.hpp"

namespace cmracd::daemon::op {

using nlohmann::json;

struct Dispatcher::Call {
  ClientId client = 0;
  protocol::MethodSpec spec{};
  json parameters;
  bool oneway = false;
  bool more = false;
};

namespace {

// True when the JSON text nests no deeper than max_depth. Checked on the raw
// bytes before parsing: the parser itself copes with any depth, but whatever
// later walks the tree recursively (dumping, the program parser) might not.
bool nesting_within(std::string_view text, int max_depth) {
  int depth = 0;
  bool in_string = false;
  bool escaped = false;
  for (const char c : text) {
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) return false;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return true;
}

// Why `text` is not JSON, found by a second pass that builds nothing: no
// exception is thrown for a client's bad input (they are slow, and the
// socket's thread would pay for every garbage message).
class ErrorOnlySax {
 public:
  std::string error = "invalid";
  bool null() { return true; }
  bool boolean(bool) { return true; }
  bool number_integer(json::number_integer_t) { return true; }
  bool number_unsigned(json::number_unsigned_t) { return true; }
  bool number_float(json::number_float_t, const json::string_t&) { return true; }
  bool string(json::string_t&) { return true; }
  bool binary(json::binary_t&) { return true; }
  bool start_object(std::size_t) { return true; }
  bool key(json::string_t&) { return true; }
  bool end_object() { return true; }
  bool start_array(std::size_t) { return true; }
  bool end_array() { return true; }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) {
    error = e.what();
    return false;
  }
};

std::string parse_error_of(std::string_view text) {
  ErrorOnlySax sax;
  json::sax_parse(text, &sax);
  return sax.error;
}

std::chrono::nanoseconds default_timeout(double period_s) {
  const double five_periods_ns = std::isfinite(period_s) && period_s > 0.0 ? 5.0 * period_s * 1e9 : 0.0;
  const double ns = std::min(std::max(1e9, five_periods_ns), 3600e9);
  return std::chrono::nanoseconds(static_cast<std::int64_t>(ns));
}

std::string reason_text(const LoopReply& r) {
  const std::size_t n = strnlen(r.reason.data(), r.reason.size());
  return n == 0 ? std::string("refused") : std::string(r.reason.data(), n);
}

}  // namespace

Dispatcher::Dispatcher(LoopPort& port, ServiceInfo info, DispatcherOptions options)
    : port_(port), info_(std::move(info)), options_(std::move(options)), next_command_id_(options_.first_command_id) {
  reply_timeout_ = options_.reply_timeout.count() > 0 ? options_.reply_timeout : default_timeout(info_.period_s);
}

void Dispatcher::log(const std::string& line) const {
  if (!options_.log) return;
  try {
    options_.log(line);
  } catch (...) {
    // The journal sink failing must not cost the operator the reply.
  }
}

Dispatcher::ClientState& Dispatcher::client_state(ClientId client, const PeerCredentials& peer) {
  auto [it, inserted] = clients_.try_emplace(client);
  if (inserted) it->second.peer = peer;
  return it->second;
}

void Dispatcher::handle(ClientId client, const PeerCredentials& peer, std::string_view message, Clock::time_point now,
                        std::vector<Outgoing>& out) {
  ClientState& state = client_state(client, peer);
  if (state.pending) {
    if (state.queued.size() >= options_.max_queued_calls) {
      out.push_back({client, protocol::error(protocol::kTooManyCalls, {{"max_calls", options_.max_queued_calls}}), true});
      return;
    }
    state.queued.emplace_back(message);
    return;
  }
  process(client, state, message, now, out);
}

void Dispatcher::message_too_long(ClientId client, std::size_t max_bytes, std::vector<Outgoing>& out) {
  out.push_back({client, protocol::error(protocol::kMessageTooLong, {{"max_bytes", max_bytes}}), true});
}

void Dispatcher::process(ClientId client, ClientState& state, std::string_view message, Clock::time_point now,
                         std::vector<Outgoing>& out) {
  const auto malformed = [&](const std::string& reason) {
    out.push_back({client, protocol::error(protocol::kMalformedMessage, {{"reason", reason}})});
  };
  try {
    if (!nesting_within(message, kMaxNesting)) {
      malformed("nested deeper than " + std::to_string(kMaxNesting) + " levels");
      return;
    }
    json j = json::parse(message, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded()) return malformed("not JSON: " + parse_error_of(message));
    if (!j.is_object()) return malformed("not a JSON object");
    const auto method = j.find("method");
    if (method == j.end() || !method->is_string()) return malformed("no \"method\" string");
    Call call;
    call.client = client;
    for (const char* flag : {"oneway", "more"}) {
      const auto f = j.find(flag);
      if (f != j.end() && !f->is_boolean() && !f->is_null()) return malformed(std::string("\"") + flag + "\" is not a boolean");
      if (f != j.end() && f->is_boolean() && f->get<bool>()) (std::strcmp(flag, "oneway") == 0 ? call.oneway : call.more) = true;
    }
    const std::string& name = method->get_ref<const std::string&>();
    const auto params = j.find("parameters");
    call.parameters = params == j.end() || params->is_null() ? json::object() : *params;
    // A oneway call gets no reply at all, not even an error (varlink).
    std::vector<Outgoing> replies;
    if (!call.parameters.is_object()) {
      replies.push_back({client, protocol::error(protocol::kInvalidParameter, {{"parameter", "parameters"}})});
    } else if (const auto spec = protocol::find_method(name)) {
      call.spec = *spec;
      dispatch(call, state, now, replies);
    } else {
      replies.push_back({client, protocol::error(protocol::kMethodNotFound, {{"method", name}})});
    }
    if (!call.oneway) out.insert(out.end(), replies.begin(), replies.end());
  } catch (const std::exception& e) {
    out.push_back({client, protocol::error(protocol::kInternalError, {{"reason", e.what()}})});
  } catch (...) {
    out.push_back({client, protocol::error(protocol::kInternalError, {{"reason", "unknown exception"}})});
  }
}

void Dispatcher::dispatch(const Call& call, ClientState& state, Clock::time_point now, std::vector<Outgoing>& out) {
  using protocol::MethodClass;
  const auto invalid = [&](const std::string& parameter) {
    out.push_back({call.client, protocol::error(protocol::kInvalidParameter, {{"parameter", parameter}})});
  };
  const auto no_parameters = [&]() {
    const auto bad = unknown_parameter(call.parameters, {});
    if (bad) invalid(*bad);
    return !bad;
  };
  switch (call.spec.cls) {
    case MethodClass::get_info: {
      if (!no_parameters()) return;
      json interfaces = json::array({protocol::kServiceInterface, protocol::kControlInterface});
      out.push_back({call.client, protocol::reply({{"vendor", options_.vendor},
                                                   {"product", "cmracd"},
                                                   {"version", info_.version},
                                                   {"url", options_.url},
                                                   {"interfaces", interfaces}})});
      return;
    }
    case MethodClass::get_interface_description: {
      if (const auto bad = unknown_parameter(call.parameters, {"interface"})) return invalid(*bad);
      const auto it = call.parameters.find("interface");
      if (it == call.parameters.end() || !it->is_string()) return invalid("interface");
      const std::string& iface = it->get_ref<const std::string&>();
      std::string_view text;
      if (iface == protocol::kControlInterface) text = control_interface_description();
      else if (iface == protocol::kServiceInterface) text = service_interface_description();
      else {
        out.push_back({call.client, protocol::error(protocol::kInterfaceNotFound, {{"interface", iface}})});
        return;
      }
      out.push_back({call.client, protocol::reply({{"description", std::string(text)}})});
      return;
    }
    case MethodClass::get_status:
      if (no_parameters()) out.push_back({call.client, status_reply(false)});
      return;
    case MethodClass::get_timing: {
      if (!no_parameters()) return;
      StatusSnapshot s;
      port_.status.load(s);
      out.push_back({call.client, protocol::reply({{"tick", s.tick}, {"timing", timing_json(s.timing)}})});
      return;
    }
    case MethodClass::watch: return watch(call, state, now, out);
    case MethodClass::take_control: return take_control(call, state, out);
    case MethodClass::release_control: return release_control(call, out);
    case MethodClass::command: return command(call, state, now, out);
  }
}

std::string Dispatcher::status_reply(bool continues) const {
  StatusSnapshot s;  // before the first tick: the defaults, state INIT
  port_.status.load(s);
  json status = status_json(s, info_);
  status["owner"] = ownership_.held() ? json(ownership_.owner_description()) : json(nullptr);
  return protocol::reply({{"status", std::move(status)}}, continues);
}

void Dispatcher::watch(const Call& call, ClientState& state, Clock::time_point now, std::vector<Outgoing>& out) {
  if (!call.more) {
    out.push_back({call.client, protocol::error(protocol::kExpectedMore)});
    return;
  }
  if (const auto bad = unknown_parameter(call.parameters, {"rate_hz"})) {
    out.push_back({call.client, protocol::error(protocol::kInvalidParameter, {{"parameter", *bad}})});
    return;
  }
  double rate_hz = kDefaultWatchRateHz;
  const auto it = call.parameters.find("rate_hz");
  if (it != call.parameters.end() && !it->is_null()) {
    const auto rate = finite_number(*it);
    if (!rate || *rate < kMinWatchRateHz || *rate > kMaxWatchRateHz) {
      out.push_back({call.client, protocol::error(protocol::kInvalidParameter,
                                                  {{"parameter", "rate_hz"}, {"min", kMinWatchRateHz}, {"max", kMaxWatchRateHz}})});
      return;
    }
    rate_hz = *rate;
  }
  const auto interval = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
  state.watch = WatchStream{interval, now + interval};
  out.push_back({call.client, status_reply(true)});
}

void Dispatcher::take_control(const Call& call, ClientState& state, std::vector<Outgoing>& out) {
  const auto error = [&](const char* name, json params) {
    out.push_back({call.client, protocol::error(name, std::move(params))});
  };
  if (!may_change(state.peer, options_.identity)) {
    return error(protocol::kPermissionDenied, {{"uid", state.peer.uid}, {"gid", state.peer.gid}});
  }
  if (const auto bad = unknown_parameter(call.parameters, {"name"})) return error(protocol::kInvalidParameter, {{"parameter", *bad}});
  std::string name;
  if (const auto it = call.parameters.find("name"); it != call.parameters.end() && !it->is_null()) {
    if (!it->is_string() || it->get_ref<const std::string&>().size() > kMaxNameBytes) {
      return error(protocol::kInvalidParameter, {{"parameter", "name"}});
    }
    name = it->get<std::string>();
  }
  const auto taken = ownership_.take(call.client, state.peer, name);
  if (taken == ControlOwnership::Take::busy) return error(protocol::kBusy, {{"owner", ownership_.owner_description()}});
  if (taken == ControlOwnership::Take::taken) log("control taken by " + ownership_.owner_description());
  out.push_back({call.client, protocol::reply({{"owner", ownership_.owner_description()}})});
}

void Dispatcher::release_control(const Call& call, std::vector<Outgoing>& out) {
  if (const auto bad = unknown_parameter(call.parameters, {})) {
    out.push_back({call.client, protocol::error(protocol::kInvalidParameter, {{"parameter", *bad}})});
    return;
  }
  const std::string who = ownership_.owner_description();
  if (!ownership_.release(call.client)) {
    out.push_back({call.client, protocol::error(protocol::kNotOwner, {{"owner", ownership_.held() ? json(who) : json(nullptr)}})});
    return;
  }
  log("control released by " + who);
  out.push_back({call.client, protocol::reply(json::object())});
}

void Dispatcher::command(const Call& call, ClientState& state, Clock::time_point now, std::vector<Outgoing>& out) {
  const auto error = [&](const char* name, json params) {
    out.push_back({call.client, protocol::error(name, std::move(params))});
  };
  if (!may_change(state.peer, options_.identity)) {
    return error(protocol::kPermissionDenied, {{"uid", state.peer.uid}, {"gid", state.peer.gid}});
  }
  if (!ownership_.is_owner(call.client)) {
    return error(protocol::kNotOwner, {{"owner", ownership_.held() ? json(ownership_.owner_description()) : json(nullptr)}});
  }
  CommandBuild built = build_command(call.spec.kind, call.parameters, info_, options_.parse_program);
  if (!built.command) {
    json params = built.problem.extra.is_object() ? built.problem.extra : json::object();
    params["parameter"] = built.problem.parameter;
    params["reason"] = built.problem.reason;
    return error(protocol::kInvalidParameter, std::move(params));
  }
  LoopCommand c = *built.command;
  c.id = next_command_id_;
  // full() first: a try_push on a full ring would count a drop that is
  // really a refusal the client hears about.
  if (port_.commands.full() || !port_.commands.try_push(c)) return error(protocol::kQueueFull, json::object());
  ++next_command_id_;
  const std::string method = call.spec.name + std::strlen("io.cmracd.Control.");
  state.pending = Pending{c.id, now + reply_timeout_, call.oneway, method};
  pending_by_id_[c.id] = call.client;
  log(method + " by " + ownership_.owner_description());
}

void Dispatcher::on_reply(const LoopReply& reply, Clock::time_point now, std::vector<Outgoing>& out) {
  const auto it = pending_by_id_.find(reply.id);
  if (it == pending_by_id_.end()) return;  // timed out or disconnected: discarded
  const ClientId client = it->second;
  pending_by_id_.erase(it);
  auto c = clients_.find(client);
  if (c == clients_.end() || !c->second.pending || c->second.pending->id != reply.id) return;
  const Pending pending = *c->second.pending;
  c->second.pending.reset();
  if (reply.outcome == Outcome::applied) {
    if (!pending.oneway) out.push_back({client, protocol::reply({{"outcome", "applied"}, {"tick", reply.tick}})});
  } else {
    const std::string reason = reason_text(reply);
    log(pending.method + " refused: " + reason);
    if (!pending.oneway) out.push_back({client, protocol::error(protocol::kRefused, {{"reason", reason}, {"tick", reply.tick}})});
  }
  process_queued(client, now, out);
}

void Dispatcher::drain_replies(Clock::time_point now, std::vector<Outgoing>& out) {
  LoopReply r;
  while (port_.replies.try_pop(r)) on_reply(r, now, out);
}

void Dispatcher::process_queued(ClientId client, Clock::time_point now, std::vector<Outgoing>& out) {
  for (;;) {
    auto c = clients_.find(client);
    if (c == clients_.end() || c->second.pending || c->second.queued.empty()) return;
    const std::string message = std::move(c->second.queued.front());
    c->second.queued.pop_front();
    process(client, c->second, message, now, out);
  }
}

void Dispatcher::on_disconnect(ClientId client) {
  if (ownership_.is_owner(client)) {
    log("control released: " + ownership_.owner_description() + " disconnected");
    ownership_.release(client);
  }
  const auto c = clients_.find(client);
  if (c == clients_.end()) return;
  if (c->second.pending) pending_by_id_.erase(c->second.pending->id);
  clients_.erase(c);
}

void Dispatcher::tick(Clock::time_point now, std::vector<Outgoing>& out) {
  std::vector<ClientId> timed_out;
  for (auto& [client, state] : clients_) {
    if (state.pending && state.pending->deadline <= now) {
      pending_by_id_.erase(state.pending->id);
      const Pending pending = *state.pending;
      state.pending.reset();
      log(pending.method + ": the loop did not answer in time");
      if (!pending.oneway) {
        const double timeout_s = std::chrono::duration<double>(reply_timeout_).count();
        out.push_back({client, protocol::error(protocol::kTimeout, {{"timeout_s", timeout_s}})});
      }
      timed_out.push_back(client);
    }
    if (state.watch && state.watch->next_due <= now) {
      out.push_back({client, status_reply(true)});
      state.watch->next_due += state.watch->interval;
      // Fallen behind (a stalled thread): the next one a whole interval on,
      // not a burst of catch-up updates.
      if (state.watch->next_due <= now) state.watch->next_due = now + state.watch->interval;
    }
  }
  for (const ClientId client : timed_out) process_queued(client, now, out);
}

bool Dispatcher::expects_replies(ClientId client) const {
  const auto c = clients_.find(client);
  return c != clients_.end() && (c->second.pending || !c->second.queued.empty() || c->second.watch);
}

std::optional<Dispatcher::Clock::time_point> Dispatcher::next_deadline() const {
  std::optional<Clock::time_point> next;
  const auto consider = [&](Clock::time_point t) {
    if (!next || t < *next) next = t;
  };
  for (const auto& [client, state] : clients_) {
    if (state.pending) consider(state.pending->deadline);
    if (state.watch) consider(state.watch->next_due);
  }
  return next;
}

}  // namespace cmracd::daemon::op
