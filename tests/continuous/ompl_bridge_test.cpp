#include <fmt/format.h>
#include <gtest/gtest.h>
#include <malloc.h>
#include <ompl/base/PlannerDataGraph.h>
#include <ompl/util/Console.h>

#include <avln/continuous/free_space_map.hpp>
#include <avln/continuous/ompl_bridge.hpp>
#include <avln/continuous/ompl_planner_data.hpp>
#include <avln/graph/shortest_paths.hpp>
#include <avln/planners/error.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>
#include <boost/property_map/function_property_map.hpp>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "synthetic_scans.hpp"
#include "test_data.hpp"

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#define AVLN_TEST_LEAK_SANITIZER 1
#endif

using avln::test::error_of;

namespace avln::planners {
namespace {

// The planner keeps a pointer to the scan: temporaries are refused at compile time.
static_assert(
    !std::is_constructible_v<avln::planners::OmplPlanner, avln::graph::Scan&&, avln::graph::FreeSpaceMap>);
static_assert(std::is_constructible_v<avln::planners::OmplPlanner, const avln::graph::Scan&,
                                      avln::graph::FreeSpaceMap>);

class QuietOmpl : public ::testing::Environment {
 public:
  void SetUp() override { ompl::msg::setLogLevel(ompl::msg::LOG_WARN); }
};
const auto* const quiet_ompl = ::testing::AddGlobalTestEnvironment(new QuietOmpl);

const std::vector<std::string> kScans = {"17DRP5sb8fy", "2t7WUuJeko7", "8194nk5LbLH"};

// One real scan with its shortest paths, loaded once per process (faster than all 90 of real_scans()).
struct RealScan {
  explicit RealScan(graph::Scan s) : scan(std::move(s)), paths(scan) {}
  graph::Scan scan;
  graph::ShortestPaths paths;
};

const RealScan& real_scan(const std::string& name) {
  static std::map<std::string, std::unique_ptr<RealScan>> cache;
  auto& entry = cache[name];
  if (!entry)
    entry = std::make_unique<RealScan>(
        graph::Scan::load(test::data_dir() / "connectivity" / (name + "_connectivity.json")));
  return *entry;
}

// The two nodes of a scan farthest apart along the graph.
std::pair<graph::VertexId, graph::VertexId> far_pair(const graph::Scan& scan,
                                                     const graph::ShortestPaths& sp) {
  std::pair<graph::VertexId, graph::VertexId> best{0, 0};
  double longest = -1;
  for (graph::VertexId u = 0; u < scan.size(); ++u)
    for (graph::VertexId v = 0; v < scan.size(); ++v)
      if (sp.distance(u, v) != graph::kInfinity && sp.distance(u, v) > longest) {
        longest = sp.distance(u, v);
        best = {u, v};
      }
  return best;
}

TEST(OmplPlannerData, DijkstraOverTheBoostGraphMatchesShortestPaths) {
  AVLN_REQUIRE_DATA();
  for (const auto& name : kScans) {
    const graph::Scan& scan = real_scan(name).scan;
    const graph::ShortestPaths& sp = real_scan(name).paths;
    auto si = std::make_shared<ompl::base::SpaceInformation>(scan_state_space(scan));
    const ompl::base::PlannerDataPtr data = scan_planner_data(scan, si);
    ASSERT_EQ(data->numVertices(), scan.num_included()) << name;
    ASSERT_EQ(data->numEdges(), 2 * scan.num_edges()) << name;
    std::vector<graph::VertexId> viewpoint(data->numVertices());
    for (unsigned i = 0; i < data->numVertices(); ++i) {
      const auto& vertex = data->getVertex(i);
      viewpoint[i] = static_cast<graph::VertexId>(vertex.getTag());
      const auto* values = vertex.getState()->as<ompl::base::RealVectorStateSpace::StateType>()->values;
      ASSERT_EQ(Eigen::Vector3d(values[0], values[1], values[2]), scan.position(viewpoint[i]));
    }

    auto& g = data->toBoostGraph();
    const auto cost = boost::get(boost::edge_weight, g);
    const auto weight = boost::make_function_property_map<ompl::base::PlannerData::Graph::Edge, double>(
        [&](const ompl::base::PlannerData::Graph::Edge& e) { return cost[e].value(); });
    for (unsigned source = 0; source < data->numVertices(); source += 7) {
      std::vector<double> dist(data->numVertices());
      boost::dijkstra_shortest_paths(g, source,
                                     boost::weight_map(weight).distance_map(boost::make_iterator_property_map(
                                         dist.begin(), boost::get(boost::vertex_index, g))));
      for (unsigned target = 0; target < data->numVertices(); ++target) {
        const double expected = sp.distance(viewpoint[source], viewpoint[target]);
        if (expected == graph::kInfinity) {
          EXPECT_EQ(dist[target], std::numeric_limits<double>::max()) << name;
        } else {
          EXPECT_NEAR(dist[target], expected, 1e-12) << name << " " << source << " -> " << target;
        }
      }
    }
  }
}

TEST(OmplPlanner, PathBetweenFarViewpointsIsFreeAndNoLongerThanTheGraph) {
  AVLN_REQUIRE_DATA();
  for (const auto& name : kScans) {
    const graph::Scan& scan = real_scan(name).scan;
    const graph::ShortestPaths& sp = real_scan(name).paths;
    const auto [from, to] = far_pair(scan, sp);
    const OmplPlanner planner(scan, graph::FreeSpaceMap::build(scan));
    const OmplPath path = planner.plan(from, to);
    ASSERT_TRUE(path.solved()) << name;
    EXPECT_EQ(path.waypoints.front(), scan.position(from));
    EXPECT_EQ(path.waypoints.back(), scan.position(to));
    EXPECT_EQ(planner.map().first_blocked_segment(path.waypoints), std::nullopt) << name;
    EXPECT_DOUBLE_EQ(path.length, polyline_length(path.waypoints));
    EXPECT_LE(path.length, sp.distance(from, to) + 1e-9) << name;
    EXPECT_GE(path.length, (scan.position(to) - scan.position(from)).norm() - 1e-9) << name;
  }
}

TEST(OmplPlanner, WithoutShortcutsTheFirstPathIsAtMostTheGraphDistance) {
  AVLN_REQUIRE_DATA();
  const graph::Scan& scan = real_scan(kScans[0]).scan;
  const graph::ShortestPaths& sp = real_scan(kScans[0]).paths;
  const auto [from, to] = far_pair(scan, sp);
  OmplPlanOptions options;
  options.shortcut = false;
  const OmplPlanner planner(scan, graph::FreeSpaceMap::build(scan), options);
  const OmplPath path = planner.plan(scan.viewpoint_id(from), scan.viewpoint_id(to));
  ASSERT_TRUE(path.solved());
  EXPECT_LE(path.length, sp.distance(from, to) + 1e-9);
  EXPECT_EQ(planner.map().first_blocked_segment(path.waypoints), std::nullopt);
}

TEST(OmplPlanner, SameSeedSamePath) {
  AVLN_REQUIRE_DATA();
  const graph::Scan& scan = real_scan(kScans[1]).scan;
  const auto [from, to] = far_pair(scan, real_scan(kScans[1]).paths);
  const OmplPlanner planner(scan, graph::FreeSpaceMap::build(scan));
  const OmplPath first = planner.plan(from, to);
  const OmplPath second = planner.plan(from, to);
  ASSERT_TRUE(first.solved());
  EXPECT_EQ(first.waypoints, second.waypoints);
  EXPECT_EQ(first.length, second.length);
}

TEST(OmplPlanner, SameViewpointIsAZeroLengthPath) {
  AVLN_REQUIRE_DATA();
  const graph::Scan& scan = real_scan(kScans[0]).scan;
  const OmplPlanner planner(scan, graph::FreeSpaceMap::build(scan));
  graph::VertexId v = 0;
  while (!scan.is_node(v)) ++v;
  const OmplPath path = planner.plan(v, v);
  ASSERT_EQ(path.waypoints.size(), 1u);
  EXPECT_EQ(path.length, 0.0);
}

TEST(OmplBridge, GraphShortestPathPolylinesAreFree) {
  AVLN_REQUIRE_DATA();
  const graph::Scan& scan = real_scan(kScans[2]).scan;
  const graph::ShortestPaths& sp = real_scan(kScans[2]).paths;
  const auto map = graph::FreeSpaceMap::build(scan);
  std::size_t checked = 0;
  for (graph::VertexId u = 0; u < scan.size(); u += 5)
    for (graph::VertexId v = 0; v < scan.size(); v += 3)
      if (u != v && sp.distance(u, v) != graph::kInfinity) {
        const auto path = sp.path(u, v);
        const auto line = graph_path_polyline(scan, path);
        ASSERT_EQ(map.first_blocked_segment(line), std::nullopt);
        EXPECT_NEAR(polyline_length(line), sp.distance(u, v), 1e-9);
        ++checked;
      }
  EXPECT_GT(checked, 10u);
}

TEST(OmplBridgeBadInput, UnknownViewpoint) {
  AVLN_REQUIRE_DATA();
  const graph::Scan& scan = real_scan(kScans[0]).scan;
  const OmplPlanner planner(scan, graph::FreeSpaceMap::build(scan));
  EXPECT_EQ(error_of([&] { planner.plan("nope", scan.viewpoint_id(0)); }),
            "17DRP5sb8fy: viewpoint nope: unknown viewpoint");
  EXPECT_EQ(error_of([&] { planner.plan(0, 100000); }),
            fmt::format("17DRP5sb8fy: viewpoint #100000: index out of range ({} viewpoints)", scan.size()));
}

TEST(OmplBridgeBadInput, ViewpointOutsideFreeSpace) {
  // A lone viewpoint has no edge, so no free space around its camera.
  const auto solo = graph::Scan::parse(
      R"([{"image_id":"x","pose":[1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1],"included":true,"unobstructed":[false]}])",
      "solo", "solo_connectivity.json");
  const OmplPlanner planner(solo, graph::FreeSpaceMap::build(solo));
  EXPECT_EQ(error_of([&] { planner.plan(0, 0); }),
            "solo: viewpoint x: camera not in free space (excluded or isolated)");
}

TEST(OmplBridgeBadInput, PolylineIndexOutOfRange) {
  AVLN_REQUIRE_DATA();
  const graph::Scan& scan = real_scan(kScans[0]).scan;
  const std::vector<graph::VertexId> path = {0, 9999};
  EXPECT_EQ(error_of([&] { graph_path_polyline(scan, path); }),
            fmt::format("17DRP5sb8fy: viewpoint #9999: index out of range ({} viewpoints)", scan.size()));
}

TEST(OmplBridgeBadInput, BadTimeLimit) {
  AVLN_REQUIRE_DATA();
  const graph::Scan& scan = real_scan(kScans[0]).scan;
  OmplPlanOptions options;
  options.time_limit = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(error_of([&] { OmplPlanner(scan, graph::FreeSpaceMap::build(scan), options); }),
            "17DRP5sb8fy: time limit: nan s is not a positive finite duration");
}

TEST(OmplBridgeBadInput, NanPointInPolylineCheck) {
  AVLN_REQUIRE_DATA();
  const graph::Scan& scan = real_scan(kScans[0]).scan;
  const auto map = graph::FreeSpaceMap::build(scan);
  const std::vector<Eigen::Vector3d> line = {scan.position(0),
                                             {std::numeric_limits<double>::quiet_NaN(), 0, 0}};
  EXPECT_NE(error_of([&] { map.first_blocked_segment(line); }).find("17DRP5sb8fy: point (nan, 0, 0)"),
            std::string::npos);
}

// ---- The bridge on the houses of a synthetic world generated in the test (no real data needed).

const graph::ScanSet& synthetic() { return test::synthetic_scans().scans; }

graph::VertexId first_node(const graph::Scan& scan) {
  graph::VertexId v = 0;
  while (!scan.is_node(v)) ++v;
  return v;
}

TEST(OmplSynthetic, PlannerDataIsTheNavigationGraph) {
  for (std::size_t i = 0; i < synthetic().size(); ++i) {
    const graph::Scan& scan = synthetic().scan_at(i);
    auto si = std::make_shared<ompl::base::SpaceInformation>(scan_state_space(scan));
    const ompl::base::PlannerDataPtr data = scan_planner_data(scan, si);
    ASSERT_EQ(data->numVertices(), scan.num_included()) << scan.name();
    EXPECT_EQ(data->numEdges(), 2 * scan.num_edges()) << scan.name();
    for (unsigned k = 0; k < data->numVertices(); ++k) {
      const auto v = static_cast<graph::VertexId>(data->getVertex(k).getTag());
      const auto* values =
          data->getVertex(k).getState()->as<ompl::base::RealVectorStateSpace::StateType>()->values;
      EXPECT_EQ(Eigen::Vector3d(values[0], values[1], values[2]), scan.position(v));
      for (graph::VertexId n : scan.neighbors(v)) {
        unsigned target = 0;
        while (target < data->numVertices() && data->getVertex(target).getTag() != static_cast<int>(n))
          ++target;
        ASSERT_LT(target, data->numVertices());
        EXPECT_TRUE(data->edgeExists(k, target)) << scan.name();
      }
    }
  }
}

TEST(OmplSynthetic, PathBetweenFarViewpointsIsFreeAndNoLongerThanTheGraph) {
  for (std::size_t i = 0; i < synthetic().size(); ++i) {
    const graph::Scan& scan = synthetic().scan_at(i);
    const graph::ShortestPaths& sp = synthetic().paths_at(i);
    const auto [from, to] = far_pair(scan, sp);
    for (bool shortcut : {true, false}) {
      OmplPlanOptions options;
      options.shortcut = shortcut;
      const OmplPlanner planner(scan, graph::FreeSpaceMap::build(scan), options);
      const OmplPath path = planner.plan(from, to);
      ASSERT_TRUE(path.solved()) << scan.name();
      EXPECT_EQ(path.waypoints.front(), scan.position(from));
      EXPECT_EQ(path.waypoints.back(), scan.position(to));
      EXPECT_EQ(planner.map().first_blocked_segment(path.waypoints), std::nullopt) << scan.name();
      EXPECT_DOUBLE_EQ(path.length, polyline_length(path.waypoints));
      EXPECT_LE(path.length, sp.distance(from, to) + 1e-9) << scan.name();
      EXPECT_GE(path.length, (scan.position(to) - scan.position(from)).norm() - 1e-9) << scan.name();
    }
  }
}

TEST(OmplSynthetic, SameSeedSamePathAndSameViewpointIsZeroLength) {
  const graph::Scan& scan = synthetic().scan_at(0);
  const auto [from, to] = far_pair(scan, synthetic().paths_at(0));
  const OmplPlanner planner(scan, graph::FreeSpaceMap::build(scan));
  const OmplPath first = planner.plan(from, to);
  const OmplPath second = planner.plan(scan.viewpoint_id(from), scan.viewpoint_id(to));
  ASSERT_TRUE(first.solved());
  EXPECT_EQ(first.waypoints, second.waypoints);
  EXPECT_EQ(first.length, second.length);
  const OmplPath still = planner.plan(first_node(scan), first_node(scan));
  ASSERT_EQ(still.waypoints.size(), 1u);
  EXPECT_EQ(still.length, 0.0);
}

// OMPL 1.5's ~LazyPRM leaves the states of its roadmap allocated (those copied from the navigation
// graph and those it samples): plan() clears the planner before it goes. Under ASan LeakSanitizer looks
// for them; elsewhere the heap in use must not grow with the number of plans (without the clear() it
// grows by about a kilobyte per plan).
TEST(OmplSynthetic, PlansLeaveNoStatesBehind) {
  const graph::Scan& scan = synthetic().scan_at(0);
  const auto [from, to] = far_pair(scan, synthetic().paths_at(0));
  const OmplPlanner planner(scan, graph::FreeSpaceMap::build(scan));
  const auto plan = [&](int times) {
    for (int i = 0; i < times; ++i) ASSERT_TRUE(planner.plan(from, to).solved());
  };
#ifdef AVLN_TEST_LEAK_SANITIZER
  plan(3);
  EXPECT_EQ(__lsan_do_recoverable_leak_check(), 0) << "leaks: see the LeakSanitizer report above";
#else
  plan(3);  // one-time allocations (OMPL's and the allocator's)
  const auto before = static_cast<long long>(mallinfo2().uordblks);
  plan(40);
  EXPECT_LT(static_cast<long long>(mallinfo2().uordblks) - before, 16 * 1024);
#endif
}

TEST(OmplSynthetic, GraphShortestPathPolylinesAreFree) {
  const graph::Scan& scan = synthetic().scan_at(1);
  const graph::ShortestPaths& sp = synthetic().paths_at(1);
  const auto map = graph::FreeSpaceMap::build(scan);
  std::size_t checked = 0;
  for (graph::VertexId u = 0; u < scan.size(); u += 2)
    for (graph::VertexId v = 0; v < scan.size(); v += 3)
      if (u != v && sp.distance(u, v) != graph::kInfinity) {
        const auto line = graph_path_polyline(scan, sp.path(u, v));
        ASSERT_EQ(map.first_blocked_segment(line), std::nullopt);
        EXPECT_NEAR(polyline_length(line), sp.distance(u, v), 1e-9);
        ++checked;
      }
  EXPECT_GT(checked, 10u);
}

TEST(OmplSyntheticBadInput, ErrorsNameTheScanAndTheItem) {
  const graph::Scan& scan = synthetic().scan_at(0);
  const OmplPlanner planner(scan, graph::FreeSpaceMap::build(scan));
  EXPECT_EQ(error_of([&] { planner.plan("nope", scan.viewpoint_id(first_node(scan))); }),
            scan.name() + ": viewpoint nope: unknown viewpoint");
  EXPECT_EQ(
      error_of([&] { planner.plan(first_node(scan), 100000); }),
      fmt::format("{}: viewpoint #100000: index out of range ({} viewpoints)", scan.name(), scan.size()));
  const std::vector<graph::VertexId> path = {first_node(scan), 9999};
  EXPECT_EQ(error_of([&] { graph_path_polyline(scan, path); }),
            fmt::format("{}: viewpoint #9999: index out of range ({} viewpoints)", scan.name(), scan.size()));
  OmplPlanOptions options;
  options.time_limit = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(error_of([&] { OmplPlanner(scan, graph::FreeSpaceMap::build(scan), options); }),
            scan.name() + ": time limit: nan s is not a positive finite duration");
  const std::vector<Eigen::Vector3d> line = {scan.position(first_node(scan)),
                                             {std::numeric_limits<double>::quiet_NaN(), 0, 0}};
  EXPECT_NE(
      error_of([&] { planner.map().first_blocked_segment(line); }).find(scan.name() + ": point (nan, 0, 0)"),
      std::string::npos);
}

}  // namespace
}  // namespace avln::planners
