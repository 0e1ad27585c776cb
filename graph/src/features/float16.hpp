// IEEE 754 binary16 ("half") conversion for compact feature storage, exact and platform-independent.
// Usage: std::uint16_t h = avln::graph::float_to_half(0.1f); float back = avln::graph::half_to_float(h);
//
// float_to_half rounds to nearest, ties to even; |x| >= 65520 becomes +-inf, NaN stays NaN. Error bounds:
// |back - x| <= 2^-11 |x| for 2^-14 <= |x| <= 65504, and <= 2^-25 below 2^-14 (subnormal halves).
#pragma once

#include <cstdint>

namespace avln::graph {

inline constexpr float kHalfMax = 65504.0f;

std::uint16_t float_to_half(float value);
float half_to_float(std::uint16_t half);

}  // namespace avln::graph
