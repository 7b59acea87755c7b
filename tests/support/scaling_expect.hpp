#pragma once
// Field-by-field comparison of a channel scaling, shared by the config tests
// that check a parsed or round-tripped HAL section, so that a failure names
// the field.
#include <gtest/gtest.h>

#include "hal/channel_scaling.hpp"

namespace cmracd::test {

inline void expect_same(const hal::LinearScaling& a, const hal::LinearScaling& b) {
  EXPECT_EQ(a.raw_min, b.raw_min);
  EXPECT_EQ(a.raw_max, b.raw_max);
  EXPECT_EQ(a.eng_min, b.eng_min);
  EXPECT_EQ(a.eng_max, b.eng_max);
  EXPECT_EQ(a.tolerance_raw, b.tolerance_raw);
}

}  // namespace cmracd::test
