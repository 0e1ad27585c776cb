// Same seed, same bytes: every command that draws randomness, run twice (synth, baseline random,
// routes sample, train follower, demo, run with sampling-free inference on 1 and 2 threads).
#include <gtest/gtest.h>

#include <avln/graph/io.hpp>
#include <filesystem>

#include "cli_runner.hpp"
#include "small_follower.hpp"
#include "small_world.hpp"
#include "test_data.hpp"

namespace avln::test {
namespace {

namespace fs = std::filesystem;

std::string bytes(const fs::path& file) { return graph::read_text_file(file); }

// Every file under `a` has the same bytes under `b`, and the other way round.
void expect_same_tree(const fs::path& a, const fs::path& b) {
  std::size_t files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(a)) {
    if (!entry.is_regular_file()) continue;
    const auto other = b / fs::relative(entry.path(), a);
    ASSERT_TRUE(fs::exists(other)) << other;
    EXPECT_TRUE(bytes(entry.path()) == bytes(other)) << entry.path();
    ++files;
  }
  for (const auto& entry : fs::recursive_directory_iterator(b)) {
    if (entry.is_regular_file()) {
      EXPECT_TRUE(fs::exists(a / fs::relative(entry.path(), b))) << entry.path();
    }
  }
  EXPECT_GT(files, 0u);
}

TEST(Reproducibility, SynthTwiceGivesTheSameWorld) {
  const auto dir = temp_dir("repro_synth");
  for (const char* name : {"a", "b"})
    ASSERT_EQ(
        run_cli({"synth", "--out", (dir / name).string(), "--seed", "6", "--houses", "3", "--unseen", "1"})
            .exit_code,
        0);
  expect_same_tree(dir / "a", dir / "b");
}

TEST(Reproducibility, RandomBaselineAndRoutesTwiceGiveTheSameFiles) {
  const auto dir = temp_dir("repro_random");
  const auto w = small_world();
  for (const char* name : {"a", "b"}) {
    ASSERT_EQ(
        run_cli({"baseline", "--agent", "random", "--seed", "5", "--connectivity",
                 (w / "connectivity").string(), "--episodes", (w / "R2R" / "R2R_val_seen.json").string(),
                 "--out", (dir / (std::string(name) + "-random.json")).string()})
            .exit_code,
        0);
    ASSERT_EQ(
        run_cli({"routes", "sample", "--connectivity", (w / "connectivity").string(), "--count", "50",
                 "--seed", "8", "--out", (dir / (std::string(name) + "-routes.json")).string(), "--quiet"})
            .exit_code,
        0);
  }
  EXPECT_TRUE(bytes(dir / "a-random.json") == bytes(dir / "b-random.json"));
  EXPECT_TRUE(bytes(dir / "a-routes.json") == bytes(dir / "b-routes.json"));
  // Another seed, another walk (so the comparison above could fail).
  ASSERT_EQ(run_cli({"baseline", "--agent", "random", "--seed", "6", "--connectivity",
                     (w / "connectivity").string(), "--episodes", (w / "R2R" / "R2R_val_seen.json").string(),
                     "--out", (dir / "c-random.json").string()})
                .exit_code,
            0);
  EXPECT_FALSE(bytes(dir / "a-random.json") == bytes(dir / "c-random.json"));
}

#ifdef AVLN_TEST_POLICY_COMMANDS
// Training twice with one seed gives the same checkpoint bytes (the model, and the optimizer state in
// parameter order); inference gives the same results on 1 and 2 threads. Not claimed yet: training on
// 2 threads against 1 (libtorch's parallel reductions change the last float bits).
TEST(Reproducibility, TrainTwiceAndRunOnOneOrTwoThreads) {
  const auto dir = temp_dir("repro_train");
  for (const char* name : {"a", "b"}) {
    auto args = small_follower_args(dir / name, "3");
    args.push_back("--quiet");
    ASSERT_EQ(run_cli(args).exit_code, 0);
  }
  EXPECT_TRUE(bytes(dir / "a" / "best.pt") == bytes(dir / "b" / "best.pt"));
  EXPECT_TRUE(bytes(dir / "a" / "checkpoint.pt") == bytes(dir / "b" / "checkpoint.pt"));
  const auto w = small_world();
  for (const char* threads : {"1", "2"}) {
    const auto r = run_cli({"run", "--checkpoint", (dir / "a" / "best.pt").string(), "--data", w.string(),
                            "--episodes", (w / "R2R" / "R2R_val_unseen.json").string(), "--out",
                            (dir / (std::string("run-") + threads + ".json")).string(), "--threads", threads,
                            "--batch", "2"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_TRUE(bytes(dir / "run-1.json") == bytes(dir / "run-2.json"));
}

// The demo twice: the same world, results and follower (run.json names its own folder and the log
// holds timings, so those two are left out). `avln speak` twice: SpeakerCli.
TEST(Reproducibility, DemoTwiceGivesTheSameWorldResultsAndFollower) {
  const auto dir = temp_dir("repro_demo");
  for (const char* name : {"a", "b"})
    ASSERT_EQ(run_cli({"demo", "--out", (dir / name).string(), "--follower-iterations", "12"}).exit_code, 0);
  expect_same_tree(dir / "a" / "world", dir / "b" / "world");
  expect_same_tree(dir / "a" / "results", dir / "b" / "results");
  for (const char* file : {"checkpoint.pt", "best.pt", "best.json"})
    EXPECT_TRUE(bytes(dir / "a" / "follower" / file) == bytes(dir / "b" / "follower" / file)) << file;
}
#endif

}  // namespace
}  // namespace avln::test
