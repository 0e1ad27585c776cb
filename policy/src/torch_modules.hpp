// Private to policy/src: the libtorch building blocks the learned models share (soft-dot attention,
// the BiLSTM instruction encoder, the attention decoder step over a panorama), sized by plain option
// structs so that the follower, the explorer and the speaker each assemble their own network.
// Usage: InstructionEncoderModule enc({.vocabulary_size = 100, .word_embedding = 16, .hidden = 32});
//        auto [ctx, h0, c0] = enc(tokens, lengths);
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <tuple>
#include <utility>
#include <vector>

namespace avln::policy::detail {

// SoftDotAttention: scores = M (W_in q) over the context rows; tilde = tanh(W_out [m; q]).
struct SoftDotAttentionImpl : torch::nn::Module {
  SoftDotAttentionImpl(int query_size, int context_size);
  // Returns (tilde, m); tilde is undefined unless want_tilde. `mask` (B x N, true = ignore) may be
  // undefined.
  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& query, const torch::Tensor& context,
                                                  const torch::Tensor& mask, bool want_tilde);
  torch::nn::Linear linear_in{nullptr}, linear_out{nullptr};
};
TORCH_MODULE(SoftDotAttention);

struct InstructionEncoderOptions {
  std::int64_t vocabulary_size = 0;
  int word_embedding = 128;
  int hidden = 256;  // each direction has hidden / 2
  double dropout = 0.5;
  std::int64_t max_length = 80;  // the longest instruction (tokens); shorter ones count as padded
};

// Embedding (pad id 0) -> BiLSTM -> the context rows and the decoder's initial state.
struct InstructionEncoderModuleImpl : torch::nn::Module {
  explicit InstructionEncoderModuleImpl(const InstructionEncoderOptions& o);
  // tokens B x L (0 = pad), lengths B. Returns ctx (B x L x H, dropped out), h~0 = tanh(W max_L ctx)
  // where the maximum takes a padding zero for every instruction shorter than max_length, whatever the
  // batch's L (so that no episode depends on its batch), c0 = [backward cell; forward cell].
  std::tuple<torch::Tensor, torch::Tensor, torch::Tensor> forward(const torch::Tensor& tokens,
                                                                  const torch::Tensor& lengths);
  torch::nn::Embedding embedding{nullptr};
  torch::nn::LSTM lstm{nullptr};
  torch::nn::Linear encoder2decoder{nullptr};
  torch::nn::Dropout drop{nullptr};
  std::int64_t max_length = 80;
};
TORCH_MODULE(InstructionEncoderModule);

struct DecoderOptions {
  int feature_size = 0;  // F = visual + angle + extra columns
  int angle_size = 128;  // columns after the visual ones (no feature dropout)
  int extra_size = 0;    // columns after the angle ones (no feature dropout): graph features
  int action_embedding = 64;
  int hidden = 256;
  double dropout = 0.5;
  double feature_dropout = 0.4;
};

struct DecoderStep {
  torch::Tensor h;           // LSTM output (critic input)
  torch::Tensor c;           // cell
  torch::Tensor h_tilde;     // attention output, the carried hidden state
  torch::Tensor logits;      // A x C raw candidate scores
  torch::Tensor query;       // A x F: W_c dropout(h~'), logits = candidates . query
  torch::Tensor candidates;  // A x C x F as scored (feature dropout applied in training)
};

// One step: attend over the panorama, LSTM cell, attend over the instruction, score the candidates.
struct AttentionDecoderImpl : torch::nn::Module {
  explicit AttentionDecoderImpl(const DecoderOptions& o);
  // action A x angle, panorama A x 36 x F, candidates A x C x F, state (h~, c), ctx A x L x H, mask A x L.
  DecoderStep forward(const torch::Tensor& action, const torch::Tensor& panorama,
                      const torch::Tensor& candidates, const torch::Tensor& h_tilde, const torch::Tensor& c,
                      const torch::Tensor& ctx, const torch::Tensor& lang_mask);
  // Dropout of the visual columns only (training mode, unless features_dropped).
  torch::Tensor feature_drop(const torch::Tensor& features);

  int visual_size;
  double feature_dropout;
  bool features_dropped =
      false;  // the rows come masked already: no feature dropout (EnvDrop's already_dropfeat)
  torch::nn::Sequential embedding{nullptr};
  torch::nn::Dropout drop{nullptr};
  torch::nn::LSTMCell lstm{nullptr};
  SoftDotAttention feat_att{nullptr}, lang_att{nullptr};
  torch::nn::Linear candidate_query{nullptr};
};
TORCH_MODULE(AttentionDecoder);

// Dropout (probability p, training only) of the first `visual_size` entries of the last dimension;
// the angle and graph columns after them are kept as they are.
torch::Tensor drop_visual_columns(const torch::Tensor& features, std::int64_t visual_size, double p,
                                  bool training);

// The angle features of n headings / elevations (graph::angle_feature per row) as an n x size tensor.
torch::Tensor angle_features(const std::vector<double>& headings, const std::vector<double>& elevations,
                             int size);

// Runs `make` with libtorch's global CPU generator seeded by `seed` (parameter initialisation draws
// from it), then restores the generator's previous state: the global stream is left as it was.
// Not safe against other threads drawing from that generator at the same time.
template <class F>
auto with_seeded_global_generator(std::uint64_t seed, F&& make) {
  auto generator = at::detail::getDefaultCPUGenerator();
  torch::Tensor saved;
  {
    std::lock_guard<std::mutex> lock(generator.mutex());
    saved = generator.get_state();
    generator.set_current_seed(seed);
  }
  struct Restore {
    at::Generator& generator;
    torch::Tensor& state;
    ~Restore() {
      std::lock_guard<std::mutex> lock(generator.mutex());
      generator.set_state(state);
    }
  } restore{generator, saved};
  return make();
}

// While alive, libtorch's global CPU generator runs the stream held in `state` (dropout draws from
// the global generator only); on destruction the advanced stream is written back to `state` and the
// previous global state is restored, exceptions included. Same thread caveat as above.
class GeneratorStreamScope {
 public:
  explicit GeneratorStreamScope(torch::Tensor& state);
  ~GeneratorStreamScope();
  GeneratorStreamScope(const GeneratorStreamScope&) = delete;
  GeneratorStreamScope& operator=(const GeneratorStreamScope&) = delete;

 private:
  torch::Tensor& state_;
  torch::Tensor saved_;
};

// The state of a fresh CPU generator seeded with `seed` (for GeneratorStreamScope).
torch::Tensor seeded_generator_state(std::uint64_t seed);

}  // namespace avln::policy::detail
