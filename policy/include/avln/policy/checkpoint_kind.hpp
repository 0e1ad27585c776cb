// Which model an avln checkpoint holds ("follower", "active", ...), read without building the model,
// so that a program can pick the right loader; how far apart the parameters of two checkpoints are
// (e.g. a data-parallel run against one process).
// Usage: if (avln::policy::checkpoint_kind("run/best.pt") == "active") { ... }
//        if (avln::policy::compare_parameters("a/checkpoint.pt", "b/checkpoint.pt").max_abs < 1e-5) { ... }
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

namespace avln::policy {

// Throws policy::Error naming the file for an unreadable file or a checkpoint of another format.
std::string checkpoint_kind(const std::filesystem::path& file);

struct ParameterComparison {
  std::size_t parameters = 0;  // parameter tensors compared
  std::size_t values = 0;      // their elements
  double max_abs = 0;          // the largest |a - b| over every element
  std::string worst;           // the parameter where it is ("follower/decoder.lstm.weight_ih")
};

// Compares every model parameter of two checkpoints of the same kind (the "<module>/<param>" tensors;
// the training state under "trainer/" is not a parameter). Throws policy::Error naming a file for an
// unreadable checkpoint, checkpoints of different kinds, a parameter one of them lacks or one whose
// shapes differ.
ParameterComparison compare_parameters(const std::filesystem::path& a, const std::filesystem::path& b);

}  // namespace avln::policy
