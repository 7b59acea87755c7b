#pragma once
// The published status as the JSON GetStatus, Watch and GetTiming reply
// with: StatusSnapshot carries numbers only, ServiceInfo the names that go
// with them (fault classes by name, parameters as {name: value}). Values
// that are not finite become null (JSON has no NaN).
#include <nlohmann/json.hpp>

#include "daemon/operator/service_info.hpp"
#include "daemon/operator/status_snapshot.hpp"

namespace cmracd::daemon::op {

// The fault classes set in `mask`, by name, in bit order.
nlohmann::json fault_names(std::uint32_t mask);

nlohmann::json timing_json(const TimingFigures& t);

// GetStatus's reply parameters (without "owner", which the dispatcher adds).
nlohmann::json status_json(const StatusSnapshot& s, const ServiceInfo& info);

// "none", "controller" or "fallback" (StatusSnapshot::driving).
const char* driving_name(int driving);

}  // namespace cmracd::daemon::op
