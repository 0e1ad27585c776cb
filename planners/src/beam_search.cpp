#include <algorithm>
#include <avln/detail/json.hpp>
#include <avln/graph/memory_graph.hpp>
#include <avln/planners/beam_search.hpp>
#include <avln/planners/error.hpp>
#include <cmath>
#include <limits>
#include <string>
#include <unordered_map>

#include "beam_frontier.hpp"
#include "exploration_rounds.hpp"
#include "navigation_episode.hpp"

namespace avln::planners {
namespace {

using detail::BeamFrontier;
using detail::BeamKey;
using detail::BeamState;

constexpr std::size_t kNoSlot = static_cast<std::size_t>(-1);
constexpr graph::MemoryPathOptions kWalkPaths{graph::MemoryWeight::metres, true};

// What the search keeps of an expanded state.
struct Expansion {
  std::size_t state = 0;  // frontier index
  graph::SimState sim;    // the agent at the state's viewpoint, as the route's moves leave it
  int depth = 0;          // moves from the start
  std::vector<graph::Candidate> candidates;
  std::size_t slot = kNoSlot;  // scorer slot of the state after its step, while a child may need it
  int waiting = 0;             // unpopped move children whose parent it is
};

struct EpisodeSearch {
  explicit EpisodeSearch(detail::NavigationEpisode episode)
      : nav(std::move(episode)), start(nav.state), memory(*nav.scan) {
    frontier.reset(start.viewpoint);
    walk.push_back(start.viewpoint);
  }

  // nav.path is reused as the route of the state being observed (the observation's visited path).
  detail::NavigationEpisode nav;
  graph::SimState start;
  graph::MemoryGraph memory;
  BeamFrontier frontier;
  std::vector<Expansion> expansions;
  std::unordered_map<std::size_t, std::size_t> expansion_of;  // frontier index -> expansions index
  std::vector<std::size_t> finished;                          // popped STOP states, in order
  std::vector<graph::VertexId> walk;
  std::size_t pending = BeamState::kNoParent;  // the state popped for expansion this iteration
  int iterations = 0;
  int explored_directions = 0;
  bool running = true;

  Expansion& expansion(std::size_t state) { return expansions[expansion_of.at(state)]; }

  // Frontier states from `state` back to the start, start first.
  std::vector<std::size_t> chain(std::size_t state) const {
    std::vector<std::size_t> out;
    for (std::size_t s = state; s != BeamState::kNoParent; s = frontier[s].parent) out.push_back(s);
    std::reverse(out.begin(), out.end());
    return out;
  }

  // Walks to `v` through what the agent knows (v is the start, or a candidate seen before).
  void walk_to(graph::VertexId v) {
    if (walk.back() == v) return;
    const auto path = memory.shortest_path(walk.back(), v, kWalkPaths);
    walk.insert(walk.end(), path.begin() + 1, path.end());
  }

