// `avln observations cache|info|objects` on generated TSV files, the real BBox folder and bad input.
#include <gtest/gtest.h>

#include <avln/graph/features/feature_tsv.hpp>

#include "cli_runner.hpp"
#include "test_data.hpp"

namespace {

using avln::test::run_cli;

TEST(ObservationsCli, CacheThenInfo) {
  const auto dir = avln::test::temp_dir("observations-cli");
  const std::vector<float> features(36 * 4, 0.5f);
  const auto tsv =
      avln::test::write_file(dir / "f.tsv", avln::graph::format_feature_row("scanA", "v0", features) +
                                                avln::graph::format_feature_row("scanA", "v1", features));
  const auto cache = (dir / "f.avlnfeat").string();
  const auto built = run_cli({"observations", "cache", tsv.string(), cache, "--dim", "4", "--float16"});
  ASSERT_EQ(built.exit_code, 0) << built.err;
  EXPECT_NE(built.out.find("2 viewpoints, D = 4, float16"), std::string::npos) << built.out;
  const auto info = run_cli({"observations", "info", cache});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("2 viewpoints, D = 4, float16, 4702 bytes"), std::string::npos) << info.out;
}

TEST(ObservationsCli, WrongDimensionIsOneLineError) {
  const auto dir = avln::test::temp_dir("observations-cli-bad");
  const std::vector<float> features(36 * 4, 0.5f);
  const auto tsv =
      avln::test::write_file(dir / "f.tsv", avln::graph::format_feature_row("scanA", "v0", features));
  const auto r = run_cli({"observations", "cache", tsv.string(), (dir / "c").string(), "--dim", "8"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  EXPECT_NE(
      r.err.find("avln: error: " + tsv.string() + ": line 1 viewpoint v0: features decode to 576 bytes"),
      std::string::npos)
      << r.err;
}

TEST(ObservationsCli, ObjectsSummary) {
  AVLN_REQUIRE_DATA();
  const auto r = run_cli({"observations", "objects", "--bbox", (avln::test::data_dir() / "BBox").string(),
                          "--connectivity", (avln::test::data_dir() / "connectivity").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("10567 viewpoints (0 missing), vocabulary 882 words"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("most frequent: chair picture window table cabinet pillow"), std::string::npos)
      << r.out;
}

}  // namespace
