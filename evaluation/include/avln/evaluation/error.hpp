// The exception of the evaluation layer (results files, trajectories, metrics), one line like graph::Error.
// Usage: throw avln::evaluation::Error("results.json", "instr_id 12_0", "trajectory is empty");
#pragma once

#include <avln/graph/error.hpp>

namespace avln::evaluation {
// what() is "<file>: <item>: <message>".
class Error : public avln::Error {
 public:
  using avln::Error::Error;
};
}  // namespace avln::evaluation
