// Private to policy/src: the explorer's network, the active agent's per-slot state, and the recorder
// through which its trainer receives the tensors of a rollout (score, where, explore and fold record
// into an attached ActiveRecorder; nothing is recorded otherwise).
// Usage: ActiveRecorder recorder;  ActiveRecordingScope scope(agent, recorder, true);  nav.run(batch);
//        recorder.navigation[t].logits ...  // while the scope lives
#pragma once

#include <avln/policy/active_agent.hpp>
#include <vector>

#include "follower_internal.hpp"

namespace avln::policy::detail {

// The paper's explorer (docs/agent.md 3), saved under "explorer/...".
// The paper's modules or the released ones (by ExplorerConfig::kind), and the critic.
struct ExplorerNetImpl : torch::nn::Module {
  ExplorerNetImpl(const FollowerConfig& follower, const ExplorerConfig& explorer);
  ExplorerKind kind;
  SoftDotAttention where_attention{nullptr};      // att(V~, h^nv)
  torch::nn::Linear where_query{nullptr};         // W^ep: [v^; h^nv] -> F
  SoftDotAttention history_attention{nullptr};    // att(Y_{s-1}, h^ep_{s-1})
  torch::nn::LSTMCell explorer{nullptr};          // LSTM^ep over [h^nv; att; a^ep]
  SoftDotAttention knowledge_attention{nullptr};  // att(Y_s, h^ep_s)
  torch::nn::LSTMCell knowledge{nullptr};         // LSTM^kw
  torch::nn::Linear step_query{nullptr};          // W^ep': [h^kw; h^ep] -> F
  torch::nn::Linear residual{nullptr};            // W^o: h^kw -> visual columns
  AttentionDecoder decoder{nullptr};              // released: the explorer decoder
  torch::nn::Sequential knowledge_mlp{nullptr};   // released: h~^ex -> visual columns
  torch::nn::Sequential critic{nullptr};          // b^ep(h^ep) for the exploration A2C
  torch::Tensor value(const torch::Tensor& h) { return critic->forward(h).squeeze(1); }
  // The residual of the visual columns from a direction's final knowledge state.
  torch::Tensor knowledge_residual(const torch::Tensor& state);
};
TORCH_MODULE(ExplorerNet);

// What one slot holds during a navigation step (set by score(), updated by explore() and fold()).
struct ActiveSlot {
  torch::Tensor h_nv;      // H: the follower's h~ after this step's decoder call
  torch::Tensor query;     // F: the decoder's candidate query of this step
  torch::Tensor features;  // (K + 1) x F: V~, the explorer's view of the candidates (knowledge added)
  torch::Tensor seen;      // (K + 1) x F: the candidates as the decoder scored them, knowledge added
  torch::Tensor logits;    // K + 1: the current navigation logits
  std::vector<graph::VertexId> viewpoints;  // the K candidates' viewpoints
  std::vector<bool> folded;                 // per direction: updated at this step
  std::size_t record = 0;                   // its navigation record and row there (while recording)
  std::size_t row = 0;
  bool scored = false;  // score() ran for it at the current step
  // The direction being explored (direction < 0: none).
  int direction = -1;
  int steps = 0;
  torch::Tensor h_ep, c_ep, h_kw, c_kw;  // released: h_ep, c_ep = the explorer decoder's (h~, c)
  torch::Tensor history;                 // Y_{s-1}: (K' + 1) x F
  torch::Tensor action;                  // a^ep_{s-1}: F
  std::vector<graph::VertexId> history_viewpoints;
  // Released explorer: this step's decoder inputs, and the state its where-step left (this round).
  torch::Tensor before_h, before_c, heading, panorama, ctx, lang_mask;
  torch::Tensor where_h, where_c;
};

// The tensors of one rollout, in call order.
struct NavigationRecord {  // one score() call
  std::vector<std::size_t> slots;
  std::vector<torch::Tensor> logits;  // per row: K + 1 navigation logits, replaced by fold()
  torch::Tensor h;                    // A x H decoder LSTM output (the navigation critic's input)
};
struct WhereRecord {  // one where() call
  std::vector<std::size_t> slots;
  torch::Tensor logits;  // A x C, padding and the query's explored directions = -inf
  torch::Tensor h;       // A x H: h^nv = h^ep_0 (the exploration critic's input)
};
struct ExploreRecord {  // one explore() call
  std::vector<std::size_t> slots;
  torch::Tensor logits;  // A x C, padding = -inf
  torch::Tensor h;       // A x H: h^ep_s
};

struct ActiveRecorder {
  bool keep_graph = true;  // false: records without autograd history (evaluation losses)
  std::vector<NavigationRecord> navigation;
  std::vector<WhereRecord> where;
  std::vector<ExploreRecord> explore;
  void clear() {
    navigation.clear();
    where.clear();
    explore.clear();
  }
};

// What the trainer may reach of an ActiveAgent.
struct ActiveAccess {
  static const ActiveAgent::Impl& impl(const ActiveAgent& agent);
  static Follower& follower(ActiveAgent& agent);
  static ExplorerNet& explorer(ActiveAgent& agent);
  static void attach(ActiveAgent& agent, ActiveRecorder* recorder);
};

class CheckpointWriter;
class CheckpointReader;
// The agent's entries of a checkpoint (the follower's, "explorer/config", "explorer/<parameter>").
void write_active(CheckpointWriter& writer, const ActiveAgent& agent);
// The stored explorer config, checked (its parameters: reader.modules({{"explorer", net}})).
ExplorerConfig read_explorer_config(CheckpointReader& reader);

// Attaches a recorder and sets the training mode for its lifetime; on destruction (exceptions
// included) detaches it, clears its records and restores the previous mode.
class ActiveRecordingScope {
 public:
  ActiveRecordingScope(ActiveAgent& agent, ActiveRecorder& recorder, bool training);
  ~ActiveRecordingScope();
  ActiveRecordingScope(const ActiveRecordingScope&) = delete;
  ActiveRecordingScope& operator=(const ActiveRecordingScope&) = delete;

 private:
  ActiveAgent& agent_;
  ActiveRecorder& recorder_;
  bool was_training_;
};

}  // namespace avln::policy::detail

namespace avln::policy {

struct ActiveAgent::Impl {
  Follower follower;
  ExplorerConfig config;
  detail::ExplorerNet net{nullptr};
  detail::ActiveRecorder* recorder = nullptr;
  std::vector<detail::ActiveSlot> slots;  // one per current slot
  bool keep_graph() const { return recorder && recorder->keep_graph; }
};

}  // namespace avln::policy
