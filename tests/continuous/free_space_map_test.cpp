#include <fmt/format.h>
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <avln/continuous/free_space_map.hpp>
#include <avln/graph/error.hpp>
#include <avln/graph/scan.hpp>
#include <avln/graph/shortest_paths.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "test_data.hpp"

using avln::test::error_of;

namespace avln::graph {
namespace {

// Three viewpoints on a line at camera height 1.5 m above the floor z = 0: a -(3 m)- b -(3 m)- c,
// a-b and b-c unobstructed; a and c see each other (`visible`) without an edge.
constexpr const char* kLineConnectivity = R"([
 {"image_id":"a","pose":[1,0,0,0, 0,1,0,0, 0,0,1,1.5, 0,0,0,1],"included":true,"height":1.5,
  "unobstructed":[false,true,false],"visible":[false,true,true]},
 {"image_id":"b","pose":[1,0,0,3, 0,1,0,0, 0,0,1,1.5, 0,0,0,1],"included":true,"height":1.5,
  "unobstructed":[true,false,true],"visible":[true,false,true]},
 {"image_id":"c","pose":[1,0,0,3, 0,1,0,3, 0,0,1,1.5, 0,0,0,1],"included":true,"height":1.5,
  "unobstructed":[false,true,false],"visible":[true,true,false]}])";

Scan line_scan() { return Scan::parse(kLineConnectivity, "line", "line_connectivity.json"); }

std::filesystem::path write_line_connectivity(const std::filesystem::path& dir) {
  return test::write_file(dir / "line_connectivity.json", kLineConnectivity);
}

// One real scan with its shortest paths, loaded once per process (faster than all 90 of real_scans()).
struct RealScan {
  explicit RealScan(Scan s) : scan(std::move(s)), paths(scan) {}
  Scan scan;
  ShortestPaths paths;
};

const RealScan& real_scan(const std::string& name) {
  static std::map<std::string, std::unique_ptr<RealScan>> cache;
  auto& entry = cache[name];
  if (!entry)
    entry = std::make_unique<RealScan>(
        Scan::load(test::data_dir() / "connectivity" / (name + "_connectivity.json")));
  return *entry;
}

const std::vector<std::string> kRealScans = {"17DRP5sb8fy", "2t7WUuJeko7", "8194nk5LbLH"};

TEST(FreeSpaceMapReal, EveryNavigationEdgeIsFree) {
  AVLN_REQUIRE_DATA();
  for (const auto& name : kRealScans) {
    const Scan& scan = real_scan(name).scan;
    const auto map = FreeSpaceMap::build(scan);
    std::size_t edges = 0;
    for (VertexId u = 0; u < scan.size(); ++u)
      for (VertexId v : scan.neighbors(u)) {
        ASSERT_TRUE(map.segment_free(scan.position(u), scan.position(v)))
            << name << " " << scan.viewpoint_id(u) << " -> " << scan.viewpoint_id(v);
        ++edges;
      }
    EXPECT_EQ(edges, 2 * scan.num_edges());
    EXPECT_GT(map.num_free_leaves(), 0u) << name;
    EXPECT_EQ(map.num_occupied_leaves(), 0u) << name;
    EXPECT_DOUBLE_EQ(map.resolution(), 0.1);
  }
}

TEST(FreeSpaceMapReal, FarOutsideTheBuildingIsUnknown) {
  AVLN_REQUIRE_DATA();
  const Scan& scan = real_scan(kRealScans[0]).scan;
  const auto map = FreeSpaceMap::build(scan);
  const Box known = map.known_bounds();
  EXPECT_EQ(map.occupancy(known.max + Eigen::Vector3d(50, 50, 50)), Occupancy::unknown);
  EXPECT_EQ(map.occupancy(Eigen::Vector3d(1e5, -1e5, 1e5)), Occupancy::unknown);  // beyond the key range
  for (VertexId v = 0; v < scan.size(); ++v)
    if (scan.is_node(v)) {
      EXPECT_TRUE(map.is_free(scan.position(v)));
      EXPECT_FALSE(map.segment_free(scan.position(v), known.max + Eigen::Vector3d(20, 0, 0)));
    }
}

