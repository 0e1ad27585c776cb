// `avln run --explore` on a small synthetic world: the scripted gates with a follower, the statistics
// file, and the refusals (each a one-line error, exit 1, no results written).
#include <gtest/gtest.h>

#include <avln/graph/io.hpp>
#include <filesystem>

#include "cli_runner.hpp"
#include "small_follower.hpp"
#include "small_world.hpp"
#include "test_data.hpp"

#ifdef AVLN_TEST_POLICY_COMMANDS
namespace avln::test {
namespace {

CliResult run_explore(const std::filesystem::path& out, std::vector<std::string> extra) {
  const auto w = small_world();
  std::vector<std::string> args{
      "run",        small_follower_checkpoint().string(),         "--data", w.string(),
      "--episodes", (w / "R2R" / "R2R_val_unseen.json").string(), "--out",  (out / "results.json").string()};
  args.insert(args.begin() + 1, "--checkpoint");
  args.insert(args.end(), extra.begin(), extra.end());
  return run_cli(args);
}

TEST(ExploreCli, ScriptedGatesWriteResultsAndStatistics) {
  for (const char* gate : {"never", "all", "entropy", "teacher"}) {
    const auto out = temp_dir(std::string("explore_cli_") + gate);
    const auto r = run_explore(out, {"--explore", gate, "--explore-steps", "2", "--thresholds", "0.5...",
                                     "--stats", (out / "stats.json").string()});
    ASSERT_EQ(r.exit_code, 0) << gate << ": " << r.err;
    EXPECT_NE(r.out.find("exploration rate (per step)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("SR "), std::string::npos) << r.out;
    EXPECT_TRUE(std::filesystem::exists(out / "results.json"));
    const std::string stats = graph::read_text_file(out / "stats.json");
    EXPECT_NE(stats.find("\"exploration_rate\""), std::string::npos) << stats;
    EXPECT_EQ(stats.find("\"exploration_rate\": 0.0,") != std::string::npos, std::string(gate) == "never")
        << gate << ": " << stats;
  }
}

TEST(ExploreCli, BadExplorationOptionsAreOneLineErrors) {
  const auto out = temp_dir("explore_cli_bad");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"--explore", "all", "--explore-steps", "0"}, "--explore-steps: 0: must be at least 1"},
      {{"--explore", "all", "--explore-steps", "-3"}, "--explore-steps: -3: must be at least 1"},
      {{"--explore", "learned"}, "--explore learned: needs an active agent's checkpoint"},
      {{"--explore", "entropy", "--thresholds", "0.4,zero"},
       "--thresholds: entry 2 \"zero\" is not a finite number"},
      {{"--explore", "entropy", "--thresholds", "0.4,0.5"},
       "--thresholds: no threshold for navigation step 2"},
      {{"--stats", (out / "s.json").string()}, "--stats: needs --explore"},
  };
  for (const auto& [extra, message] : cases) {
    const auto r = run_explore(out, extra);
    EXPECT_EQ(r.exit_code, 1) << message;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out / "results.json")) << message;
    EXPECT_FALSE(std::filesystem::exists(out / "s.json")) << message;
  }
}

}  // namespace
}  // namespace avln::test
#endif
