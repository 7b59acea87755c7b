#pragma once
// The varlink interface definition (IDL) of io.cmracd.Control, returned by
// org.varlink.service.GetInterfaceDescription: what varlinkctl and the
// varlink libraries read to introspect and validate calls.
#include <string_view>

namespace cmracd::daemon::op {

std::string_view control_interface_description();

// org.varlink.service's own definition (the varlink specification's text).
std::string_view service_interface_description();

}  // namespace cmracd::daemon::op
