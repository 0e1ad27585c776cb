// The exception of the policy layer (follower, checkpoints, training): file, item, message.
// Usage: throw avln::policy::Error(path, "parameter decoder.lstm.weight_ih", "shape [8, 4] expected [16,
// 4]");
#pragma once

#include <avln/graph/error.hpp>

namespace avln::policy {
class Error : public avln::Error {
 public:
  using avln::Error::Error;
};
}  // namespace avln::policy
