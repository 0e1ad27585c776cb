// Same seed, same bytes: every command that draws randomness, run twice (synth, baseline random,
// routes sample, train follower, speaker and active, speak --sample, demo); and every command with a
// --threads option (train follower, speaker and active, speak, speaker bleu, run) on 1 and 2 threads.
// Across threads plain --threads gives the same bytes at the sizes of these tests only: OpenBLAS's
// threaded matrix products (above 262,144 multiply-adds) round differently from its single-threaded
// ones; --reproducible-threads gives them at any size (docs/conventions.md 10.2).
#include <gtest/gtest.h>

#include <algorithm>
#include <avln/graph/io.hpp>
#include <cstdio>
#include <filesystem>
#include <functional>

#include "cli_runner.hpp"
#include "small_active.hpp"
#include "small_follower.hpp"
#include "small_speaker.hpp"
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
// parameter order); inference gives the same results on 1 and 2 threads.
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

// Both runs of `make(out, threads)` (into a/ and b/) give the same checkpoint bytes.
void expect_same_checkpoints(const fs::path& dir,
                             const std::function<std::vector<std::string>(const fs::path&)>& make,
                             const std::string& stage = "") {
  for (const char* name : {"a", "b"}) {
    auto args = make(dir / name);
    args.push_back("--quiet");
    const auto r = run_cli(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  for (const char* file : {"checkpoint.pt", "best.pt", "best.json"})
    EXPECT_TRUE(bytes(dir / "a" / stage / file) == bytes(dir / "b" / stage / file)) << dir << " " << file;
}

TEST(Reproducibility, SpeakerAndActiveTrainingTwiceGiveTheSameCheckpoints) {
  const auto dir = temp_dir("repro_train_models");
  expect_same_checkpoints(dir / "speaker", [](const fs::path& out) {
    auto args = small_speaker_args(out, "3", "3");
    args.insert(args.end(), {"--seed", "5"});
    return args;
  });
  expect_same_checkpoints(
      dir / "active",
      [](const fs::path& out) {
        auto args = with_option(small_active_args(out, "1"), "--iters", "3");
        args.insert(args.end(), {"--seed", "5", "--feedback", "mix"});
        return args;
      },
      "steps-1");
}

std::vector<std::string> speak_args(const fs::path& out, const std::string& seed,
                                    const std::string& threads) {
  const auto w = small_world();
  return {"speak",
          "--checkpoint",
          (small_speaker_run() / "best.pt").string(),
          "--data",
          w.string(),
          "--routes",
          (w / "R2R" / "R2R_train.json").string(),
          "--out",
          out.string(),
          "--sample",
          "--count",
          "2",
          "--seed",
          seed,
          "--threads",
          threads,
          "--quiet"};
}

TEST(Reproducibility, SampledSpeechTwiceGivesTheSameInstructions) {
  const auto dir = temp_dir("repro_speak");
  for (const char* name : {"a.json", "b.json"})
    ASSERT_EQ(run_cli(speak_args(dir / name, "3", "1")).exit_code, 0);
  EXPECT_TRUE(bytes(dir / "a.json") == bytes(dir / "b.json"));
  // Another seed, other words (so the comparison above could fail).
  ASSERT_EQ(run_cli(speak_args(dir / "c.json", "4", "1")).exit_code, 0);
  EXPECT_FALSE(bytes(dir / "a.json") == bytes(dir / "c.json"));
}

// Every command with --threads, on 1 and on 2 threads, at the sizes of the tests (hidden 16, batch 4):
// the same bytes. `run` on 1 and 2 threads: TrainTwiceAndRunOnOneOrTwoThreads.
TEST(Reproducibility, OneOrTwoThreadsGiveTheSameBytesAtTheTestSizes) {
  const auto dir = temp_dir("repro_threads");
  const auto w = small_world();
  auto threads = [](std::vector<std::string> args, const char* n) {
    args.insert(args.end(), {"--threads", n, "--quiet"});
    return args;
  };
  for (const char* n : {"1", "2"}) {
    const auto at = dir / n;
    ASSERT_EQ(
        run_cli(threads(with_option(with_option(small_follower_args(at / "follower", "3"), "--iters", "4"),
                                    "--feedback", "mix"),
                        n))
            .exit_code,
        0);
    ASSERT_EQ(run_cli(threads(small_speaker_args(at / "speaker", "3", "3"), n)).exit_code, 0);
    auto active = with_option(small_active_args(at / "active", "1"), "--iters", "3");
    active.insert(active.end(), {"--feedback", "mix"});
    ASSERT_EQ(run_cli(threads(active, n)).exit_code, 0);
    ASSERT_EQ(run_cli(speak_args(at / "spoken.json", "3", n)).exit_code, 0);
    auto greedy = speak_args(at / "greedy.json", "3", n);
    greedy.erase(std::find(greedy.begin(), greedy.end(), "--sample"),
                 std::find(greedy.begin(), greedy.end(), "--seed"));
    ASSERT_EQ(run_cli(greedy).exit_code, 0);
    const auto bleu = run_cli({"speaker", "bleu", "--checkpoint", (small_speaker_run() / "best.pt").string(),
                               "--data", w.string(), "--episodes", (w / "R2R" / "R2R_val_seen.json").string(),
                               "--json", "--threads", n});
    ASSERT_EQ(bleu.exit_code, 0) << bleu.err;
    write_file(at / "bleu.json", bleu.out);
  }
  for (const char* file :
       {"follower/checkpoint.pt", "follower/best.pt", "speaker/checkpoint.pt", "speaker/best.pt",
        "active/steps-1/checkpoint.pt", "active/steps-1/best.pt", "spoken.json", "greedy.json", "bleu.json"})
    EXPECT_TRUE(bytes(dir / "1" / file) == bytes(dir / "2" / file)) << file;
}

// Above the test sizes, --reproducible-threads on 2 threads gives the bytes of 1 thread: a follower of
// hidden 256 (its decoder's gate products, 1,024 x 4 x 256, are above OpenBLAS's one-thread limit)
// trained and run, a speaker of hidden 256 trained, and the active agent trained from that follower.
// Whether plain --threads 2 differs is printed, not asserted: it depends on the BLAS.
TEST(Reproducibility, ReproducibleThreadsGiveTheBytesOfOneThreadAtHidden256) {
  const auto dir = temp_dir("repro_threads_256");
  const auto w = small_world();
  const auto one = dir / "1";
  const auto on_threads = [](std::vector<std::string> args, const char* threads, bool reproducible) {
    args.insert(args.end(), {"--threads", threads});
    if (args.front() == "train") args.push_back("--quiet");
    if (reproducible) args.push_back("--reproducible-threads");
    return args;
  };
  const auto follower = [](const fs::path& at) {
    return with_option(with_option(small_follower_args(at / "follower", "5"), "--hidden", "256"), "--iters",
                       "3");
  };
  const auto speaker = [](const fs::path& at) {
    return with_option(small_speaker_args(at / "speaker", "3", "3"), "--hidden", "256");
  };
  const auto active = [&](const fs::path& at) {
    return with_option(small_active_args(at / "active", "1", one / "follower" / "best.pt"), "--iters", "2");
  };
  const auto inference = [&](const fs::path& at) {
    return std::vector<std::string>{"run",
                                    "--checkpoint",
                                    (one / "follower" / "best.pt").string(),
                                    "--data",
                                    w.string(),
                                    "--episodes",
                                    (w / "R2R" / "R2R_val_unseen.json").string(),
                                    "--out",
                                    (at / "run.json").string(),
                                    "--batch",
                                    "8"};
  };
  const std::vector<std::pair<std::string, bool>> setups{{"1", false}, {"2", true}, {"2", false}};
  for (const auto& [threads, reproducible] : setups) {
    const auto at = dir / (threads + (reproducible ? "-reproducible" : ""));
    for (const auto& args : {follower(at), speaker(at), active(at), inference(at)}) {
      const auto r = run_cli(on_threads(args, threads.c_str(), reproducible));
      ASSERT_EQ(r.exit_code, 0) << r.err;
    }
  }
  const auto two = dir / "2-reproducible";
  for (const char* file :
       {"follower/checkpoint.pt", "follower/best.pt", "follower/best.json", "speaker/checkpoint.pt",
        "speaker/best.pt", "active/steps-1/checkpoint.pt", "active/steps-1/best.pt", "run.json"})
    EXPECT_TRUE(bytes(one / file) == bytes(two / file)) << file;
  for (const char* file : {"follower/checkpoint.pt", "speaker/checkpoint.pt", "active/steps-1/checkpoint.pt"})
    std::printf("plain --threads 2 at hidden 256: %s %s the 1-thread one\n", file,
                bytes(one / file) == bytes(dir / "2" / file) ? "equals" : "differs from");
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
