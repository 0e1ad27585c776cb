// Training killed with kill -9 at seeded random moments and resumed each time ends with the same
// checkpoint, byte for byte, as an uninterrupted run: the follower's, the speaker's and the active
// agent's run folders (checkpoints written atomically, the log truncated to the checkpoint on resume).
#include <gtest/gtest.h>

#include <avln/graph/io.hpp>
#include <chrono>
#include <filesystem>
#include <random>

#include "cli_runner.hpp"
#include "small_active.hpp"
#include "small_follower.hpp"
#include "small_speaker.hpp"
#include "small_world.hpp"
#include "test_data.hpp"

#ifdef AVLN_TEST_POLICY_COMMANDS
namespace avln::test {
namespace {

// 40 iterations with a checkpoint every 4: room for kills between checkpoints.
std::vector<std::string> speaker_args(const std::filesystem::path& out) {
  auto args = small_speaker_args(out, "40", "4");
  args.push_back("--quiet");
  return args;
}

std::vector<std::string> follower_args(const std::filesystem::path& out) {
  auto args = with_option(with_option(small_follower_args(out, "1"), "--iters", "40"), "--val-every", "4");
  args.push_back("--quiet");
  return args;
}

// The active agent on one curriculum stage (S = 1): its files are in the stage's folder steps-1.
std::vector<std::string> active_args(const std::filesystem::path& out) {
  auto args = with_option(with_option(small_active_args(out, "1"), "--iters", "40"), "--val-every", "4");
  args = with_option(with_option(args, "--batch", "2"), "--max-steps", "4");
  args.push_back("--quiet");
  return args;
}

// Runs `args` (an avln-learn command line) killed with SIGKILL after `seconds`; its exit code (137 when
// the kill landed first).
int run_killed(const std::vector<std::string>& args, double seconds) {
  std::string script = "exec_line() { \"$@\" & p=$!; sleep ";
  script += std::to_string(seconds);
  script += "; kill -9 $p 2>/dev/null; wait $p; }; exec_line \"$@\"";
  std::vector<std::string> command{"bash", "-c", script, "bash", cli_program("avln-learn").string()};
  command.insert(command.end(), args.begin(), args.end());
  return run_process(command).exit_code;
}

// `stage`: the folder of the run's checkpoints inside --out ("" for the run folder itself).
void expect_kills_leave_no_trace(const std::string& name,
                                 std::vector<std::string> (*make)(const std::filesystem::path&),
                                 const std::string& stage = "") {
  const auto dir = temp_dir("kill_resume_" + name);
  const auto whole_args = make(dir / "whole");
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(run_cli(whole_args).exit_code, 0);
  const double whole = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> when(0.1 * whole, 0.7 * whole);
  double scale = 1;  // halved whenever a run ends before its kill (a loaded machine runs unevenly)
  int killed = 0;
  for (int attempt = 0; attempt < 12; ++attempt) {
    auto args = make(dir / "killed");
    if (std::filesystem::exists(dir / "killed" / stage / "checkpoint.pt"))
      args.push_back("--resume");
    else if (std::filesystem::exists(dir / "killed"))
      args.push_back("--overwrite");
    const int code = run_killed(args, scale * when(rng));
    if (code == 0) {
      if (killed > 0) break;
      std::filesystem::remove_all(dir / "killed");  // no kill landed yet: start over, killing sooner
      scale /= 2;
      continue;
    }
    EXPECT_EQ(code, 137) << name << " attempt " << attempt;
    ++killed;
  }
  auto finish = make(dir / "killed");
  finish.push_back(std::filesystem::exists(dir / "killed" / stage / "checkpoint.pt") ? "--resume"
                                                                                     : "--overwrite");
  ASSERT_EQ(run_cli(finish).exit_code, 0) << name;
  EXPECT_GT(killed, 0) << name << ": no kill landed before the run ended";
  // The log's lines hold timings (it_per_s, elapsed_s); the model, optimizer and best files are compared.
  for (const char* file : {"checkpoint.pt", "best.pt", "best.json"})
    EXPECT_EQ(graph::read_text_file(dir / "whole" / stage / file),
              graph::read_text_file(dir / "killed" / stage / file))
        << name << " " << file;
}

TEST(KillResumeCli, TheSpeakerEndsAsIfNeverKilled) { expect_kills_leave_no_trace("speaker", speaker_args); }
TEST(KillResumeCli, TheFollowerEndsAsIfNeverKilled) {
  expect_kills_leave_no_trace("follower", follower_args);
}
TEST(KillResumeCli, TheActiveAgentEndsAsIfNeverKilled) {
  expect_kills_leave_no_trace("active", active_args, "steps-1");
}

}  // namespace
}  // namespace avln::test
#endif
