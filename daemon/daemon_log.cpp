#include "daemon/daemon_log.hpp"

#include <sys/stat.h>
#include <sys/uio.h>
#include <syslog.h>

#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <vector>

#include <spdlog/sinks/base_sink.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <systemd/sd-journal.h>

namespace cmracd::daemon {

namespace {

struct Fields {
  const char* state = nullptr;
  const char* fault = nullptr;
  std::int64_t tick = -1;
};
thread_local Fields t_fields;

int priority(spdlog::level::level_enum l) {
  switch (l) {
    case spdlog::level::trace:
    case spdlog::level::debug: return LOG_DEBUG;
    case spdlog::level::info: return LOG_INFO;
    case spdlog::level::warn: return LOG_WARNING;
    case spdlog::level::err: return LOG_ERR;
    case spdlog::level::critical: return LOG_CRIT;
    default: return LOG_INFO;
  }
}

// spdlog's own systemd sink sends MESSAGE, PRIORITY and SYSLOG_IDENTIFIER
// only; this one adds the fields above.
class JournalSink final : public spdlog::sinks::base_sink<std::mutex> {
 public:
  explicit JournalSink(std::string profile) : profile_("CMRACD_PROFILE=" + std::move(profile)) {}

 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    std::vector<std::string> f;
    f.reserve(7);
    f.push_back("MESSAGE=" + std::string(msg.payload.data(), msg.payload.size()));
    f.push_back("PRIORITY=" + std::to_string(priority(msg.level)));
    f.push_back("SYSLOG_IDENTIFIER=cmracd");
    f.push_back(profile_);
    if (t_fields.state) f.push_back(std::string("CMRACD_STATE=") + t_fields.state);
    if (t_fields.fault) f.push_back(std::string("CMRACD_FAULT=") + t_fields.fault);
    if (t_fields.tick >= 0) f.push_back("CMRACD_TICK=" + std::to_string(t_fields.tick));
    std::vector<iovec> iov(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) iov[i] = {f[i].data(), f[i].size()};
    const int err = sd_journal_sendv(iov.data(), static_cast<int>(iov.size()));
    // The journal refused (it restarts, say): the entry goes to stderr
    // rather than nowhere; stderr is the journal's stream too, read later.
    if (err < 0) std::fprintf(stderr, "cmracd: %.*s\n", static_cast<int>(msg.payload.size()), msg.payload.data());
  }
  void flush_() override {}

 private:
  std::string profile_;
};

}  // namespace

bool stderr_is_journal() {
  const char* js = std::getenv("JOURNAL_STREAM");
  if (!js || !*js) return false;
  unsigned long dev = 0, ino = 0;
  if (std::sscanf(js, "%lu:%lu", &dev, &ino) != 2) return false;
  struct stat st {};
  if (fstat(2, &st) != 0) return false;
  return st.st_dev == dev && st.st_ino == ino;
}

std::shared_ptr<spdlog::logger> make_daemon_logger(const std::string& profile, LogTarget target) {
  const bool journal = target == LogTarget::journal || (target == LogTarget::automatic && stderr_is_journal());
  spdlog::sink_ptr sink;
  if (journal) {
    sink = std::make_shared<JournalSink>(profile);
  } else {
    sink = std::make_shared<spdlog::sinks::stderr_sink_mt>();
    sink->set_pattern("cmracd %Y-%m-%d %H:%M:%S.%e %l: %v");
  }
  auto logger = std::make_shared<spdlog::logger>("cmracd", sink);
  logger->set_level(spdlog::level::info);
  logger->flush_on(spdlog::level::info);  // a message is out before the next one: a crash loses none
  return logger;
}

LogFields::LogFields(const char* state, const char* fault, std::int64_t tick) { t_fields = {state, fault, tick}; }
LogFields::~LogFields() { t_fields = {}; }

}  // namespace cmracd::daemon
