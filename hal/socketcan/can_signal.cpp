#include "hal/socketcan/can_signal.hpp"

#include <cmath>
#include <cstdio>

#include "hal/config_error.hpp"

namespace cmracd::hal::socketcan {

namespace {
constexpr std::uint32_t kMaxStandardId = 0x7FF;
constexpr std::uint32_t kMaxExtendedId = 0x1FFFFFFF;

std::string hex(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%X", static_cast<unsigned>(v));
  return buf;
}
}  // namespace

const char* to_string(Endian e) { return e == Endian::little ? "little" : "big"; }

void CanSignal::validate(const std::string& field) const {
  if (!extended && id > kMaxStandardId)
    reject(field + ".id", "must be <= 0x7FF for an 11-bit identifier (set extended: true for 29 bits), got " + hex(id));
  if (extended && id > kMaxExtendedId) reject(field + ".id", "must be <= 0x1FFFFFFF for a 29-bit identifier, got " + hex(id));
  require_integer_in(field + ".dlc", dlc, 1, CAN_MAX_DLEN);
  if (length != 1 && length != 2 && length != 4)
    reject(field + ".length", "must be 1, 2 or 4 bytes, got " + std::to_string(length));
  require_integer_in(field + ".start_byte", start_byte, 0, CAN_MAX_DLEN - 1);
  if (start_byte + length > dlc)
    reject(field + ".start_byte",
           "start_byte + length must be <= dlc (" + std::to_string(dlc) + "): bytes " + std::to_string(start_byte) +
               ".." + std::to_string(start_byte + length - 1) + " are not all in the frame");
  require_finite(field + ".counts_to_raw.factor", factor);
  if (factor == 0.0) reject(field + ".counts_to_raw.factor", "must not be 0");
  require_finite(field + ".counts_to_raw.offset", offset);
}

bool CanSignal::matches(const can_frame& frame) const {
  if ((frame.can_id & (CAN_RTR_FLAG | CAN_ERR_FLAG)) != 0) return false;  // no data in them
  const bool eff = (frame.can_id & CAN_EFF_FLAG) != 0;
  if (eff != extended) return false;
  return (frame.can_id & (eff ? CAN_EFF_MASK : CAN_SFF_MASK)) == id;
}

std::int64_t CanSignal::min_counts() const {
  return is_signed ? -(std::int64_t{1} << (8 * length - 1)) : 0;
}

std::int64_t CanSignal::max_counts() const {
  return is_signed ? (std::int64_t{1} << (8 * length - 1)) - 1 : (std::int64_t{1} << (8 * length)) - 1;
}

bool decode(const CanSignal& s, const can_frame& frame, double& raw) {
  if (frame.len < s.start_byte + s.length) return false;
  std::uint64_t bits = 0;
  for (unsigned k = 0; k < s.length; ++k) {
    // Byte k of the value, counted from its least significant byte.
    const unsigned at = s.endian == Endian::little ? s.start_byte + k : s.start_byte + s.length - 1 - k;
    bits |= std::uint64_t{frame.data[at]} << (8 * k);
  }
  std::int64_t counts = static_cast<std::int64_t>(bits);
  const unsigned width = 8u * s.length;
  if (s.is_signed && (bits >> (width - 1)) != 0) counts -= std::int64_t{1} << width;  // two's complement
  raw = static_cast<double>(counts) * s.factor + s.offset;
  return true;
}

bool encode(const CanSignal& s, double raw, can_frame& frame) {
  const double wanted = std::round((raw - s.offset) / s.factor);
  const auto lo = static_cast<double>(s.min_counts());
  const auto hi = static_cast<double>(s.max_counts());
  bool in_range = true;
  std::int64_t counts = 0;
  if (std::isnan(wanted)) {
    in_range = false;
  } else if (wanted < lo) {
    counts = s.min_counts();
    in_range = false;
  } else if (wanted > hi) {
    counts = s.max_counts();
    in_range = false;
  } else {
    counts = static_cast<std::int64_t>(wanted);
  }
  const auto bits = static_cast<std::uint64_t>(counts);  // two's complement for negatives
  for (unsigned k = 0; k < s.length; ++k) {
    const unsigned at = s.endian == Endian::little ? s.start_byte + k : s.start_byte + s.length - 1 - k;
    frame.data[at] = static_cast<std::uint8_t>(bits >> (8 * k));
  }
  return in_range;
}

}  // namespace cmracd::hal::socketcan
