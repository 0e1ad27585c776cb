// The exception of the planners layer (teachers, baseline agents): one line naming file, item, problem.
// Usage: throw avln::planners::Error(scan_name, "episode 1940_0", "goal unreachable");
#pragma once

#include <avln/graph/error.hpp>

namespace avln::planners {

class Error : public avln::Error {
 public:
  using avln::Error::Error;
};

}  // namespace avln::planners
