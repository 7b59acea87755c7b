#include "hal/socketcan/can_error_frame.hpp"

namespace cmracd::hal::socketcan {

ErrorFrameInfo decode_error_frame(const can_frame& f) {
  const canid_t cls = f.can_id & CAN_ERR_MASK;
  ErrorFrameInfo e;
  e.tx_timeout = (cls & CAN_ERR_TX_TIMEOUT) != 0;
  e.no_ack = (cls & CAN_ERR_ACK) != 0;
  e.bus_off = (cls & CAN_ERR_BUSOFF) != 0;
  e.restarted = (cls & CAN_ERR_RESTARTED) != 0;
  if ((cls & CAN_ERR_CRTL) != 0) {
    // Error frames always carry CAN_ERR_DLC (8) bytes; data[1] is read
    // whatever len says, as the kernel fills it either way.
    const std::uint8_t c = f.data[1];
    e.controller_overflow = (c & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) != 0;
    e.error_passive = (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0;
    e.error_warning = !e.error_passive && (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0;
    e.error_active = !e.error_passive && !e.error_warning && (c & CAN_ERR_CRTL_ACTIVE) != 0;
  }
  return e;
}

}  // namespace cmracd::hal::socketcan
