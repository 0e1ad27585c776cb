// MatterSim discrete motion: snapping vectors, the worked example of docs/conventions.md 2.9, makeAction
// properties on the real scans and random graphs, and bad input.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <avln/graph/discrete_motion.hpp>
#include <avln/graph/error.hpp>
#include <cmath>
#include <limits>
#include <numbers>

#include "motion_synthetic.hpp"
#include "test_data.hpp"

namespace {

using avln::graph::DiscreteMotion;
using avln::graph::SimState;
using avln::graph::VertexId;

constexpr double kPi = std::numbers::pi;
double radians(double degrees) { return degrees * kPi / 180.0; }

const avln::graph::Scan& scan_2t7() { return avln::test::real_scans().scan("2t7WUuJeko7"); }

TEST(MotionSnapping, HeadingAndElevationRules) {
  EXPECT_EQ(avln::graph::heading_step(radians(14.9)), 0);
  EXPECT_EQ(avln::graph::heading_step(radians(15.0)), 1);   // lround: half away from zero
  EXPECT_EQ(avln::graph::heading_step(radians(345.0)), 0);  // 12 becomes 0
  EXPECT_EQ(avln::graph::heading_step(radians(-20.0)), 11);
  EXPECT_EQ(avln::graph::heading_step(4.767), 9);
  EXPECT_DOUBLE_EQ(avln::graph::normalize_heading(-kPi / 2), 3 * kPi / 2);
  EXPECT_EQ(avln::graph::elevation_row(radians(-15.1)), 0);
  EXPECT_EQ(avln::graph::elevation_row(radians(-15.0) + 1e-12), 1);
  EXPECT_EQ(avln::graph::elevation_row(radians(15.1)), 2);
  EXPECT_EQ(avln::graph::elevation_row(radians(80)), 2);
  EXPECT_EQ(avln::graph::view_index(4.767, 0.0), 21);
  EXPECT_EQ(avln::graph::view_index(radians(10), radians(10)), 12);
}

// The heading/elevation sequences of MP src/test/main.cpp (start, then 10 changes), run in discretized
// mode: each change acts as its sign times 30 degrees (docs/conventions.md 2.2).
TEST(MotionSnapping, MatterSimTestVectors) {
  AVLN_REQUIRE_DATA();
  const auto& scan = scan_2t7();
  const DiscreteMotion sim(scan);
  const double heading_chg[10] = {-20, -360, 371, 89, 90, -90, -180, -180, -180, 0};
  const double elevation_chg[10] = {0, -36, -30, -10, 0, 90, 5, -10, -40, 0};
  const double want_heading[11] = {0, 330, 300, 330, 0, 30, 0, 330, 300, 270, 270};
  const double want_elevation[11] = {0, 0, -30, -30, -30, -30, 0, 30, 0, -30, -30};
  const int want_view[11] = {12, 23, 10, 11, 0, 1, 12, 35, 22, 9, 9};
  SimState s = sim.new_episode(scan.index("cc34e9176bfe47ebb23c58c165203134"), radians(10), radians(10));
  for (int t = 0; t <= 10; ++t) {
    if (t > 0) s = sim.make_action(s, 0, radians(heading_chg[t - 1]), radians(elevation_chg[t - 1]));
    EXPECT_NEAR(s.heading, radians(want_heading[t]), 1e-12) << "t=" << t;
    EXPECT_NEAR(s.elevation, radians(want_elevation[t]), 1e-12) << "t=" << t;
    EXPECT_EQ(s.view_index, want_view[t]) << "t=" << t;
    EXPECT_EQ(s.step, t);
  }
}

TEST(MotionSnapping, DatasetHeadingOfPath1940) {
  AVLN_REQUIRE_DATA();
  const DiscreteMotion sim(scan_2t7());
  const SimState s = sim.new_episode(0, 4.767, 0.0);
  EXPECT_NEAR(s.heading, 4.71238898, 1e-8);
  EXPECT_EQ(s.view_index, 21);
  EXPECT_EQ(s.elevation, 0.0);
}

RC_GTEST_PROP(MotionSnapping, SnappingIsIdempotent, ()) {
  const double heading = *rc::gen::map(rc::gen::inRange(-4000000, 4000000), [](int k) { return k * 1e-5; });
  const double elevation = *rc::gen::map(rc::gen::inRange(-200000, 200000), [](int k) { return k * 1e-5; });
  const int step = avln::graph::heading_step(heading);
  const int row = avln::graph::elevation_row(elevation);
  const double snapped_h = step * avln::graph::kHeadingStep;
  const double snapped_e = (row - 1) * avln::graph::kElevationStep;
  RC_ASSERT(avln::graph::heading_step(snapped_h) == step);
  RC_ASSERT(avln::graph::elevation_row(snapped_e) == row);
  RC_ASSERT(avln::graph::view_index(snapped_h, snapped_e) == avln::graph::view_index(heading, elevation));
  // The snapped heading is within 15 degrees of the input, on the circle.
  const double diff = std::remainder(heading - snapped_h, 2 * kPi);
  RC_ASSERT(std::abs(diff) <= kPi / 12 + 1e-9);
}

TEST(MotionNavigable, WorkedExample) {
  AVLN_REQUIRE_DATA();
  const auto& scan = scan_2t7();
  const DiscreteMotion sim(scan);
  const VertexId start = scan.index("cc34e9176bfe47ebb23c58c165203134");
  const SimState s = sim.new_episode(start, 0.0, 0.0);
  EXPECT_EQ(s.view_index, 12);
  const auto nav = sim.navigable(s);
  ASSERT_EQ(nav.size(), 3u);
  EXPECT_EQ(nav[0].viewpoint, start);
  EXPECT_EQ(nav[0].rel_heading, 0.0);
  EXPECT_EQ(nav[1].viewpoint, scan.index("b72b7b78675f429a9f382a44e551cffc"));
  EXPECT_EQ(nav[1].viewpoint, 28u);
  EXPECT_NEAR(nav[1].rel_heading, 0.285148, 1e-6);
  EXPECT_NEAR(nav[1].rel_elevation, -0.008317, 1e-6);
  EXPECT_NEAR(nav[1].rel_distance, 0.714245, 1e-6);
  EXPECT_EQ(nav[2].viewpoint, scan.index("53937db036374126830e0f1203b04ead"));
  EXPECT_EQ(nav[2].viewpoint, 19u);
  EXPECT_NEAR(nav[2].rel_heading, -0.299779, 1e-6);
  EXPECT_NEAR(nav[2].rel_elevation, -0.012815, 1e-6);
  EXPECT_NEAR(nav[2].rel_distance, 2.028214, 1e-6);
}

// Every navigable entry lies within the +-40 degree window, the list is sorted, and the visible set
// is exactly the neighbours whose heading is in that window.
void check_navigable_invariants(const DiscreteMotion& sim, const SimState& s) {
  const auto& scan = sim.scan();
  const auto nav = sim.navigable(s);
  RC_ASSERT(nav.front().viewpoint == s.viewpoint);
  for (std::size_t i = 1; i < nav.size(); ++i) {
    RC_ASSERT(scan.adjacent(s.viewpoint, nav[i].viewpoint));
    RC_ASSERT(std::abs(nav[i].rel_heading) <= radians(40) + 1e-6);
    RC_ASSERT(nav[i - 1].angular_distance() <= nav[i].angular_distance());
  }
  for (VertexId n : scan.neighbors(s.viewpoint)) {
    const Eigen::Vector3d t = scan.position(n) - scan.position(s.viewpoint);
    const double rel = std::remainder(std::atan2(t.x(), t.y()) - s.heading, 2 * kPi);
    const bool listed =
        std::any_of(nav.begin() + 1, nav.end(), [&](const auto& loc) { return loc.viewpoint == n; });
    if (std::abs(rel) < radians(40) - 1e-5) RC_ASSERT(listed);
    if (std::abs(rel) > radians(40) + 1e-5) RC_ASSERT(!listed);
  }
}

// makeAction: index 0 keeps the viewpoint, index k moves to navigable[k]; the heading step moves by
// sign(dh) mod 12, the elevation row by sign(de) clamped to 0..2; step counts calls.
void check_make_action(const DiscreteMotion& sim, VertexId v) {
  const double h = *rc::gen::map(rc::gen::inRange(-700000, 700000), [](int k) { return k * 1e-5; });
  const int row = *rc::gen::inRange(0, 3);
  const double dh = *rc::gen::map(rc::gen::inRange(-3, 4), [](int k) { return k * 0.37; });
  const double de = *rc::gen::map(rc::gen::inRange(-3, 4), [](int k) { return k * 0.41; });
  const SimState s = sim.new_episode(v, h, (row - 1) * avln::graph::kElevationStep);
  check_navigable_invariants(sim, s);
  const auto nav = sim.navigable(s);
  const int index = *rc::gen::inRange(0, static_cast<int>(nav.size()));
  const SimState next = sim.make_action(s, index, dh, de);
  RC_ASSERT(next.viewpoint == nav[static_cast<std::size_t>(index)].viewpoint);
  RC_ASSERT(next.step == s.step + 1);
  const int sign_h = (dh > 0) - (dh < 0);
  const int sign_e = (de > 0) - (de < 0);
  const int want_step = ((s.view_index % 12) + sign_h + 12) % 12;
  const int want_row = std::clamp(row + sign_e, 0, 2);
  RC_ASSERT(next.view_index == 12 * want_row + want_step);
  RC_ASSERT(next.heading == want_step * avln::graph::kHeadingStep);
  RC_ASSERT(next.elevation == (want_row - 1) * avln::graph::kElevationStep);
}

RC_GTEST_PROP(MotionNavigable, MakeActionOnRealScans, ()) {
  if (avln::test::data_dir().empty()) RC_SUCCEED("real data not found (AVLN_DATA)");
  const auto& scans = avln::test::real_scans();
  const auto& scan = scans.scan_at(*rc::gen::inRange<std::size_t>(0, scans.size()));
  const VertexId v = *rc::gen::suchThat(rc::gen::inRange<VertexId>(0, static_cast<VertexId>(scan.size())),
                                        [&](VertexId x) { return scan.included(x); });
  check_make_action(DiscreteMotion(scan), v);
}

RC_GTEST_PROP(MotionNavigable, MakeActionOnRandomGraphs, (std::uint64_t seed)) {
  const int n = *rc::gen::inRange(2, 12);
  const auto scan = avln::test::random_scan(seed, n, 0.5);
  check_make_action(DiscreteMotion(scan), static_cast<VertexId>(*rc::gen::inRange(0, n)));
}

TEST(MotionNavigable, FieldOfViewUsesScaledVfov) {
  // Neighbours at headings 39 and 41 degrees: only the first is inside cos(vfov * 4/3 / 2) = cos(40 deg).
  const auto scan = avln::test::synthetic_scan({{0, 0, 0},
                                                {std::sin(radians(39)), std::cos(radians(39)), 0},
                                                {std::sin(radians(41)), std::cos(radians(41)), 0}},
                                               {{0, 1}, {0, 2}});
  const DiscreteMotion sim(scan);
  const auto nav = sim.navigable(sim.new_episode(0, 0.0, 0.0));
  ASSERT_EQ(nav.size(), 2u);
  EXPECT_EQ(nav[1].viewpoint, 1u);
  EXPECT_NEAR(nav[1].rel_heading, radians(39), 1e-6);
  DiscreteMotion::Options open;
  open.restricted_navigation = false;
  EXPECT_EQ(DiscreteMotion(scan, open).navigable(sim.new_episode(0, 0.0, 0.0)).size(), 3u);
}

TEST(MotionNavigable, ZeroHorizontalOffsetIsNeverNavigable) {
  // Viewpoint 1 is straight above viewpoint 0.
  const auto scan = avln::test::synthetic_scan({{0, 0, 0}, {0, 0, 1}, {0, 1, 0}}, {{0, 1}, {0, 2}});
  DiscreteMotion::Options open;
  open.restricted_navigation = false;
  for (const auto& sim : {DiscreteMotion(scan), DiscreteMotion(scan, open)}) {
    for (int view = 0; view < 36; ++view) {
      const auto nav = sim.navigable(sim.new_episode(0, view % 12 * kPi / 6, (view / 12 - 1) * kPi / 6));
      for (const auto& loc : nav) EXPECT_NE(loc.viewpoint, 1u);
      for (const auto& loc : nav) EXPECT_FALSE(std::isnan(loc.rel_heading));
    }
  }
}

TEST(MotionErrors, OutOfRangeViewpoint) {
  const auto scan = avln::test::synthetic_scan({{0, 0, 0}, {0, 1, 0}}, {{0, 1}});
  const DiscreteMotion sim(scan);
  try {
    sim.new_episode(7, 0.0, 0.0);
    FAIL() << "no error";
  } catch (const avln::graph::Error& e) {
    EXPECT_STREQ(e.what(), "synthetic: viewpoint index 7: out of range");
  }
}

TEST(MotionErrors, UnknownViewpointId) {
  const auto scan = avln::test::synthetic_scan({{0, 0, 0}, {0, 1, 0}}, {{0, 1}});
  try {
    DiscreteMotion(scan).new_episode(scan.index("nope"), 0.0, 0.0);
    FAIL() << "no error";
  } catch (const avln::graph::Error& e) {
    EXPECT_NE(std::string(e.what()).find("viewpoint nope"), std::string::npos) << e.what();
  }
}

TEST(MotionErrors, ExcludedViewpoint) {
  const auto scan = avln::test::synthetic_scan({{0, 0, 0}, {0, 1, 0}, {1, 0, 0}}, {{0, 1}}, {2});
  try {
    DiscreteMotion(scan).new_episode(2, 0.0, 0.0);
    FAIL() << "no error";
  } catch (const avln::graph::Error& e) {
    EXPECT_STREQ(e.what(), "synthetic: viewpoint vp2: excluded viewpoint");
  }
}

TEST(MotionErrors, NanHeading) {
  const auto scan = avln::test::synthetic_scan({{0, 0, 0}, {0, 1, 0}}, {{0, 1}});
  try {
    DiscreteMotion(scan).new_episode(0, std::numeric_limits<double>::quiet_NaN(), 0.0);
    FAIL() << "no error";
  } catch (const avln::graph::Error& e) {
    EXPECT_STREQ(e.what(), "synthetic: viewpoint vp0 heading: not a finite angle (nan)");
  }
}

TEST(MotionErrors, NanElevation) {
  const auto scan = avln::test::synthetic_scan({{0, 0, 0}, {0, 1, 0}}, {{0, 1}});
  EXPECT_THROW(DiscreteMotion(scan).new_episode(0, 0.0, std::numeric_limits<double>::quiet_NaN()),
               avln::graph::Error);
}

TEST(MotionErrors, BadActionIndex) {
  const auto scan = avln::test::synthetic_scan({{0, 0, 0}, {0, 1, 0}}, {{0, 1}});
  const DiscreteMotion sim(scan);
  const SimState s = sim.new_episode(0, 0.0, 0.0);
  EXPECT_NO_THROW(sim.make_action(s, 1, 0, 0));
  for (int index : {2, -1}) {
    try {
      sim.make_action(s, index, 0, 0);
      FAIL() << "no error for " << index;
    } catch (const avln::graph::Error& e) {
      EXPECT_EQ(std::string(e.what()), "synthetic: viewpoint vp0: invalid action index " +
                                           std::to_string(index) + " (2 navigable locations)");
    }
  }
}

TEST(MotionErrors, NanActionDelta) {
  const auto scan = avln::test::synthetic_scan({{0, 0, 0}, {0, 1, 0}}, {{0, 1}});
  const DiscreteMotion sim(scan);
  try {
    sim.make_action(sim.new_episode(0, 0.0, 0.0), 0, std::numeric_limits<double>::quiet_NaN(), 0);
    FAIL() << "no error";
  } catch (const avln::graph::Error& e) {
    EXPECT_STREQ(e.what(), "synthetic: viewpoint vp0: action angle is NaN");
  }
}

TEST(MotionErrors, BadOptions) {
  const auto scan = avln::test::synthetic_scan({{0, 0, 0}, {0, 1, 0}}, {{0, 1}});
  DiscreteMotion::Options bad;
  bad.height = 0;
  try {
    DiscreteMotion sim(scan, bad);
    FAIL() << "no error";
  } catch (const avln::graph::Error& e) {
    EXPECT_STREQ(e.what(), "synthetic: options: bad image size 640x0");
  }
}

}  // namespace
