// `avln routes sample|stats` on real scans and on bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <avln/graph/io.hpp>

#include "cli_runner.hpp"
#include "small_world.hpp"
#include "test_data.hpp"

namespace {

using avln::test::run_cli;

// Records in an R2R-format file written by `routes sample` (one "path_id" key each).
std::size_t records(const std::string& file) {
  const std::string text = avln::graph::read_text_file(file);
  std::size_t n = 0;
  for (auto at = text.find("\"path_id\""); at != std::string::npos; at = text.find("\"path_id\"", at + 1))
    ++n;
  return n;
}

std::string connectivity() { return (avln::test::data_dir() / "connectivity").string(); }

TEST(RoutesCli, SampleThenStats) {
  AVLN_REQUIRE_DATA();
  const auto dir = avln::test::temp_dir("routes-cli");
  avln::test::write_file(dir / "scans.txt", "2t7WUuJeko7\ngZ6f7yhEvPG\n");
  const auto out = (dir / "routes.json").string();
  const auto r = run_cli({"routes", "sample", "--connectivity", connectivity(), "--scans",
                          (dir / "scans.txt").string(), "--count", "120", "--seed", "3", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote 120 routes over 2 scans"), std::string::npos) << r.out;
  EXPECT_EQ(records(out), 120u);
  const auto s =
      run_cli({"routes", "stats", out, (avln::test::data_dir() / "R2R" / "R2R_val_seen.json").string()});
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_NE(s.out.find("routes                      120              340"), std::string::npos) << s.out;
  EXPECT_NE(s.out.find("edges 4"), std::string::npos);
  EXPECT_NE(s.out.find("length median"), std::string::npos);
}

TEST(RoutesCli, ExcludeR2RFilesCountsTheirRoutes) {
  AVLN_REQUIRE_DATA();
  const auto dir = avln::test::temp_dir("routes-cli-exclude");
  const auto r2r = avln::test::data_dir() / "R2R";
  const auto r = run_cli({"routes", "sample", "--connectivity", connectivity(), "--scans",
                          (r2r / "R2R_val_seen.json").string(), "--count", "10", "--exclude",
                          (r2r / "R2R_train.json").string(), (r2r / "R2R_val_seen.json").string(), "--out",
                          (dir / "r.json").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote 10 routes over 56 scans"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(5015 excluded routes,"), std::string::npos) << r.out;
}

TEST(RoutesCli, CountTooLargeWarnsAndWritesWhatExists) {
  AVLN_REQUIRE_DATA();
  const auto dir = avln::test::temp_dir("routes-cli-short");
  avln::test::write_file(dir / "scans.txt", "2t7WUuJeko7\n");
  const auto out = (dir / "routes.json").string();
  const auto r = run_cli({"routes", "sample", "--connectivity", connectivity(), "--scans",
                          (dir / "scans.txt").string(), "--count", "100000", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("avln: warning: 100000 routes requested, the scans supply only"), std::string::npos)
      << r.err;
  EXPECT_GT(records(out), 0u);
}

TEST(RoutesCli, CountNotPositiveIsOneLineErrorAndWritesNothing) {
  const auto w = avln::test::small_world();
  const auto dir = avln::test::temp_dir("routes-cli-count");
  for (const std::string count : {"-5", "0"}) {
    const auto out = dir / ("routes" + count + ".json");
    const auto r = run_cli({"routes", "sample", "--connectivity", (w / "connectivity").string(), "--count",
                            count, "--out", out.string()});
    EXPECT_EQ(r.exit_code, 1) << count;
    EXPECT_EQ(r.err, "avln: error: avln routes sample: --count: must be a positive number of routes, got " +
                         count + "\n");
    EXPECT_FALSE(std::filesystem::exists(out)) << count;
  }
  const auto out = dir / "routes.json";
  const auto r = run_cli({"routes", "sample", "--connectivity", (w / "connectivity").string(), "--min-edges",
                          "1", "--min-length", "0", "--count", "3", "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(records(out.string()), 3u);
}

TEST(RoutesCli, EmptyScanListIsOneLineError) {
  AVLN_REQUIRE_DATA();
  const auto dir = avln::test::temp_dir("routes-cli-empty");
  const auto list = avln::test::write_file(dir / "scans.txt", "\n");
  const auto r = run_cli({"routes", "sample", "--connectivity", connectivity(), "--scans", list.string(),
                          "--out", (dir / "x.json").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "avln: error: " + list.string() + ": scan list: empty: name at least one scan\n");
}

TEST(RoutesCli, ExcludeFileNotR2RIsOneLineError) {
  AVLN_REQUIRE_DATA();
  const auto dir = avln::test::temp_dir("routes-cli-bad-exclude");
  const auto bad = avln::test::write_file(dir / "bad.json",
                                          R"([{"path_id": 7, "scan": "x", "path": "abc", "heading": 0}])");
  const auto r = run_cli({"routes", "sample", "--connectivity", connectivity(), "--scans", "all", "--count",
                          "5", "--exclude", bad.string(), "--out", (dir / "x.json").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "avln: error: " + bad.string() + ": path_id 7.path: expected a JSON array\n");
}

TEST(RoutesCli, AugmentMatchesTrainUnlessNoMatch) {
  AVLN_REQUIRE_DATA();
  const auto dir = avln::test::temp_dir("routes-cli-augment");
  const auto matched = (dir / "matched.json").string(), uniform = (dir / "uniform.json").string();
  const auto m = run_cli({"routes", "sample", "--connectivity", connectivity(), "--preset", "augment",
                          "--count", "200", "--seed", "2", "--out", matched});
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_NE(m.out.find("wrote 200 routes over 61 scans"), std::string::npos) << m.out;
  EXPECT_NE(m.out.find("matching R2R_train.json)"), std::string::npos) << m.out;
  const auto u = run_cli({"routes", "sample", "--connectivity", connectivity(), "--preset", "augment",
                          "--count", "200", "--seed", "2", "--no-match", "--out", uniform});
  ASSERT_EQ(u.exit_code, 0) << u.err;
  EXPECT_NE(u.out.find("uniform)"), std::string::npos) << u.out;
  EXPECT_NE(avln::graph::read_text_file(matched), avln::graph::read_text_file(uniform));
}

TEST(RoutesCli, EmptyMatchFileIsOneLineError) {
  AVLN_REQUIRE_DATA();
  const auto dir = avln::test::temp_dir("routes-cli-empty-match");
  const auto empty = avln::test::write_file(dir / "empty.json", "[]");
  const auto r = run_cli({"routes", "sample", "--connectivity", connectivity(), "--preset", "augment",
                          "--count", "5", "--match", empty.string(), "--out", (dir / "x.json").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "avln: error: " + empty.string() + ": routes: empty: no reference routes to match\n");
}

}  // namespace
