// The paper's active agent (docs/agent.md 3): the follower's network as the navigation
// planners::Scorer and a learned explorer as the planners::ExplorationPolicy, in one object that keeps,
// per slot, the navigation state of the current step between score() and fold(). libtorch stays behind
// the pimpl.
// Usage: auto agent = avln::policy::ActiveAgent::from_follower("follower.pt", encode, {}, 1);
//        avln::planners::ActiveNavigator nav(scans, agent, agent, {.max_exploration_steps = 4}, &features);
//        agent.save("active.pt");  auto again = avln::policy::ActiveAgent::load("active.pt", encode);
//
// The explorer (the paper's, docs/agent.md 3.1-3.5). At navigation step t, h^nv is the follower's
// carried state h~ after score(), V the candidate rows (K + 1, the STOP row zero) and V~ the same rows
// with the knowledge of the directions explored so far at this step:
//   where    p^ep = softmax_k(v~_k . W^ep [att(V~, h^nv); h^nv]); the STOP row is zero, so its logit is 0.
//            where() masks nothing: the navigator removes the explored directions.
//   explore  step s of direction k, from h^ep_0 = h^nv, h^kw_0 = 0, Y_0 = V~, a^ep_0 = v~_k:
//            h^ep_s = LSTM^ep([h^nv; att(Y_{s-1}, h^ep_{s-1}); a^ep_{s-1}], h^ep_{s-1});
//            h^kw_s = LSTM^kw(att(Y_s, h^ep_s), h^kw_{s-1});
//            logits over K' + 1 = y_{s,k'} . W^ep' [h^kw_s; h^ep_s] (STOP row zero: logit 0);
//            Y_s = the candidate rows of the exploration viewpoint, a^ep_{s-1} = the row of Y_{s-1} the
//            explorer moved through (found by the new viewpoint among the previous candidates).
//   fold     v~_k = v_k + [W^o h^kw_S; 0] (visual columns only, angle columns unchanged); the
//            navigation logits of the explored directions are rescored with the decoder's candidate
//            query of this step, the others are left exactly as they were. A direction is updated at
//            most once per navigation step; the updates are forgotten at the next score().
// The released explorer (ExplorerConfig::kind = released, docs/agent.md 3.5): a second decoder, a copy
// of the follower's at construction. where() is its step from the navigation state before this step on
// this step's inputs with V~ (so, in evaluation mode and before any training, the navigation logits plus
// the knowledge); explore() continues its steps from that state on each exploration viewpoint's inputs;
// the knowledge is its h~ at the direction's last viewpoint, mapped to the residual by
// W2 LeakyReLU_0.1(W1 h~ + b1). Under a scripted gate the where-step is made when a direction starts.
// score() is exactly the follower's decoder step (the same logits as a Follower with these weights).
// The attention of where and explore covers the real candidates (STOP and padding masked). The
// explorer has no dropout; the follower's dropout applies in training mode as in Follower.
//
// Threads: one agent serves one thread at a time. Checkpoint entries: those of the follower (its
// "follower/..." keys and the observation spec) with "avln/kind" = "active", "explorer/config" and
// "explorer/<parameter>".
#pragma once

#include <array>
#include <avln/graph/enum_names.hpp>
#include <avln/planners/exploration.hpp>
#include <avln/policy/follower.hpp>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

namespace avln::policy {

// The paper's explorer (above) | the released code's.
enum class ExplorerKind { paper, released };

}  // namespace avln::policy

template <>
struct avln::EnumNames<avln::policy::ExplorerKind> {
  static constexpr std::array<std::pair<avln::policy::ExplorerKind, std::string_view>, 2> table{
      {{avln::policy::ExplorerKind::paper, "paper"}, {avln::policy::ExplorerKind::released, "released"}}};
};

namespace avln::policy {

struct ExplorerConfig {
  ExplorerKind kind = ExplorerKind::paper;
  // paper: size of the knowledge state h^kw (LSTM^ep has the follower's hidden size); released: the
  // hidden width of the knowledge MLP.
  int knowledge = 256;

  bool operator==(const ExplorerConfig&) const = default;
  // One-line JSON, and its inverse (throws policy::Error naming `source`).
  std::string to_json() const;
  static ExplorerConfig from_json(const std::string& json, const std::string& source);
};

class ActiveAgent;

namespace detail {
struct ActiveAccess;  // the training code of this layer (policy/src)
}  // namespace detail

class ActiveAgent final : public planners::Scorer, public planners::ExplorationPolicy {
 public:
  // The follower's network as it is, and a new explorer whose parameters `seed` initialises (libtorch's
  // global generator is used for that and restored afterwards). Throws policy::Error for a bad config.
  ActiveAgent(Follower follower, ExplorerConfig explorer, std::uint64_t seed);
  // The follower of a follower checkpoint (errors as Follower::load) and a new explorer.
  static ActiveAgent from_follower(const std::filesystem::path& follower_checkpoint,
                                   InstructionEncoder encode, ExplorerConfig explorer, std::uint64_t seed);
  ~ActiveAgent() override;
  ActiveAgent(ActiveAgent&&) noexcept;
  ActiveAgent& operator=(ActiveAgent&&) noexcept;

  const FollowerConfig& follower_config() const noexcept;
  const ExplorerConfig& explorer_config() const noexcept;
  // Training mode turns the follower's dropout on; evaluation mode (the default) turns it off.
  void set_training(bool training);
  bool training() const noexcept;
  std::size_t parameter_count() const;

  bool needs_features() const override { return true; }
  // Scorer: as Follower::begin / end (the instruction encoding of the batch).
  void begin(std::span<const graph::Episode> episodes) override;
  void end() override;
  // Scorer: as Follower::score (same errors); keeps the step's navigation state of each slot.
  void score(std::span<const planners::StepObservation> observations,
             std::vector<planners::Logits>& logits) override;
  // Forks and drops every per-slot state (the follower's and this step's exploration state); see
  // planners::Scorer. Throws policy::Error while a trainer records this agent.
  void reorder(std::span<const std::size_t> parents) override;

  // ExplorationPolicy: the batch's exploration state.
  void begin_exploration(std::span<const graph::Episode> episodes) override;
  void end_exploration() override;
  // ExplorationPolicy. Each throws policy::Error ("slot <s>") for a query of a slot that was not scored
  // at this step, a direction that is not one of its candidates or was already folded, or an
  // exploration step out of sequence.
  void where(std::span<const planners::DirectionQuery> queries,
             std::vector<planners::Logits>& logits) override;
  void explore(std::span<const planners::ExplorationQuery> queries,
               std::vector<planners::Logits>& logits) override;
  void fold(std::span<const planners::DirectionEnd> ends,
            std::span<planners::Logits* const> navigation_logits) override;

  // Parameters, configs, vocabulary and observation spec, written atomically.
  void save(const std::filesystem::path& file) const;
  // Throws policy::Error naming the file for a corrupt file, another checkpoint kind (a follower
  // checkpoint included: use from_follower) or format, or parameters of the wrong shape.
  static ActiveAgent load(const std::filesystem::path& file, InstructionEncoder encode);

  struct Impl;

 private:
  friend struct detail::ActiveAccess;
  std::unique_ptr<Impl> impl_;
};

}  // namespace avln::policy
