// Internal: the follower's libtorch modules (encoder, attention decoder step, critic) and the state
// a Follower keeps for one batch. Included only by policy/src/*.cpp.
#pragma once

#include <torch/torch.h>

#include <avln/policy/follower.hpp>
#include <vector>

namespace avln::policy::detail {

// SoftDotAttention (reference 2.1): scores = M (W_in q); tilde = tanh(W_out [m; q]).
struct SoftDotAttentionImpl : torch::nn::Module {
  SoftDotAttentionImpl(int query_size, int context_size);
  // Returns (tilde, m). `mask` (B x N, true = ignore) may be undefined.
  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& query, const torch::Tensor& context,
                                                  const torch::Tensor& mask, bool want_tilde);
  torch::nn::Linear linear_in{nullptr}, linear_out{nullptr};
};
TORCH_MODULE(SoftDotAttention);

struct EncoderImpl : torch::nn::Module {
  explicit EncoderImpl(const FollowerConfig& c);
  // tokens B x L (0 = pad), lengths B. Returns ctx (B x L x H, dropped out), h~0, c0.
  std::tuple<torch::Tensor, torch::Tensor, torch::Tensor> forward(const torch::Tensor& tokens,
                                                                  const torch::Tensor& lengths);
  torch::nn::Embedding embedding{nullptr};
  torch::nn::LSTM lstm{nullptr};
  torch::nn::Linear encoder2decoder{nullptr};
  torch::nn::Dropout drop{nullptr};
};
TORCH_MODULE(Encoder);

struct DecoderStep {
  torch::Tensor h;        // LSTM output (critic input)
  torch::Tensor c;        // cell
  torch::Tensor h_tilde;  // attention output, the carried hidden state
  torch::Tensor logits;   // A x C raw candidate scores
};

struct DecoderImpl : torch::nn::Module {
  explicit DecoderImpl(const FollowerConfig& c);
  // action A x angle, panorama A x 36 x F, candidates A x C x F, state (h~, c), ctx A x L x H, mask A x L.
  DecoderStep forward(const torch::Tensor& action, const torch::Tensor& panorama,
                      const torch::Tensor& candidates, const torch::Tensor& h_tilde, const torch::Tensor& c,
                      const torch::Tensor& ctx, const torch::Tensor& lang_mask);
  torch::Tensor feature_drop(const torch::Tensor& features);

  int visual_size;
  double feature_dropout;
  torch::nn::Sequential embedding{nullptr};
  torch::nn::Dropout drop{nullptr};
  torch::nn::LSTMCell lstm{nullptr};
  SoftDotAttention feat_att{nullptr}, lang_att{nullptr};
  torch::nn::Linear candidate_query{nullptr};
};
TORCH_MODULE(Decoder);

struct NetImpl : torch::nn::Module {
  explicit NetImpl(const FollowerConfig& c);
  Encoder encoder{nullptr};
  Decoder decoder{nullptr};
  torch::nn::Sequential critic{nullptr};
};
TORCH_MODULE(Net);

// The angle feature [sin h, cos h, sin e, cos e] repeated size/4 times.
torch::Tensor angle_features(const std::vector<double>& headings, const std::vector<double>& elevations,
                             int size);

// Per-step outputs kept while recording (training): for the running slots of that step.
struct StepRecord {
  torch::Tensor slots;       // A (int64)
  torch::Tensor logits;      // A x C, padding = -inf
  torch::Tensor h;           // A x H
  std::vector<int> actions;  // K_j + 1 each (number of valid logits)
};

}  // namespace avln::policy::detail

namespace avln::policy {

struct Follower::Impl {
  FollowerConfig config;
  InstructionEncoder encode;
  detail::Net net{nullptr};
  bool recording = false;
  std::vector<detail::StepRecord> records;
  // Batch state, one row per slot.
  torch::Tensor ctx, lang_mask, h_tilde, c;
  std::vector<std::string> instr_ids;
  // Critic value of h (A x H) -> A.
  torch::Tensor value(const torch::Tensor& h) { return net->critic->forward(h).squeeze(1); }
};

}  // namespace avln::policy

namespace avln::policy::detail {

// Archive helpers shared by the follower and the trainer's checkpoints.
std::string archive_bytes(torch::serialize::OutputArchive& archive);
// Parses bytes read from `file`; throws policy::Error("<file>", "", "not a checkpoint ...") when corrupt.
void read_archive(torch::serialize::InputArchive& archive, const std::string& bytes, const std::string& file);
void write_follower(torch::serialize::OutputArchive& archive, const Follower::Impl& impl);
// The config and vocabulary stored by write_follower.
FollowerConfig read_follower_config(torch::serialize::InputArchive& archive, const std::string& file);
// Copies the stored parameters into `net`, checking every name and shape.
void read_parameters(torch::serialize::InputArchive& archive, Net& net, const std::string& file);
std::string read_string(torch::serialize::InputArchive& archive, const std::string& key,
                        const std::string& file);

}  // namespace avln::policy::detail
