#include <algorithm>
#include <avln/planners/error.hpp>
#include <avln/planners/navigator.hpp>
#include <avln/planners/teacher.hpp>
#include <avln/planners/trajectory_entry.hpp>
#include <cmath>
#include <exception>
#include <string>

namespace avln::planners {
namespace {

struct EpisodeRun {
  const graph::Scan* scan = nullptr;
  const graph::ShortestPaths* paths = nullptr;
  graph::DiscreteMotion motion;
  graph::VertexId goal = graph::kNoVertex;
  graph::SimState state;
  graph::Trajectory trajectory;
  std::vector<graph::Candidate> candidates;
  bool running = true;
};

std::string episode_item(const graph::Episode& episode) { return "episode " + episode.instr_id; }

// Closes the scorer's batch however run() leaves it: end() once after a begin() that returned. When an
// exception is already on its way out, an exception of end() is dropped so that the first one reaches
// the caller.
class ScorerBatch {
 public:
  ScorerBatch(Scorer& scorer, std::span<const graph::Episode> episodes) : scorer_(scorer) {
    scorer_.begin(episodes);
  }
  ScorerBatch(const ScorerBatch&) = delete;
  ScorerBatch& operator=(const ScorerBatch&) = delete;
  ~ScorerBatch() noexcept(false) {
    if (std::uncaught_exceptions() == exceptions_) {
      scorer_.end();
      return;
    }
    try {
      scorer_.end();
    } catch (...) {  // the exception in flight is the one to report
    }
  }

