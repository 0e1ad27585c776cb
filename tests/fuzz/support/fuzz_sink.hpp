// Keeps a value computed from parsed data, so that the reads producing it are not optimised away.
// Usage: avln::fuzz::keep(sum_of_features);
#pragma once

namespace avln::fuzz {

inline volatile double sink = 0;
inline void keep(double value) { sink = value; }

}  // namespace avln::fuzz
