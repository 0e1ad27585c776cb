// Private to policy/src: the checkpoint file of every learned model. One torch archive holding
//   "avln/format"        int, kCheckpointFormat (a file of another format is refused)
//   "avln/kind"          string, the model kind ("follower"; later "explorer", "speaker")
//   "avln/observations"  string, the ObservationSpec JSON the model was trained on
//   "<module>/<param>"   every parameter of each named module ("follower/decoder.lstm.weight_ih")
//   "<module>/..."       the model's own entries (config JSON, vocabulary), "trainer/..." for training
// A model kind adds its module set; reading checks format, kind, every parameter name and shape, and
// names the file in each policy::Error.
// Usage: CheckpointWriter w("follower", spec);  w.modules({{"follower", net.ptr()}});  w.save(file);
//        CheckpointReader r(file, "follower");  r.modules({{"follower", net.ptr()}});
#pragma once

#include <torch/torch.h>

#include <avln/policy/observation_spec.hpp>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace avln::policy::detail {

inline constexpr std::int64_t kCheckpointFormat = 2;

// A module saved under "<name>/" (its parameters keep their torch names below it).
struct NamedModule {
  std::string name;
  std::shared_ptr<torch::nn::Module> module;
};

class CheckpointWriter {
 public:
  CheckpointWriter(const std::string& kind, const ObservationSpec& observations);
  void modules(const std::vector<NamedModule>& modules);
  void string(const std::string& key, const std::string& value);
  void integer(const std::string& key, std::int64_t value);
  void tensor(const std::string& key, const torch::Tensor& value);
  void archive(const std::string& key, torch::serialize::OutputArchive& value);
  // A token list, one token per line.
  void tokens(const std::string& key, const std::vector<std::string>& tokens);
  // Written atomically (temporary file + rename).
  void save(const std::filesystem::path& file);

 private:
  torch::serialize::OutputArchive archive_;
};

class CheckpointReader {
 public:
  // Throws policy::Error(file, ...) for an unreadable file, another format or another kind (an empty
  // `kind` accepts every kind).
  CheckpointReader(const std::filesystem::path& file, const std::string& kind);
  const std::string& file() const noexcept { return file_; }
  const ObservationSpec& observations() const noexcept { return observations_; }
  // Copies the stored parameters into the modules, checking every name and shape.
  void modules(const std::vector<NamedModule>& modules);
  std::string string(const std::string& key);
  std::int64_t integer(const std::string& key);
  bool contains(const std::string& key);
  torch::Tensor tensor(const std::string& key);
  void archive(const std::string& key, torch::serialize::InputArchive& value);
  // What CheckpointWriter::tokens wrote; throws policy::Error for text that is not newline-terminated.
  std::vector<std::string> tokens(const std::string& key);
  // The model's parameters: every tensor entry outside "avln/" and "trainer/", by key.
  std::vector<std::pair<std::string, torch::Tensor>> parameters();

 private:
  std::string file_;
  torch::serialize::InputArchive archive_;
  ObservationSpec observations_;
};

}  // namespace avln::policy::detail
