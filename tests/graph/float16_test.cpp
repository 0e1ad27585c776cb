// float16 conversion: known encodings, rounding ties to even, exhaustive round trip, error bounds.
#include "features/float16.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>

namespace {

using avln::graph::float_to_half;
using avln::graph::half_to_float;

TEST(Float16, KnownEncodings) {
  EXPECT_EQ(float_to_half(0.0f), 0x0000);
  EXPECT_EQ(float_to_half(-0.0f), 0x8000);
  EXPECT_EQ(float_to_half(1.0f), 0x3c00);
  EXPECT_EQ(float_to_half(-2.0f), 0xc000);
  EXPECT_EQ(float_to_half(0.1f), 0x2e66);
  EXPECT_EQ(float_to_half(65504.0f), 0x7bff);
  EXPECT_EQ(float_to_half(65519.0f), 0x7bff);  // below the rounding midpoint to infinity
  EXPECT_EQ(float_to_half(65520.0f), 0x7c00);
  EXPECT_EQ(float_to_half(std::ldexp(1.0f, -14)), 0x0400);  // smallest normal
  EXPECT_EQ(float_to_half(std::ldexp(1.0f, -24)), 0x0001);  // smallest subnormal
  EXPECT_EQ(float_to_half(std::ldexp(1.0f, -26)), 0x0000);  // a quarter of it rounds to zero
  EXPECT_EQ(float_to_half(INFINITY), 0x7c00);
  EXPECT_TRUE(std::isnan(half_to_float(float_to_half(NAN))));
  EXPECT_EQ(half_to_float(0x3555), 0.333251953125f);
  EXPECT_EQ(half_to_float(0x03ff), std::ldexp(1023.0f, -24));
}

TEST(Float16, TiesRoundToEven) {
  EXPECT_EQ(float_to_half(1.0f + std::ldexp(1.0f, -11)), 0x3c00);      // halfway 1 and 1+2^-10: even is 1
  EXPECT_EQ(float_to_half(1.0f + 3 * std::ldexp(1.0f, -11)), 0x3c02);  // halfway 0x3c01 / 0x3c02: even
  EXPECT_EQ(float_to_half(std::ldexp(3.0f, -25)), 0x0002);             // subnormal tie 1.5 -> 2
  EXPECT_EQ(float_to_half(std::ldexp(1.0f, -25)), 0x0000);             // subnormal tie 0.5 -> 0
}

TEST(Float16, EveryHalfRoundTrips) {
  for (std::uint32_t h = 0; h <= 0xffff; ++h) {
    const auto half = static_cast<std::uint16_t>(h);
    const float f = half_to_float(half);
    if (std::isnan(f)) continue;
    ASSERT_EQ(float_to_half(f), half) << std::hex << h;
  }
}

RC_GTEST_PROP(Float16, ConversionErrorWithinBounds, (std::uint32_t bits)) {
  const float x = std::bit_cast<float>(bits);
  RC_PRE(std::isfinite(x) && std::fabs(x) <= avln::graph::kHalfMax);
  const float back = half_to_float(float_to_half(x));
  const double error = std::fabs(double(back) - double(x));
  if (std::fabs(x) >= std::ldexp(1.0f, -14)) {
    RC_ASSERT(error <= std::ldexp(std::fabs(double(x)), -11));
  } else {
    RC_ASSERT(error <= std::ldexp(1.0, -25));
  }
}

}  // namespace
