#pragma once
// Where one channel's value sits in a CAN frame, and the conversion between
// the frame's integer counts and the channel's raw units (V, mV at the I/O
// module's terminal):  raw = counts * factor + offset.
// The channel's own LinearScaling (hal/channel_scaling.hpp) then maps raw to
// engineering units, exactly as for every other driver.
//
// A signal is a whole number of bytes (1, 2 or 4), little endian (Intel,
// CANopen's PDO byte order) or big endian (Motorola), signed (two's
// complement) or unsigned, starting at `start_byte` of the data field.
// validate() is run at configure time; decode()/encode() run on the tick and
// only touch the frame and plain numbers.
#include <linux/can.h>

#include <cstdint>
#include <string>

namespace cmracd::hal::socketcan {

enum class Endian : std::uint8_t { little, big };

const char* to_string(Endian e);

struct CanSignal {
  std::uint32_t id = 0;     // 11-bit (<= 0x7FF) or, with extended, 29-bit (<= 0x1FFFFFFF)
  bool extended = false;    // 29-bit identifier (CAN 2.0B)
  std::uint8_t dlc = 8;     // the frame's data length, bytes (1..8): outputs are sent with it, a received frame must have it
  std::uint8_t start_byte = 0;
  std::uint8_t length = 2;  // bytes: 1, 2 or 4
  Endian endian = Endian::little;
  bool is_signed = false;
  double factor = 1.0;  // raw units per count, finite and != 0
  double offset = 0.0;  // raw units at 0 counts

  // `field` prefixes the messages ("socketcan.inputs[0].frame"); the
  // sub-fields are named as the YAML keys are (id, start_byte, ...,
  // counts_to_raw.factor).
  void validate(const std::string& field) const;

  // The identifier as struct can_frame carries it (with CAN_EFF_FLAG).
  canid_t can_id() const { return extended ? (id | CAN_EFF_FLAG) : id; }
  // Whether `frame` (a data frame) carries this signal's identifier.
  bool matches(const can_frame& frame) const;

  std::int64_t min_counts() const;
  std::int64_t max_counts() const;
};

// The signal's value in raw units. false: the frame is shorter than the
// signal's bytes (its DLC is below start_byte + length); `raw` is untouched.
bool decode(const CanSignal& s, const can_frame& frame, double& raw);

// Writes the counts nearest to `raw` into the signal's bytes of `frame`
// (other bytes untouched). Beyond the integer's range (or NaN) the counts
// are clamped (NaN: to 0 counts, i.e. `offset`) and the result is false,
// so that the caller counts the clamp; the frame is written either way.
bool encode(const CanSignal& s, double raw, can_frame& frame);

}  // namespace cmracd::hal::socketcan
