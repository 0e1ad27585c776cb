// Evaluator id rules, per-episode quantities and every bad-input case, on the toy scan.
#include <gtest/gtest.h>

#include <avln/evaluation/error.hpp>
#include <avln/evaluation/evaluator.hpp>
#include <avln/evaluation/report.hpp>
#include <avln/evaluation/results.hpp>
#include <avln/graph/io.hpp>
#include <cmath>

#include "test_data.hpp"
#include "toy_world.hpp"

namespace {

using namespace avln::evaluation;
using avln::graph::EpisodeResult;
using avln::graph::Trajectory;

Trajectory walk(std::initializer_list<const char*> viewpoints) {
  Trajectory t;
  for (const char* vp : viewpoints) t.push_back({vp, 0.0, 0.0});
  return t;
}

std::vector<EpisodeResult> all_three(const Trajectory& t) { return {{"1_0", t}, {"1_1", t}, {"1_2", t}}; }

Evaluator toy_evaluator(Options options = {}, int instructions = 3) {
  return Evaluator(avln::test::toy_scans(), avln::test::toy_dataset(instructions).episodes(), options);
}

std::string error_of(const Evaluator& evaluator, const std::vector<EpisodeResult>& results) {
  try {
    evaluator.evaluate(results, "res.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(Evaluator, PerEpisodeQuantities) {
  // a b (turn) b e b c d: overshoots the goal c by 1 m.
  const auto out = toy_evaluator().evaluate(all_three(walk({"a", "b", "b", "e", "b", "c", "d"})), "res.json");
  ASSERT_EQ(out.episodes.size(), 3u);
  const EpisodeMetrics& m = out.episodes[0];
  EXPECT_EQ(m.instr_id, "1_0");
  EXPECT_DOUBLE_EQ(m.ne, 1.0);
  EXPECT_DOUBLE_EQ(m.oe, 0.0);
  EXPECT_DOUBLE_EQ(m.tl, 1 + 4 + 4 + 1 + 1);
  EXPECT_DOUBLE_EQ(m.sp, 2.0);
  EXPECT_EQ(m.steps, 6u);
  EXPECT_TRUE(m.success);
  EXPECT_TRUE(m.oracle_success);
  EXPECT_DOUBLE_EQ(m.spl, 2.0 / 11.0);
  EXPECT_DOUBLE_EQ(m.sdtw, m.ndtw);
  EXPECT_DOUBLE_EQ(out.summary.success_rate, 1.0);
  EXPECT_DOUBLE_EQ(out.summary.steps, 6.0);
  EXPECT_TRUE(out.warnings.empty());
}

TEST(Evaluator, SuccessIsStrictSdtwIsNot) {
  // Ending at e: d(e, c) = 5. With success_distance 5, NE < 5 fails but SDTW's NE <= 5 holds.
  const auto out = toy_evaluator({.success_distance = 5.0}).evaluate(all_three(walk({"a", "b", "e"})), "r");
  EXPECT_FALSE(out.episodes[0].success);
  EXPECT_GT(out.episodes[0].sdtw, 0.0);
  EXPECT_DOUBLE_EQ(out.episodes[0].spl, 0.0);
}

TEST(Evaluator, MpExpectsThreeIdsPerPathWhateverTheInstructionCount) {
  const Evaluator mp = toy_evaluator({}, 4);
  EXPECT_EQ(mp.expected_ids(), (std::vector<std::string>{"1_0", "1_1", "1_2"}));
  const Evaluator one = toy_evaluator({}, 1);
  EXPECT_EQ(one.expected_ids().size(), 3u);
  const Evaluator ed = toy_evaluator({.variant = Variant::envdrop}, 4);
  EXPECT_EQ(ed.expected_ids(), (std::vector<std::string>{"1_0", "1_1", "1_2", "1_3"}));
}

TEST(Evaluator, FirstOccurrenceCountsAndRepeatsWarn) {
  auto results = all_three(walk({"a", "b", "c"}));
  results.push_back({"1_0", walk({"a"})});
  const auto out = toy_evaluator().evaluate(results, "res.json");
  EXPECT_DOUBLE_EQ(out.summary.success_rate, 1.0);
  ASSERT_EQ(out.warnings.size(), 1u);
  EXPECT_EQ(out.warnings[0], "res.json: ignored 1 repeated instr_id(s) (the first occurrence counts): 1_0");
}

TEST(Evaluator, UnknownInstrIdWarnsNamingIt) {
  auto results = all_three(walk({"a", "b", "c"}));
  results.push_back({"1_3", walk({"a"})});
  results.push_back({"99_0", walk({"x"})});
  const auto out = toy_evaluator().evaluate(results, "res.json");
  EXPECT_EQ(out.summary.num_scored, 3u);
  ASSERT_EQ(out.warnings.size(), 1u);
  EXPECT_EQ(out.warnings[0], "res.json: ignored 2 unexpected instr_id(s): 1_3, 99_0");
}

TEST(EvaluatorErrors, MissingIdUnderMp) {
  const auto t = walk({"a", "b", "c"});
  EXPECT_EQ(error_of(toy_evaluator(), {{"1_0", t}, {"1_2", t}}),
            "res.json: instr_id 1_1: missing 1 of 3 expected instr_ids (mp rules): 1_1");
}

TEST(EvaluatorErrors, MissingFourthInstructionUnderEnvDrop) {
  EXPECT_EQ(error_of(toy_evaluator({.variant = Variant::envdrop}, 4), all_three(walk({"a"}))),
            "res.json: instr_id 1_3: missing 1 of 4 expected instr_ids (envdrop rules): 1_3");
}

TEST(EvaluatorErrors, TrajectoryStartingElsewhere) {
  EXPECT_EQ(error_of(toy_evaluator(), all_three(walk({"b", "c"}))),
            "res.json: instr_id 1_0: trajectory starts at b, not at the episode start a");
}

TEST(EvaluatorErrors, NonAdjacentMove) {
  EXPECT_EQ(
      error_of(toy_evaluator(), all_three(walk({"a", "b", "d"}))),
      "res.json: instr_id 1_0: trajectory[1] -> [2]: move b -> d does not follow a navigation graph edge");
}

TEST(Evaluator, AllowJumpsChargesTheGeodesicLength) {
  const auto out = toy_evaluator({.allow_jumps = true}).evaluate(all_three(walk({"a", "d", "c"})), "r");
  EXPECT_DOUBLE_EQ(out.episodes[0].tl, 3.0 + 1.0);
  EXPECT_DOUBLE_EQ(out.episodes[0].ne, 0.0);
}

TEST(EvaluatorErrors, UnknownViewpoint) {
  EXPECT_EQ(error_of(toy_evaluator(), all_three(walk({"a", "zz"}))),
            "res.json: instr_id 1_0: trajectory[1]: unknown viewpoint zz in scan toy");
}

TEST(EvaluatorErrors, EmptyTrajectory) {
  EXPECT_EQ(error_of(toy_evaluator(), all_three(Trajectory{})), "res.json: instr_id 1_0: empty trajectory");
}

TEST(EvaluatorErrors, EpisodeWithoutGoal) {
  const auto data = avln::graph::Dataset::parse(
      R"([{"scan": "toy", "path_id": 4, "path": ["a"], "heading": 0, "instructions": ["x"]}])", "test.json");
  try {
    Evaluator(avln::test::toy_scans(), data.episodes());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "instr_id 4_0: episode has no goal (test split?), it cannot be scored");
  }
}

TEST(EvaluatorErrors, EpisodeInUnknownScan) {
  const auto data = avln::graph::Dataset::parse(
      R"([{"scan": "nope", "path_id": 4, "path": ["a", "b"], "heading": 0, "instructions": ["x"]}])",
      "d.json");
  try {
    Evaluator(avln::test::toy_scans(), data.episodes());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "instr_id 4_0: unknown scan nope");
  }
}

TEST(EvaluatorErrors, UnknownVariantName) {
  EXPECT_EQ(parse_variant("envdrop"), Variant::envdrop);
  EXPECT_THROW(parse_variant("sf"), Error);
}

TEST(EvaluatorVariant, ResolvedFromTheInstructionsPerPath) {
  const auto three = avln::test::toy_dataset(3);
  const auto one = avln::test::toy_dataset(1);
  EXPECT_EQ(resolve_variant("auto", three, "three.json"), Variant::mp);
  EXPECT_EQ(resolve_variant("auto", one, "one.json"), Variant::envdrop);
  EXPECT_EQ(resolve_variant("envdrop", three, "three.json"), Variant::envdrop);
  EXPECT_EQ(resolve_variant("mp", three, "three.json"), Variant::mp);
  const std::string error = avln::test::error_of<Error>([&] { resolve_variant("mp", one, "one.json"); });
  EXPECT_EQ(error.rfind("one.json: path_id ", 0), 0u) << error;
  EXPECT_NE(error.find(": 1 instruction(s), but MP's rules score ids _0.._2 of every path"),
            std::string::npos)
      << error;
  EXPECT_THROW(resolve_variant("sf", three, "three.json"), Error);
}

// Results files.
std::string results_error(const std::string& json) {
  try {
    parse_results(json, "res.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(ResultsErrors, NotJson) {
  EXPECT_NE(results_error("[{\"instr_id\": ").find("res.json: not valid JSON"), std::string::npos);
}

TEST(ResultsErrors, TopLevelScalar) {
  EXPECT_EQ(results_error("42"),
            "res.json: top level: expected a list of results or a dict keyed by instr_id");
}

TEST(ResultsErrors, MissingTrajectory) {
  EXPECT_EQ(results_error(R"([{"instr_id": "1_0"}])"), "res.json: instr_id 1_0: missing field 'trajectory'");
}

TEST(ResultsErrors, BadPose) {
  EXPECT_EQ(results_error(R"([{"instr_id": "1_0", "trajectory": [["a", 0]]}])"),
            "res.json: instr_id 1_0.trajectory[0]: expected [viewpoint, heading, elevation]");
  EXPECT_EQ(results_error(R"([{"instr_id": "1_0", "trajectory": [["a", "up", 0]]}])"),
            "res.json: instr_id 1_0.trajectory[0][1]: expected a number");
}

TEST(ResultsErrors, MissingInstrId) {
  EXPECT_EQ(results_error(R"([{"trajectory": []}])"), "res.json: entry 0: missing field 'instr_id'");
}

TEST(ResultsErrors, DictKeyDisagreesWithInstrId) {
  EXPECT_EQ(results_error(R"({"1_0": {"instr_id": "1_1", "trajectory": []}})"),
            "res.json: instr_id 1_0: key and instr_id '1_1' differ");
}

TEST(Results, DictFormatKeepsFileOrder) {
  const auto results = parse_results(
      R"({"1_2": {"instr_id": "1_2", "trajectory": [["a", 1.5, 0]]}, "1_0": [["a", 0, 0.5]]})", "r");
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].instr_id, "1_2");
  EXPECT_EQ(results[0].trajectory[0].heading, 1.5);
  EXPECT_EQ(results[1].instr_id, "1_0");
  EXPECT_EQ(results[1].trajectory[0].elevation, 0.5);
}

TEST(Results, WriteReadRoundTripGz) {
  const std::vector<EpisodeResult> results{
      {"1_0", {{"a", 0.1, -0.5235987755982988}, {"b", 3.141592653589793, 0}}}, {"1_1", {}}};
  const auto file = avln::test::temp_dir("results") / "out.json.gz";
  write_results(file, results);
  const auto back = read_results(file);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].instr_id, "1_0");
  EXPECT_EQ(back[0].trajectory, results[0].trajectory);
  EXPECT_TRUE(back[1].trajectory.empty());
}

TEST(Report, PerItemAndSummaryFiles) {
  const auto out = toy_evaluator().evaluate(all_three(walk({"a", "b", "c"})), "r");
  const auto dir = avln::test::temp_dir("report");
  write_per_item(dir / "per_item.json", out.episodes);
  write_summary(dir / "metrics.json", out.summary);
  const std::string per_item = avln::graph::read_text_file(dir / "per_item.json");
  EXPECT_NE(per_item.find("\"instr_id\": \"1_2\",\n\"ne\": 0.0,"), std::string::npos) << per_item;
  EXPECT_NE(per_item.find("\"steps\": 2,"), std::string::npos);
  const std::string summary = avln::graph::read_text_file(dir / "metrics.json");
  EXPECT_NE(summary.find("\"num_scored\": 3,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"spl\": 1.0,"), std::string::npos) << summary;
}

}  // namespace
