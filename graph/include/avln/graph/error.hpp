// The exception every avln layer throws for bad input: what failed, in which file, for which item.
// Usage: throw avln::graph::Error(path, "viewpoint abc", "unknown viewpoint");
//        // what(): "path: viewpoint abc: unknown viewpoint"
#pragma once

#include <stdexcept>
#include <string>

namespace avln {

// Base of the per-layer error types. what() is one line: "<file>: <item>: <message>" (empty parts are
// left out).
class Error : public std::runtime_error {
 public:
  Error(std::string file, std::string item, const std::string& message);

  const std::string& file() const noexcept { return file_; }
  const std::string& item() const noexcept { return item_; }

 private:
  std::string file_;
  std::string item_;
};

namespace graph {
// Errors of the graph layer: connectivity, datasets, observations, synthetic world.
class Error : public avln::Error {
 public:
  using avln::Error::Error;
};
}  // namespace graph

}  // namespace avln