TEST(FreeSpaceMapReal, SaveLoadPreservesTheMap) {
  AVLN_REQUIRE_DATA();
  const Scan& scan = real_scan(kRealScans[1]).scan;
  const auto map = FreeSpaceMap::build(scan);
  const auto dir = test::temp_dir("free_space_map_roundtrip");
  for (const char* file : {"map.ot", "map.ot.gz"}) {
    map.save(dir / file);
    const auto back = FreeSpaceMap::load(dir / file);
    EXPECT_EQ(back.num_leaves(), map.num_leaves()) << file;
    EXPECT_EQ(back.num_free_leaves(), map.num_free_leaves()) << file;
    EXPECT_DOUBLE_EQ(back.resolution(), map.resolution());
    EXPECT_DOUBLE_EQ(back.free_volume(), map.free_volume());
    const Box known = map.known_bounds();
    // A grid of probes across the known space answers the same in both maps.
    for (double x = known.min.x(); x <= known.max.x(); x += 0.37)
      for (double y = known.min.y(); y <= known.max.y(); y += 0.41)
        for (double z = known.min.z(); z <= known.max.z(); z += 0.29) {
          const Eigen::Vector3d p(x, y, z);
          ASSERT_EQ(back.occupancy(p), map.occupancy(p)) << file << " at " << p.transpose();
        }
  }
}

TEST(FreeSpaceMap, SweepsFromCameraDownToTheFloor) {
  const Scan scan = line_scan();
  const auto map = FreeSpaceMap::build(scan);
  EXPECT_TRUE(map.is_free({1.5, 0, 1.5}));                        // on the a-b ray
  EXPECT_TRUE(map.is_free({1.5, 0, 0.1}));                        // below it, above the floor
  EXPECT_TRUE(map.is_free({1.5, 0.2, 0.8}));                      // within the radius beside it
  EXPECT_EQ(map.occupancy({1.5, 0.6, 0.8}), Occupancy::unknown);  // beyond the radius
  EXPECT_EQ(map.occupancy({1.5, 0, -0.5}), Occupancy::unknown);   // under the floor
  EXPECT_EQ(map.occupancy({1.5, 0, 2.0}), Occupancy::unknown);    // above the camera
  EXPECT_TRUE(map.segment_free({0, 0, 1.5}, {3, 0, 1.5}));
  EXPECT_TRUE(map.segment_free({0, 0, 0.2}, {3, 0, 1.4}));
  EXPECT_FALSE(map.segment_free({0, 0, 1.5}, {3, 3, 1.5}));  // a-c is visible, not an edge
  const std::vector<Eigen::Vector3d> path = {{0, 0, 1.5}, {3, 0, 1.5}, {3, 3, 1.5}};
  EXPECT_EQ(map.first_blocked_segment(path), std::nullopt);
  const std::vector<Eigen::Vector3d> shortcut = {{0, 0, 1.5}, {3, 3, 1.5}};
  EXPECT_EQ(map.first_blocked_segment(shortcut), std::optional<std::size_t>(0));
}

// A point within radius - half a voxel diagonal (0.25 - 0.087 m) of the swept quadrilateral lies in a voxel
// whose centre is within the radius: it is free.
RC_GTEST_PROP(FreeSpaceMapProperty, EveryPointOfTheSweptBodyIsFree, ()) {
  static const Scan scan = line_scan();
  static const FreeSpaceMap map = FreeSpaceMap::build(scan);
  const double t = *rc::gen::inRange(0, 1001) / 1000.0;
  const double s = *rc::gen::inRange(0, 1001) / 1000.0;
  const double side = *rc::gen::inRange(-160, 161) / 1000.0;
  const bool second_edge = *rc::gen::arbitrary<bool>();
  const Eigen::Vector3d a = scan.position(second_edge ? 1 : 0);
  const Eigen::Vector3d b = scan.position(second_edge ? 2 : 1);
  Eigen::Vector3d p = a + t * (b - a) - s * 1.5 * Eigen::Vector3d::UnitZ();
  p += side * (second_edge ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY());
  RC_ASSERT(map.is_free(p));
}

