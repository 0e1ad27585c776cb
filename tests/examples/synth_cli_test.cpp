// `avln synth`: the summary, the files it writes, --stats, and one-line errors.
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_runner.hpp"
#include "test_data.hpp"

namespace {

using avln::test::run_cli;

TEST(SynthCli, WritesASmallWorldAndPrintsTheSummary) {
  const auto dir = avln::test::temp_dir("synth-cli");
  const auto r = run_cli({"synth", "--out", dir.string(), "--seed", "4", "--houses", "3", "--unseen", "1",
                          "--paths-per-house", "2", "--stats"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("houses 3 (2 training, 1 held out)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("train: 4 paths, 12 instructions"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| mean degree"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "connectivity" / "scans.txt"));
  for (const char* split : {"train", "val_seen", "val_unseen", "test"})
    EXPECT_TRUE(std::filesystem::exists(dir / "R2R" / (std::string("R2R_") + split + ".json"))) << split;
}

TEST(SynthCli, StatsOfAnExistingFolder) {
  const auto dir = avln::test::temp_dir("synth-cli-stats-of");
  ASSERT_EQ(run_cli({"synth", "--out", dir.string(), "--houses", "2", "--unseen", "1"}).exit_code, 0);
  const auto r = run_cli({"synth", "--stats-of", dir.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("| scans"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| train paths / instr / scans"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("written to"), std::string::npos) << r.out;
}

TEST(SynthCli, BadOptionIsOneLineError) {
  const auto dir = avln::test::temp_dir("synth-cli-bad");
  const auto r = run_cli({"synth", "--out", dir.string(), "--houses", "0"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "avln: error: synthetic world: houses: must be in 1..1000, got 0\n");
}

TEST(SynthCli, MissingOutIsOneLineError) {
  const auto r = run_cli({"synth"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "avln: error: avln synth: --out: an output folder is required\n");
}

}  // namespace
