// R2R dataset files: expansion into episodes, the real splits of docs/conventions.md 3.2, bad input.
#include <gtest/gtest.h>

#include <avln/graph/data/dataset.hpp>
#include <avln/graph/error.hpp>
#include <set>

#include "test_data.hpp"

namespace {

using avln::graph::Dataset;

const char* kTwoRecords = R"([
  {"scan": "s1", "path_id": 7, "path": ["a", "b", "c"], "heading": 1.5, "distance": 4.25,
   "instructions": ["Go left.", "Walk.", "Turn.", "Stop."]},
  {"scan": "s2", "path_id": 9, "path": ["x"], "heading": 0, "instructions": ["Enter."]}
])";

std::string error_of(const std::string& json) {
  try {
    Dataset::parse(json, "data.json");
  } catch (const avln::graph::Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(Dataset, ExpandsInstructionsIntoEpisodes) {
  const Dataset data = Dataset::parse(kTwoRecords, "data.json");
  ASSERT_EQ(data.paths().size(), 2u);
  EXPECT_EQ(data.paths()[0].distance, 4.25);
  EXPECT_FALSE(data.paths()[1].distance.has_value());
  ASSERT_EQ(data.episodes().size(), 5u);
  EXPECT_EQ(data.episodes()[3].instr_id, "7_3");
  EXPECT_EQ(data.episodes()[3].instruction, "Stop.");
  EXPECT_EQ(data.episodes()[3].instruction_index, 3);
  EXPECT_EQ(data.episodes()[0].goal(), "c");
  EXPECT_TRUE(data.episodes()[0].has_goal());
  EXPECT_EQ(data.episodes()[4].instr_id, "9_0");
  EXPECT_FALSE(data.episodes()[4].has_goal());
  EXPECT_EQ(data.episodes()[4].start(), "x");
  EXPECT_EQ(data.scans(), (std::vector<std::string>{"s1", "s2"}));
}

TEST(Dataset, RecordWithoutInstructionsGivesOneEpisode) {
  const Dataset data =
      Dataset::parse(R"([{"scan": "s", "path_id": 3, "path": ["a", "b"], "heading": 0}])", "r");
  ASSERT_EQ(data.episodes().size(), 1u);
  EXPECT_EQ(data.episodes()[0].instr_id, "3_0");
  EXPECT_TRUE(data.episodes()[0].instruction.empty());
}

TEST(DatasetErrors, NotJson) {
  const std::string what = error_of("this is not json");
  EXPECT_NE(what.find("data.json: not valid JSON"), std::string::npos) << what;
}

TEST(DatasetErrors, Truncated) {
  const std::string text = kTwoRecords;
  const std::string what = error_of(text.substr(0, text.size() / 2));
  EXPECT_NE(what.find("data.json: not valid JSON"), std::string::npos) << what;
}

TEST(DatasetErrors, TopLevelNotAList) {
  EXPECT_EQ(error_of(R"({"scan": "s"})"), "data.json: top level: expected a JSON array");
}

TEST(DatasetErrors, MissingPathId) {
  EXPECT_EQ(error_of(R"([{"scan": "s", "path": ["a"], "heading": 0}])"),
            "data.json: record 0: missing field 'path_id'");
}

TEST(DatasetErrors, PathIdNotAnInteger) {
  EXPECT_EQ(error_of(R"([{"scan": "s", "path_id": "7", "path": ["a"], "heading": 0}])"),
            "data.json: record 0.path_id: expected an integer");
}

TEST(DatasetErrors, HeadingNotANumber) {
  EXPECT_EQ(error_of(R"([{"scan": "s", "path_id": 7, "path": ["a"], "heading": "east"}])"),
            "data.json: path_id 7.heading: expected a number");
}

TEST(DatasetErrors, PathEntryNotAString) {
  EXPECT_EQ(error_of(R"([{"scan": "s", "path_id": 7, "path": ["a", 3], "heading": 0}])"),
            "data.json: path_id 7.path[1]: expected a string");
}

TEST(DatasetErrors, EmptyPath) {
  EXPECT_EQ(error_of(R"([{"scan": "s", "path_id": 7, "path": [], "heading": 0}])"),
            "data.json: path_id 7.path: empty path");
}

TEST(DatasetErrors, InstructionNotAString) {
  EXPECT_EQ(
      error_of(R"([{"scan": "s", "path_id": 7, "path": ["a"], "heading": 0, "instructions": ["go", 1]}])"),
      "data.json: path_id 7.instructions[1]: expected a string");
}

TEST(DatasetErrors, LoadMissingFileNamesIt) {
  try {
    Dataset::load("/nonexistent/R2R_nothing.json");
    FAIL() << "no error";
  } catch (const avln::graph::Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/R2R_nothing.json"), std::string::npos) << e.what();
  }
}

// Validation against the real scans.
std::string validate_error(const std::string& json) {
  try {
    Dataset::parse(json, "bad.json").validate(avln::test::real_scans());
  } catch (const avln::graph::Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(DatasetValidate, UnknownScan) {
  AVLN_REQUIRE_DATA();
  EXPECT_EQ(validate_error(R"([{"scan": "noSuchScan", "path_id": 5, "path": ["a"], "heading": 0}])"),
            "bad.json: path_id 5: unknown scan noSuchScan");
}

TEST(DatasetValidate, UnknownViewpoint) {
  AVLN_REQUIRE_DATA();
  EXPECT_EQ(validate_error(R"([{"scan": "17DRP5sb8fy", "path_id": 5, "path": ["0000"], "heading": 0}])"),
            "bad.json: path_id 5: unknown viewpoint 0000 in scan 17DRP5sb8fy");
}

TEST(DatasetValidate, ConsecutiveViewpointsNotNeighbours) {
  AVLN_REQUIRE_DATA();
  const auto& scan = avln::test::real_scans().scan("17DRP5sb8fy");
  avln::graph::VertexId far = 1;
  while (scan.adjacent(0, far) || !scan.is_node(far)) ++far;
  const std::string a = scan.viewpoint_id(0), b = scan.viewpoint_id(far);
  const std::string json =
      R"([{"scan": "17DRP5sb8fy", "path_id": 5, "path": [")" + a + R"(", ")" + b + R"("], "heading": 0}])";
  EXPECT_EQ(validate_error(json),
            "bad.json: path_id 5: path viewpoints " + a + " -> " + b + " are not neighbours");
}

struct SplitStats {
  std::size_t paths, episodes, scans, four_instruction_paths;
};

SplitStats stats_of(const Dataset& data) {
  std::set<std::string> scans;
  std::size_t four = 0;
  for (const auto& record : data.paths()) {
    scans.insert(record.scan);
    four += record.instructions.size() == 4 ? 1 : 0;
  }
  return {data.paths().size(), data.episodes().size(), scans.size(), four};
}

TEST(DatasetReal, SplitsMatchConventions) {
  AVLN_REQUIRE_DATA();
  const auto dir = avln::test::data_dir() / "R2R";
  const Dataset train = Dataset::load(dir / "R2R_train.json");
  const Dataset val = Dataset::load(dir / "R2R_val_seen.json");
  const Dataset test = Dataset::load(dir / "R2R_test.json");
  const auto& scans = avln::test::real_scans();
  train.validate(scans);
  val.validate(scans);
  test.validate(scans);
  const SplitStats t = stats_of(train), v = stats_of(val), s = stats_of(test);
  EXPECT_EQ(t.paths, 4675u);
  EXPECT_EQ(t.episodes, 14039u);
  EXPECT_EQ(t.scans, 61u);
  EXPECT_EQ(t.four_instruction_paths, 14u);
  EXPECT_EQ(v.paths, 340u);
  EXPECT_EQ(v.episodes, 1021u);
  EXPECT_EQ(v.scans, 56u);
  EXPECT_EQ(v.four_instruction_paths, 1u);
  EXPECT_EQ(s.paths, 1391u);
  EXPECT_EQ(s.episodes, 4173u);
  EXPECT_EQ(s.scans, 18u);
  for (const auto& ep : test.episodes()) ASSERT_FALSE(ep.has_goal()) << ep.instr_id;
  for (const auto& record : test.paths()) ASSERT_FALSE(record.distance.has_value());
  bool has_757_3 = false;
  for (const auto& ep : val.episodes()) has_757_3 |= ep.instr_id == "757_3";
  EXPECT_TRUE(has_757_3);
}

}  // namespace
