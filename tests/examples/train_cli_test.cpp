// `avln train follower` and `avln run` on a small synthetic world: a run, its results, refusals.
#include <gtest/gtest.h>

#include <algorithm>
#include <avln/graph/io.hpp>
#include <avln/synthetic/synthetic_world.hpp>
#include <filesystem>

#include "cli_runner.hpp"
#include "small_follower.hpp"
#include "small_world.hpp"
#include "test_data.hpp"

#ifdef AVLN_TEST_POLICY_COMMANDS
namespace avln::test {
namespace {

TEST(TrainCli, TrainsThenRunsTheBestCheckpoint) {
  const auto out = temp_dir("train_cli_run");
  const auto t = run_cli(small_follower_args(out / "run", "1"));
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("iter 2/2"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("R2R_val_unseen SR"), std::string::npos) << t.out;
  const auto w = small_world();
  const auto r =
      run_cli({"run", "--checkpoint", (out / "run" / "best.pt").string(), "--data", w.string(), "--episodes",
               (w / "R2R" / "R2R_val_unseen.json").string(), "--out", (out / "results.json").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(out / "results.json"));
  EXPECT_NE(r.out.find("SR "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(mp rules, 6 scored)"), std::string::npos) << r.out;
}

TEST(TrainCli, RunScoresOneInstructionPerPathUnderEnvDropRules) {
  const auto w = small_world(1);
  const auto out = temp_dir("train_cli_one_instruction");
  // Training validates under the rules the validation file fits (--variant auto, the default) ...
  ASSERT_EQ(run_cli(small_follower_args(out / "run", "1", w)).exit_code, 0);
  // ... and refuses MP's rules for it before training.
  auto mp_args = small_follower_args(out / "mp-run", "1", w);
  mp_args.insert(mp_args.end(), {"--variant", "mp"});
  const auto mp_train = run_cli(mp_args);
  EXPECT_EQ(mp_train.exit_code, 1);
  EXPECT_NE(mp_train.err.find(": 1 instruction(s), but MP's rules score ids _0.._2 of every path"),
            std::string::npos)
      << mp_train.err;
  EXPECT_FALSE(std::filesystem::exists(out / "mp-run" / "checkpoint.pt"));
  const auto episodes = (w / "R2R" / "R2R_val_unseen.json").string();
  const auto run = [&](const std::filesystem::path& results, const std::string& variant) {
    return run_cli({"run", "--checkpoint", (out / "run" / "best.pt").string(), "--data", w.string(),
                    "--episodes", episodes, "--out", results.string(), "--variant", variant});
  };
  const auto r = run(out / "auto.json", "auto");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("(envdrop rules, 2 scored)"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(out / "auto.json"));
  // MP's rules asked for explicitly: refused before the run, nothing written.
  const auto mp = run(out / "mp.json", "mp");
  EXPECT_EQ(mp.exit_code, 1);
  EXPECT_EQ(mp.err.rfind("avln: error: " + episodes + ": path_id ", 0), 0u) << mp.err;
  EXPECT_NE(mp.err.find(": 1 instruction(s), but MP's rules score ids _0.._2 of every path"),
            std::string::npos)
      << mp.err;
  EXPECT_EQ(std::count(mp.err.begin(), mp.err.end(), '\n'), 1);
  EXPECT_FALSE(std::filesystem::exists(out / "mp.json"));
}

TEST(TrainCli, QuietTrainsWithoutPrinting) {
  const auto out = temp_dir("train_cli_quiet");
  auto args = small_follower_args(out / "run", "1");
  args.push_back("--quiet");
  const auto t = run_cli(args);
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_EQ(t.out, "");
  EXPECT_EQ(t.err, "");
  EXPECT_TRUE(std::filesystem::exists(out / "run" / "best.pt"));
  EXPECT_TRUE(std::filesystem::exists(out / "run" / "log.jsonl"));  // the log is written all the same
}

TEST(TrainCli, AFolderHoldingAnotherRunIsRefused) {
  const auto out = temp_dir("train_cli_other") / "run";
  ASSERT_EQ(run_cli(small_follower_args(out, "1")).exit_code, 0);
  const auto r = run_cli(small_follower_args(out, "2"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("avln: error: " + out.string() + ": run.json: the folder holds another run"),
            std::string::npos)
      << r.err;
}

TEST(TrainCli, CorruptCheckpointIsOneLineError) {
  const auto out = temp_dir("train_cli_corrupt");
  const auto bad = write_file(out / "bad.pt", "garbage");
  const auto w = small_world();
  const auto r = run_cli({"run", "--checkpoint", bad.string(), "--data", w.string(), "--episodes",
                          (w / "R2R" / "R2R_val_unseen.json").string(), "--out", (out / "r.json").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("avln: error: " + bad.string() + ": not a readable avln checkpoint"),
            std::string::npos)
      << r.err;
}

TEST(TrainCli, InitStartsFromAFollowerAndChecksItsObservations) {
  const auto out = temp_dir("train_cli_init");
  ASSERT_EQ(run_cli(small_follower_args(out / "first", "1")).exit_code, 0);
  const auto init = (out / "first" / "checkpoint.pt").string();
  auto args = small_follower_args(out / "second", "2");
  args.insert(args.end(), {"--init", init});
  const auto r = run_cli(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("iter 2/2"), std::string::npos) << r.out;
  // The same follower under another object vocabulary cut-off: refused, nothing written.
  auto other = small_follower_args(out / "third", "2");
  *(std::find(other.begin(), other.end(), "--object-min-count") + 1) = "3";
  other.insert(other.end(), {"--init", init});
  const auto bad = run_cli(other);
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("avln: error: " + init + ": observations: the follower was trained on"),
            std::string::npos)
      << bad.err;
  EXPECT_FALSE(std::filesystem::exists(out / "third" / "run.json"));
}

// The observation options of issue "agent quality": tied words, graph features and environmental
// dropout train, are stored in the checkpoint, and `avln run` rebuilds those observations from it.
TEST(TrainCli, ObservationOptionsTrainAndRunFromTheCheckpoint) {
  const auto out = temp_dir("train_cli_options");
  auto args = small_follower_args(out / "run", "1");
  args.insert(args.end(), {"--view-encoding", "tied_words", "--graph-features", "--env-dropout", "0.3"});
  const auto t = run_cli(args);
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("as tied_words + 128 angle + 4 graph"), std::string::npos) << t.out;
  const auto run_json = graph::read_text_file(out / "run" / "run.json");
  EXPECT_NE(run_json.find("\"environment_dropout\": 0.3"), std::string::npos) << run_json;
  const auto w = small_world();
  const auto r =
      run_cli({"run", "--checkpoint", (out / "run" / "best.pt").string(), "--data", w.string(), "--episodes",
               (w / "R2R" / "R2R_val_unseen.json").string(), "--out", (out / "results.json").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("(mp rules, 6 scored)"), std::string::npos) << r.out;
  // Exploring with the follower's own look-ahead observes the explored viewpoints the same way.
  const auto a = run_cli({"run", "--checkpoint", (out / "run" / "best.pt").string(), "--data", w.string(),
                          "--episodes", (w / "R2R" / "R2R_val_unseen.json").string(), "--out",
                          (out / "explored.json").string(), "--explore", "all"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  // Out-of-range dropout and an unknown encoding are refused before anything is written.
  for (const auto& [flag, value] : {std::pair{"--env-dropout", "1.5"}, {"--view-encoding", "glove"}}) {
    auto bad = small_follower_args(out / "bad", "1");
    bad.insert(bad.end(), {flag, value});
    const auto b = run_cli(bad);
    EXPECT_NE(b.exit_code, 0) << flag;
    EXPECT_NE(b.err.find(flag), std::string::npos) << b.err;
    EXPECT_FALSE(std::filesystem::exists(out / "bad" / "run.json"));
  }
}

}  // namespace
}  // namespace avln::test
#endif