TEST(FreeSpaceMap, VisiblePairsAddRays) {
  const auto dir = test::temp_dir("free_space_visible");
  const Scan scan = Scan::load(write_line_connectivity(dir));
  const auto pairs = load_visible_pairs(dir / "line_connectivity.json", scan);
  ASSERT_EQ(pairs, (std::vector<ViewpointPair>{{0, 2}}));
  FreeSpaceOptions options;
  options.extra_rays = pairs;
  const auto map = FreeSpaceMap::build(scan, options);
  EXPECT_TRUE(map.segment_free(scan.position(0), scan.position(2)));
}

TEST(FreeSpaceMap, OccupiedBoxesWinOverFreeSpace) {
  const auto dir = test::temp_dir("free_space_boxes");
  const auto file = test::write_file(dir / "walls.json",
                                     R"({"boxes": [{"min": [1.4, -1, 0], "max": [1.6, 1, 2.5]},
                                                   {"min": [10, 10, 10], "max": [10.5, 10.5, 10.5]}]})");
  FreeSpaceOptions options;
  options.occupied = load_boxes(file);
  ASSERT_EQ(options.occupied.size(), 2u);
  const auto map = FreeSpaceMap::build(line_scan(), options);
  EXPECT_EQ(map.occupancy({1.5, 0, 1.5}), Occupancy::occupied);
  EXPECT_EQ(map.occupancy({10.2, 10.2, 10.2}), Occupancy::occupied);
  EXPECT_FALSE(map.segment_free({0, 0, 1.5}, {3, 0, 1.5}));
  EXPECT_TRUE(map.segment_free({3, 0, 1.5}, {3, 3, 1.5}));
  EXPECT_GT(map.num_occupied_leaves(), 0u);
}

TEST(FreeSpaceMap, ResolutionIsConfigurable) {
  FreeSpaceOptions options;
  options.resolution = 0.2;
  options.radius = 0.3;
  const auto coarse = FreeSpaceMap::build(line_scan(), options);
  const auto fine = FreeSpaceMap::build(line_scan());
  EXPECT_DOUBLE_EQ(coarse.resolution(), 0.2);
  EXPECT_TRUE(coarse.segment_free({0, 0, 1.5}, {3, 0, 1.5}));
  EXPECT_GT(fine.num_leaves(), coarse.num_leaves());
}

TEST(FreeSpaceMapBadInput, NanCoordinates) {
  const auto map = FreeSpaceMap::build(line_scan());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::string message = error_of<avln::graph::Error>([&] { map.is_free({nan, 0, 1}); });
  EXPECT_NE(message.find("line: point (nan, 0, 1): coordinates must be finite"), std::string::npos)
      << message;
  EXPECT_NE(error_of<avln::graph::Error>([&] {
              map.segment_free({0, 0, 1}, {0, std::numeric_limits<double>::infinity(), 1});
            }).find("line: point (0, inf, 1)"),
            std::string::npos);
}

TEST(FreeSpaceMapBadInput, RadiusBelowResolution) {
  FreeSpaceOptions options;
  options.radius = 0.05;
  EXPECT_NE(error_of<avln::graph::Error>([&] {
              FreeSpaceMap::build(line_scan(), options);
            }).find("line: radius: 0.05 must be"),
            std::string::npos);
}

TEST(FreeSpaceMapBadInput, ExtraRayToUnknownViewpoint) {
  FreeSpaceOptions options;
  options.extra_rays = {{0, 7}};
  const std::string message =
      error_of<avln::graph::Error>([&] { FreeSpaceMap::build(line_scan(), options); });
  EXPECT_NE(message.find("line: extra ray 0 -> 7: viewpoint index 7 out of range"), std::string::npos)
      << message;
}

TEST(FreeSpaceMapBadInput, BoxFileNotJson) {
  const auto file = test::write_file(test::temp_dir("boxes_not_json") / "b.json", "{\"boxes\": [");
  const std::string message = error_of<avln::graph::Error>([&] { load_boxes(file); });
  EXPECT_NE(message.find(file.string() + ": not valid JSON"), std::string::npos) << message;
}

