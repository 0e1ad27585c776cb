// The exception of the planners layer (navigator, scorers): what failed, in which file, for which item.
// Usage: throw avln::planners::Error(episode.instr_id, "step 3", "scorer returned 2 logits for 4 actions");
#pragma once

#include <avln/graph/error.hpp>

namespace avln::planners {
class Error : public avln::Error {
 public:
  using avln::Error::Error;
};
}  // namespace avln::planners
