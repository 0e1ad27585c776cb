// nDTW, SDTW and CLS on the toy scan, against values computed by hand from the definitions of
// docs/conventions.md 4.5 (the doc quotes no GR doctest values).
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <avln/evaluation/path_metrics.hpp>
#include <cmath>

#include "toy_world.hpp"

namespace {

using namespace avln::evaluation;
using avln::graph::VertexId;
using avln::graph::without_consecutive_repeats;

const avln::graph::ShortestPaths& toy_paths() { return avln::test::toy_scans().paths("toy"); }
VertexId v(const char* id) { return avln::test::toy_scans().scan("toy").index(id); }

TEST(PathMetrics, HandComputedDetour) {
  // R = a b c, Q = a b e. Cost rows d(q, r): a: 0 1 2; b: 1 0 1; e: 5 4 5. DTW = 5.
  const std::vector<VertexId> r{v("a"), v("b"), v("c")}, q{v("a"), v("b"), v("e")};
  EXPECT_DOUBLE_EQ(dtw(toy_paths(), r, q), 5.0);
  EXPECT_DOUBLE_EQ(ndtw(toy_paths(), r, q), std::exp(-5.0 / 9.0));
  EXPECT_DOUBLE_EQ(sdtw(toy_paths(), r, q), 0.0);  // d(e, c) = 5 > 3
  // PC = (1 + 1 + exp(-1/3)) / 3, PL(R) = 2, PL(Q) = 5, EPL = 2 PC, LS = EPL / 5.
  const double pc = (2.0 + std::exp(-1.0 / 3.0)) / 3.0;
  EXPECT_NEAR(cls(toy_paths(), r, q), 2.0 * pc * pc / 5.0, 1e-15);
}

TEST(PathMetrics, HandComputedOvershoot) {
  // R = a b c, Q = a b c d: DTW = 0 + 0 + 0 + d(d, c) = 1; SDTW keeps nDTW since d(d, c) = 1 <= 3.
  const std::vector<VertexId> r{v("a"), v("b"), v("c")}, q{v("a"), v("b"), v("c"), v("d")};
  EXPECT_DOUBLE_EQ(dtw(toy_paths(), r, q), 1.0);
  EXPECT_DOUBLE_EQ(sdtw(toy_paths(), r, q), std::exp(-1.0 / 9.0));
  // PC = 1, EPL = 2, PL(Q) = 3: LS = 2 / 3.
  EXPECT_DOUBLE_EQ(cls(toy_paths(), r, q), 2.0 / 3.0);
}

TEST(PathMetrics, StayingAtTheStart) {
  // Q = a: DTW = 0 + 1 + 2 = 3; PC = (1 + e^(-1/3) + e^(-2/3)) / 3, PL(Q) = 0 so LS = 1/2.
  const std::vector<VertexId> r{v("a"), v("b"), v("c")}, q{v("a")};
  EXPECT_DOUBLE_EQ(dtw(toy_paths(), r, q), 3.0);
  const double pc = (1.0 + std::exp(-1.0 / 3.0) + std::exp(-2.0 / 3.0)) / 3.0;
  EXPECT_DOUBLE_EQ(cls(toy_paths(), r, q), pc * 0.5);
}

TEST(PathMetrics, RepeatsCostInDtwButNotInCls) {
  // Q = a b e e b c turns in place at e. De-duplicated (a b e b c) DTW = 4; the repeated e adds
  // another row of cost >= 4: DTW = 8. CLS is the same, since a repeat adds no length or coverage.
  const std::vector<VertexId> r{v("a"), v("b"), v("c")};
  const std::vector<VertexId> q{v("a"), v("b"), v("e"), v("e"), v("b"), v("c")};
  EXPECT_EQ(without_consecutive_repeats(q), (std::vector<VertexId>{v("a"), v("b"), v("e"), v("b"), v("c")}));
  EXPECT_DOUBLE_EQ(dtw(toy_paths(), r, without_consecutive_repeats(q)), 4.0);
  EXPECT_DOUBLE_EQ(dtw(toy_paths(), r, q), 8.0);
  EXPECT_DOUBLE_EQ(cls(toy_paths(), r, q), cls(toy_paths(), r, without_consecutive_repeats(q)));
  EXPECT_DOUBLE_EQ(avln::graph::geodesic_length(toy_paths(), q), 10.0);
}

RC_GTEST_PROP(PathMetrics, PerfectPathScoresOne, (std::vector<bool> steps)) {
  // Any walk along a -> b -> c -> d (with repeats) scored against itself de-duplicated.
  const VertexId line[] = {v("a"), v("b"), v("c"), v("d")};
  std::vector<VertexId> walk{line[0]};
  std::size_t at = 0;
  for (bool forward : steps) {
    if (forward && at < 3) ++at;
    walk.push_back(line[at]);
  }
  const auto reference = without_consecutive_repeats(walk);
  RC_ASSERT(ndtw(toy_paths(), reference, reference) == 1.0);
  RC_ASSERT(cls(toy_paths(), reference, walk) == 1.0);
  RC_ASSERT(ndtw(toy_paths(), reference, walk) <= 1.0);
}

}  // namespace
