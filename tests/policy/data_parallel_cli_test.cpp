// `avln train ... --nproc N` and `--rank/--world-size/--master` (c10d, Gloo on loopback): 2 ranks with
// half a batch each train the weights of 1 process with the whole batch (follower, speaker, active
// agent; imitation, dropout off); a resumed 2-rank run repeats the uninterrupted one bit for bit (dropout
// and sampling on); a rank that dies, hangs or cannot start stops the others with a clear error.
#include <gtest/gtest.h>

#include <avln/graph/io.hpp>
#include <avln/policy/checkpoint_kind.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <sstream>

#include "cli_runner.hpp"
#include "loopback_master.hpp"
#include "small_active.hpp"
#include "small_follower.hpp"
#include "small_speaker.hpp"
#include "small_world.hpp"
#include "test_data.hpp"

namespace avln::test {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> plus(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

// The small follower's command line for 20 teacher-forced iterations of batch 16 without dropout.
std::vector<std::string> follower_args(const fs::path& out) {
  auto args = with_option(with_option(small_follower_args(out, "3"), "--iters", "20"), "--val-every", "10");
  return plus(with_option(args, "--batch", "16"), {"--dropout", "0", "--feature-dropout", "0", "--quiet"});
}

// The imitation loss of the last line of a run's log.jsonl.
double last_imitation(const fs::path& run) {
  const std::string log = graph::read_text_file(run / "log.jsonl");
  std::string last;
  const std::regex imitation("\"imitation\": ?([-0-9.e+]+)");
  for (auto it = std::sregex_iterator(log.begin(), log.end(), imitation); it != std::sregex_iterator(); ++it)
    last = (*it)[1];
  EXPECT_FALSE(last.empty()) << log;
  return std::stod(last);
}

// Runs `args` alone and with --nproc 2 (into out/one and out/two) and compares the checkpoints.
policy::ParameterComparison one_against_two(const fs::path& dir,
                                            std::vector<std::string> (*make)(const fs::path&),
                                            const std::string& stage = "") {
  const auto one = run_cli(make(dir / "one"));
  EXPECT_EQ(one.exit_code, 0) << one.err;
  const auto two = run_cli(plus(make(dir / "two"), {"--nproc", "2"}));
  EXPECT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(two.out, "") << "--quiet: nothing from any rank";
  const auto d = policy::compare_parameters(dir / "one" / stage / "checkpoint.pt",
                                            dir / "two" / stage / "checkpoint.pt");
  std::printf("  1 process vs 2 ranks: max |difference| %.3g over %zu values (at %s)\n", d.max_abs, d.values,
              d.worst.c_str());
  return d;
}

TEST(DataParallelCli, TwoRanksOfHalfABatchTrainTheFollowerOfTheWholeBatch) {
  const auto dir = temp_dir("dp_follower");
  const auto d = one_against_two(dir, follower_args);
  EXPECT_GT(d.parameters, 10u);
  EXPECT_LE(d.max_abs, 1e-5) << d.worst;
  // The log's losses are the ranks' weighted average: the whole batch's loss.
  EXPECT_NEAR(last_imitation(dir / "two"), last_imitation(dir / "one"), 1e-4 * last_imitation(dir / "one"));
  // Rank 1 writes nothing: the folders hold the same files.
  std::vector<std::string> one_files, two_files;
  for (const auto& e : fs::directory_iterator(dir / "one")) one_files.push_back(e.path().filename());
  for (const auto& e : fs::directory_iterator(dir / "two")) two_files.push_back(e.path().filename());
  std::sort(one_files.begin(), one_files.end());
  std::sort(two_files.begin(), two_files.end());
  EXPECT_EQ(one_files, two_files);
}

std::vector<std::string> speaker_args(const fs::path& out) {
  return plus(with_option(small_speaker_args(out, "20", "10"), "--batch", "16"),
              {"--dropout", "0", "--feature-dropout", "0", "--quiet"});
}

TEST(DataParallelCli, TwoRanksTrainTheSpeakerOfTheWholeBatch) {
  const auto d = one_against_two(temp_dir("dp_speaker"), speaker_args);
  EXPECT_LE(d.max_abs, 1e-5) << d.worst;
}

// A follower without dropout for the active agent to start from (it inherits the follower's dropout).
const fs::path& follower_without_dropout() {
  static const fs::path checkpoint = [] {
    const auto out = temp_dir("dp_active_follower") / "run";
    const auto r = run_cli(with_option(follower_args(out), "--iters", "2"));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return out / "checkpoint.pt";
  }();
  return checkpoint;
}

std::vector<std::string> active_args(const fs::path& out) {
  auto args = small_active_args(out, "2", follower_without_dropout());
  args = with_option(with_option(with_option(args, "--iters", "10"), "--batch", "16"), "--val-every", "10");
  return plus(args, {"--feedback", "teacher", "--imitation-exploration", "teacher", "--quiet"});
}

TEST(DataParallelCli, TwoRanksTrainTheActiveAgentOfTheWholeBatch) {
  const auto d = one_against_two(temp_dir("dp_active"), active_args, "steps-2");
  EXPECT_LE(d.max_abs, 1e-5) << d.worst;
}

TEST(DataParallelCli, AResumedRunOfTwoRanksRepeatsTheUninterruptedOne) {
  // Mix feedback and dropout on: rank 1's sampling and dropout streams must be restored too.
  const auto dir = temp_dir("dp_resume");
  const auto args = [&](const std::string& name, const std::string& iters) {
    auto a = with_option(small_follower_args(dir / name, "5"), "--iters", iters);
    return plus(with_option(with_option(a, "--feedback", "mix"), "--val-every", "5"),
                {"--nproc", "2", "--quiet"});
  };
  ASSERT_EQ(run_cli(args("whole", "12")).exit_code, 0);
  ASSERT_EQ(run_cli(args("resumed", "6")).exit_code, 0);
  const auto r = run_cli(plus(args("resumed", "12"), {"--resume"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto d =
      policy::compare_parameters(dir / "whole" / "checkpoint.pt", dir / "resumed" / "checkpoint.pt");
  EXPECT_EQ(d.max_abs, 0.0) << d.worst;
  EXPECT_EQ(graph::read_text_file(dir / "whole" / "log.jsonl").substr(0, 40),
            graph::read_text_file(dir / "resumed" / "log.jsonl").substr(0, 40));
}

// Starts ranks 0 and 1 of a long run by hand, does `to_rank_1` to rank 1 (a shell command on $p1) once
// both train (rank 0's log has a line), and returns rank 0's exit code, stderr and the seconds it took
// to stop after that.
struct Stopped {
  int code = -1;
  std::string err, out;
  double seconds = 0;
};
Stopped rank_0_after(const std::string& name, const std::string& to_rank_1, const std::string& timeout) {
  const auto dir = temp_dir("dp_stop_" + name);
  const std::string master = free_master();
  const auto args = [&](int rank) {
    auto a = with_option(small_follower_args(dir / "run", "1"), "--iters", "100000");
    return plus(with_option(a, "--val-every", "100000"), {"--rank", std::to_string(rank), "--world-size", "2",
                                                          "--master", master, "--timeout", timeout});
  };
  const auto a0 = args(0), a1 = args(1);
  const std::string n = std::to_string(a0.size());
  std::string script = "\"$0\" \"${@:1:" + n + "}\" 2>\"$ERR\" >/dev/null & p0=$!; ";
  script += "\"$0\" \"${@:" + std::to_string(a0.size() + 1) + "}\" >/dev/null 2>&1 & p1=$!; ";
  script += "for i in $(seq 600); do [ -s \"$LOG\" ] && break; sleep 0.1; done; ";
  script += to_rank_1 + "; t=$EPOCHREALTIME; wait $p0; c=$?; echo $c $t $EPOCHREALTIME; ";
  script += "kill -9 $p1 2>/dev/null; wait $p1 2>/dev/null; true";
  std::vector<std::string> command{"bash", "-c", script, cli_program("avln-learn").string()};
  command.insert(command.end(), a0.begin(), a0.end());
  command.insert(command.end(), a1.begin(), a1.end());
  const auto r =
      run_process(command, {"ERR=" + (dir / "err").string(), "LOG=" + (dir / "run" / "log.jsonl").string()});
  Stopped s;
  s.out = r.out + r.err;
  double from = 0, to = 0;
  std::istringstream out(r.out);
  out >> s.code >> from >> to;
  s.seconds = to - from;
  s.err = fs::exists(dir / "err") ? graph::read_text_file(dir / "err") : "";
  return s;
}

TEST(DataParallelCli, ARankKilledMidRunStopsTheOtherAtOnceWithAClearError) {
  const auto s = rank_0_after("killed", "kill -9 $p1", "600");
  EXPECT_EQ(s.code, 1) << s.err << s.out;
  EXPECT_LT(s.seconds, 30) << "seen by the closed connection, not the 600 s timeout";
  EXPECT_NE(s.err.find("avln: error: rank 0 of 2: the gradient all-reduce of iteration"), std::string::npos)
      << s.err;
  EXPECT_NE(s.err.find("another rank stopped"), std::string::npos) << s.err;
  EXPECT_EQ(std::count(s.err.begin(), s.err.end(), '\n'), 1) << "one line: " << s.err;
}

TEST(DataParallelCli, AHungRankStopsTheOtherAtTheTimeout) {
  const auto s = rank_0_after("hung", "kill -STOP $p1", "3");
  EXPECT_EQ(s.code, 1) << s.err;
  EXPECT_LT(s.seconds, 60);
  EXPECT_NE(s.err.find("rank 0 of 2"), std::string::npos) << s.err;
}

TEST(DataParallelCli, KillingTheLauncherKillsItsRanks) {
  const auto dir = temp_dir("dp_launcher");
  auto args = with_option(with_option(small_follower_args(dir / "run", "1"), "--iters", "100000"),
                          "--val-every", "100000");
  args = plus(args, {"--nproc", "2", "--quiet"});
  // The launcher's children are the ranks; after its kill, count those still running (not zombies).
  std::string script = "\"$0\" \"$@\" & p=$!; for i in $(seq 600); do ";
  script +=
      "[ \"$(pgrep -P $p | wc -l)\" -eq 2 ] && break; sleep 0.1; done; sleep 2; ranks=$(pgrep -P $p); echo "
      "$ranks | wc -w; ";
  script += "kill -9 $p; wait $p 2>/dev/null; sleep 1; for q in $ranks; do [ -e /proc/$q ] && ";
  script += "! grep -q '^State:.*Z' /proc/$q/status && echo $q; done | wc -l";
  std::vector<std::string> command{"bash", "-c", script, cli_program("avln-learn").string()};
  command.insert(command.end(), args.begin(), args.end());
  const auto r = run_process(command);
  EXPECT_EQ(r.out, "2\n0\n") << "2 ranks before the kill, none after: " << r.err;
}

TEST(DataParallelCli, ARankThatCannotStartStopsTheRunAtOnce) {
  const auto dir = temp_dir("dp_start");
  ASSERT_EQ(run_cli(follower_args(dir / "run")).exit_code, 0);
  // Another run's folder: rank 0 refuses it, rank 1 hears so, the launcher names the rank.
  const auto r = run_cli(plus(follower_args(dir / "run"), {"--lr", "0.01", "--nproc", "2"}));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("the folder holds another run"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("rank 1: rank 0 could not start"), std::string::npos) << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex("--nproc: rank [01] of 2 exited with status 1"))) << r.err;
}

TEST(DataParallelCli, ARankStartedWithAnotherRunIsRefusedByEveryRank) {
  const auto dir = temp_dir("dp_identity");
  const std::string master = free_master();
  const auto rank = [&](int r, const std::string& lr) {
    return plus(follower_args(dir / "run"), {"--lr", lr, "--rank", std::to_string(r), "--world-size", "2",
                                             "--master", master, "--timeout", "60"});
  };
  const auto a0 = rank(0, "0.001"), a1 = rank(1, "0.002");
  const std::string script = "\"$0\" \"${@:1:" + std::to_string(a0.size()) +
                             "}\" 2>\"$ERR0\" & p0=$!; \"$0\" \"${@:" + std::to_string(a0.size() + 1) +
                             "}\" 2>\"$ERR1\"; c1=$?; wait $p0; echo $? $c1";
  std::vector<std::string> command{"bash", "-c", script, cli_program("avln-learn").string()};
  command.insert(command.end(), a0.begin(), a0.end());
  command.insert(command.end(), a1.begin(), a1.end());
  const auto r = run_process(command, {"ERR0=" + (dir / "err0").string(), "ERR1=" + (dir / "err1").string()});
  EXPECT_EQ(r.out, "1 1\n");
  const auto err0 = graph::read_text_file(dir / "err0"), err1 = graph::read_text_file(dir / "err1");
  EXPECT_NE(err1.find("rank 1: was started with another run than rank 0's"), std::string::npos) << err1;
  EXPECT_NE(err0.find("rank 0: rank(s) 1 could not start the run"), std::string::npos) << err0;
}

TEST(DataParallelCli, BadGroupOptionsAreRefusedInOneLine) {
  const auto dir = temp_dir("dp_bad");
  const auto base = follower_args(dir / "run");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"--nproc", "2", "--rank", "1"}, "--nproc: starts its own ranks"},
      {{"--world-size", "2"}, "--master: a run across processes needs HOST:PORT"},
      {{"--rank", "2", "--world-size", "2", "--master", "127.0.0.1:1"}, "rank: 2 is outside 0..1"},
      {{"--rank", "1"}, "--rank: needs --world-size above the rank"},
      {{"--world-size", "2", "--master", "localhost"}, "master: 'localhost' is not HOST:PORT"},
      {{"--world-size", "2", "--master", "127.0.0.1:99999"}, "is not HOST:PORT"},
  };
  for (const auto& [extra, message] : cases) {
    const auto r = run_cli(plus(base, extra));
    EXPECT_EQ(r.exit_code, 1) << extra[0];
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

TEST(DataParallelCli, ABatchSmallerThanTheGroupIsRefused) {
  const auto dir = temp_dir("dp_small_batch");
  const auto r = run_cli(plus(with_option(follower_args(dir / "run"), "--batch", "1"), {"--nproc", "2"}));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("1 episodes cannot be shared by 2 ranks"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace avln::test
