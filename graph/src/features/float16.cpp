#include "float16.hpp"

#include <bit>

namespace avln::graph {

// After F. Giesen's float_to_half_fast3_rtne (public domain).
std::uint16_t float_to_half(float value) {
  constexpr std::uint32_t kFloatInfinity = 255u << 23;
  constexpr std::uint32_t kHalfOverflow = (127u + 16u) << 23;                      // 2^16
  constexpr std::uint32_t kDenormMagic = ((127u - 15u) + (23u - 10u) + 1u) << 23;  // 0.5f
  std::uint32_t x = std::bit_cast<std::uint32_t>(value);
  const std::uint32_t sign = x & 0x80000000u;
  x ^= sign;
  std::uint32_t out = 0;
  if (x >= kHalfOverflow) {
    out = x > kFloatInfinity ? 0x7e00u : 0x7c00u;  // NaN stays NaN; the rest overflows to infinity
  } else if (x < (113u << 23)) {
    // Below 2^-14: adding 0.5 aligns the mantissa so the float addition rounds (to nearest even) for us.
    const float shifted = std::bit_cast<float>(x) + std::bit_cast<float>(kDenormMagic);
    out = std::bit_cast<std::uint32_t>(shifted) - kDenormMagic;
  } else {
    const std::uint32_t mantissa_odd = (x >> 13) & 1u;
    x += (static_cast<std::uint32_t>(15 - 127) << 23) + 0xfffu + mantissa_odd;  // rebias, round half to even
    out = x >> 13;  // a carry into the exponent gives the next binade, or infinity from 65520 up
  }
  return static_cast<std::uint16_t>(out | (sign >> 16));
}

// After F. Giesen's half_to_float (public domain): shift into place, rebias, fix up the two edge binades.
float half_to_float(std::uint16_t half) {
  constexpr std::uint32_t kShiftedExponent = 0x7c00u << 13;
  std::uint32_t bits = (half & 0x7fffu) << 13;
  const std::uint32_t exponent = bits & kShiftedExponent;
  bits += (127u - 15u) << 23;
  if (exponent == kShiftedExponent) {
    bits += (128u - 16u) << 23;  // infinity / NaN
  } else if (exponent == 0) {    // zero / subnormal: renormalise through an exact float subtraction
    bits += 1u << 23;
    bits = std::bit_cast<std::uint32_t>(std::bit_cast<float>(bits) - std::bit_cast<float>(113u << 23));
  }
  return std::bit_cast<float>(bits | (static_cast<std::uint32_t>(half & 0x8000u) << 16));
}

}  // namespace avln::graph