TEST(FreeSpaceMapBadInput, BoxFileWithoutBoxes) {
  const auto file = test::write_file(test::temp_dir("boxes_missing") / "b.json", R"({"walls": []})");
  EXPECT_EQ(error_of<avln::graph::Error>([&] { load_boxes(file); }),
            file.string() + ": top level: missing field 'boxes'");
}

TEST(FreeSpaceMapBadInput, BoxCornerWithTwoNumbers) {
  const auto file =
      test::write_file(test::temp_dir("boxes_two") / "b.json",
                       R"({"boxes": [{"min": [0,0,0], "max": [1,1,1]}, {"min": [0,0], "max": [1,1,1]}]})");
  EXPECT_EQ(error_of<avln::graph::Error>([&] { load_boxes(file); }),
            file.string() + ": boxes[1].min: has 2 numbers, expected 3");
}

TEST(FreeSpaceMapBadInput, BoxCornerNotANumber) {
  const auto file = test::write_file(test::temp_dir("boxes_string") / "b.json",
                                     R"({"boxes": [{"min": [0,0,0], "max": [1,"x",1]}]})");
  EXPECT_EQ(error_of<avln::graph::Error>([&] { load_boxes(file); }),
            file.string() + ": boxes[0].max[1]: expected a number");
}

TEST(FreeSpaceMapBadInput, BoxWithoutMax) {
  const auto file =
      test::write_file(test::temp_dir("boxes_nomax") / "b.json", R"({"boxes": [{"min": [0,0,0]}]})");
  EXPECT_EQ(error_of<avln::graph::Error>([&] { load_boxes(file); }),
            file.string() + ": boxes[0]: missing field 'max'");
}

TEST(FreeSpaceMapBadInput, BoxMinAboveMax) {
  const auto file = test::write_file(test::temp_dir("boxes_inverted") / "b.json",
                                     R"({"boxes": [{"min": [0,2,0], "max": [1,1,1]}]})");
  EXPECT_EQ(error_of<avln::graph::Error>([&] { load_boxes(file); }),
            file.string() + ": boxes[0]: min[1] = 2 is above max[1] = 1");
}

TEST(FreeSpaceMapBadInput, BoxTooLarge) {
  FreeSpaceOptions options;
  options.occupied = {Box{Eigen::Vector3d(-1000, -1000, -10), Eigen::Vector3d(1000, 1000, 10)}};
  const std::string message =
      error_of<avln::graph::Error>([&] { FreeSpaceMap::build(line_scan(), options); });
  EXPECT_NE(message.find("line: occupied box #0: covers 8.04e+10 voxels, more than 1e+08"), std::string::npos)
      << message;
}

TEST(FreeSpaceMapBadInput, LoadNotAnOctreeFile) {
  const auto file = test::write_file(test::temp_dir("ot_bad") / "map.ot", "hello\n");
  EXPECT_EQ(error_of<avln::graph::Error>([&] { FreeSpaceMap::load(file); }),
            file.string() + ": header: not an OctoMap .ot file");
}

TEST(FreeSpaceMapBadInput, LoadTruncatedOctree) {
  const auto dir = test::temp_dir("ot_truncated");
  FreeSpaceMap::build(line_scan()).save(dir / "full.ot");
  std::ifstream in(dir / "full.ot", std::ios::binary);
  std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto file = test::write_file(dir / "cut.ot", content.substr(0, content.size() / 2));
  const std::string message = error_of<avln::graph::Error>([&] { FreeSpaceMap::load(file); });
  EXPECT_NE(message.find(file.string() + ": octree: unreadable OctoMap data"), std::string::npos) << message;
}

TEST(FreeSpaceMapBadInput, VisiblePairsFromAnotherScan) {
  const auto dir = test::temp_dir("visible_other");
  const auto file =
      test::write_file(dir / "one_connectivity.json",
                       R"([{"image_id":"z","pose":[1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1],"included":true,
                                          "unobstructed":[false],"visible":[false]}])");
  const std::string message = error_of<avln::graph::Error>([&] { load_visible_pairs(file, line_scan()); });
  EXPECT_EQ(message, file.string() + ": top level: has 1 viewpoints, scan line has 3");
}

}  // namespace
}  // namespace avln::graph
