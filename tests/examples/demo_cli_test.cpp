// `avln demo` on the embedded synthetic world with a short follower training: the world line and the
// comparison table with every agent's rows, their numbers in range.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "test_data.hpp"

namespace avln::test {
namespace {

struct Row {
  std::size_t n = 0;
  double sr = 0, osr = 0, spl = 0, ne = 0, tl = 0, steps = 0, ndtw = 0, sdtw = 0, cls = 0;
};

// "<agent> <split>" -> its row in the demo's table (agent split n SR OSR SPL NE TL steps nDTW SDTW CLS).
std::map<std::string, Row> table_rows(const std::string& out) {
  std::map<std::string, Row> rows;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream fields(line);
    std::string agent, split;
    Row r;
    if (fields >> agent >> split >> r.n >> r.sr >> r.osr >> r.spl >> r.ne >> r.tl >> r.steps >> r.ndtw >>
        r.sdtw >> r.cls)
      rows[agent + " " + split] = r;
  }
  return rows;
}

TEST(DemoCli, ShortRunPrintsEveryAgentsRow) {
  const auto out = temp_dir("demo-cli");
  const auto r = run_cli({"demo", "--out", out.string(), "--follower-iterations", "12"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("generated the default synthetic world"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("world " + (out / "world" / "connectivity").string() + ": 12 scans"),
            std::string::npos)
      << r.out;
  const auto rows = table_rows(r.out);
  std::vector<std::string> agents{"stop", "shortest", "random"};
#ifdef AVLN_TEST_POLICY_COMMANDS
  agents.push_back("follower");
#endif
  EXPECT_EQ(rows.size(), 2 * agents.size()) << r.out;
  for (const auto& agent : agents) {
    for (const std::string split : {"val_seen", "val_unseen"}) {
      const auto found = rows.find(agent + " " + split);
      ASSERT_NE(found, rows.end()) << agent << " " << split << "\n" << r.out;
      const Row& row = found->second;
      EXPECT_GT(row.n, 0u);
      for (double percent : {row.sr, row.osr, row.spl, row.ndtw, row.sdtw, row.cls}) {
        EXPECT_GE(percent, 0.0) << agent;
        EXPECT_LE(percent, 100.0) << agent;
      }
      EXPECT_GE(row.ne, 0.0);
      EXPECT_GE(row.tl, 0.0);
      EXPECT_LE(row.sr, row.osr) << agent;
      EXPECT_TRUE(std::filesystem::exists(out / "results" / (agent + "_" + split + ".json"))) << agent;
    }
  }
  const Row& shortest = rows.at("shortest val_unseen");
  EXPECT_EQ(shortest.sr, 100.0);
  EXPECT_EQ(shortest.ne, 0.0);
  const Row& stop = rows.at("stop val_seen");
  EXPECT_EQ(stop.tl, 0.0);
  EXPECT_EQ(stop.steps, 0.0);
  EXPECT_EQ(rows.at("stop val_seen").n, rows.at("random val_seen").n);
}

}  // namespace
}  // namespace avln::test
