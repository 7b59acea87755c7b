#include "daemon/adaptation_saver.hpp"

#include <chrono>


namespace cmracd::daemon {

namespace {
constexpr auto kPollInterval = std::chrono::milliseconds(100);
}

AdaptationSaver::AdaptationSaver(AdaptationExport& exports, std::string path, AdaptationRecord record,
                                 std::shared_ptr<spdlog::logger> log)
    : exports_(exports), path_(std::move(path)), record_(std::move(record)), log_(std::move(log)) {}

AdaptationSaver::~AdaptationSaver() { stop(); }

void AdaptationSaver::start() { thread_.start(kPollInterval, [this] { save_offered(); }); }

void AdaptationSaver::stop() { thread_.stop(); }

void AdaptationSaver::save_offered() {
  std::vector<double> values;
  std::uint64_t tick = 0;
  if (!exports_.take(values, tick)) return;
  const std::string err = save_now(values, tick);
  if (!err.empty()) log_->error("saving the adapted parameters failed (the run goes on): {}", err);
}

std::string AdaptationSaver::save_now(const std::vector<double>& values, std::uint64_t tick) {
  AdaptationRecord r = record_;
  r.values = values;
  r.saved_at_tick = tick;
  std::string err = save_adaptation(path_, r);
  if (err.empty())
    exports_.saved.fetch_add(1);
  else
    failures_.fetch_add(1);
  return err;
}

}  // namespace cmracd::daemon
