// Private to policy/src: how a model turns the object-word columns of its feature rows into view
// vectors (ObservationSpec::view_encoding), and EnvDrop's environmental dropout over those columns.
// Usage: ViewEncoder views(spec, instruction_vocabulary, 128);  auto rows = views(raw, word_embedding);
//        auto masks = environment_masks(scans, visual_size, 0.4);  // one mask per building
//        auto mask = environment_mask(visual_size, 0.4);              // one for a whole batch
#pragma once

#include <torch/torch.h>

#include <avln/policy/observation_spec.hpp>
#include <map>
#include <string>
#include <vector>

namespace avln::policy::detail {

// bag: the rows as they are. tied_words: the first visual_size columns (one per object word, area
// weights) replaced by sum_w weight_w * e_w, e_w the instruction encoder's embedding of the word when
// the instruction vocabulary has it (the same tensor, so the two stay tied in training), else a
// vector of its own ("follower/views/absent_words", one row per such word, initialised like the
// embedding: N(0, 1)). The angle and graph columns follow unchanged.
struct ViewEncoderImpl : torch::nn::Module {
  ViewEncoderImpl(const ObservationSpec& spec, const std::vector<std::string>& instruction_vocabulary,
                  int word_embedding);
  // rows ... x F (F = spec.feature_size()), word_embedding V x E -> ... x (the visual part E wide with
  // tied_words, as it is with bag; then the angle and graph columns). decoder_options sizes the decoder.
  torch::Tensor forward(const torch::Tensor& rows, const torch::Tensor& word_embedding);
  // The view vector of every object word (visual_size x E); tied_words only.
  torch::Tensor word_table(const torch::Tensor& word_embedding) const;

  bool tied = false;
  std::int64_t visual_size = 0;
  torch::Tensor tokens;       // instruction token of each tied word, in word order of `tied_words`
  torch::Tensor table_order;  // row of each object word in cat(tied rows, absent rows)
  torch::Tensor absent_words{};
  std::size_t absent_count = 0;
};
TORCH_MODULE(ViewEncoder);

// One environmental-dropout mask of `size` entries, each 0 with probability p and 1 / (1 - p)
// otherwise, drawn from libtorch's global generator (all ones, nothing drawn, for p = 0).
torch::Tensor environment_mask(std::int64_t size, double p);

// Environmental dropout (EnvDrop): for each distinct scan of `scans`, in first-seen order, one mask of
// `size` entries, each 0 with probability p and 1 / (1 - p) otherwise, drawn from libtorch's global
// generator. Every view of a building in a batch is multiplied by the same mask.
std::map<std::string, torch::Tensor> environment_masks(const std::vector<std::string>& scans,
                                                       std::int64_t size, double p);

// rows (A x N x F) with the first mask.size(0) columns of row a multiplied by masks[a] (A x M).
torch::Tensor apply_environment_masks(const torch::Tensor& rows, const torch::Tensor& masks);

}  // namespace avln::policy::detail
