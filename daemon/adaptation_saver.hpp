#pragma once
// The persistence thread (issue 12, item 6): takes the adapted state the
// tick offers (daemon/adaptation_export.hpp: periodically and on
// SaveParameters) and writes it to the state directory atomically
// (daemon/adaptation_store.hpp), logging each failure. The final save at the
// stop is the caller's (save_now(), after the loop has ended).
#include <atomic>
#include <memory>
#include <string>

#include <spdlog/logger.h>

#include "daemon/adaptation_export.hpp"
#include "daemon/adaptation_store.hpp"
#include "daemon/polling_thread.hpp"

namespace cmracd::daemon {

class AdaptationSaver {
 public:
  // `record` carries everything but the values and the tick.
  AdaptationSaver(AdaptationExport& exports, std::string path, AdaptationRecord record,
                  std::shared_ptr<spdlog::logger> log);
  ~AdaptationSaver();
  AdaptationSaver(const AdaptationSaver&) = delete;
  AdaptationSaver& operator=(const AdaptationSaver&) = delete;

  void start();
  void stop();  // joins; an offer still waiting is saved first
  // Writes these values now (the caller's thread). Empty on success, else the error.
  std::string save_now(const std::vector<double>& values, std::uint64_t tick);
  std::uint64_t failures() const { return failures_.load(); }

 private:
  void save_offered();

  AdaptationExport& exports_;
  std::string path_;
  AdaptationRecord record_;
  std::shared_ptr<spdlog::logger> log_;
  std::atomic<std::uint64_t> failures_{0};
  PollingThread thread_;
};

}  // namespace cmracd::daemon
