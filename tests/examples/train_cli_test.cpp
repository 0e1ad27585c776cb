// `avln train follower` and `avln run` on a small synthetic world: a run, its results, refusals.
#include <gtest/gtest.h>

#include <avln/synthetic/synthetic_world.hpp>
#include <filesystem>

#include "cli_runner.hpp"
#include "test_data.hpp"

#ifdef AVLN_TEST_POLICY_COMMANDS
namespace avln::test {
namespace {

std::filesystem::path small_world() {
  static const auto dir = [] {
    auto d = temp_dir("train_cli_world");
    graph::SyntheticWorld::generate({.seed = 4,
                                     .houses = 3,
                                     .unseen_houses = 1,
                                     .train_paths_per_house = 4,
                                     .val_seen_paths_per_house = 1,
                                     .val_unseen_paths_per_house = 2,
                                     .test_paths_per_house = 1})
        .write(d);
    return d;
  }();
  return dir;
}

std::vector<std::string> train_args(const std::filesystem::path& out, const std::string& seed) {
  const auto w = small_world();
  return {"train",
          "follower",
          "--data",
          w.string(),
          "--train",
          (w / "R2R" / "R2R_train.json").string(),
          "--val",
          (w / "R2R" / "R2R_val_unseen.json").string(),
          "--out",
          out.string(),
          "--iters",
          "2",
          "--val-every",
          "2",
          "--batch",
          "4",
          "--hidden",
          "16",
          "--embedding",
          "8",
          "--min-count",
          "1",
          "--object-min-count",
          "1",
          "--seed",
          seed,
          "--feedback",
          "teacher"};
}

TEST(TrainCli, TrainsThenRunsTheBestCheckpoint) {
  const auto out = temp_dir("train_cli_run");
  const auto t = run_cli(train_args(out / "run", "1"));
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
}

TEST(TrainCli, AFolderHoldingAnotherRunIsRefused) {
  const auto out = temp_dir("train_cli_other") / "run";
  ASSERT_EQ(run_cli(train_args(out, "1")).exit_code, 0);
  const auto r = run_cli(train_args(out, "2"));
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

}  // namespace
}  // namespace avln::test
#endif
