#pragma once
// Who is on the other end of a connection (SO_PEERCRED) and whether they may
// change anything. Reading is open to anyone who can open the socket (its
// mode is 0660); changing needs root, the daemon's own user, or the daemon's
// group: the same people who could stop the service or edit its profile.
#include <cstdint>
#include <string>

namespace cmracd::daemon::op {

struct PeerCredentials {
  std::int64_t pid = -1;
  std::int64_t uid = -1;
  std::int64_t gid = -1;
};

// The daemon's own effective ids (geteuid/getegid at start).
struct DaemonIdentity {
  std::int64_t euid = 0;
  std::int64_t egid = 0;
};

inline bool may_change(const PeerCredentials& peer, const DaemonIdentity& self) {
  return peer.uid == 0 || peer.uid == self.euid || peer.gid == self.egid;
}

inline std::string describe(const PeerCredentials& peer) {
  return "pid " + std::to_string(peer.pid) + ", uid " + std::to_string(peer.uid);
}

}  // namespace cmracd::daemon::op
