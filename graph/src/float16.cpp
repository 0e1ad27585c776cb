#include <avln/graph/float16.hpp>
#include <bit>
#include <cmath>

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

float half_to_float(std::uint16_t half) {
  const std::uint32_t sign = static_cast<std::uint32_t>(half & 0x8000u) << 16;
  const std::uint32_t exponent = (half >> 10) & 0x1fu;
  const std::uint32_t mantissa = half & 0x3ffu;
  if (exponent == 0) {
    const float magnitude = std::ldexp(static_cast<float>(mantissa), -24);  // zero or subnormal, exact
    return sign ? -magnitude : magnitude;
  }
  const std::uint32_t bits = exponent == 31 ? (sign | 0x7f800000u | (mantissa << 13))
                                            : (sign | ((exponent + 112u) << 23) | (mantissa << 13));
  return std::bit_cast<float>(bits);
}

}  // namespace avln::graph
