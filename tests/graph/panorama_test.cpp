// EnvDrop panoramic candidates: the worked example of docs/conventions.md 2.9, the closed-form pointId and
// the candidate set on every real viewpoint and on random graphs, view angles and the angle feature.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <avln/graph/discrete_motion.hpp>
#include <avln/graph/error.hpp>
#include <avln/graph/panorama.hpp>
#include <cmath>
#include <map>
#include <numbers>

#include "motion_synthetic.hpp"
#include "test_data.hpp"

namespace {

using avln::graph::Candidate;
using avln::graph::panorama_candidates;
using avln::graph::Scan;
using avln::graph::VertexId;

constexpr double kPi = std::numbers::pi;

TEST(Panorama, ViewAngles) {
  EXPECT_EQ(avln::graph::view_heading(0), 0.0);
  EXPECT_DOUBLE_EQ(avln::graph::view_heading(23), 11 * kPi / 6);
  EXPECT_DOUBLE_EQ(avln::graph::view_elevation(3), -kPi / 6);
  EXPECT_EQ(avln::graph::view_elevation(12), 0.0);
  EXPECT_DOUBLE_EQ(avln::graph::view_elevation(35), kPi / 6);
  EXPECT_THROW(avln::graph::view_heading(36), avln::graph::Error);
  EXPECT_THROW(avln::graph::view_elevation(-1), avln::graph::Error);
}

TEST(Panorama, AngleFeatureIsInterleavedTiling) {
  const auto f = avln::graph::angle_feature(0.3, -0.2);
  ASSERT_EQ(f.size(), 128u);
  for (std::size_t i = 0; i < f.size(); i += 4) {
    EXPECT_EQ(f[i], static_cast<float>(std::sin(0.3)));
    EXPECT_EQ(f[i + 1], static_cast<float>(std::cos(0.3)));
    EXPECT_EQ(f[i + 2], static_cast<float>(std::sin(-0.2)));
    EXPECT_EQ(f[i + 3], static_cast<float>(std::cos(-0.2)));
  }
  EXPECT_EQ(avln::graph::angle_feature(0, 0, 4).size(), 4u);
}

TEST(Panorama, AngleFeatureBadSize) {
  try {
    avln::graph::angle_feature(0, 0, 6);
    FAIL() << "no error";
  } catch (const avln::graph::Error& e) {
    EXPECT_STREQ(e.what(), "angle feature size: 6 is not a positive multiple of 4");
  }
}

TEST(Panorama, WorkedExample) {
  AVLN_REQUIRE_DATA();
  const Scan& scan = avln::test::real_scans().scan("2t7WUuJeko7");
  const VertexId v = scan.index("cc34e9176bfe47ebb23c58c165203134");
  const auto c = panorama_candidates(scan, v, 12);
  ASSERT_EQ(c.size(), 3u);
  struct Want {
    const char* id;
    int point_id;
    double heading, elevation, angular_distance;
    int idx;
  };
  const Want want[] = {{"b72b7b78675f429a9f382a44e551cffc", 13, 0.285148, -0.008317, 0.238596, 1},
                       {"53937db036374126830e0f1203b04ead", 23, 5.983407, -0.012815, 0.224187, 1},
                       {"5db6d45b905f458a8290e69ff3e8d820", 14, 1.178504, -0.023560, 0.133404, 1}};
  for (std::size_t k = 0; k < 3; ++k) {
    SCOPED_TRACE(want[k].id);
    EXPECT_EQ(c[k].viewpoint, scan.index(want[k].id));
    EXPECT_EQ(c[k].point_id, want[k].point_id);
    EXPECT_NEAR(c[k].heading, want[k].heading, 1e-6);
    EXPECT_NEAR(c[k].elevation, want[k].elevation, 1e-6);
    EXPECT_NEAR(c[k].angular_distance, want[k].angular_distance, 1e-6);
    EXPECT_EQ(c[k].nav_index, want[k].idx);
    EXPECT_NEAR(c[k].absolute_heading, c[k].heading, 1e-15);  // agent heading 0
  }
  // Another agent heading only shifts the relative heading.
  const auto turned = panorama_candidates(scan, v, 12 + 3);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(turned[k].point_id, c[k].point_id);
    EXPECT_NEAR(turned[k].heading, c[k].heading - kPi / 2, 1e-12);
  }
}

// The candidate at pointId is navigable in that view at index nav_index, and the view sees it at
// the recorded angular distance.
void check_candidates(const Scan& scan, VertexId v, int agent_view) {
  const auto cands = panorama_candidates(scan, v, agent_view);
  RC_ASSERT(cands.size() == scan.degree(v));
  std::vector<VertexId> got;
  for (const Candidate& c : cands) got.push_back(c.viewpoint);
  std::sort(got.begin(), got.end());
  const auto nb = scan.neighbors(v);
  RC_ASSERT(std::equal(got.begin(), got.end(), nb.begin(), nb.end()));
  const avln::graph::DiscreteMotion sim(scan);
  for (const Candidate& c : cands) {
    RC_ASSERT(c.point_id == avln::graph::closed_form_point_id(scan, v, c.viewpoint));
    const auto nav = sim.navigable(
        sim.new_episode(v, avln::graph::view_heading(c.point_id), avln::graph::view_elevation(c.point_id)));
    RC_ASSERT(nav.at(static_cast<std::size_t>(c.nav_index)).viewpoint == c.viewpoint);
    RC_ASSERT(nav[static_cast<std::size_t>(c.nav_index)].angular_distance() == c.angular_distance);
    RC_ASSERT(std::abs(c.heading - (c.absolute_heading - (agent_view % 12) * kPi / 6)) < 1e-12);
  }
}

