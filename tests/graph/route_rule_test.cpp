// The shared R2R route rule: its bounds, its checks, and the synthetic world's routes obeying it.
#include <gtest/gtest.h>

#include <avln/graph/data/dataset.hpp>
#include <avln/graph/data/route_rule.hpp>
#include <avln/graph/scan_set.hpp>
#include <cmath>

#include "synthetic_fixture.hpp"

namespace {

using avln::graph::RouteRule;

TEST(RouteRule, DefaultsAreR2rs) {
  const RouteRule rule;
  EXPECT_FALSE(rule.accepts_edges(3));
  EXPECT_TRUE(rule.accepts_edges(4));
  EXPECT_TRUE(rule.accepts_edges(6));
  EXPECT_FALSE(rule.accepts_edges(7));
  EXPECT_FALSE(rule.accepts_length(4.999));
  EXPECT_TRUE(rule.accepts_length(5.0));
  EXPECT_FALSE(rule.accepts_length(std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(rule.accepts_length(std::nan("")));
  EXPECT_EQ(rule.problem(), std::nullopt);
}

TEST(RouteRule, Problems) {
  EXPECT_EQ(RouteRule{.min_edges = 0}.problem(), "need 1 <= min_edges <= max_edges, got 0..6");
  EXPECT_EQ((RouteRule{.min_edges = 5, .max_edges = 4}.problem()),
            "need 1 <= min_edges <= max_edges, got 5..4");
  EXPECT_EQ(RouteRule{.min_length = -1}.problem(), "min_length must be a finite non-negative number, got -1");
}

TEST(RouteRule, SyntheticRoutesObeyIt) {
  const auto& w = avln::test::default_world();
  const auto scans = avln::graph::ScanSet::load(w.dir / "connectivity");
  const RouteRule rule;
  std::size_t checked = 0;
  for (const char* split : {"train", "val_seen", "val_unseen"}) {
    const auto data = avln::graph::Dataset::load(w.dir / "R2R" / (std::string("R2R_") + split + ".json"));
    for (const auto& r : data.paths()) {
      const auto& scan = scans.scan(r.scan);
      const double d = scans.paths(r.scan).distance(scan.index(r.path.front()), scan.index(r.path.back()));
      EXPECT_TRUE(rule.accepts_edges(r.path.size() - 1)) << r.path_id;
      EXPECT_TRUE(rule.accepts_length(d)) << r.path_id;
      ++checked;
    }
  }
  EXPECT_GT(checked, 100u);
}

}  // namespace
