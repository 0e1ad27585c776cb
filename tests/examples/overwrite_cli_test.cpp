// One rule for every command's output: an existing file (or non-empty folder) is refused with a
// one-line error naming it, exit 1 and the output untouched; --overwrite replaces it.
#include <gtest/gtest.h>

#include <avln/graph/data/dataset.hpp>
#include <avln/graph/features/feature_tsv.hpp>
#include <avln/graph/io.hpp>
#include <filesystem>

#include "cli_runner.hpp"
#include "small_follower.hpp"
#include "small_world.hpp"
#include "test_data.hpp"

namespace avln::test {
namespace {

namespace fs = std::filesystem;

// Runs `args` once (it must succeed and create `output`), then again: refused, one line naming
// `output`, and `output` unchanged (a marker file written into it stays); then with --overwrite.
void expect_overwrite_rule(std::vector<std::string> args, const fs::path& output) {
  SCOPED_TRACE(args[0] + " " + args[1]);
  const auto first = run_cli(args);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  ASSERT_TRUE(fs::exists(output));
  const fs::path marker = fs::is_directory(output) ? output / "marker.txt" : output;
  write_file(marker, "kept");
  const auto again = run_cli(args);
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.err.find("avln: error: " + output.string() + ": "), std::string::npos) << again.err;
  EXPECT_NE(again.err.find("exists (use --overwrite to replace it)"), std::string::npos) << again.err;
  EXPECT_EQ(std::count(again.err.begin(), again.err.end(), '\n'), 1) << again.err;
  EXPECT_EQ(graph::read_text_file(marker), "kept");
  args.push_back("--overwrite");
  const auto replaced = run_cli(args);
  ASSERT_EQ(replaced.exit_code, 0) << replaced.err;
  if (!fs::is_directory(output)) {
    EXPECT_NE(graph::read_text_file(output), "kept");
  }
}

TEST(OverwriteCli, EveryCommandRefusesAnExistingOutputWithoutOverwrite) {
  const auto dir = temp_dir("overwrite_cli");
  const auto w = small_world();
  const auto connectivity = (w / "connectivity").string();
  const auto val_seen = (w / "R2R" / "R2R_val_seen.json").string();
  const auto results = dir / "random.json";
  expect_overwrite_rule({"baseline", "--agent", "random", "--connectivity", connectivity, "--episodes",
                         val_seen, "--out", results.string()},
                        results);
  expect_overwrite_rule({"routes", "sample", "--connectivity", connectivity, "--count", "20", "--out",
                         (dir / "routes.json").string(), "--quiet"},
                        dir / "routes.json");
  expect_overwrite_rule({"eval", "--connectivity", connectivity, "--episodes", val_seen, results.string(),
                         "--per-item", (dir / "per_item.json").string()},
                        dir / "per_item.json");
  const auto id = graph::Dataset::load(val_seen).episodes().front().instr_id;
  expect_overwrite_rule({"draw", "--connectivity", connectivity, "--episodes", val_seen, "--results",
                         results.string(), "--instr-id", id, "--out", (dir / "plan.svg").string()},
                        dir / "plan.svg");
  write_file(dir / "run" / "log.jsonl",
             "{\"iteration\": 10, \"imitation\": 1.0, \"a2c\": 0.0, \"loss\": 1.0, \"it_per_s\": 9.0, "
             "\"elapsed_s\": 1.0, \"val\": {\"seen\": {\"success_rate\": 0.2, \"spl\": 0.1}}}\n");
  expect_overwrite_rule(
      {"plot", (dir / "run" / "log.jsonl").string(), "--out", (dir / "curves.svg").string()},
      dir / "curves.svg");
  expect_overwrite_rule({"report", "--connectivity", connectivity, "--episodes", val_seen, results.string(),
                         "--out", (dir / "page").string(), "--quiet"},
                        dir / "page");
  expect_overwrite_rule({"synth", "--out", (dir / "world").string(), "--houses", "2", "--unseen", "1"},
                        dir / "world");
  const std::vector<float> features(36 * 4, 0.5f);
  const auto tsv = write_file(dir / "f.tsv", graph::format_feature_row("scanA", "v0", features));
  expect_overwrite_rule(
      {"observations", "cache", tsv.string(), (dir / "f.avlnfeat").string(), "--dim", "4", "--quiet"},
      dir / "f.avlnfeat");
}

TEST(OverwriteCli, AnEmptyFolderIsNotAnExistingOutput) {
  const auto dir = temp_dir("overwrite_cli_empty");
  fs::create_directories(dir / "world");
  const auto r = run_cli({"synth", "--out", (dir / "world").string(), "--houses", "2", "--unseen", "1"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

#ifdef AVLN_TEST_POLICY_COMMANDS
TEST(OverwriteCli, RunRefusesExistingResultsAndStats) {
  const auto dir = temp_dir("overwrite_cli_run");
  const auto w = small_world();
  const std::vector<std::string> base{
      "run",      "--checkpoint", small_follower_checkpoint().string(),        "--data",
      w.string(), "--episodes",   (w / "R2R" / "R2R_val_unseen.json").string()};
  auto args = base;
  args.insert(args.end(), {"--out", (dir / "results.json").string()});
  expect_overwrite_rule(args, dir / "results.json");
  // --stats is an output too: a new --out with an existing stats file is refused.
  write_file(dir / "stats.json", "old");
  auto stats = base;
  stats.insert(stats.end(), {"--out", (dir / "explored.json").string(), "--explore", "all", "--stats",
                             (dir / "stats.json").string()});
  const auto r = run_cli(stats);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find((dir / "stats.json").string() + ": --stats: exists"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "explored.json"));
}
#endif

}  // namespace
}  // namespace avln::test
