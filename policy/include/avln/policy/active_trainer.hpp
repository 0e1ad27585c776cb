// Training of the active agent (docs/agent.md 5): rollouts with planners::ActiveNavigator and the
// learned gate, the whole batch exploring in lock-step; Adam, clipping, checkpoints that resume bit for
// bit, as FollowerTrainer.
// Usage: avln::policy::ActiveTrainer t(agent, scans, observations, train_episodes, {.max_exploration_steps =
// 1});
//        for (int i = 0; i < 100; ++i) t.step();
//        t.save_checkpoint("run/checkpoint.pt");
//
// Per iteration, by navigation.feedback (teacher | sample | mix, as the follower's):
//   teacher rollout  navigation teacher-forced; the exploration sampled from the agent's own logits by
//                    default (imitation_exploration = teacher forces it too: the teacher's direction,
//                    along the teacher's path, then STOP, which lets the knowledge update learn a
//                    shortcut, docs/agent.md 5.8); loss = navigation IL on the logits after exploration +
//                    exploration IL: CE(where() logits, DirectionQuery::teacher_action) and CE(explore()
//                    logits, the viewpoint's teacher action) for the exploration steps on the teacher's
//                    path (paper: the teacher's navigation actions t+1 .. t+S), or for every exploration
//                    step (ExplorationImitation::every_step, the released code's). Sums per episode.
//   sample rollout   navigation and exploration sampled; loss = the follower's navigation A2C + the
//                    exploration A2C: per explored direction k at step t the decisions are where()'s
//                    choice of k and each executed explore() choice; the direction's reward
//                    r^ep = r^nv(after) - r^nv(before) (argmax navigation actions before the step's
//                    exploration and after this direction's fold, r^nv the navigation reward) is spread
//                    over its S_k steps: each decision that moved the explorer gets r^ep / S_k + beta,
//                    a final STOP 0 (ExplorationReward::released: every decision gets A20's round
//                    reward sign(d_before - d_after) + 3 ([d_after < 3 m] - [d_after > 3 m]) [after = STOP]
//                    + beta, d the goal distance after each action);
//                    R = r + gamma R', critic b^ep(h^ep) (h^ep_0 = h^nv); a where() STOP
//                    is a decision of return 0. Loss per decision: -log p A + 0.5 (R - b)^2 - 0.01 H, summed
//                    and divided by the number of decisions.
//   mix              ml_weight * (teacher rollout's loss) + the sample rollout's, one Adam step.
// Deviation from the paper: none in the losses; the where() STOP decision's return of 0 is our reading.
//
// Randomness, lifetimes, threads: as FollowerTrainer (options.navigation.seed drives the data order,
// the samples and dropout).
#pragma once

#include <avln/planners/navigator.hpp>
#include <avln/policy/active_agent.hpp>
#include <avln/policy/trainer.hpp>
#include <avln/policy/training_run.hpp>
#include <ostream>

namespace avln::policy {

// Which exploration steps the explore() imitation covers: those on the teacher's path | all.
enum class ExplorationImitation { teacher_path, every_step };
// The exploration reward of a direction (docs/agent.md 5.4): the paper's, spread over its steps | the
// released code's (A20), given whole to every decision.
enum class ExplorationReward { paper, released };

}  // namespace avln::policy

template <>
struct avln::EnumNames<avln::policy::ExplorationImitation> {
  static constexpr std::array<std::pair<avln::policy::ExplorationImitation, std::string_view>, 2> table{
      {{avln::policy::ExplorationImitation::teacher_path, "teacher-path"},
       {avln::policy::ExplorationImitation::every_step, "every-step"}}};
};
template <>
struct avln::EnumNames<avln::policy::ExplorationReward> {
  static constexpr std::array<std::pair<avln::policy::ExplorationReward, std::string_view>, 2> table{
      {{avln::policy::ExplorationReward::paper, "paper"},
       {avln::policy::ExplorationReward::released, "released"}}};
};

