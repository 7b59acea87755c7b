#include "daemon/operator/control_ownership.hpp"

namespace cmracd::daemon::op {

ControlOwnership::Take ControlOwnership::take(ClientId client, const PeerCredentials& peer, const std::string& name) {
  if (owner_.has_value() && *owner_ != client) return Take::busy;
  const Take result = owner_.has_value() ? Take::already_owner : Take::taken;
  owner_ = client;
  // An owner taking again without a name keeps the name it gave.
  if (result == Take::taken || !name.empty()) {
    description_ = name.empty() ? describe(peer) : name + " (" + describe(peer) + ")";
  }
  return result;
}

bool ControlOwnership::release(ClientId client) {
  if (!is_owner(client)) return false;
  owner_.reset();
  description_.clear();
  return true;
}

}  // namespace cmracd::daemon::op