// docs/conventions.md 2.6: closed form == sweep for all 42,936 directed neighbours, count == degree,
// and the row histogram 1,128 / 40,680 / 1,128.
TEST(Panorama, AllRealViewpointsMatchClosedForm) {
  AVLN_REQUIRE_DATA();
  const auto& scans = avln::test::real_scans();
  std::size_t directed = 0, viewpoints = 0, mismatches = 0;
  std::size_t rows[3] = {0, 0, 0};
  std::map<std::size_t, std::size_t> max_sharing;
  for (std::size_t s = 0; s < scans.size(); ++s) {
    const Scan& scan = scans.scan_at(s);
    for (VertexId v = 0; v < scan.size(); ++v) {
      if (!scan.included(v)) continue;
      ++viewpoints;
      const auto cands = panorama_candidates(scan, v, 12);
      ASSERT_EQ(cands.size(), scan.degree(v)) << scan.name() << " " << scan.viewpoint_id(v);
      std::map<int, std::size_t> per_view;
      for (const Candidate& c : cands) {
        ++directed;
        ++rows[c.point_id / 12];
        ++per_view[c.point_id];
        mismatches += c.point_id != avln::graph::closed_form_point_id(scan, v, c.viewpoint) ? 1 : 0;
      }
      std::size_t m = 0;
      for (auto [view, count] : per_view) m = std::max(m, count);
      if (m > 0) ++max_sharing[m];
    }
  }
  EXPECT_EQ(viewpoints, 10567u);
  EXPECT_EQ(directed, 42936u);
  EXPECT_EQ(mismatches, 0u);
  EXPECT_EQ(rows[0], 1128u);
  EXPECT_EQ(rows[1], 40680u);
  EXPECT_EQ(rows[2], 1128u);
  const std::map<std::size_t, std::size_t> want_sharing{{1, 7349}, {2, 3024}, {3, 180}, {4, 6}};
  EXPECT_EQ(max_sharing, want_sharing);
}

RC_GTEST_PROP(Panorama, CandidatesOnRealScans, ()) {
  if (avln::test::data_dir().empty()) RC_SUCCEED("real data not found (AVLN_DATA)");
  const auto& scans = avln::test::real_scans();
  const Scan& scan = scans.scan_at(*rc::gen::inRange<std::size_t>(0, scans.size()));
  const VertexId v = *rc::gen::suchThat(rc::gen::inRange<VertexId>(0, static_cast<VertexId>(scan.size())),
                                        [&](VertexId x) { return scan.included(x); });
  check_candidates(scan, v, *rc::gen::inRange(0, 36));
}

RC_GTEST_PROP(Panorama, CandidatesOnRandomGraphs, (std::uint64_t seed)) {
  const int n = *rc::gen::inRange(2, 14);
  const Scan scan = avln::test::random_scan(seed, n, 0.6);
  check_candidates(scan, static_cast<VertexId>(*rc::gen::inRange(0, n)), *rc::gen::inRange(0, 36));
}

TEST(PanoramaErrors, ExcludedViewpoint) {
  const Scan scan = avln::test::synthetic_scan({{0, 0, 0}, {0, 1, 0}, {1, 0, 0}}, {{0, 1}}, {2});
  try {
    panorama_candidates(scan, 2, 12);
    FAIL() << "no error";
  } catch (const avln::graph::Error& e) {
    EXPECT_STREQ(e.what(), "synthetic: viewpoint vp2: excluded viewpoint");
  }
}

TEST(PanoramaErrors, BadAgentView) {
  const Scan scan = avln::test::synthetic_scan({{0, 0, 0}, {0, 1, 0}}, {{0, 1}});
  try {
    panorama_candidates(scan, 0, 40);
    FAIL() << "no error";
  } catch (const avln::graph::Error& e) {
    EXPECT_STREQ(e.what(), "synthetic: view 40: outside 0..35");
  }
}

TEST(PanoramaErrors, ClosedFormNeedsNeighbours) {
  const Scan scan =
      avln::test::synthetic_scan({{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 2}}, {{0, 1}, {0, 3}});
  try {
    avln::graph::closed_form_point_id(scan, 1, 2);
    FAIL() << "no error";
  } catch (const avln::graph::Error& e) {
    EXPECT_STREQ(e.what(), "synthetic: edge vp1 -> vp2: not neighbours");
  }
  try {
    avln::graph::closed_form_point_id(scan, 0, 3);
    FAIL() << "no error";
  } catch (const avln::graph::Error& e) {
    EXPECT_STREQ(e.what(), "synthetic: edge vp0 -> vp3: no horizontal offset");
  }
  // The co-located neighbour is not a candidate either.
  const auto cands = panorama_candidates(scan, 0, 12);
  ASSERT_EQ(cands.size(), 1u);
  EXPECT_EQ(cands[0].viewpoint, 1u);
}

}  // namespace
