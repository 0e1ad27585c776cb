// The graph features of a candidate step (length, height change, onward neighbours, visited) against
// values worked out by hand on a four-viewpoint scan, and their place in ObservationFeatures' rows.
#include <gtest/gtest.h>

#include <avln/graph/error.hpp>
#include <avln/graph/panorama.hpp>
#include <avln/planners/graph_features.hpp>
#include <avln/planners/observation_features.hpp>
#include <cmath>

#include "random_scan.hpp"

namespace {

using avln::planners::candidate_graph_features;
using avln::planners::kGraphFeatureSize;

// vp000 (0,0,0) - vp001 (3,4,0); vp001 - vp002 (4,4,1.5), a stair up; vp001 - vp003 (6,4,0).
avln::graph::Scan four_viewpoints() {
  std::vector<bool> edges(16, false);
  for (auto [a, b] : {std::pair{0, 1}, {1, 2}, {1, 3}}) edges[a * 4 + b] = true;
  const auto json = avln::test::connectivity_json(4, {0, 0, 0, 3, 4, 0, 4, 4, 1.5, 6, 4, 0}, edges,
                                                  {false, false, false, false});
  return avln::graph::Scan::parse(json, "four", "four.json");
}

TEST(GraphFeatures, LengthHeightChangeOnwardNeighboursAndVisitedByHand) {
  const auto scan = four_viewpoints();
  const auto a = scan.index("vp000"), b = scan.index("vp001"), c = scan.index("vp002"),
             d = scan.index("vp003");
  const std::vector<avln::graph::VertexId> path{a};
  // a -> b: 5 m (3-4-5), level, b has 2 neighbours besides a, not visited.
  auto g = candidate_graph_features(scan, a, b, &path);
  EXPECT_FLOAT_EQ(g[0], 5.0f);
  EXPECT_FLOAT_EQ(g[1], 0.0f);
  EXPECT_FLOAT_EQ(g[2], 0.2f);
  EXPECT_EQ(g[3], 0.0f);
  // b -> c: 1 m across and 1.5 m up (sqrt(3.25) m), a dead end.
  const std::vector<avln::graph::VertexId> walked{a, b};
  g = candidate_graph_features(scan, b, c, &walked);
  EXPECT_FLOAT_EQ(g[0], std::sqrt(3.25f));
  EXPECT_FLOAT_EQ(g[1], 1.5f);
  EXPECT_FLOAT_EQ(g[2], 0.0f);
  EXPECT_EQ(g[3], 0.0f);
  // c -> b: down again, b's onward neighbours are a and d; b -> a: back where the agent started.
  EXPECT_FLOAT_EQ(candidate_graph_features(scan, c, b, &walked)[1], -1.5f);
  EXPECT_FLOAT_EQ(candidate_graph_features(scan, c, b, &walked)[2], 0.2f);
  EXPECT_EQ(candidate_graph_features(scan, b, a, &walked)[3], 1.0f);
  EXPECT_EQ(candidate_graph_features(scan, b, a, nullptr)[3], 0.0f);  // no path known: not visited
  EXPECT_FLOAT_EQ(candidate_graph_features(scan, b, d, &walked)[0], 3.0f);
}

TEST(GraphFeatures, StepBetweenViewpointsThatAreNotNeighboursIsAnError) {
  const auto scan = four_viewpoints();
  EXPECT_THROW(candidate_graph_features(scan, scan.index("vp000"), scan.index("vp003"), nullptr),
               avln::graph::Error);
}

// Every view holds 1 in its single visual column.
class OnesViews : public avln::graph::Observations {
 public:
  std::size_t dim() const override { return 1; }
  bool has(std::string_view, std::string_view) const override { return true; }
  void copy_views(std::string_view, std::string_view, std::span<float> out) const override {
    std::fill(out.begin(), out.end(), 1.0f);
  }
};

TEST(GraphFeatures, ObservationFeaturesAppendThemToCandidateRowsOnly) {
  const auto scan = four_viewpoints();
  const OnesViews views;
  const avln::planners::ObservationFeatures plain(views, 8), with_graph(views, 8, true);
  EXPECT_EQ(plain.feature_size(), 1 + 8);
  EXPECT_EQ(with_graph.feature_size(), 1 + 8 + kGraphFeatureSize);

  const auto b = scan.index("vp001");
  const std::vector<avln::graph::VertexId> path{scan.index("vp000"), b};
  const auto candidates = avln::graph::panorama_candidates(scan, b, 12);
  ASSERT_EQ(candidates.size(), 3u);
  avln::planners::StepObservation obs, bare;
  obs.scan = bare.scan = &scan;
  obs.viewpoint = bare.viewpoint = b;
  obs.candidates = bare.candidates = &candidates;
  obs.visited = &path;
  with_graph.fill(obs);
  plain.fill(bare);
  ASSERT_EQ(obs.panorama.cols(), 13);
  EXPECT_EQ(obs.panorama.leftCols(9), bare.panorama);
  EXPECT_TRUE(obs.panorama.rightCols(kGraphFeatureSize).isZero());
  EXPECT_EQ(obs.candidate_features.leftCols(9), bare.candidate_features);
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const auto g = candidate_graph_features(scan, b, candidates[k].viewpoint, &path);
    for (int i = 0; i < kGraphFeatureSize; ++i)
      EXPECT_EQ(obs.candidate_features(static_cast<Eigen::Index>(k), 9 + i), g[static_cast<std::size_t>(i)]);
  }
  EXPECT_TRUE(obs.candidate_features.row(3).isZero());  // STOP
}

}  // namespace
