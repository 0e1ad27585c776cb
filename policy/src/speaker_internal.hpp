// Private to policy/src: the speaker's network, its batch tensors, and what its trainer reaches.
// Usage: auto batch = route_batch(routes);  auto logits = net->teacher_logits(batch, tokens);
#pragma once

#include <avln/policy/speaker.hpp>
#include <memory>

#include "torch_modules.hpp"

namespace avln::policy::detail {

// Routes as padded tensors: actions B x S x F, panoramas B x S x 36 x F, lengths B (int64).
struct RouteBatch {
  torch::Tensor actions, panoramas, lengths;
};
// Throws policy::Error for an empty route or rows that are not `feature_size` wide.
RouteBatch route_batch(std::span<const planners::RouteObservation> routes, int feature_size);

// Encoded routes: ctx B x S x H and the mask of its padding (B x S, true = padding).
struct EncodedRoutes {
  torch::Tensor ctx, mask;
};

// Saved under "speaker/encoder...", "speaker/decoder...".
struct SpeakerNetImpl : torch::nn::Module {
  explicit SpeakerNetImpl(const SpeakerConfig& c);
  EncodedRoutes encode(const RouteBatch& routes);
  // Decoder logits for every position of `tokens` (B x L, 0 = padding): B x L x V. `state` (h, c of
  // the decoder LSTM) is updated when given (generation); teacher forcing starts from zeros.
  torch::Tensor decode(const EncodedRoutes& routes, const torch::Tensor& tokens,
                       std::tuple<torch::Tensor, torch::Tensor>* state);
  // Teacher-forced logits of tokens[:, 1:] (B x (L - 1) x V).
  torch::Tensor teacher_logits(const RouteBatch& routes, const torch::Tensor& tokens);

  std::int64_t visual_size;
  double feature_dropout;
  torch::nn::LSTM action_lstm{nullptr}, view_lstm{nullptr}, decoder_lstm{nullptr};
  SoftDotAttention view_att{nullptr}, route_att{nullptr};
  torch::nn::Embedding embedding{nullptr};
  torch::nn::Linear projection{nullptr};
  torch::nn::Dropout drop{nullptr};
};
TORCH_MODULE(SpeakerNet);

// Tokens (each starting with <BOS>) as a B x L tensor padded with 0; lengths through the first <EOS>.
// Throws policy::Error for ids outside [0, vocabulary_size) or a sequence without <BOS> first.
torch::Tensor token_batch(std::span<const std::vector<std::int64_t>> tokens, std::int64_t vocabulary_size,
                          std::int64_t bos);

class CheckpointWriter;
class CheckpointReader;
void write_speaker(CheckpointWriter& writer, const Speaker& speaker);
SpeakerConfig read_speaker_config(CheckpointReader& reader);
SpeakerNet& speaker_net(Speaker& speaker);
// A 64-bit hash (FNV-1a) of the speaker's config, vocabulary and parameter values: what a resumed
// trainer compares to know its augmentation speaker is the same.
std::uint64_t parameter_fingerprint(const Speaker& speaker);

}  // namespace avln::policy::detail

namespace avln::policy {

struct Speaker::Impl {
  SpeakerConfig config;
  std::shared_ptr<const graph::Vocabulary> vocabulary;
  detail::SpeakerNet net{nullptr};
};

struct SpeakerAccess {
  static Speaker::Impl& impl(Speaker& s) { return *s.impl_; }
  static const Speaker::Impl& impl(const Speaker& s) { return *s.impl_; }
};

}  // namespace avln::policy
