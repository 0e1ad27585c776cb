// World statistics: exact counts on the real data (docs/conventions.md 1.3, 3.2, 7), the synthetic world
// beside it (the table is printed for the record), and bad input.
#include <gtest/gtest.h>

#include <avln/graph/data/world_stats.hpp>
#include <avln/graph/error.hpp>
#include <iostream>

#include "synthetic_fixture.hpp"

namespace {

using avln::graph::compute_world_stats;
using avln::graph::WorldStats;

const avln::graph::SplitStats& split(const WorldStats& s, const std::string& name) {
  for (const auto& x : s.splits)
    if (x.split == name) return x;
  throw std::runtime_error("no split " + name);
}

double mean(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

TEST(WorldStats, SyntheticWorldCounts) {
  const auto& w = avln::test::default_world();
  const WorldStats s = compute_world_stats(w.dir);
  EXPECT_EQ(s.scans, 12u);
  EXPECT_EQ(s.graph.edges, w.world.summary().edges);
  EXPECT_EQ(s.graph.components, 12u);
  ASSERT_EQ(s.splits.size(), 4u);
  EXPECT_EQ(split(s, "train").paths, 200u);
  EXPECT_EQ(split(s, "train").instructions, 600u);
  EXPECT_EQ(split(s, "train").scans, 8u);
  EXPECT_EQ(split(s, "val_unseen").scans, 4u);
  EXPECT_TRUE(split(s, "test").distances.empty());
  EXPECT_EQ(split(s, "test").edges_per_path.size(), 0u);
  for (const auto& [edges, count] : split(s, "train").edges_per_path) {
    EXPECT_GE(edges, 4u);
    EXPECT_LE(edges, 6u);
  }
  EXPECT_GE(split(s, "train").distances.front(), 5.0);
  EXPECT_GT(s.bbox_files, 0u);
  EXPECT_GT(s.visible_entries, 0u);
  EXPECT_LE(s.visible_entries, s.object_entries);
}

TEST(WorldStats, RealDataMatchesTheConventions) {
  AVLN_REQUIRE_DATA();
  const WorldStats real = compute_world_stats(avln::test::data_dir());
  EXPECT_EQ(real.scans, 90u);
  EXPECT_EQ(real.graph.nodes, 10559u);
  EXPECT_EQ(real.graph.edges, 21468u);
  ASSERT_EQ(real.splits.size(), 3u);  // no val_unseen in the shared data
  EXPECT_EQ(split(real, "train").paths, 4675u);
  EXPECT_EQ(split(real, "train").instructions, 14039u);
  EXPECT_EQ(split(real, "train").scans, 61u);
  const std::map<std::size_t, std::size_t> edges{{3, 8}, {4, 1655}, {5, 1325}, {6, 1687}};
  EXPECT_EQ(split(real, "train").edges_per_path, edges);
  EXPECT_NEAR(mean(split(real, "train").tokens), 29.4, 0.05);
  EXPECT_EQ(split(real, "val_seen").instructions, 1021u);
  EXPECT_EQ(split(real, "test").instructions, 4173u);
  EXPECT_EQ(real.bbox_files, 10567u);
  EXPECT_EQ(real.object_entries, 38293u);
  EXPECT_EQ(real.object_entries - real.visible_entries, 10233u);
  EXPECT_EQ(real.object_names, 1325u);

  const auto& synthetic = avln::test::default_world();
  const std::string table = avln::graph::format_world_stats(
      {{"real (shared/data)", real}, {"synthetic (default)", compute_world_stats(synthetic.dir)}});
  EXPECT_NE(table.find("| mean degree"), std::string::npos);
  std::cout << table;
}

TEST(WorldStats, MissingConnectivityFolderIsAnError) {
  const auto dir = avln::test::temp_dir("world-stats-empty");
  EXPECT_THROW(compute_world_stats(dir), avln::graph::Error);
}

TEST(WorldStats, BadR2RFileNamesTheFileAndRecord) {
  const auto dir = avln::test::temp_dir("world-stats-bad-r2r");
  avln::graph::SyntheticWorld::generate(avln::test::small_world(3)).write(dir);
  const auto file = avln::test::write_file(dir / "R2R" / "R2R_train.json", "[{\"scan\": \"x\"}]");
  try {
    compute_world_stats(dir);
    FAIL() << "no error";
  } catch (const avln::graph::Error& e) {
    EXPECT_EQ(e.file(), file.string());
    EXPECT_FALSE(e.item().empty()) << e.what();
  }
}

TEST(WorldStats, BadBBoxFileNamesTheFileAndObject) {
  const auto dir = avln::test::temp_dir("world-stats-bad-bbox");
  avln::graph::SyntheticWorld::generate(avln::test::small_world(3)).write(dir);
  const auto file =
      avln::test::write_file(dir / "BBox" / "zzz_bad.json", "{\"vp\": {\"7\": {\"visible_pos\": []}}}");
  try {
    compute_world_stats(dir);
    FAIL() << "no error";
  } catch (const avln::graph::Error& e) {
    EXPECT_EQ(std::string(e.what()), file.string() + ": vp: object 7: missing field 'name'");
  }
}

}  // namespace
