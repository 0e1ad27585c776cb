// `avln eval` on the val_seen reference trajectories and on bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <avln/detail/json.hpp>
#include <avln/graph/io.hpp>
#include <cmath>

#include "cli_runner.hpp"
#include "test_data.hpp"

namespace {

using avln::test::run_cli;

std::vector<std::string> eval_args(const std::string& results) {
  const auto data = avln::test::data_dir();
  return {"eval",
          "--connectivity",
          (data / "connectivity").string(),
          "--episodes",
          (data / "R2R" / "R2R_val_seen.json").string(),
          (data / "reference" / "val_seen" / results).string()};
}

TEST(EvalCli, JsonIsTheReferenceMetricsAndWarnsOn757_3) {
  AVLN_REQUIRE_DATA();
  auto args = eval_args("random_agent.json.gz");
  args.push_back("--json");
  const auto r = run_cli(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The metrics-file object: the reference metrics of the random agent, key by key.
  const auto reference = avln::test::data_dir() / "reference" / "val_seen" / "metrics_random_mp.json";
  const std::string expected_text = avln::graph::read_text_file(reference);
  simdjson::dom::parser parser, expected_parser;
  const auto printed = avln::detail::object(avln::detail::parse_json(parser, r.out, "stdout"), "stdout", "");
  const auto expected = avln::detail::object(
      avln::detail::parse_json(expected_parser, expected_text, reference.string()), reference.string(), "");
  EXPECT_EQ(printed.size(), expected.size());
  for (auto [key, value] : expected) {
    const double want = avln::detail::number(value, reference.string(), std::string(key));
    EXPECT_NEAR(
        avln::detail::number(avln::detail::field(printed, key, "stdout", ""), "stdout", std::string(key)),
        want, 1e-12 * std::abs(want))
        << key;
  }
  EXPECT_NE(r.err.find("avln: warning: "), std::string::npos);
  EXPECT_NE(r.err.find("ignored 1 unexpected instr_id(s): 757_3"), std::string::npos) << r.err;
}

TEST(EvalCli, EnvDropNoDedupeTableAndPerItem) {
  AVLN_REQUIRE_DATA();
  const auto out = avln::test::temp_dir("eval-cli") / "per_item.json";
  auto args = eval_args("random_agent.json.gz");
  for (const char* a : {"--variant", "envdrop", "--no-dedupe", "--per-item"}) args.push_back(a);
  args.push_back(out.string());
  const auto r = run_cli(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("1021 episodes scored (envdrop rules, nDTW/CLS without de-duplication)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("0.274225"), std::string::npos) << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_TRUE(std::filesystem::exists(out));
}

TEST(EvalCli, BadResultsIsOneLineError) {
  AVLN_REQUIRE_DATA();
  const auto bad =
      avln::test::write_file(avln::test::temp_dir("eval-cli-bad") / "bad.json", "[{\"instr_id\": ");
  auto args = eval_args("random_agent.json.gz");
  args.back() = bad.string();
  const auto r = run_cli(args);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err.rfind("avln: error: " + bad.string() + ": not valid JSON", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
}

TEST(EvalCli, MissingResultsArgument) {
  AVLN_REQUIRE_DATA();
  auto args = eval_args("random_agent.json.gz");
  args.pop_back();
  const auto r = run_cli(args);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "avln: error: RESULTS: missing the results file argument\n");
}

}  // namespace
