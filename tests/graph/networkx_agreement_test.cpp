// All-pairs distances and next hops against networkx (tests/bench/python/graph_reference.py), and the
// reference mean shortest distances of docs/conventions.md 6.5.
#include <gtest/gtest.h>
#include <simdjson.h>

#include <avln/graph/scan_set.hpp>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "test_data.hpp"

namespace {

using avln::graph::VertexId;

bool python_networkx_available() {
  return std::system("/usr/bin/python3 -c 'import networkx' > /dev/null 2>&1") == 0;
}

TEST(NetworkxAgreement, EveryDistanceAndNextHopOfThe90Scans) {
  AVLN_REQUIRE_DATA();
  if (!python_networkx_available()) GTEST_SKIP() << "python3 with networkx not found";
  const auto dump = avln::test::temp_dir("networkx") / "nx.bin";
  const std::string command = std::string("/usr/bin/python3 ") + AVLN_SOURCE_DIR +
                              "/tests/bench/python/graph_reference.py " +
                              (avln::test::data_dir() / "connectivity").string() + " --repeat 1 --dump " +
                              dump.string() + " > /dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  std::ifstream in(dump, std::ios::binary);
  const auto& scans = avln::test::real_scans();
  std::size_t pairs = 0, next_hop_mismatches = 0;
  double max_difference = 0;
  for (std::size_t s = 0; s < scans.size(); ++s) {
    const auto& scan = scans.scan_at(s);
    const auto& sp = scans.paths_at(s);
    const std::size_t n = scan.size();
    std::vector<double> dist(n * n);
    std::vector<std::int32_t> hop(n * n);
    in.read(reinterpret_cast<char*>(dist.data()), static_cast<std::streamsize>(n * n * sizeof(double)));
    in.read(reinterpret_cast<char*>(hop.data()), static_cast<std::streamsize>(n * n * sizeof(std::int32_t)));
    ASSERT_TRUE(in) << scan.name();
    for (VertexId u = 0; u < n; ++u) {
      for (VertexId v = 0; v < n; ++v) {
        const double expected = dist[u * n + v];
        const double actual = sp.distance(u, v);
        if (std::isinf(expected)) {
          ASSERT_TRUE(std::isinf(actual)) << scan.name() << " " << u << " " << v;
          continue;
        }
        ++pairs;
        max_difference = std::max(max_difference, std::fabs(actual - expected));
        next_hop_mismatches += static_cast<VertexId>(hop[u * n + v]) != sp.next_hop(u, v) ? 1 : 0;
      }
    }
  }
  EXPECT_EQ(pairs, 1699919u);  // ordered pairs of 1.4, d(u, u) included
  EXPECT_LE(max_difference, 1e-13);
  EXPECT_EQ(next_hop_mismatches, 0u);
}

TEST(NetworkxAgreement, MeanStartGoalDistanceOfValSeen) {
  AVLN_REQUIRE_DATA();
  // docs/conventions.md 6.5: 10.179682447266336 per path; 10.180657682117698 per instruction.
  const std::string text = [] {
    std::ifstream in(avln::test::data_dir() / "R2R" / "R2R_val_seen.json");
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  simdjson::dom::parser parser;
  double per_path = 0, per_instruction = 0;
  std::size_t paths = 0, instructions = 0;
  for (auto record : parser.parse(text).get_array()) {
    const std::string scan_name{std::string_view(record["scan"])};
    const auto& scan = avln::test::real_scans().scan(scan_name);
    auto path = record["path"].get_array();
    const VertexId start = scan.index(std::string_view(path.at(0)));
    const VertexId goal = scan.index(std::string_view(path.at(path.size() - 1)));
    const double d = avln::test::real_scans().paths(scan_name).distance(start, goal);
    per_path += d;
    ++paths;
    const auto k = record["instructions"].get_array().size();
    per_instruction += d * static_cast<double>(k);
    instructions += k;
  }
  EXPECT_EQ(paths, 340u);
  EXPECT_EQ(instructions, 1021u);
  EXPECT_NEAR(per_path / static_cast<double>(paths), 10.179682447266336, 1e-12);
  EXPECT_NEAR(per_instruction / static_cast<double>(instructions), 10.180657682117698, 1e-12);
}

}  // namespace
