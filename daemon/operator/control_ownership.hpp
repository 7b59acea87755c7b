#pragma once
// Which connection holds control. One owner at a time: two operators
// steering one bench is how test rigs get damaged, so a second TakeControl is
// refused (Busy, naming the owner) rather than queued or shared.
#include <cstdint>
#include <optional>
#include <string>

#include "daemon/operator/peer_credentials.hpp"

namespace cmracd::daemon::op {

using ClientId = std::uint64_t;

class ControlOwnership {
 public:
  enum class Take { taken, already_owner, busy };

  // Gives control to `client` unless another holds it. An owner taking again
  // keeps control (a new name replaces the old).
  Take take(ClientId client, const PeerCredentials& peer, const std::string& name);

  // True when `client` held control (and now does not).
  bool release(ClientId client);

  bool is_owner(ClientId client) const { return owner_.has_value() && *owner_ == client; }
  bool held() const { return owner_.has_value(); }

  // "<name> (pid P, uid U)" or "pid P, uid U"; empty when nobody holds control.
  const std::string& owner_description() const { return description_; }

 private:
  std::optional<ClientId> owner_;
  std::string description_;
};

}  // namespace cmracd::daemon::op
