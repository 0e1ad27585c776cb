#include "torch_modules.hpp"

#include <avln/graph/panorama.hpp>
#include <cstring>
#include <limits>

namespace avln::policy::detail {

SoftDotAttentionImpl::SoftDotAttentionImpl(int query_size, int context_size) {
  linear_in = register_module(
      "linear_in", torch::nn::Linear(torch::nn::LinearOptions(query_size, context_size).bias(false)));
  linear_out = register_module(
      "linear_out",
      torch::nn::Linear(torch::nn::LinearOptions(query_size + context_size, query_size).bias(false)));
}

std::pair<torch::Tensor, torch::Tensor> SoftDotAttentionImpl::forward(const torch::Tensor& query,
                                                                      const torch::Tensor& context,
                                                                      const torch::Tensor& mask,
                                                                      bool want_tilde) {
  auto scores = torch::bmm(context, linear_in(query).unsqueeze(2)).squeeze(2);
  if (mask.defined()) scores = scores.masked_fill(mask, -std::numeric_limits<float>::infinity());
  const auto alpha = torch::softmax(scores, 1);
  const auto m = torch::bmm(alpha.unsqueeze(1), context).squeeze(1);
  if (!want_tilde) return {torch::Tensor(), m};
  return {torch::tanh(linear_out(torch::cat({m, query}, 1))), m};
}

InstructionEncoderModuleImpl::InstructionEncoderModuleImpl(const InstructionEncoderOptions& o) {
  embedding = register_module(
      "embedding",
      torch::nn::Embedding(torch::nn::EmbeddingOptions(o.vocabulary_size, o.word_embedding).padding_idx(0)));
  lstm = register_module(
      "lstm",
      torch::nn::LSTM(
          torch::nn::LSTMOptions(o.word_embedding, o.hidden / 2).bidirectional(true).batch_first(true)));
  encoder2decoder = register_module("encoder2decoder", torch::nn::Linear(o.hidden, o.hidden));
  drop = register_module("drop", torch::nn::Dropout(o.dropout));
  max_length = o.max_length;
}

std::tuple<torch::Tensor, torch::Tensor, torch::Tensor> InstructionEncoderModuleImpl::forward(
    const torch::Tensor& tokens, const torch::Tensor& lengths) {
  const auto embeds = drop(embedding(tokens));
  auto packed = torch::nn::utils::rnn::pack_padded_sequence(embeds, lengths, /*batch_first=*/true,
                                                            /*enforce_sorted=*/false);
  auto [output, state] = lstm->forward_with_packed_input(packed);
  auto ctx = std::get<0>(
      torch::nn::utils::rnn::pad_packed_sequence(output, /*batch_first=*/true, 0.0, tokens.size(1)));
  const auto& cell = std::get<1>(state);        // 2 x B x H/2: forward, backward
  auto c0 = torch::cat({cell[1], cell[0]}, 1);  // backward half first
  // The rows shorter than the batch's width already have their padding zeros in ctx; the others
  // shorter than max_length get theirs here.
  const auto padded = lengths.lt(max_length).unsqueeze(1);
  const auto pooled = std::get<0>(ctx.max(1));
  auto h0 = torch::tanh(encoder2decoder(torch::where(padded, pooled.clamp_min(0), pooled)));
  return {drop(ctx), h0, c0};
}

AttentionDecoderImpl::AttentionDecoderImpl(const DecoderOptions& o)
    : visual_size(o.feature_size - o.angle_size - o.extra_size), feature_dropout(o.feature_dropout) {
  embedding = register_module(
      "embedding",
      torch::nn::Sequential(torch::nn::Linear(o.angle_size, o.action_embedding), torch::nn::Tanh()));
  drop = register_module("drop", torch::nn::Dropout(o.dropout));
  lstm = register_module("lstm", torch::nn::LSTMCell(o.action_embedding + o.feature_size, o.hidden));
  feat_att = register_module("feat_att", SoftDotAttention(o.hidden, o.feature_size));
  lang_att = register_module("lang_att", SoftDotAttention(o.hidden, o.hidden));
  candidate_query = register_module(
      "candidate_query", torch::nn::Linear(torch::nn::LinearOptions(o.hidden, o.feature_size).bias(false)));
}

torch::Tensor drop_visual_columns(const torch::Tensor& features, std::int64_t visual_size, double p,
                                  bool training) {
  if (!training || p <= 0) return features;
  const auto last = features.dim() - 1;
  return torch::cat({torch::dropout(features.narrow(last, 0, visual_size), p, true),
                     features.narrow(last, visual_size, features.size(last) - visual_size)},
                    last);
}

torch::Tensor AttentionDecoderImpl::feature_drop(const torch::Tensor& features) {
  return drop_visual_columns(features, visual_size, feature_dropout, is_training() && !features_dropped);
}

DecoderStep AttentionDecoderImpl::forward(const torch::Tensor& action, const torch::Tensor& panorama,
                                          const torch::Tensor& candidates, const torch::Tensor& h_tilde,
                                          const torch::Tensor& c, const torch::Tensor& ctx,
                                          const torch::Tensor& lang_mask) {
  const auto e = drop(embedding->forward(action));
  const auto x = feat_att(drop(h_tilde), feature_drop(panorama), torch::Tensor(), false).second;
  auto [h, c1] = lstm(torch::cat({e, x}, 1), std::make_tuple(h_tilde, c));  // h~ is the recurrent hidden
  auto h_tilde1 = lang_att(drop(h), ctx, lang_mask, true).first;
  auto q = candidate_query(drop(h_tilde1));
  auto seen = feature_drop(candidates);
  auto logits = torch::bmm(seen, q.unsqueeze(2)).squeeze(2);
  return {h, c1, h_tilde1, logits, q, seen};
}

torch::Tensor angle_features(const std::vector<double>& headings, const std::vector<double>& elevations,
                             int size) {
  const auto n = static_cast<std::int64_t>(headings.size());
  auto out = torch::empty({n, size});
  for (std::int64_t i = 0; i < n; ++i) {
    const auto row = graph::angle_feature(headings[static_cast<std::size_t>(i)],
                                          elevations[static_cast<std::size_t>(i)], size);
    std::memcpy(out[i].data_ptr<float>(), row.data(), sizeof(float) * row.size());
  }
  return out;
}

GeneratorStreamScope::GeneratorStreamScope(torch::Tensor& state) : state_(state) {
  auto generator = at::detail::getDefaultCPUGenerator();
  std::lock_guard<std::mutex> lock(generator.mutex());
  saved_ = generator.get_state();
  generator.set_state(state_);
}

GeneratorStreamScope::~GeneratorStreamScope() {
  auto generator = at::detail::getDefaultCPUGenerator();
  std::lock_guard<std::mutex> lock(generator.mutex());
  state_ = generator.get_state();
  generator.set_state(saved_);
}

torch::Tensor seeded_generator_state(std::uint64_t seed) {
  auto generator = at::detail::createCPUGenerator(seed);
  std::lock_guard<std::mutex> lock(generator.mutex());
  return generator.get_state();
}

}  // namespace avln::policy::detail
