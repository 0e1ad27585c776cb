// `avln train active` on a small synthetic world: a two-stage curriculum from a trained follower, its
// stage folders and logs, and the one-line refusals (curriculum, checkpoint kind, observations).
#include <gtest/gtest.h>

#include <algorithm>
#include <avln/graph/io.hpp>
#include <filesystem>

#include "cli_runner.hpp"
#include "small_active.hpp"
#include "small_follower.hpp"
#include "small_world.hpp"
#include "test_data.hpp"

#ifdef AVLN_TEST_POLICY_COMMANDS
namespace avln::test {
namespace {

std::filesystem::path follower() { return small_follower_checkpoint(); }

std::vector<std::string> active_args(const std::filesystem::path& out, const std::string& curriculum,
                                     const std::filesystem::path& from = follower()) {
  return small_active_args(out, curriculum, from);
}

TEST(TrainActiveCli, RunsACurriculumStageAfterStageFromTheBestCheckpoint) {
  const auto out = temp_dir("train_active_cli_run") / "run";
  const auto r = run_cli(active_args(out, "1,2"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("curriculum stage S=2 in " + (out / "steps-2").string() + ", from " +
                       (out / "steps-1" / "best.pt").string()),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("exp il "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("done: stage S=2, 2 iterations"), std::string::npos) << r.out;
  for (const char* stage : {"steps-1", "steps-2"}) {
    EXPECT_TRUE(std::filesystem::exists(out / stage / "best.pt")) << stage;
    const auto log = graph::read_text_file(out / stage / "log.jsonl");
    EXPECT_NE(log.find("\"exploration_imitation\": "), std::string::npos) << log;
    EXPECT_NE(log.find("\"R2R_val_unseen\": {\"success_rate\""), std::string::npos) << log;
  }
  // Resuming a finished curriculum trains nothing more.
  auto again = active_args(out, "1,2");
  again.push_back("--resume");
  const auto resumed = run_cli(again);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.out.find("resumed " + (out / "steps-2").string() + " at iteration 2"), std::string::npos)
      << resumed.out;
}

TEST(TrainActiveCli, FineTunesAnActiveAgentFromItsCheckpoint) {
  const auto dir = temp_dir("train_active_cli_init");
  ASSERT_EQ(run_cli(active_args(dir / "first", "1")).exit_code, 0);
  const auto agent = (dir / "first" / "steps-1" / "best.pt").string();
  auto tune = active_args(dir / "tuned", "2");
  tune.insert(tune.end(), {"--init", agent});
  const auto r = run_cli(tune);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("from the given agent"), std::string::npos) << r.out;
  EXPECT_NE(graph::read_text_file(dir / "tuned" / "steps-2" / "run.json").find("\"init\": "),
            std::string::npos);
  // An active agent whose follower is of another size than --follower's is refused, naming the checkpoint.
  const auto other = dir / "other";
  auto smaller = small_follower_args(other, "2");
  *(std::find(smaller.begin(), smaller.end(), "--hidden") + 1) = "8";
  ASSERT_EQ(run_cli(smaller).exit_code, 0);
  auto mismatch = active_args(dir / "mismatch", "2", other / "checkpoint.pt");
  mismatch.insert(mismatch.end(), {"--init", agent});
  const auto m = run_cli(mismatch);
  EXPECT_EQ(m.exit_code, 1);
  EXPECT_NE(m.err.find(agent + ": --init: its follower is not the one of --follower"), std::string::npos)
      << m.err;
}

TEST(TrainActiveCli, ACurriculumThatDoesNotIncreaseIsOneLineErrorAndTouchesNothing) {
  const auto out = temp_dir("train_active_cli_bad") / "run";
  for (const auto& [curriculum, message] : std::vector<std::pair<std::string, std::string>>{
           {"2,1", "curriculum: 2,1: lengths must increase"},
           {"0,1", "curriculum: 0,1: exploration lengths must be at least 1"},
           {"1,x", "'1,x': entry 'x' is not an integer"}}) {
    const auto r = run_cli(active_args(out, curriculum));
    EXPECT_EQ(r.exit_code, 1) << curriculum;
    EXPECT_EQ(r.err.rfind("avln: error: --curriculum: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(TrainActiveCli, AnActiveCheckpointIsNotAFollower) {
  const auto dir = temp_dir("train_active_cli_kind");
  ASSERT_EQ(run_cli(active_args(dir / "run", "1")).exit_code, 0);
  const auto active = dir / "run" / "steps-1" / "best.pt";
  const auto r = run_cli(active_args(dir / "again", "1", active));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "avln: error: " + active.string() +
                       ": avln/kind: an active checkpoint, expected a follower checkpoint\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "again"));
}

TEST(TrainActiveCli, AFollowerTrainedOnOtherObservationsIsOneLineError) {
  const auto out = temp_dir("train_active_cli_spec") / "run";
  auto args = active_args(out, "1");
  const auto at = std::find(args.begin(), args.end(), "--object-min-count");
  ASSERT_NE(at, args.end());
  *(at + 1) = "4";
  const auto r = run_cli(args);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(
      r.err.rfind("avln: error: " + follower().string() + ": observations: the follower was trained on ", 0),
      0u)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace avln::test
#endif