  // Walks out along each direction explored at viewpoint `from`, from `from` each time, and learns what
  // it sees there.
  void walk_explorations(graph::VertexId from, std::span<const detail::ExploredDirection> explored) {
    for (const auto& direction : explored) {
      walk_to(from);
      for (std::size_t i = 0; i < direction.walk.size(); ++i) {
        walk.push_back(direction.walk[i]);
        memory.observe(direction.walk[i], direction.seen[i]);
      }
    }
    explored_directions += static_cast<int>(explored.size());
  }
};

// log-softmax in double; all -infinity when no action is allowed.
std::vector<double> log_softmax(const Logits& logits) {
  std::vector<double> out(static_cast<std::size_t>(logits.size()), -std::numeric_limits<double>::infinity());
  double top = -std::numeric_limits<double>::infinity();
  for (Eigen::Index k = 0; k < logits.size(); ++k)
    if (std::isfinite(logits[k])) top = std::max(top, static_cast<double>(logits[k]));
  if (!std::isfinite(top)) return out;
  double sum = 0;
  for (Eigen::Index k = 0; k < logits.size(); ++k)
    if (std::isfinite(logits[k])) sum += std::exp(static_cast<double>(logits[k]) - top);
  const double lse = top + std::log(sum);
  for (Eigen::Index k = 0; k < logits.size(); ++k)
    if (std::isfinite(logits[k])) out[static_cast<std::size_t>(k)] = static_cast<double>(logits[k]) - lse;
  return out;
}

// Pops the episode's next state: a STOP state finishes a candidate, any other becomes `pending`.
void pop_state(EpisodeSearch& s, int max_candidates) {
  s.pending = BeamState::kNoParent;
  const auto popped = s.frontier.pop();
  if (!popped) {
    s.running = false;
    return;
  }
  ++s.iterations;
  const BeamState& state = s.frontier[*popped];
  if (state.stop) {
    s.finished.push_back(*popped);
    if (s.finished.size() >= static_cast<std::size_t>(max_candidates)) s.running = false;
    return;
  }
  if (state.parent != BeamState::kNoParent) --s.expansion(state.parent).waiting;
  s.pending = *popped;
}

// The expansion of the pending state: the agent's state there (moved from its parent by EnvDrop's
// rule), its candidates, the walk to it and what the agent learns there.
Expansion& expand_pending(EpisodeSearch& s) {
  const BeamState& state = s.frontier[s.pending];
  Expansion x;
  x.state = s.pending;
  if (state.parent == BeamState::kNoParent) {
    x.sim = s.start;
  } else {
    const Expansion& parent = s.expansion(state.parent);
    graph::Trajectory ignored;
    x.sim = move_to_candidate(s.nav.motion, parent.sim,
                              parent.candidates[static_cast<std::size_t>(state.key.action)], ignored);
    x.depth = parent.depth + 1;
  }
  x.candidates = graph::panorama_candidates(*s.nav.scan, x.sim.viewpoint, x.sim.view_index);
  s.walk_to(x.sim.viewpoint);
  std::vector<graph::VertexId> seen;
  seen.reserve(x.candidates.size());
  for (const auto& c : x.candidates) seen.push_back(c.viewpoint);
  s.memory.observe(x.sim.viewpoint, seen);
  s.nav.path.clear();
  for (const std::size_t c : s.chain(s.pending)) {
    const BeamState& link = s.frontier[c];
    s.nav.path.push_back(
        link.parent == BeamState::kNoParent
            ? s.start.viewpoint
            : s.expansion(link.parent).candidates[static_cast<std::size_t>(link.key.action)].viewpoint);
  }
  s.expansion_of[s.pending] = s.expansions.size();
  s.expansions.push_back(std::move(x));
  return s.expansions.back();
}

// Children of the expanded state for every allowed action.
void offer_children(EpisodeSearch& s, Expansion& x, const Logits& logits, int max_steps) {
  const auto log_probs = log_softmax(logits);
  const double base = s.frontier[x.state].score;
  const graph::VertexId v = x.sim.viewpoint;
  const int stop = static_cast<int>(x.candidates.size());
  if (x.depth < max_steps) {
    for (int k = 0; k < stop; ++k) {
      const double lp = log_probs[static_cast<std::size_t>(k)];
      if (!std::isfinite(lp)) continue;
      const auto offered = s.frontier.offer({v, k}, base + lp, x.state, lp, false);
      if (offered.what == BeamFrontier::Offer::kept) continue;
      ++x.waiting;
      if (offered.what == BeamFrontier::Offer::improved) --s.expansion(offered.previous_parent).waiting;
    }
  }
  const double lp = log_probs[static_cast<std::size_t>(stop)];
  if (std::isfinite(lp)) s.frontier.offer({v, stop}, base + lp, x.state, lp, true);
}

BeamCandidate finished_candidate(EpisodeSearch& s, std::size_t stop_state) {
  BeamCandidate c;
  const auto chain = s.chain(stop_state);
  graph::SimState sim = s.start;
  c.trajectory.push_back(s.nav.trajectory.front());
  c.path.push_back(s.start.viewpoint);
  for (std::size_t i = 1; i < chain.size(); ++i) {
    const BeamState& link = s.frontier[chain[i]];
    c.listener_log_probs.push_back(link.log_prob);
    if (link.stop) break;
    const Expansion& parent = s.expansion(link.parent);
    sim = move_to_candidate(s.nav.motion, sim, parent.candidates[static_cast<std::size_t>(link.key.action)],
                            c.trajectory);
    c.path.push_back(sim.viewpoint);
  }
  c.score = s.frontier[stop_state].score;
  return c;
}

}  // namespace

double BeamCandidate::listener_mean() const {
  if (listener_log_probs.empty()) return 0;
  double sum = 0;
  for (const double lp : listener_log_probs) sum += lp;
  return sum / static_cast<double>(listener_log_probs.size());
}

BeamSearch::BeamSearch(const graph::ScanSet& scans, Scorer& scorer, BeamOptions options,
                       const ObservationSource* observations)
    : scans_(&scans), scorer_(&scorer), options_(options), observations_(observations) {
  if (options.candidates < 1)
    throw Error("", "beam options",
                "candidates " + std::to_string(options.candidates) + ": must be at least 1");
  if (options.max_expansions < 1)
    throw Error("", "beam options",
                "max_expansions " + std::to_string(options.max_expansions) + ": must be at least 1");
  if (options.max_steps < 0)
    throw Error("", "beam options",
                "max_steps " + std::to_string(options.max_steps) + ": must not be negative");
  if (scorer.needs_features() && observations == nullptr)
    throw Error("", "beam search", "the scorer needs features but no observation source was given");
}

BeamSearch::BeamSearch(const graph::ScanSet& scans, Scorer& scorer, ExplorationPolicy& explorer,
                       BeamExploration exploration, BeamOptions options,
                       const ObservationSource* observations)
    : BeamSearch(scans, scorer, options, observations) {
  explorer_ = &explorer;
  exploration_ = std::move(exploration);
  exploration_rng_.seed(exploration_.seed);
  const std::string what = "beam exploration";
  if (exploration_.max_exploration_steps < 1)
    throw Error("", what,
                "max_exploration_steps " + std::to_string(exploration_.max_exploration_steps) +
                    ": must be at least 1");
  if (exploration_.gate == ExplorationGate::teacher || exploration_.choice == Choice::teacher)
    throw Error("", what, "the teacher needs the goal, which beam search does not use");
  if (exploration_.gate == ExplorationGate::entropy)
    exploration_.thresholds.require_steps(options.max_steps, "entropy thresholds");
  if (dynamic_cast<const LookaheadExplorer*>(&explorer) != nullptr)
    throw Error("", what,
                "LookaheadExplorer forks the scorer's begin() slots and cannot follow the search's forks; "
                "it gathers no knowledge either, so a search with it would only walk further");
  if (explorer.needs_features() && observations == nullptr)
    throw Error("", what, "the explorer needs features but no observation source was given");
}

std::vector<BeamResult> BeamSearch::run(std::span<const graph::Episode> episodes) {
  std::vector<EpisodeSearch> searches;
  searches.reserve(episodes.size());
  for (const auto& episode : episodes) searches.emplace_back(detail::start_episode(*scans_, episode, false));

  scorer_->begin(episodes);
  const detail::BatchGuard batch([this] { scorer_->end(); });
  if (explorer_) explorer_->begin_exploration(episodes);
  const detail::BatchGuard exploration_batch([this] {
    if (explorer_) explorer_->end_exploration();
  });
  const ObservationSource* features = scorer_->needs_features() ? observations_ : nullptr;
  const ObservationSource* explore_features =
      explorer_ && explorer_->needs_features() ? observations_ : nullptr;
  const detail::ExplorationSettings settings{exploration_.gate, exploration_.choice,
                                             exploration_.max_exploration_steps, &exploration_.thresholds};
  std::vector<detail::StepExploration> entries;
  std::vector<StepObservation> observations;
  std::vector<Logits> logits;
  std::vector<std::size_t> parents, scored, forks;
  for (int iteration = 0; iteration < options_.max_expansions; ++iteration) {
    scored.clear();
    for (std::size_t i = 0; i < searches.size(); ++i) {
      if (!searches[i].running) continue;
      pop_state(searches[i], options_.candidates);
      if (searches[i].pending != BeamState::kNoParent) scored.push_back(i);
    }
    if (scored.empty()) {
      if (std::none_of(searches.begin(), searches.end(), [](const auto& s) { return s.running; })) break;
      continue;
    }

    // The slots of this iteration: forks of the parents' post-step slots for the states to score (in
    // `scored` order), then every slot some unpopped child still needs. The first iteration scores the
    // starts on begin()'s slots.
    if (iteration > 0) {
      parents.clear();
      forks.clear();
      for (const std::size_t i : scored) {
        auto& s = searches[i];
        parents.push_back(s.expansion(s.frontier[s.pending].parent).slot);
      }
      for (auto& s : searches) {
        for (auto& x : s.expansions) {
          if (x.slot == kNoSlot) continue;
          if (s.running && x.waiting > 0) {
            parents.push_back(x.slot);
            x.slot = parents.size() - 1;
          } else {
            x.slot = kNoSlot;
          }
        }
      }
      scorer_->reorder(parents);
    }

    observations.clear();
    for (std::size_t j = 0; j < scored.size(); ++j) {
      auto& s = searches[scored[j]];
      Expansion& x = expand_pending(s);
      x.slot = iteration > 0 ? j : scored[j];
      observations.push_back(
          detail::observe(s.nav, x.sim, x.candidates, x.slot, episodes[scored[j]], features));
    }
    logits.clear();
    scorer_->score(observations, logits);
    const std::string stage = "beam iteration " + std::to_string(iteration);
    detail::check_logits(observations, logits, stage, "scorer");
    if (explorer_) {
      entries.assign(scored.size(), {});
      for (std::size_t j = 0; j < scored.size(); ++j) {
        auto& s = searches[scored[j]];
        const Expansion& x = s.expansions.back();
        auto& entry = entries[j];
        entry.nav = &s.nav;
        entry.observation = &observations[j];
        entry.state = x.sim;
        entry.episode = &episodes[scored[j]];
        entry.step = x.depth;
        entry.may_explore = x.depth < options_.max_steps;
        entry.logits = std::move(logits[j]);
      }
      detail::run_exploration_rounds(entries, *explorer_, settings, exploration_rng_, explore_features,
                                     nullptr, stage);
      for (std::size_t j = 0; j < scored.size(); ++j) {
        auto& s = searches[scored[j]];
        s.walk_explorations(s.expansions.back().sim.viewpoint, entries[j].explored);
        logits[j] = std::move(entries[j].logits);
      }
    }
    for (std::size_t j = 0; j < scored.size(); ++j) {
      auto& s = searches[scored[j]];
      offer_children(s, s.expansions.back(), logits[j], options_.max_steps);
    }
  }

  std::vector<BeamResult> results;
  results.reserve(searches.size());
  for (std::size_t i = 0; i < searches.size(); ++i) {
    auto& s = searches[i];
    BeamResult r;
    r.instr_id = episodes[i].instr_id;
    r.scan = episodes[i].scan;
    for (const std::size_t f : s.finished) r.candidates.push_back(finished_candidate(s, f));
    s.walk_to(s.start.viewpoint);
    r.search_walk = std::move(s.walk);
    r.iterations = s.iterations;
    r.expansions = static_cast<int>(s.expansions.size());
    r.explored_directions = s.explored_directions;
    results.push_back(std::move(r));
  }
  return results;
}

std::vector<BeamResult> BeamSearch::run_all(std::span<const graph::Episode> episodes,
                                            std::size_t batch_size) {
  return detail::run_in_batches(episodes, batch_size,
                                [this](std::span<const graph::Episode> batch) { return run(batch); });
}

graph::Trajectory submitted_trajectory(const BeamResult& result, std::optional<std::size_t> chosen,
                                       const graph::Scan& scan) {
  if (chosen && *chosen >= result.candidates.size())
    throw Error(scan.name(), "episode " + result.instr_id,
                "candidate " + std::to_string(*chosen) + " of " + std::to_string(result.candidates.size()));
  graph::Trajectory out;
  out.reserve(result.search_walk.size() + (chosen ? result.candidates[*chosen].trajectory.size() : 0));
  for (const graph::VertexId v : result.search_walk) out.push_back({scan.viewpoint_id(v), 0.0, 0.0});
  if (chosen) {
    const auto& route = result.candidates[*chosen].trajectory;
    out.insert(out.end(), route.begin(), route.end());
  }
  return out;
}

std::string beam_candidates_json(std::span<const BeamResult> results, const graph::ScanSet& scans) {
  avln::detail::JsonWriter w;
  w.raw("[");
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    const auto& scan = scans.scan(r.scan);
    auto ids = [&](std::span<const graph::VertexId> path) {
      w.raw("[");
      for (std::size_t k = 0; k < path.size(); ++k) {
        if (k) w.raw(", ");
        w.str(scan.viewpoint_id(path[k]));
      }
      w.raw("]");
    };
    w.raw(i ? ",\n" : "\n").raw("{").key("instr_id").str(r.instr_id).raw(", ").key("scan").str(r.scan);
    w.raw(", ").key("search_walk");
    ids(r.search_walk);
    w.raw(", ").key("candidates").raw("[");
    for (std::size_t c = 0; c < r.candidates.size(); ++c) {
      const auto& cand = r.candidates[c];
      w.raw(c ? ", {" : "{").key("path");
      ids(cand.path);
      w.raw(", ").key("end").str(scan.viewpoint_id(cand.end()));
      w.raw(", ").key("listener_mean").num(cand.listener_mean());
      w.raw(", ").key("listener_log_probs").raw("[");
      for (std::size_t k = 0; k < cand.listener_log_probs.size(); ++k) {
        if (k) w.raw(", ");
        w.num(cand.listener_log_probs[k]);
      }
      w.raw("]");
      if (cand.speaker_mean) w.raw(", ").key("speaker_mean").num(*cand.speaker_mean);
      w.raw("}");
    }
    w.raw("]}");
  }
  w.raw(results.empty() ? "]" : "\n]");
  return w.take();
}

}  // namespace avln::planners