 private:
  Scorer& scorer_;
  int exceptions_ = std::uncaught_exceptions();
};

int teacher_action(const EpisodeRun& run) {
  if (run.goal == graph::kNoVertex) return -1;
  return static_cast<int>(
      Teacher(*run.scan, *run.paths).candidate_index(run.candidates, run.state.viewpoint, run.goal));
}

}  // namespace

graph::SimState move_to_candidate(const graph::DiscreteMotion& motion, graph::SimState state,
                                  const graph::Candidate& target, graph::Trajectory& trajectory) {
  const auto& scan = motion.scan();
  const int row = target.point_id / graph::kHeadingCount;
  while (state.view_index / graph::kHeadingCount < row) {
    state = motion.make_action(state, 0, 0, 1);
    trajectory.push_back(trajectory_entry(scan, state));
  }
  while (state.view_index / graph::kHeadingCount > row) {
    state = motion.make_action(state, 0, 0, -1);
    trajectory.push_back(trajectory_entry(scan, state));
  }
  while (state.view_index != target.point_id) {
    state = motion.make_action(state, 0, 1, 0);
    trajectory.push_back(trajectory_entry(scan, state));
  }
  const auto nav = motion.navigable(state);
  if (target.nav_index <= 0 || static_cast<std::size_t>(target.nav_index) >= nav.size() ||
      nav[target.nav_index].viewpoint != target.viewpoint)
    throw Error(scan.name(), "viewpoint " + scan.viewpoint_id(target.viewpoint),
                "candidate not navigable at index " + std::to_string(target.nav_index) + " of view " +
                    std::to_string(target.point_id));
  state = motion.make_action(state, target.nav_index, 0, 0);
  trajectory.push_back(trajectory_entry(scan, state));
  return state;
}

int argmax_action(const Logits& logits) {
  int best = 0;
  for (int k = 1; k < logits.size(); ++k)
    if (logits[k] > logits[best]) best = k;
  return best;
}

int sample_action(const Logits& logits, std::mt19937_64& rng) {
  const float top = logits.maxCoeff();
  std::vector<double> weights(static_cast<std::size_t>(logits.size()));
  double total = 0;
  for (int k = 0; k < logits.size(); ++k) total += weights[k] = std::exp(double(logits[k]) - double(top));
  double u = uniform01(rng) * total;
  int last = 0;
  for (int k = 0; k < logits.size(); ++k) {
    if (weights[k] <= 0) continue;
    last = k;
    if (u < weights[k]) return k;
    u -= weights[k];
  }
  return last;
}

Navigator::Navigator(const graph::ScanSet& scans, Scorer& scorer, Options options,
                     const ObservationSource* observations)
    : scans_(&scans), scorer_(&scorer), options_(options), observations_(observations), rng_(options.seed) {
  if (scorer.needs_features() && observations == nullptr)
    throw Error("", "navigator", "the scorer needs features but no observation source was given");
}

std::vector<graph::EpisodeResult> Navigator::run(std::span<const graph::Episode> episodes,
                                                 NavigatorVisitor* visitor) {
  std::vector<EpisodeRun> runs;
  runs.reserve(episodes.size());
  for (const auto& episode : episodes) {
    if (!scans_->contains(episode.scan))
      throw Error(scans_->directory().string(), episode_item(episode), "unknown scan " + episode.scan);
    const auto& scan = scans_->scan(episode.scan);
    if (episode.path.empty()) throw Error(scan.name(), episode_item(episode), "empty path");
    const auto start = scan.find(episode.start());
    if (!start) throw Error(scan.name(), episode_item(episode), "unknown start viewpoint " + episode.start());
    EpisodeRun run{
        &scan, &scans_->paths(episode.scan), graph::DiscreteMotion(scan), graph::kNoVertex, {}, {}, {}, true};
    if (episode.has_goal()) {
      const auto goal = scan.find(episode.goal());
      if (!goal) throw Error(scan.name(), episode_item(episode), "unknown goal viewpoint " + episode.goal());
      run.goal = *goal;
    } else if (options_.choice == Choice::teacher) {
      throw Error(scan.name(), episode_item(episode), "teacher forcing needs an episode with a goal");
    }
    run.state = run.motion.new_episode(*start, episode.heading, 0.0);
    run.trajectory.push_back(trajectory_entry(scan, run.state));
    runs.push_back(std::move(run));
  }

  const ScorerBatch batch(*scorer_, episodes);
  const bool features = scorer_->needs_features();
  std::vector<StepObservation> observations;
  std::vector<Logits> logits;
  std::vector<int> actions;
  for (int step = 0;; ++step) {
    observations.clear();
    for (std::size_t i = 0; i < runs.size(); ++i) {
      auto& run = runs[i];
      if (!run.running) continue;
      if (step == options_.max_steps) {
        run.running = false;
        if (visitor) visitor->on_end(i, run.state, false);
        continue;
      }
      run.candidates = graph::panorama_candidates(*run.scan, run.state.viewpoint, run.state.view_index);
      StepObservation obs;
      obs.slot = i;
      obs.episode = &episodes[i];
      obs.scan = run.scan;
      obs.viewpoint = run.state.viewpoint;
      obs.heading = run.state.heading;
      obs.elevation = run.state.elevation;
      obs.view_index = run.state.view_index;
      obs.candidates = &run.candidates;
      obs.teacher_action = teacher_action(run);
      obs.distance_to_goal =
          run.goal == graph::kNoVertex ? 0.0 : run.paths->distance(run.state.viewpoint, run.goal);
      if (features) observations_->fill(obs);
      observations.push_back(std::move(obs));
    }
    if (observations.empty()) break;

    logits.clear();
    scorer_->score(observations, logits);
    if (logits.size() != observations.size())
      throw Error("", "step " + std::to_string(step),
                  "scorer returned " + std::to_string(logits.size()) + " logit vectors for " +
                      std::to_string(observations.size()) + " episodes");
    actions.resize(observations.size());
    for (std::size_t j = 0; j < observations.size(); ++j) {
      const auto& obs = observations[j];
      if (logits[j].size() != obs.stop_action() + 1)
        throw Error(obs.scan->name(), episode_item(*obs.episode) + " step " + std::to_string(step),
                    "scorer returned " + std::to_string(logits[j].size()) + " logits for " +
                        std::to_string(obs.stop_action() + 1) + " actions");
      switch (options_.choice) {
        case Choice::teacher:
          actions[j] = obs.teacher_action;
          break;
        case Choice::sample:
          actions[j] = sample_action(logits[j], rng_);
          break;
        case Choice::argmax:
          actions[j] = argmax_action(logits[j]);
          break;
      }
    }
    if (visitor) visitor->on_step(step, observations, logits, actions);

    for (std::size_t j = 0; j < observations.size(); ++j) {
      auto& run = runs[observations[j].slot];
      if (actions[j] == observations[j].stop_action()) {
        run.running = false;
        if (visitor) visitor->on_end(observations[j].slot, run.state, true);
        continue;
      }
      const graph::SimState from = run.state;
      run.state = move_to_candidate(run.motion, run.state, run.candidates[actions[j]], run.trajectory);
      if (visitor) visitor->on_move(observations[j].slot, from, run.state);
    }
  }

  std::vector<graph::EpisodeResult> results;
  results.reserve(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i)
    results.push_back({episodes[i].instr_id, std::move(runs[i].trajectory)});
  return results;
}

std::vector<graph::EpisodeResult> Navigator::run_all(std::span<const graph::Episode> episodes,
                                                     std::size_t batch_size, NavigatorVisitor* visitor) {
  if (batch_size == 0) throw Error("", "batch size", "must be positive");
  std::vector<graph::EpisodeResult> results;
  results.reserve(episodes.size());
  for (std::size_t begin = 0; begin < episodes.size(); begin += batch_size) {
    auto batch = run(episodes.subspan(begin, std::min(batch_size, episodes.size() - begin)), visitor);
    for (auto& r : batch) results.push_back(std::move(r));
  }
  return results;
}

}  // namespace avln::planners
