// Navigator inputs: panorama rows with the relative-heading angle feature, candidate rows from the view
// of each pointId, the all-zero STOP row (docs/agent.md 1.3, 1.5; docs/conventions.md 2.8, 2.9).
#include <gtest/gtest.h>

#include <avln/graph/error.hpp>
#include <avln/graph/features/observations.hpp>
#include <avln/planners/navigator_features.hpp>
#include <cmath>
#include <functional>
#include <numbers>

#include "test_data.hpp"

namespace {

using avln::graph::Candidate;
using avln::planners::navigator_features;
using avln::planners::NavigatorFeatures;

constexpr double kPi = std::numbers::pi;

// View i, dimension d holds 1000 i + d, so every row names the view it came from.
class NumberedViews : public avln::graph::Observations {
 public:
  std::size_t dim() const override { return 3; }
  bool has(std::string_view, std::string_view) const override { return true; }
  void copy_views(std::string_view, std::string_view, std::span<float> out) const override {
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = static_cast<float>(1000 * (i / 3) + i % 3);
  }
};

const avln::graph::Scan& worked_scan() { return avln::test::real_scans().scan("2t7WUuJeko7"); }

void expect_angle(const avln::graph::FeatureMatrix& m, Eigen::Index row, double heading, double elevation) {
  for (Eigen::Index k = 0; k < 128; k += 4) {
    ASSERT_FLOAT_EQ(m(row, 3 + k), static_cast<float>(std::sin(heading))) << "row " << row << " k " << k;
    ASSERT_FLOAT_EQ(m(row, 3 + k + 1), static_cast<float>(std::cos(heading)));
    ASSERT_FLOAT_EQ(m(row, 3 + k + 2), static_cast<float>(std::sin(elevation)));
    ASSERT_FLOAT_EQ(m(row, 3 + k + 3), static_cast<float>(std::cos(elevation)));
  }
}

// docs/conventions.md 2.9: from cc34e917 at view 12 the candidates are b72b7b78 (pointId 13, heading
// 0.285148, elevation -0.008317), 53937db0 (23, 5.983407, -0.012815), 5db6d45b (14, 1.178504, -0.023560).
TEST(NavigatorFeatures, WorkedExampleAtViewTwelve) {
  AVLN_REQUIRE_DATA();
  const auto& scan = worked_scan();
  const NavigatorFeatures in =
      navigator_features(NumberedViews(), scan, scan.index("cc34e9176bfe47ebb23c58c165203134"), 12);
  ASSERT_EQ(in.panorama.rows(), 36);
  ASSERT_EQ(in.panorama.cols(), 3 + 128);
  EXPECT_EQ(in.panorama(0, 0), 0.0f);
  EXPECT_EQ(in.panorama(35, 2), 35002.0f);
  expect_angle(in.panorama, 0, 0.0, -kPi / 6);      // view 0: heading 0 relative to 0, looking down
  expect_angle(in.panorama, 27, kPi / 2, kPi / 6);  // view 27: 90 deg, looking up

  ASSERT_EQ(in.candidates.size(), 3u);
  ASSERT_EQ(in.candidate_features.rows(), 4);
  const int point_ids[] = {13, 23, 14};
  const double headings[] = {0.285148, 5.983407, 1.178504};
  const double elevations[] = {-0.008317, -0.012815, -0.023560};
  for (Eigen::Index k = 0; k < 3; ++k) {
    EXPECT_EQ(in.candidates[k].point_id, point_ids[k]);
    EXPECT_NEAR(in.candidates[k].heading, headings[k], 1e-6);
    EXPECT_NEAR(in.candidates[k].elevation, elevations[k], 1e-6);
    EXPECT_EQ(in.candidate_features(k, 1), 1000.0f * point_ids[k] + 1);
    expect_angle(in.candidate_features, k, in.candidates[k].heading, in.candidates[k].elevation);
  }
  EXPECT_TRUE(in.candidate_features.row(3).isZero());  // STOP, angle part included
}

TEST(NavigatorFeatures, HeadingsAreRelativeToTheAgentElevationAbsolute) {
  AVLN_REQUIRE_DATA();
  const auto& scan = worked_scan();
  const auto v = scan.index("cc34e9176bfe47ebb23c58c165203134");
  const NavigatorFeatures in = navigator_features(NumberedViews(), scan, v, 27);  // facing 90 deg, up
  expect_angle(in.panorama, 12, -kPi / 2, 0.0);  // view 12 lies 90 deg to the left
  expect_angle(in.panorama, 3, 0.0, -kPi / 6);   // straight ahead, looking down: elevation stays absolute
  EXPECT_NEAR(in.candidates[0].heading, 0.285148 - kPi / 2, 1e-6);
  expect_angle(in.candidate_features, 0, in.candidates[0].heading, in.candidates[0].elevation);
}

TEST(NavigatorFeatures, GivenCandidatesAndAngleSize) {
  AVLN_REQUIRE_DATA();
  const auto& scan = worked_scan();
  const auto v = scan.index("cc34e9176bfe47ebb23c58c165203134");
  Candidate c;
  c.point_id = 30;
  c.heading = 0.5;
  c.elevation = 0.25;
  const NavigatorFeatures in = navigator_features(NumberedViews(), scan, v, 12, {c}, 8);
  ASSERT_EQ(in.candidate_features.rows(), 2);
  ASSERT_EQ(in.candidate_features.cols(), 11);
  EXPECT_EQ(in.candidate_features(0, 0), 30000.0f);
  EXPECT_FLOAT_EQ(in.candidate_features(0, 7), static_cast<float>(std::sin(0.5)));
  EXPECT_FLOAT_EQ(in.candidate_features(0, 10), static_cast<float>(std::cos(0.25)));
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const avln::graph::Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(NavigatorFeatures, BadAgentViewCandidateOrViewpoint) {
  AVLN_REQUIRE_DATA();
  const auto& scan = worked_scan();
  const auto v = scan.index("cc34e9176bfe47ebb23c58c165203134");
  EXPECT_NE(error_of([&] { navigator_features(NumberedViews(), scan, v, 36); }).find("36"),
            std::string::npos);
  Candidate c;
  c.point_id = 40;
  EXPECT_NE(error_of([&] { navigator_features(NumberedViews(), scan, v, 12, {c}); })
                .find("2t7WUuJeko7: viewpoint cc34e9176bfe47ebb23c58c165203134 candidate 0: pointId 40 "
                      "outside 0..35"),
            std::string::npos);
}

}  // namespace
