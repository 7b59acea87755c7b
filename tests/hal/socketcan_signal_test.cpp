// The CAN signal codec: known bytes to known values and back, both byte
// orders, signed and unsigned, every length, clamping on encode, and the
// configure-time rules. Every expected value is worked out in its comment.
#include "hal/socketcan/can_signal.hpp"

#include <cmath>
#include <initializer_list>
#include <limits>

#include <gtest/gtest.h>

#include "hal/config_error.hpp"
#include "tests/hal/socketcan_test_support.hpp"

namespace cmracd::hal::socketcan {
namespace {

using test::signal;

can_frame frame(canid_t id, std::initializer_list<std::uint8_t> bytes) {
  can_frame f{};
  f.can_id = id;
  f.len = static_cast<std::uint8_t>(bytes.size());
  std::size_t k = 0;
  for (std::uint8_t b : bytes) f.data[k++] = b;
  return f;
}

double decoded(const CanSignal& s, const can_frame& f) {
  double raw = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(decode(s, f, raw));
  return raw;
}

TEST(CanSignalDecode, UnsignedBothByteOrders) {
  const can_frame f = frame(0x181, {0x34, 0x12, 0x12, 0x34, 0, 0, 0, 0});
  // Little endian at byte 0: 0x34 + 0x12 * 256 = 0x1234 = 4660 counts; 1 mV/count -> 4.660 V.
  EXPECT_DOUBLE_EQ(decoded(signal(0x181, 0, 2, Endian::little, false, 0.001), f), 4.660);
  // Big endian at byte 2: 0x12 * 256 + 0x34 = 4660 counts too.
  EXPECT_DOUBLE_EQ(decoded(signal(0x181, 2, 2, Endian::big, false, 0.001), f), 4.660);
  // The same bytes read the other way round: 0x3412 = 13330 counts.
  EXPECT_DOUBLE_EQ(decoded(signal(0x181, 0, 2, Endian::big, false, 1.0), f), 13330.0);
  // One byte: 0x12 = 18; factor 0.5, offset -4 -> 18 * 0.5 - 4 = 5.
  EXPECT_DOUBLE_EQ(decoded(signal(0x181, 1, 1, Endian::little, false, 0.5, -4.0), f), 5.0);
}

TEST(CanSignalDecode, SignedTwosComplement) {
  // 0xFFFE little endian = 65534 unsigned = -2 signed; * 0.5 + 1 = 0.
  EXPECT_DOUBLE_EQ(decoded(signal(0x100, 0, 2, Endian::little, true, 0.5, 1.0), frame(0x100, {0xFE, 0xFF})), 0.0);
  // The same bytes unsigned: 65534 * 0.5 + 1 = 32768.
  EXPECT_DOUBLE_EQ(decoded(signal(0x100, 0, 2, Endian::little, false, 0.5, 1.0), frame(0x100, {0xFE, 0xFF})), 32768.0);
  // One byte 0x80 = -128; 0x7F = 127.
  EXPECT_DOUBLE_EQ(decoded(signal(0x100, 0, 1, Endian::big, true, 1.0), frame(0x100, {0x80})), -128.0);
  EXPECT_DOUBLE_EQ(decoded(signal(0x100, 0, 1, Endian::big, true, 1.0), frame(0x100, {0x7F})), 127.0);
  // 0xFF6A big endian = 65386 - 65536 = -150 counts; 10 mV/count -> -1.5 V.
  EXPECT_DOUBLE_EQ(decoded(signal(0x100, 2, 2, Endian::big, true, 0.01), frame(0x100, {0, 0, 0xFF, 0x6A})), -1.5);
}

TEST(CanSignalDecode, FourBytes) {
  const can_frame f = frame(0x100, {0xDE, 0xAD, 0xBE, 0xEF, 0xFF, 0xFF, 0xFF, 0x7F});
  // Big endian 0xDEADBEEF = 3735928559 unsigned; signed: 3735928559 - 2^32 = -559038737.
  EXPECT_DOUBLE_EQ(decoded(signal(0x100, 0, 4, Endian::big, false, 1.0), f), 3735928559.0);
  EXPECT_DOUBLE_EQ(decoded(signal(0x100, 0, 4, Endian::big, true, 1.0), f), -559038737.0);
  // Little endian at byte 4: 0x7FFFFFFF = 2147483647, the largest int32.
  EXPECT_DOUBLE_EQ(decoded(signal(0x100, 4, 4, Endian::little, true, 1.0), f), 2147483647.0);
  // 0x80000000 little endian = the smallest int32.
  EXPECT_DOUBLE_EQ(decoded(signal(0x100, 0, 4, Endian::little, true, 1.0), frame(0x100, {0, 0, 0, 0x80})),
                   -2147483648.0);
}

TEST(CanSignalDecode, AFrameShorterThanTheSignalIsRefused) {
  double raw = 42.0;
  // Bytes 1..2 wanted, only 2 bytes (0..1) in the frame.
  EXPECT_FALSE(decode(signal(0x100, 1, 2, Endian::little, false, 1.0), frame(0x100, {1, 2}), raw));
  EXPECT_EQ(raw, 42.0);  // untouched
}

TEST(CanSignalEncode, KnownValuesToKnownBytes) {
  can_frame f = frame(0x201, {0xAA, 0xAA, 0xAA, 0xAA});
  // 4.2 V at 1 mV/count = 4200 counts = 0x1068: little endian 0x68, 0x10.
  EXPECT_TRUE(encode(signal(0x201, 0, 2, Endian::little, false, 0.001), 4.2, f));
  EXPECT_EQ(f.data[0], 0x68);
  EXPECT_EQ(f.data[1], 0x10);
  EXPECT_EQ(f.data[2], 0xAA);  // other bytes untouched
  // -1.5 V at 10 mV/count = -150 counts = 0xFF6A: big endian 0xFF, 0x6A.
  EXPECT_TRUE(encode(signal(0x201, 2, 2, Endian::big, true, 0.01), -1.5, f));
  EXPECT_EQ(f.data[2], 0xFF);
  EXPECT_EQ(f.data[3], 0x6A);
  EXPECT_EQ(f.data[1], 0x10);
  // Offset: raw 5 with offset 1 and factor 0.5 -> (5 - 1) / 0.5 = 8 counts.
  EXPECT_TRUE(encode(signal(0x201, 0, 1, Endian::little, false, 0.5, 1.0), 5.0, f));
  EXPECT_EQ(f.data[0], 8);
  // Rounding to the nearest count: 4.2004 V -> 4200.4 -> 4200; 4.2006 -> 4201 = 0x1069.
  EXPECT_TRUE(encode(signal(0x201, 0, 2, Endian::little, false, 0.001), 4.2004, f));
  EXPECT_EQ(f.data[0], 0x68);
  EXPECT_TRUE(encode(signal(0x201, 0, 2, Endian::little, false, 0.001), 4.2006, f));
  EXPECT_EQ(f.data[0], 0x69);
  // Four bytes big endian: 0x01020304 = 16909060.
  EXPECT_TRUE(encode(signal(0x201, 4, 4, Endian::big, false, 1.0), 16909060.0, f));
  EXPECT_EQ(f.data[4], 0x01);
  EXPECT_EQ(f.data[7], 0x04);
}

TEST(CanSignalEncode, BeyondTheIntegerIsClampedAndSaysSo) {
  can_frame f{};
  f.len = 8;
  const CanSignal u16 = signal(0x201, 0, 2, Endian::little, false, 0.001);
  // 70 V = 70000 counts > 65535: clamped to 0xFFFF.
  EXPECT_FALSE(encode(u16, 70.0, f));
  EXPECT_EQ(f.data[0], 0xFF);
  EXPECT_EQ(f.data[1], 0xFF);
  // -1 V = -1000 counts < 0: clamped to 0.
  EXPECT_FALSE(encode(u16, -1.0, f));
  EXPECT_EQ(f.data[0], 0x00);
  EXPECT_EQ(f.data[1], 0x00);
  // Exactly the top, 65.535 V, is in range.
  EXPECT_TRUE(encode(u16, 65.535, f));
  EXPECT_EQ(f.data[1], 0xFF);
  // int8: -200 -> -128 = 0x80; +200 -> 127 = 0x7F.
  const CanSignal s8 = signal(0x201, 2, 1, Endian::little, true, 1.0);
  EXPECT_FALSE(encode(s8, -200.0, f));
  EXPECT_EQ(f.data[2], 0x80);
  EXPECT_FALSE(encode(s8, 200.0, f));
  EXPECT_EQ(f.data[2], 0x7F);
  // NaN is never sent as garbage: 0 counts, reported.
  EXPECT_FALSE(encode(s8, std::numeric_limits<double>::quiet_NaN(), f));
  EXPECT_EQ(f.data[2], 0x00);
}

TEST(CanSignalEncode, DecodeOfEncodeIsTheValueToOneCount) {
  for (const Endian e : {Endian::little, Endian::big})
    for (const bool sgn : {false, true})
      for (const std::uint8_t len : {std::uint8_t{1}, std::uint8_t{2}, std::uint8_t{4}}) {
        const CanSignal s = signal(0x300, 8 - len, len, e, sgn, 0.25, 3.0);
        can_frame f{};
        f.len = 8;
        const double value = 3.0 + 0.25 * 100.0;  // 100 counts: in every integer's range
        EXPECT_TRUE(encode(s, value, f));
        double back = 0.0;
        ASSERT_TRUE(decode(s, f, back));
        EXPECT_DOUBLE_EQ(back, value) << to_string(e) << " signed " << sgn << " length " << int(len);
      }
}

TEST(CanSignalIds, StandardAndExtendedFramesAreDifferentIds) {
  CanSignal std_id = signal(0x181, 0, 2, Endian::little, false, 1.0);
  CanSignal ext_id = std_id;
  ext_id.extended = true;
  EXPECT_TRUE(std_id.matches(frame(0x181, {0, 0})));
  EXPECT_FALSE(std_id.matches(frame(0x181 | CAN_EFF_FLAG, {0, 0})));
  EXPECT_TRUE(ext_id.matches(frame(0x181 | CAN_EFF_FLAG, {0, 0})));
  EXPECT_FALSE(ext_id.matches(frame(0x181, {0, 0})));
  EXPECT_FALSE(std_id.matches(frame(0x181 | CAN_RTR_FLAG, {})));  // a remote request carries no data
  EXPECT_FALSE(std_id.matches(frame(0x182, {0, 0})));
  EXPECT_EQ(ext_id.can_id(), 0x181u | CAN_EFF_FLAG);
}

std::string rejected(const CanSignal& s) {
  try {
    s.validate("f");
  } catch (const ConfigurationError& e) {
    return e.field() + ": " + e.rule();
  }
  return "accepted";
}

TEST(CanSignalValidate, EveryRuleNamesItsField) {
  CanSignal ok = signal(0x7FF, 6, 2, Endian::little, false, 1.0);
  EXPECT_EQ(rejected(ok), "accepted");
  CanSignal s = ok;
  s.id = 0x800;
  EXPECT_EQ(rejected(s), "f.id: must be <= 0x7FF for an 11-bit identifier (set extended: true for 29 bits), got 0x800");
  s.extended = true;
  EXPECT_EQ(rejected(s), "accepted");
  s.id = 0x20000000;
  EXPECT_EQ(rejected(s), "f.id: must be <= 0x1FFFFFFF for a 29-bit identifier, got 0x20000000");
  s = ok;
  s.start_byte = 7;  // bytes 7..8: byte 8 is not in an 8-byte frame
  EXPECT_EQ(rejected(s), "f.start_byte: start_byte + length must be <= dlc (8): bytes 7..8 are not all in the frame");
  s = ok;
  s.dlc = 4;  // bytes 6..7 beyond a 4-byte frame
  EXPECT_EQ(rejected(s), "f.start_byte: start_byte + length must be <= dlc (4): bytes 6..7 are not all in the frame");
  s.dlc = 9;
  EXPECT_EQ(rejected(s), "f.dlc: must be in [1, 8], got 9");
  s = ok;
  s.length = 3;
  EXPECT_EQ(rejected(s), "f.length: must be 1, 2 or 4 bytes, got 3");
  s = ok;
  s.factor = 0.0;
  EXPECT_EQ(rejected(s), "f.counts_to_raw.factor: must not be 0");
  s.factor = std::numeric_limits<double>::infinity();
  EXPECT_EQ(rejected(s), "f.counts_to_raw.factor: must be finite, got inf");
  s = ok;
  s.offset = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(rejected(s), "f.counts_to_raw.offset: must be finite, got nan");
}

}  // namespace
}  // namespace cmracd::hal::socketcan
