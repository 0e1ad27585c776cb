// `avln run --beam N` on a small synthetic world: the honest results (search walk, then the best route)
// that the strict evaluator accepts, the candidates file, an active agent's search with exploration, and
// the refusals (each a one-line error, exit 1, nothing written).
#include <gtest/gtest.h>

#include <algorithm>
#include <avln/evaluation/evaluator.hpp>
#include <avln/evaluation/results.hpp>
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/io.hpp>
#include <avln/graph/scan_set.hpp>
#include <filesystem>

#include "cli_runner.hpp"
#include "small_active.hpp"
#include "small_follower.hpp"
#include "small_world.hpp"
#include "test_data.hpp"

#ifdef AVLN_TEST_POLICY_COMMANDS
namespace avln::test {
namespace {

std::vector<std::string> run_args(const std::filesystem::path& out, std::vector<std::string> extra,
                                  const std::filesystem::path& checkpoint = small_follower_checkpoint()) {
  const auto w = small_world();
  std::vector<std::string> args{"run",
                                "--checkpoint",
                                checkpoint.string(),
                                "--data",
                                w.string(),
                                "--episodes",
                                (w / "R2R" / "R2R_val_unseen.json").string(),
                                "--out",
                                (out / "results.json").string()};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

TEST(BeamCli, WritesHonestResultsAndEveryCandidate) {
  const auto out = temp_dir("beam_cli_run");
  const auto r =
      run_cli(run_args(out, {"--beam", "3", "--candidates-out", (out / "candidates.json").string()}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("beam 3: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" routes and "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("SR "), std::string::npos) << r.out;

  // The strict evaluator (no jumps) accepts every trajectory.
  const auto w = small_world();
  const auto dataset = graph::Dataset::load(w / "R2R" / "R2R_val_unseen.json");
  const auto scans = graph::ScanSet::load(w / "connectivity", dataset.scans());
  const auto results = evaluation::read_results(out / "results.json");
  ASSERT_EQ(results.size(), dataset.episodes().size());
  const evaluation::Evaluator ev(scans, dataset.episodes(), {.variant = evaluation::Variant::mp});
  const auto scored = ev.evaluate(results, "results.json");
  EXPECT_EQ(scored.summary.num_scored, dataset.episodes().size());

  const std::string candidates = graph::read_text_file(out / "candidates.json");
  for (const auto& e : dataset.episodes())
    EXPECT_NE(candidates.find("{\"instr_id\": \"" + e.instr_id + "\""), std::string::npos) << e.instr_id;
  EXPECT_NE(candidates.find("\"listener_mean\": "), std::string::npos);
  EXPECT_NE(candidates.find("\"end\": "), std::string::npos);
  EXPECT_NE(candidates.find("\"search_walk\": "), std::string::npos);

  // Existing outputs are kept without --overwrite, replaced with it.
  const auto again =
      run_cli(run_args(out, {"--beam", "3", "--candidates-out", (out / "candidates.json").string()}));
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.err.find("--out: exists (use --overwrite to replace it)"), std::string::npos) << again.err;
  std::filesystem::remove(out / "results.json");
  const auto kept =
      run_cli(run_args(out, {"--beam", "3", "--candidates-out", (out / "candidates.json").string()}));
  EXPECT_EQ(kept.exit_code, 1);
  EXPECT_NE(kept.err.find("--candidates-out: exists (use --overwrite to replace it)"), std::string::npos)
      << kept.err;
  EXPECT_FALSE(std::filesystem::exists(out / "results.json"));
  const auto replaced = run_cli(
      run_args(out, {"--beam", "2", "--candidates-out", (out / "candidates.json").string(), "--overwrite"}));
  EXPECT_EQ(replaced.exit_code, 0) << replaced.err;
  EXPECT_NE(replaced.out.find("beam 2: "), std::string::npos) << replaced.out;
}

void expect_refused(const std::filesystem::path& out, const std::vector<std::string>& args,
                    const std::string& message) {
  const auto r = run_cli(args);
  EXPECT_EQ(r.exit_code, 1) << message;
  EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  EXPECT_EQ(r.err.rfind("avln: error: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out / "results.json")) << message;
  EXPECT_FALSE(std::filesystem::exists(out / "c.json")) << message;
}

TEST(BeamCli, BadBeamOptionsAreOneLineErrors) {
  const auto out = temp_dir("beam_cli_bad");
  const auto c = (out / "c.json").string();
  expect_refused(out, run_args(out, {"--beam", "0"}), "--beam: 0: must be at least 1");
  expect_refused(out, run_args(out, {"--beam", "-2", "--candidates-out", c}),
                 "--beam: -2: must be at least 1");
  expect_refused(out, run_args(out, {"--candidates-out", c}), "--candidates-out: needs --beam");
  expect_refused(out, run_args(out, {"--beam", "3", "--explore", "all"}),
                 "--beam: a follower's look-ahead (--explore) gathers no knowledge and cannot follow the "
                 "search's forks; beam search explores with an active agent's checkpoint");
  expect_refused(out, run_args(out, {"--beam", "3", "--stats", c}),
                 "--stats: the exploration statistics are the exploring navigator's, not --beam's");
}

// An active agent explores at each expansion: the summary counts the directions, the strict evaluator
// accepts every trajectory, and gate `never` walks no further than the plain search of its follower.
TEST(BeamCli, AnActiveAgentExploresAtEachExpansion) {
  const auto dir = temp_dir("beam_cli_active");
  const auto w = small_world();
  const auto trained = run_cli(with_option(small_active_args(dir / "run", "1"), "--max-steps", "4"));
  ASSERT_EQ(trained.exit_code, 0) << trained.err;
  const auto active = dir / "run" / "steps-1" / "best.pt";
  const auto r = run_cli(run_args(dir, {"--beam", "2", "--explore-steps", "1"}, active));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("beam 2: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" directions explored per episode"), std::string::npos) << r.out;
  const auto dataset = graph::Dataset::load(w / "R2R" / "R2R_val_unseen.json");
  const auto scans = graph::ScanSet::load(w / "connectivity", dataset.scans());
  const evaluation::Evaluator ev(scans, dataset.episodes(), {.variant = evaluation::Variant::mp});
  const auto explored = ev.evaluate(evaluation::read_results(dir / "results.json"), "results.json").summary;
  EXPECT_EQ(explored.num_scored, dataset.episodes().size());
  std::filesystem::remove(dir / "results.json");
  const auto never = run_cli(run_args(dir, {"--beam", "2", "--explore", "never"}, active));
  ASSERT_EQ(never.exit_code, 0) << never.err;
  const auto plain = ev.evaluate(evaluation::read_results(dir / "results.json"), "results.json").summary;
  EXPECT_GT(explored.length, plain.length);
  std::filesystem::remove(dir / "results.json");
  expect_refused(dir, run_args(dir, {"--beam", "2", "--explore", "teacher"}, active),
                 "beam exploration: the teacher needs the goal, which beam search does not use");
}

}  // namespace
}  // namespace avln::test
#endif
