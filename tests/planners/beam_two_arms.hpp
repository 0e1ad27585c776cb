// Private to tests/planners: the five-viewpoint scan of the beam-search tests and a scripted listener
// whose every pop is worked out by hand (beam_search_test.cpp), shared with the active beam search's.
#pragma once

#include <gtest/gtest.h>

#include <avln/graph/scan_set.hpp>
#include <avln/planners/scorer.hpp>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "random_scan.hpp"

namespace avln::planners::two_arms_fixture {

using graph::VertexId;

// S (0,0) - A (2,0) - B (4,0) and S - C (0,2) - D (0,4): every edge 2 m.
inline graph::ScanSet two_arms() {
  std::vector<bool> edges(25, false);
  for (auto [a, b] : {std::pair{0, 1}, {1, 2}, {0, 3}, {3, 4}}) edges[a * 5 + b] = true;
  const auto json = test::connectivity_json(5, {0, 0, 0, 2, 0, 0, 4, 0, 0, 0, 2, 0, 0, 4, 0}, edges,
                                            std::vector<bool>(5, false));
  std::vector<graph::Scan> scans;
  scans.push_back(graph::Scan::parse(json, "arms", "arms.json"));
  return graph::ScanSet::from_scans(std::move(scans), 1);
}
constexpr VertexId S = 0, A = 1, B = 2, C = 3, D = 4;
inline constexpr const char* kNames[] = {"vp000", "vp001", "vp002", "vp003", "vp004"};

inline graph::Episode arms_episode(std::string instr_id = "1_0") {
  graph::Episode e;
  e.instr_id = std::move(instr_id);
  e.path_id = 1;
  e.scan = "arms";
  e.path = {kNames[S], kNames[A], kNames[B]};
  e.instruction = "walk to the end of the corridor";
  return e;
}

// Logits = log of a scripted probability per (viewpoint, target), STOP under the key kNoVertex; an
// action without a probability is ruled out. Counts its calls; its slots carry nothing.
class ScriptedListener final : public Scorer {
 public:
  std::map<VertexId, std::map<VertexId, double>> probabilities;
  int calls = 0;
  std::size_t slots = 0;

  void begin(std::span<const graph::Episode> episodes) override { slots = episodes.size(); }
  void score(std::span<const StepObservation> observations, std::vector<Logits>& logits) override {
    ++calls;
    for (const auto& o : observations) {
      EXPECT_LT(o.slot, slots);
      const auto& p = probabilities.at(o.viewpoint);
      Logits l = Logits::Constant(o.stop_action() + 1, kMaskedLogit);
      for (int k = 0; k < o.stop_action(); ++k)
        if (p.contains((*o.candidates)[k].viewpoint)) l[k] = std::log(p.at((*o.candidates)[k].viewpoint));
      if (p.contains(graph::kNoVertex)) l[o.stop_action()] = std::log(p.at(graph::kNoVertex));
      logits.push_back(std::move(l));
    }
  }
  void reorder(std::span<const std::size_t> parents) override {
    check_parents(parents, slots);
    slots = parents.size();
  }
};

constexpr VertexId kStop = graph::kNoVertex;

inline ScriptedListener arms_listener() {
  ScriptedListener l;
  l.probabilities = {{S, {{A, 0.6}, {C, 0.3}, {kStop, 0.1}}},
                     {A, {{B, 0.52}, {S, 0.08}, {kStop, 0.4}}},
                     {B, {{A, 0.2}, {kStop, 0.8}}},
                     {C, {{D, 0.9}, {S, 0.06}, {kStop, 0.04}}},
                     {D, {{C, 0.1}, {kStop, 0.9}}}};
  return l;
}

}  // namespace avln::planners::two_arms_fixture
