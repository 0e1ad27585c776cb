// `avln graph stats` on the real scans and on bad input.
#include <gtest/gtest.h>

#include "cli_runner.hpp"
#include "test_data.hpp"

namespace {

using avln::test::run_cli;

TEST(GraphCli, StatsJsonTotals) {
  AVLN_REQUIRE_DATA();
  const auto r = run_cli(
      {"graph", "stats", "--connectivity", (avln::test::data_dir() / "connectivity").string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("{\"scans\": 90, \"nodes\": 10559, \"edges\": 21468,"), std::string::npos);
  EXPECT_NE(r.out.find("\"components\": 90"), std::string::npos);
  EXPECT_NE(r.out.find("\"isolated\": 8"), std::string::npos);
}

TEST(GraphCli, StatsTableForChosenScans) {
  AVLN_REQUIRE_DATA();
  const auto r =
      run_cli({"graph", "stats", "--connectivity", (avln::test::data_dir() / "connectivity").string(),
               "--scans", "2t7WUuJeko7", "gZ6f7yhEvPG"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("2t7WUuJeko7"), std::string::npos);
  EXPECT_NE(r.out.find("total"), std::string::npos);
}

TEST(GraphCli, MissingFolderIsOneLineError) {
  const auto r = run_cli({"graph", "stats", "--connectivity", "/nonexistent/folder"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "avln: error: /nonexistent/folder: --connectivity: folder not found\n");
}

TEST(GraphCli, BadConnectivityFileIsOneLineError) {
  const auto dir = avln::test::temp_dir("graph-cli-bad");
  avln::test::write_file(dir / "x_connectivity.json", "[{\"image_id\": \"a\", \"pose\": [1,2]");
  const auto r = run_cli({"graph", "stats", "--connectivity", dir.string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  EXPECT_NE(r.err.find("x_connectivity.json: not valid JSON"), std::string::npos) << r.err;
}

TEST(GraphCli, UnknownScanIsOneLineError) {
  AVLN_REQUIRE_DATA();
  const auto r = run_cli({"graph", "stats", "--connectivity",
                          (avln::test::data_dir() / "connectivity").string(), "--scans", "notAScan"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("scan notAScan: connectivity file not found"), std::string::npos) << r.err;
}

}  // namespace
