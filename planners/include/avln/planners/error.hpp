// The exception of the planners layer (movers, teacher, route sampling): one line "file: item: message".
// Usage: throw avln::planners::Error(scan.name(), "viewpoint " + id, "not reachable in the memory graph");
#pragma once

#include <avln/graph/error.hpp>

namespace avln::planners {

class Error : public avln::Error {
 public:
  using avln::Error::Error;
};

}  // namespace avln::planners
