// Training runs in a folder: log, checkpoint and best; resume (log lines after the checkpoint dropped),
// folders holding other runs, resuming without a checkpoint, report/validation intervals of 0.
#include <gtest/gtest.h>

#include <avln/evaluation/evaluator.hpp>
#include <avln/graph/io.hpp>
#include <avln/policy/error.hpp>
#include <avln/policy/training_run.hpp>
#include <fstream>
#include <sstream>

#include "policy_fixture.hpp"

namespace avln::policy {
namespace {

class TrainingRunTest : public ::testing::Test {
 protected:
  void SetUp() override {
    validation = {{"val", test::episodes(w.val, 4)}};
    evaluator = std::make_unique<evaluation::Evaluator>(
        w.scans, validation[0].episodes, evaluation::Options{.variant = evaluation::Variant::envdrop});
    validator = [this](const ValidationSet&, const std::vector<graph::EpisodeResult>& results) {
      const auto s = evaluator->evaluate(results).summary;
      return ValidationScore{s.success_rate, s.spl};
    };
  }
  RunSummary train(const RunOptions& o, long long iterations) {
    auto f = test::small_follower(w);
    TrainOptions t;
    t.batch = 4;
    t.feedback = Feedback::teacher;
    t.max_steps = 8;
    FollowerTrainer trainer(f, w.scans, w.features(), test::episodes(w.train, 8), t);
    auto run = o;
    run.iterations = iterations;
    std::ostringstream progress;
    return run_training(trainer, validation, validator, run, progress);
  }
  // The "iteration" of each log line.
  std::vector<long long> log_iterations(const std::filesystem::path& dir) {
    std::vector<long long> out;
    std::istringstream in(graph::read_text_file(dir / "log.jsonl"));
    for (std::string line; std::getline(in, line);) {
      const auto at = line.find("\"iteration\": ");
      EXPECT_NE(at, std::string::npos) << line;
      out.push_back(std::stoll(line.substr(at + 13)));
    }
    return out;
  }
  const test::PolicyData& w = test::policy_world();
  std::vector<ValidationSet> validation;
  std::unique_ptr<evaluation::Evaluator> evaluator;
  Validator validator;
};

TEST_F(TrainingRunTest, WritesLogCheckpointAndBestAndResumes) {
  const auto dir = test::temp_dir("training_run");
  RunOptions o{.dir = dir, .validate_every = 2, .report_every = 1, .identity = "{\"run\": 1}"};
  const auto first = train(o, 2);
  EXPECT_EQ(first.iterations, 2);
  EXPECT_GE(first.best_iteration, 2);
  EXPECT_TRUE(std::filesystem::exists(dir / "checkpoint.pt"));
  EXPECT_TRUE(std::filesystem::exists(dir / "best.pt"));
  o.resume = true;
  const auto second = train(o, 4);
  EXPECT_EQ(second.iterations, 4);
  EXPECT_EQ(log_iterations(dir), (std::vector<long long>{1, 2, 3, 4}));
  const auto log = graph::read_text_file(dir / "log.jsonl");
  EXPECT_NE(log.find("\"val\": {\"val\": {\"success_rate\""), std::string::npos) << log;
}

TEST_F(TrainingRunTest, ResumeDropsTheLogLinesAfterTheCheckpoint) {
  const auto dir = test::temp_dir("training_run_crash");
  RunOptions o{.dir = dir, .validate_every = 2, .report_every = 1, .identity = "{\"run\": 1}"};
  train(o, 2);
  {  // as if the run had gone on to iteration 3 and died while writing the report of 4
    std::ofstream log(dir / "log.jsonl", std::ios::app);
    log << "{\"iteration\": 3, \"imitation\": 1.0}\n{\"iteration\": 4, \"imit";
  }
  o.resume = true;
  train(o, 3);
  EXPECT_EQ(log_iterations(dir), (std::vector<long long>{1, 2, 3}));
  EXPECT_EQ(graph::read_text_file(dir / "log.jsonl").find("\"imitation\": 1.0}"), std::string::npos);
}

TEST_F(TrainingRunTest, AFolderHoldingAnotherRunIsRefused) {
  const auto dir = test::temp_dir("training_run_other");
  train({.dir = dir, .validate_every = 10, .identity = "{\"run\": 1}"}, 1);
  EXPECT_EQ(test::error_of<Error>(
                [&] { train({.dir = dir, .validate_every = 10, .identity = "{\"run\": 2}"}, 1); }),
            dir.string() + ": run.json: the folder holds another run (use --overwrite to replace it)");
  EXPECT_THROW(train({.dir = dir, .validate_every = 10, .identity = "{\"run\": 1}"}, 1),
               Error);  // same run, no --resume
  EXPECT_EQ(
      train({.dir = dir, .validate_every = 10, .overwrite = true, .identity = "{\"run\": 2}"}, 1).iterations,
      1);
  EXPECT_EQ(log_iterations(dir), (std::vector<long long>{1}));
}

TEST_F(TrainingRunTest, ResumingAnEmptyFolderIsAnError) {
  const auto dir = test::temp_dir("training_run_empty");
  EXPECT_EQ(test::error_of<Error>([&] { train({.dir = dir, .resume = true, .identity = "{}"}, 1); }),
            dir.string() + ": run.json: no run to resume");
}

TEST_F(TrainingRunTest, ResumingARunWithoutACheckpointIsAnError) {
  const auto dir = test::temp_dir("training_run_no_checkpoint");
  train({.dir = dir, .validate_every = 10, .identity = "{}"}, 1);
  std::filesystem::remove(dir / "checkpoint.pt");
  EXPECT_EQ(test::error_of<Error>([&] { train({.dir = dir, .resume = true, .identity = "{}"}, 2); }),
            dir.string() + ": checkpoint.pt: the run has no checkpoint to resume from");
}

TEST_F(TrainingRunTest, ZeroIntervalsAreAnError) {
  const auto dir = test::temp_dir("training_run_zero");
  EXPECT_EQ(test::error_of<Error>([&] { train({.dir = dir, .validate_every = 0, .identity = "{}"}, 1); }),
            dir.string() + ": validate_every: must be positive");
  EXPECT_EQ(test::error_of<Error>([&] { train({.dir = dir, .report_every = 0, .identity = "{}"}, 1); }),
            dir.string() + ": report_every: must be positive");
  EXPECT_FALSE(std::filesystem::exists(dir / "run.json"));
}

}  // namespace
}  // namespace avln::policy
