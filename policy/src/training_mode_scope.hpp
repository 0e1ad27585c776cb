// Private to policy/src: a model (Follower, ActiveAgent) in a given training mode for a scope; the
// previous mode comes back when the scope ends, exceptions included.
// Usage: const TrainingModeScope evaluation(follower, false);  nav.run_all(episodes, 64);
#pragma once

namespace avln::policy::detail {

template <class Model>
class TrainingModeScope {
 public:
  TrainingModeScope(Model& model, bool training) : model_(model), was_training_(model.training()) {
    model_.set_training(training);
  }
  ~TrainingModeScope() { model_.set_training(was_training_); }
  TrainingModeScope(const TrainingModeScope&) = delete;
  TrainingModeScope& operator=(const TrainingModeScope&) = delete;

 private:
  Model& model_;
  bool was_training_;
};

}  // namespace avln::policy::detail
