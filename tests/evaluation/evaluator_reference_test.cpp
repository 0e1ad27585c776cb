// The evaluator against the val_seen reference files (docs/conventions.md section 6): every aggregate of
// metrics_*.json and every field of every per_item_*.json.gz row, 3 agents x 2 variants, to 1e-9.
#include <gtest/gtest.h>

#include <avln/detail/json.hpp>
#include <avln/evaluation/evaluator.hpp>
#include <avln/evaluation/report.hpp>
#include <avln/evaluation/results.hpp>
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/io.hpp>
#include <map>

#include "test_data.hpp"

namespace {

using avln::evaluation::Evaluation;
using avln::evaluation::Evaluator;
using avln::evaluation::Variant;

constexpr double kTolerance = 1e-9;

std::filesystem::path reference_dir() { return avln::test::data_dir() / "reference" / "val_seen"; }

const avln::graph::Dataset& val_seen() {
  static const auto data = avln::graph::Dataset::load(avln::test::data_dir() / "R2R" / "R2R_val_seen.json");
  return data;
}

Evaluation evaluate(const std::string& agent, Variant variant, bool dedupe = true) {
  const Evaluator evaluator(avln::test::real_scans(), val_seen().episodes(),
                            {.variant = variant, .dedupe = dedupe});
  const auto file = reference_dir() / (agent + "_agent.json.gz");
  return evaluator.evaluate(avln::evaluation::read_results(file), file.string());
}

std::map<std::string, double> summary_fields(const avln::evaluation::Summary& s) {
  std::map<std::string, double> out{{"num_scored", static_cast<double>(s.num_scored)}};
  for (const auto& [name, value] : avln::evaluation::summary_means(s)) out.emplace(name, value);
  return out;
}

// Parses a JSON object of numbers (one metrics file, or one per-item row).
std::map<std::string, double> numbers_of(simdjson::dom::object obj, const std::string& file) {
  std::map<std::string, double> out;
  for (auto [key, value] : obj) {
    if (key != "instr_id") out[std::string(key)] = avln::detail::number(value, file, std::string(key));
  }
  return out;
}

void expect_same(const std::map<std::string, double>& expected, const std::map<std::string, double>& actual,
                 const std::string& where) {
  ASSERT_EQ(expected.size(), actual.size()) << where;
  for (const auto& [key, value] : expected) {
    ASSERT_TRUE(actual.count(key)) << where << " " << key;
    EXPECT_NEAR(actual.at(key), value, kTolerance) << where << " " << key;
  }
}

class ReferenceMetrics : public ::testing::TestWithParam<std::tuple<std::string, Variant>> {};

TEST_P(ReferenceMetrics, AggregatesMatch) {
  AVLN_REQUIRE_DATA();
  const auto& [agent, variant] = GetParam();
  const Evaluation out = evaluate(agent, variant);
  const auto file =
      reference_dir() / ("metrics_" + agent + "_" + std::string(avln::enum_name(variant)) + ".json");
  simdjson::dom::parser parser;
  const auto root = avln::detail::parse_json(parser, avln::graph::read_text_file(file), file.string());
  expect_same(numbers_of(avln::detail::object(root, file.string(), ""), file.string()),
              summary_fields(out.summary), file.string());
  // The writer's output reads back to the same numbers.
  simdjson::dom::parser again;
  const auto written =
      avln::detail::parse_json(again, avln::evaluation::summary_to_json(out.summary), "written");
  expect_same(numbers_of(avln::detail::object(written, "written", ""), "written"),
              summary_fields(out.summary), "written");
}

TEST_P(ReferenceMetrics, PerItemRowsMatch) {
  AVLN_REQUIRE_DATA();
  const auto& [agent, variant] = GetParam();
  const Evaluation out = evaluate(agent, variant);
  const auto file =
      reference_dir() / ("per_item_" + agent + "_" + std::string(avln::enum_name(variant)) + ".json.gz");
  // Compare our per-item writer's output, so the writer is checked too.
  simdjson::dom::parser ours_parser;
  const auto ours = avln::detail::array(
      avln::detail::parse_json(ours_parser, avln::evaluation::per_item_to_json(out.episodes), "ours"), "ours",
      "");
  simdjson::dom::parser parser;
  const auto rows = avln::detail::array(
      avln::detail::parse_json(parser, avln::graph::read_text_file(file), file.string()), file.string(), "");
  ASSERT_EQ(rows.size(), ours.size());
  ASSERT_EQ(rows.size(), variant == Variant::mp ? 1020u : 1021u);
  auto mine = ours.begin();
  for (auto row : rows) {
    const auto expected = avln::detail::object(row, file.string(), "row");
    const auto actual = avln::detail::object(*mine, "ours", "row");
    const std::string id = std::string(std::string_view(expected["instr_id"]));
    ASSERT_EQ(id, std::string(std::string_view(actual["instr_id"])));
    expect_same(numbers_of(expected, file.string()), numbers_of(actual, "ours"), file.string() + " " + id);
    ++mine;
  }
}

INSTANTIATE_TEST_SUITE_P(ValSeen, ReferenceMetrics,
                         ::testing::Combine(::testing::Values("stop", "shortest", "random"),
                                            ::testing::Values(Variant::mp, Variant::envdrop)),
                         [](const auto& param_info) {
                           return std::get<0>(param_info.param) + "_" +
                                  std::string(avln::enum_name(std::get<1>(param_info.param)));
                         });

TEST(ReferenceNoDedupe, RandomAgentNumbersOfSection62) {
  AVLN_REQUIRE_DATA();
  const auto mp = evaluate("random", Variant::mp, false).summary;
  EXPECT_NEAR(mp.ndtw, 0.274480, 1e-6);
  EXPECT_NEAR(mp.sdtw, 0.124137, 1e-6);
  EXPECT_NEAR(mp.cls, 0.3860888721983442, 1e-9);  // CLS is unchanged by de-duplication
  const auto ed = evaluate("random", Variant::envdrop, false).summary;
  EXPECT_NEAR(ed.ndtw, 0.274225, 1e-6);
  EXPECT_NEAR(ed.sdtw, 0.124016, 1e-6);
}

TEST(ReferenceIds, MpScores1020AndWarnsAbout757_3) {
  AVLN_REQUIRE_DATA();
  const Evaluation mp = evaluate("random", Variant::mp);
  EXPECT_EQ(mp.summary.num_scored, 1020u);
  ASSERT_EQ(mp.warnings.size(), 1u);
  EXPECT_NE(mp.warnings[0].find("ignored 1 unexpected instr_id(s): 757_3"), std::string::npos)
      << mp.warnings[0];
  const Evaluation ed = evaluate("random", Variant::envdrop);
  EXPECT_EQ(ed.summary.num_scored, 1021u);
  EXPECT_TRUE(ed.warnings.empty());
  std::size_t successes = 0;
  for (const auto& e : mp.episodes) successes += e.success ? 1 : 0;
  EXPECT_EQ(successes, 168u);
}

}  // namespace
