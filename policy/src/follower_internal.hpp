// Private to policy/src: the follower's network and batch state, and the recorder through which its
// trainer receives the per-step tensors of a rollout (Follower::score records into an attached
// StepRecorder; nothing is recorded otherwise).
// Usage: StepRecorder recorder;  RecordingScope scope(follower, recorder, true);  nav.run(batch);
//        recorder.steps[t].logits ...  // while the scope lives
#pragma once

#include <avln/policy/follower.hpp>
#include <string>
#include <vector>

#include "torch_modules.hpp"
#include "view_encoding.hpp"

namespace avln::policy::detail {

// The decoder's sizes in a follower config.
DecoderOptions decoder_options(const FollowerConfig& c);

// Encoder, view encoder, decoder and the A2C critic, saved under "follower/encoder...",
// "follower/views..." (tied_words only), "follower/decoder...", "follower/critic...".
struct FollowerNetImpl : torch::nn::Module {
  explicit FollowerNetImpl(const FollowerConfig& c);
  InstructionEncoderModule encoder{nullptr};
  ViewEncoder views{nullptr};
  AttentionDecoder decoder{nullptr};
  torch::nn::Sequential critic{nullptr};
  // Critic value of h (A x H) -> A.
  torch::Tensor value(const torch::Tensor& h) { return critic->forward(h).squeeze(1); }
};
TORCH_MODULE(FollowerNet);

// The tensors of one scored step, for the running slots of that step (in observation order).
struct StepRecord {
  torch::Tensor slots;   // A (int64)
  torch::Tensor logits;  // A x C, padding = -inf; with autograd history
  torch::Tensor h;       // A x H decoder LSTM output (critic input)
};

// One decoder step of a batch (what Follower::score computes), for the running slots of that step.
struct ScoredStep {
  torch::Tensor slots;       // A (int64)
  torch::Tensor logits;      // A x C, padding = -inf
  torch::Tensor h;           // A x H decoder LSTM output
  torch::Tensor h_tilde;     // A x H the navigation state after the step
  torch::Tensor query;       // A x F candidate query: logits = candidates . query
  torch::Tensor candidates;  // A x C x F as scored (feature dropout applied in training)
  // The step's inputs: the action (heading) features A x angle, the panorama A x 36 x F (as the view
  // encoder gives it), the state
  // before the step (h~, c: A x H), the instruction context and its mask.
  torch::Tensor action, panorama, h_tilde_before, c_before, ctx, lang_mask;
};

struct StepRecorder {
  bool keep_graph = true;  // false: records without autograd history (evaluation losses)
  std::vector<StepRecord> steps;
};

// What the trainer and the active agent may reach of a Follower.
struct FollowerAccess {
  static FollowerNet& net(Follower& follower);
  static const Follower::Impl& impl(const Follower& follower);
  static Follower::Impl& state(Follower& follower);
  // Attaches (or with nullptr detaches) the recorder that score() appends to; while attached, begin()
  // and score() keep the autograd graph.
  static void attach(Follower& follower, StepRecorder* recorder);
};

// Follower::begin and Follower::score without the recorder: encode the instructions (slots 0..N-1) and
// run one decoder step, updating the batch state of `m`; autograd history is kept when keep_graph.
// Errors as Follower::begin / Follower::score.
void begin_batch(Follower::Impl& m, std::span<const graph::Episode> episodes, bool keep_graph);
ScoredStep score_step(Follower::Impl& m, std::span<const planners::StepObservation> observations,
                      bool keep_graph);
// Row j of `logits` (its first K_j + 1 entries) as out[j].
void copy_logits(const torch::Tensor& logits, std::span<const planners::StepObservation> observations,
                 std::vector<planners::Logits>& out);

class CheckpointWriter;
class CheckpointReader;
// The follower's entries of a checkpoint ("follower/config", "follower/vocabulary", parameters).
void write_follower(CheckpointWriter& writer, const Follower& follower);
// The stored config (with the reader's observation spec), checked; parameters are read separately
// (reader.modules({{"follower", net}})).
FollowerConfig read_follower_config(CheckpointReader& reader);

// Attaches a recorder and sets the training mode for its lifetime; on destruction (exceptions
// included) detaches it, clears its records and restores the previous mode.
class RecordingScope {
 public:
  RecordingScope(Follower& follower, StepRecorder& recorder, bool training);
  ~RecordingScope();
  RecordingScope(const RecordingScope&) = delete;
  RecordingScope& operator=(const RecordingScope&) = delete;

 private:
  Follower& follower_;
  StepRecorder& recorder_;
  bool was_training_;
};

}  // namespace avln::policy::detail

namespace avln::policy {

struct Follower::Impl {
  FollowerConfig config;
  InstructionEncoder encode;
  detail::FollowerNet net{nullptr};
  detail::StepRecorder* recorder = nullptr;
  // Batch state, one row per slot.
  torch::Tensor ctx, lang_mask, h_tilde, c;
  std::vector<std::string> instr_ids;
  std::map<std::string, torch::Tensor> environment_masks;  // per scan; training with environment_dropout
  torch::Tensor batch_mask;                                // Follower::set_batch_mask's, or undefined
};

}  // namespace avln::policy