namespace avln::policy {

struct ActiveTrainOptions {
  TrainOptions navigation;        // batch, seed, feedback, rewards, optimiser, step limit (gamma: both)
  int max_exploration_steps = 4;  // S >= 1 (a curriculum stage's)
  ExplorationImitation exploration_imitation = ExplorationImitation::teacher_path;
  ExplorationReward exploration_reward = ExplorationReward::paper;
  // How the teacher rollout explores (its navigation is the teacher's): by the agent's own sampled
  // (default) or argmax choices, or teacher-forced (the teacher's direction along its path); the
  // imitation targets are the same.
  planners::Choice imitation_exploration = planners::Choice::sample;
  double exploration_step_reward = -0.1;  // beta (both rewards)

  bool operator==(const ActiveTrainOptions&) const = default;
  // One-line JSON (the navigation options nested), and its inverse (throws policy::Error naming
  // `source`).
  std::string to_json() const;
  static ActiveTrainOptions from_json(const std::string& json, const std::string& source);
};

class ActiveTrainer final : public NavigationTrainer {
 public:
  // The referenced objects must outlive the trainer. Throws policy::Error as FollowerTrainer's, and for
  // max_exploration_steps below 1.
  // `augment`: back-translated episodes alternated with the training batches, as FollowerTrainer's.
  ActiveTrainer(ActiveAgent& agent, const graph::ScanSet& scans,
                const planners::ObservationSource& observations, std::vector<graph::Episode> train,
                ActiveTrainOptions options, Augmentation augment = {});
  ActiveTrainer(ActiveAgent&, const graph::ScanSet&&, const planners::ObservationSource&,
                std::vector<graph::Episode>, ActiveTrainOptions, Augmentation = {}) = delete;
  ActiveTrainer(ActiveAgent&, const graph::ScanSet&, const planners::ObservationSource&&,
                std::vector<graph::Episode>, ActiveTrainOptions, Augmentation = {}) = delete;
  ~ActiveTrainer() override;

  // One iteration (see the top); on an exception nothing changes, as FollowerTrainer::step.
  IterationLosses step() override;
  // The teacher rollout's navigation + exploration imitation loss of a batch, in evaluation mode,
  // without training.
  double imitation_loss(std::span<const graph::Episode> episodes);
  long long iteration() const noexcept override;
  bool explores() const noexcept override { return true; }
  const ActiveTrainOptions& options() const noexcept;
  ActiveAgent& agent() noexcept;

  // Kind "active": the agent, the options, the optimizer and the progress, written atomically.
  void save_checkpoint(const std::filesystem::path& file) const override;
  // Throws policy::Error naming the file for a corrupt file, another kind, a model of another size,
  // vocabulary, observations or explorer, or other training options.
  void load_checkpoint(const std::filesystem::path& file) override;
  void save_model(const std::filesystem::path& file) const override;
  // The learned gate, every choice argmax, at most max_exploration_steps per direction.
  std::vector<graph::EpisodeResult> validate(std::span<const graph::Episode> episodes,
                                             std::size_t batch) override;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// Throws policy::Error ("curriculum") for an empty list, a length below 1 or lengths that do not
// increase.
void check_curriculum(const std::vector<int>& lengths);

// The curriculum over the maximum exploration length (docs/agent.md 5.10): one training run per length
// S of `lengths` in run.dir / "steps-<S>" (run.iterations each), the first from `agent` as it is, each
// later one from the previous stage's best model (its best.pt, or its checkpoint.pt without
// validation), as its progress line says. `agent` ends as the last stage's. Resuming resumes the
// stages that have a run.json and starts the others. Throws as check_curriculum before touching any
// folder, else as run_training.
std::vector<RunSummary> run_curriculum(ActiveAgent& agent, const InstructionEncoder& encode,
                                       const graph::ScanSet& scans,
                                       const planners::ObservationSource& observations,
                                       const std::vector<graph::Episode>& train, ActiveTrainOptions options,
                                       const std::vector<int>& lengths,
                                       const std::vector<ValidationSet>& validation,
                                       const Validator& validator, const RunOptions& run,
                                       std::ostream& progress, const Augmentation& augment = {});

// The agent's argmax trajectories with the learned gate (evaluation mode, restored afterwards).
std::vector<graph::EpisodeResult> run_active(ActiveAgent& agent, const graph::ScanSet& scans,
                                             const planners::ObservationSource& observations,
                                             std::span<const graph::Episode> episodes, std::size_t batch,
                                             int max_steps, int max_exploration_steps);

}  // namespace avln::policy
