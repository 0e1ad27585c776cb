// `avln run --shard I/N` and `avln baseline --shard I/N` (examples/avln/shard.hpp), and `avln eval` of the
// shards' results files together: the shards' union is the unsharded results file, each episode once
// and in file order, for the follower, the active agent, beam search and the random agent; scored
// together the shards give the unsharded scores byte for byte; every refusal is one line and exit 1.
#include <gtest/gtest.h>

#include <algorithm>
#include <avln/evaluation/results.hpp>
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/io.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "small_active.hpp"
#include "small_follower.hpp"
#include "small_world.hpp"
#include "test_data.hpp"

namespace avln::test {
namespace {

namespace fs = std::filesystem;

// The small world's train split: 8 paths of 3 instructions, so 3 shards of 3, 3 and 2 paths.
fs::path episodes_file() { return small_world() / "R2R" / "R2R_train.json"; }

std::vector<std::string> shard_files(const fs::path& dir, int n) {
  std::vector<std::string> files;
  for (int i = 1; i <= n; ++i) files.push_back((dir / ("shard-" + std::to_string(i) + ".json")).string());
  return files;
}

// The shards' entries in shard order, each episode once, are the unsharded file's, trajectories included.
void expect_union_is(const std::vector<std::string>& shards, const fs::path& unsharded) {
  std::vector<graph::EpisodeResult> joined;
  for (const auto& s : shards) {
    const auto part = evaluation::read_results(s);
    EXPECT_FALSE(part.empty()) << s;
    joined.insert(joined.end(), part.begin(), part.end());
  }
  const auto whole = evaluation::read_results(unsharded);
  ASSERT_EQ(joined.size(), whole.size());
  for (std::size_t i = 0; i < whole.size(); ++i) {
    EXPECT_EQ(joined[i].instr_id, whole[i].instr_id) << i;
    EXPECT_EQ(joined[i].trajectory, whole[i].trajectory) << whole[i].instr_id;
  }
}

std::vector<std::string> eval_args(const fs::path& world, const fs::path& episodes,
                                   const std::vector<std::string>& results, const fs::path& per_item) {
  std::vector<std::string> args{"eval", "--json", "--per-item", per_item.string()};
  args.insert(args.end(), results.begin(), results.end());
  args.insert(args.end(),
              {"--connectivity", (world / "connectivity").string(), "--episodes", episodes.string()});
  return args;
}

// `avln eval` of the shards together (given in reverse order) prints the unsharded file's summary and
// writes its per-item file, byte for byte.
void expect_eval_together_equals(const fs::path& world, const fs::path& episodes,
                                 std::vector<std::string> shards, const fs::path& unsharded,
                                 const fs::path& dir) {
  const auto whole = run_cli(eval_args(world, episodes, {unsharded.string()}, dir / "per_item_whole.json"));
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  std::reverse(shards.begin(), shards.end());
  const auto together = run_cli(eval_args(world, episodes, shards, dir / "per_item_shards.json"));
  ASSERT_EQ(together.exit_code, 0) << together.err;
  EXPECT_EQ(together.out, whole.out);
  // Warnings (ignored ids) name the files scored.
  std::string joined;
  for (const auto& s : shards) joined += (joined.empty() ? "" : " + ") + s;
  std::string expected_err = whole.err;
  for (std::size_t at = 0; (at = expected_err.find(unsharded.string(), at)) != std::string::npos;
       at += joined.size())
    expected_err.replace(at, unsharded.string().size(), joined);
  EXPECT_EQ(together.err, expected_err);
  EXPECT_EQ(graph::read_text_file(dir / "per_item_shards.json"),
            graph::read_text_file(dir / "per_item_whole.json"));
}

// A refused command: exit 1, the one line `message` (its end), nothing written to `out`.
void expect_refused(const std::vector<std::string>& args, const std::string& message, const fs::path& out) {
  const auto r = run_cli(args);
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_TRUE(r.err.starts_with("avln: error: ")) << r.err;
  EXPECT_TRUE(r.err.ends_with(message + "\n")) << r.err << "(expected: " << message << ")";
  EXPECT_FALSE(fs::exists(out)) << out;
}

std::vector<std::string> baseline_args(const fs::path& world, const fs::path& episodes, const fs::path& out,
                                       const std::string& shard = "") {
  std::vector<std::string> args{"baseline",
                                "--agent",
                                "random",
                                "--seed",
                                "3",
                                "--connectivity",
                                (world / "connectivity").string(),
                                "--episodes",
                                episodes.string(),
                                "--out",
                                out.string()};
  if (!shard.empty()) {
    args.push_back("--shard");
    args.push_back(shard);
  }
  return args;
}

// Runs the unsharded command and its 3 shards into `dir`; `command(out, shard)` gives each command line.
template <class Command>
std::vector<std::string> run_sharded(const fs::path& dir, int n, Command command) {
  const auto whole = run_cli(command(dir / "whole.json", ""));
  EXPECT_EQ(whole.exit_code, 0) << whole.err;
  const auto files = shard_files(dir, n);
  for (int i = 1; i <= n; ++i) {
    const std::string shard = std::to_string(i) + "/" + std::to_string(n);
    const auto r = run_cli(command(files[i - 1], shard));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("shard " + shard + ": paths "), std::string::npos) << r.out;
  }
  return files;
}

TEST(ShardCli, RandomAgentShardsAreTheUnshardedRun) {
  const auto dir = temp_dir("shard_cli_baseline");
  const auto w = small_world();
  const auto files = run_sharded(dir, 3, [&](const fs::path& out, const std::string& shard) {
    return baseline_args(w, episodes_file(), out, shard);
  });
  // Contiguous blocks of paths in file order, the larger first: 3, 3 and 2 paths of 3 instructions.
  EXPECT_EQ(evaluation::read_results(files[0]).size(), 9u);
  EXPECT_EQ(evaluation::read_results(files[1]).size(), 9u);
  EXPECT_EQ(evaluation::read_results(files[2]).size(), 6u);
  expect_union_is(files, dir / "whole.json");
  expect_eval_together_equals(w, episodes_file(), files, dir / "whole.json", dir);
  // One shard of one is the whole run.
  const auto one = run_cli(baseline_args(w, episodes_file(), dir / "one.json", "1/1"));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(graph::read_text_file(dir / "one.json"), graph::read_text_file(dir / "whole.json"));
}

TEST(ShardCli, BadShardValuesAreOneLineErrors) {
  const auto dir = temp_dir("shard_cli_bad");
  const auto w = small_world();
  const auto out = dir / "out.json";
  auto refused = [&](const std::string& shard, const std::string& message) {
    SCOPED_TRACE(shard);
    expect_refused(baseline_args(w, episodes_file(), out, shard), message, out);
  };
  const std::string form = ": expected I/N, shard I of N counted from 1 (e.g. 1/4 .. 4/4)";
  refused("0/0", "--shard: '0/0': N must be at least 1");
  refused("3/2", "--shard: '3/2': I must be in 1..2 (shards count from 1)");
  refused("0/3", "--shard: '0/3': I must be in 1..3 (shards count from 1)");
  for (const std::string bad : {"-1/2", "a/b", "1/", "/2", "2", "1/2/3", "+1/2", "1.5/2", " 1/2"})
    refused(bad, "--shard: '" + bad + "'" + form);
  refused("99999999999999999999/2", "--shard: '99999999999999999999/2'" + form);
  // More shards than paths would leave one empty.
  refused("9/9", episodes_file().string() + ": --shard 9/9: 9 shards of 8 paths: a shard would be empty");
  EXPECT_EQ(run_cli(baseline_args(w, episodes_file(), out, "8/8")).exit_code, 0);
  EXPECT_EQ(evaluation::read_results(out).size(), 3u);  // the last path
}

// Errors of `avln eval` with several results files.
TEST(ShardCli, EvalOfSeveralFilesRefusesOverlapsAndGaps) {
  const auto dir = temp_dir("shard_cli_eval");
  const auto w = small_world();
  const auto files = run_sharded(dir, 3, [&](const fs::path& out, const std::string& shard) {
    return baseline_args(w, episodes_file(), out, shard);
  });
  const auto per_item = dir / "per_item.json";
  const auto first_id = evaluation::read_results(files[0]).front().instr_id;
  const auto second_id = evaluation::read_results(files[1]).front().instr_id;
  // The same instr_id in two files names both.
  expect_refused(eval_args(w, episodes_file(), {files[0], files[1], (dir / "whole.json").string()}, per_item),
                 (dir / "whole.json").string() + ": instr_id " + first_id + ": also in " + files[0] +
                     " (each episode belongs in one results file)",
                 per_item);
  // A file that does not parse: the reader's error.
  const auto bad = write_file(dir / "bad.json", "[{\"instr_id\": ");
  {
    const auto r = run_cli(eval_args(w, episodes_file(), {files[0], bad.string()}, per_item));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_TRUE(r.err.starts_with("avln: error: " + bad.string() + ": not valid JSON")) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  // A missing shard: the evaluator's rule for missing ids, naming the files scored together.
  {
    const auto r = run_cli(eval_args(w, episodes_file(), {files[0], files[2]}, per_item));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_TRUE(r.err.starts_with("avln: error: " + files[0] + " + " + files[2] + ": instr_id " + second_id +
                                  ": missing 9 of 24 expected instr_ids (mp rules)"))
        << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(per_item));
  }
  // A bad trajectory names its own file.
  auto broken = evaluation::read_results(files[2]);
  broken.back().trajectory.front().viewpoint = "nowhere";
  evaluation::write_results(dir / "broken.json", broken);
  {
    const auto r = run_cli(
        eval_args(w, episodes_file(), {files[0], files[1], (dir / "broken.json").string()}, per_item));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_TRUE(r.err.starts_with("avln: error: " + (dir / "broken.json").string() + ": instr_id " +
                                  broken.back().instr_id + ": "))
        << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  // The files after "--" (the greedy --episodes list cannot swallow them), and the table's header.
  std::vector<std::string> args{"eval",       "--connectivity",         (w / "connectivity").string(),
                                "--episodes", episodes_file().string(), "--"};
  args.insert(args.end(), files.begin(), files.end());
  const auto r = run_cli(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.starts_with(files[0] + " + " + files[1] + " + " + files[2] + ": 24 episodes scored"))
      << r.out;
}

// Real data: the random agent's 4 shards of val_seen are its unsharded run, and evaluated together
// they score as it does.
TEST(ShardCli, RealValSeenShardsScoreAsTheUnshardedRun) {
  AVLN_REQUIRE_DATA();
  const auto dir = temp_dir("shard_cli_real");
  const auto data = data_dir();
  const auto val_seen = data / "R2R" / "R2R_val_seen.json";
  const auto files = run_sharded(dir, 4, [&](const fs::path& out, const std::string& shard) {
    return baseline_args(data, val_seen, out, shard);
  });
  expect_union_is(files, dir / "whole.json");
  expect_eval_together_equals(data, val_seen, files, dir / "whole.json", dir);
}

#ifdef AVLN_TEST_POLICY_COMMANDS
std::vector<std::string> run_args(const fs::path& checkpoint, const fs::path& out, const std::string& shard,
                                  std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"run",
                                "--checkpoint",
                                checkpoint.string(),
                                "--data",
                                small_world().string(),
                                "--episodes",
                                episodes_file().string(),
                                "--out",
                                out.string(),
                                "--batch",
                                "4"};
  if (!shard.empty()) {
    args.push_back("--shard");
    args.push_back(shard);
  }
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

void expect_run_shards_are_the_unsharded_run(const std::string& name, const fs::path& checkpoint,
                                             const std::vector<std::string>& extra) {
  const auto dir = temp_dir(name);
  const auto files = run_sharded(dir, 3, [&](const fs::path& out, const std::string& shard) {
    return run_args(checkpoint, out, shard, extra);
  });
  expect_union_is(files, dir / "whole.json");
  expect_eval_together_equals(small_world(), episodes_file(), files, dir / "whole.json", dir);
}

TEST(ShardCli, FollowerShardsAreTheUnshardedRun) {
  expect_run_shards_are_the_unsharded_run("shard_cli_follower", small_follower_checkpoint(), {});
}

TEST(ShardCli, FollowerBeamSearchShardsAreTheUnshardedRun) {
  expect_run_shards_are_the_unsharded_run("shard_cli_beam", small_follower_checkpoint(), {"--beam", "2"});
}

TEST(ShardCli, ActiveAgentShardsAreTheUnshardedRun) {
  const auto dir = temp_dir("shard_cli_active_train");
  const auto trained = run_cli(with_option(small_active_args(dir / "run", "1"), "--max-steps", "4"));
  ASSERT_EQ(trained.exit_code, 0) << trained.err;
  const auto active = dir / "run" / "steps-1" / "best.pt";
  expect_run_shards_are_the_unsharded_run("shard_cli_active", active, {"--explore-steps", "1"});
  expect_run_shards_are_the_unsharded_run("shard_cli_active_beam", active,
                                          {"--beam", "2", "--explore-steps", "1"});
}

TEST(ShardCli, RunRefusesBadShardsAndStats) {
  const auto dir = temp_dir("shard_cli_run_bad");
  const auto out = dir / "out.json";
  const auto& checkpoint = small_follower_checkpoint();
  expect_refused(run_args(checkpoint, out, "3/2"), "--shard: '3/2': I must be in 1..2 (shards count from 1)",
                 out);
  expect_refused(run_args(checkpoint, out, "a/b"),
                 "--shard: 'a/b': expected I/N, shard I of N counted from 1 (e.g. 1/4 .. 4/4)", out);
  expect_refused(run_args(checkpoint, out, "9/9"),
                 episodes_file().string() + ": --shard 9/9: 9 shards of 8 paths: a shard would be empty",
                 out);
  expect_refused(
      run_args(checkpoint, out, "1/2", {"--explore", "all", "--stats", (dir / "stats.json").string()}),
      "--stats: the exploration statistics are the whole episode list's; run without --shard", out);
  EXPECT_FALSE(fs::exists(dir / "stats.json"));
}
#endif

}  // namespace
}  // namespace avln::test
