#pragma once
// The one place the operator interface and the loop meet: commands in and
// replies out through wait-free SPSC rings, the status through a seqlock,
// and the tick counter the service's watchdog thread watches. The socket's
// thread is the only producer of `commands` and the only consumer of
// `replies`; the tick is the other end of both and the only writer of
// `status` and `ticks`. Nothing here blocks either side.
#include <atomic>
#include <cstdint>

#include "daemon/operator/loop_command.hpp"
#include "daemon/operator/status_snapshot.hpp"
#include "daemon/seqlock.hpp"
#include "daemon/spsc_ring.hpp"

namespace cmracd::daemon::op {

struct LoopPort {
  static constexpr std::size_t kQueueCapacity = 64;
  SpscRing<LoopCommand> commands{kQueueCapacity};
  SpscRing<LoopReply> replies{kQueueCapacity};
  Seqlock<StatusSnapshot> status;
  std::atomic<std::uint64_t> ticks{0};  // advanced once per tick run
  // SIGHUP's reload (daemon/service_thread.cpp asks, the tick decides): a
  // new profile replaces the run only while disarmed (READY).
  enum Reload : int { reload_none = 0, reload_pending = 1, reload_accepted = 2, reload_refused = 3 };
  std::atomic<int> reload{reload_none};
  std::atomic<int> reload_refused_in{0};  // the supervisor::State that refused it
};

}  // namespace cmracd::daemon::op
