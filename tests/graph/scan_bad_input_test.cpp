// Bad connectivity files: each gives one graph::Error line naming the file and the item.
#include <gtest/gtest.h>

#include <avln/graph/error.hpp>
#include <avln/graph/graph_stats.hpp>
#include <avln/graph/scan.hpp>
#include <avln/graph/scan_set.hpp>
#include <cmath>
#include <stdexcept>

#include "random_scan.hpp"
#include "test_data.hpp"

namespace {

using avln::graph::Scan;
using avln::graph::ShortestPaths;

std::string two_viewpoints(const std::string& pose_a = "1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1",
                           const std::string& unobstructed_b = "true,false") {
  return R"([{"image_id":"a","pose":[)" + pose_a +
         R"(],"included":true,"unobstructed":[false,true]},{"image_id":"b","pose":[1,0,0,1,0,1,0,0,0,0,1,0,0,0,0,1],"included":true,"unobstructed":[)" +
         unobstructed_b + "]}]";
}

// Parses `json` and returns the error message ("" if it parsed).
std::string error_of(const std::string& json) {
  try {
    Scan::parse(json, "s", "bad.json");
  } catch (const avln::graph::Error& e) {
    EXPECT_EQ(e.file(), "bad.json");
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    return e.what();
  }
  return "";
}

TEST(ScanBadInput, ValidTwoViewpointFileParses) {
  const Scan scan = Scan::parse(two_viewpoints(), "s", "ok.json");
  EXPECT_EQ(scan.num_edges(), 1u);
  EXPECT_DOUBLE_EQ(scan.edge_length(0, 1), 1.0);
}

TEST(ScanBadInput, NotJson) {
  EXPECT_NE(error_of("this is not json").find("bad.json: not valid JSON"), std::string::npos);
}

TEST(ScanBadInput, Truncated) {
  const std::string full = two_viewpoints();
  EXPECT_NE(error_of(full.substr(0, full.size() / 2)).find("not valid JSON"), std::string::npos);
}

TEST(ScanBadInput, TopLevelNotAList) {
  EXPECT_NE(error_of(R"({"image_id":"a"})").find("top level: expected a JSON array"), std::string::npos);
}

TEST(ScanBadInput, PoseNotSixteenNumbers) {
  EXPECT_NE(error_of(two_viewpoints("1,0,0,0")).find("viewpoint a: pose has 4 numbers, expected 16"),
            std::string::npos);
}

TEST(ScanBadInput, PoseWithWrongType) {
  EXPECT_NE(error_of(two_viewpoints(R"(1,0,0,"x",0,1,0,0,0,0,1,0,0,0,0,1)"))
                .find("viewpoint a: pose[3]: expected a number"),
            std::string::npos);
}

TEST(ScanBadInput, NonFinitePose) {
  // JSON has no NaN; Python writes NaN/Infinity tokens, which are rejected as invalid JSON, and an
  // overflowing literal is rejected as a number out of range.
  EXPECT_NE(error_of(two_viewpoints("1,0,0,NaN,0,1,0,0,0,0,1,0,0,0,0,1")).find("bad.json"),
            std::string::npos);
  EXPECT_NE(error_of(two_viewpoints("1,0,0,Infinity,0,1,0,0,0,0,1,0,0,0,0,1")).find("bad.json"),
            std::string::npos);
  EXPECT_NE(error_of(two_viewpoints("1,0,0,1e999,0,1,0,0,0,0,1,0,0,0,0,1")).find("bad.json"),
            std::string::npos);
}

TEST(ScanBadInput, UnobstructedOfWrongLength) {
  EXPECT_NE(error_of(two_viewpoints("1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1", "true"))
                .find("viewpoint b: unobstructed: has 1 entries, expected 2"),
            std::string::npos);
}

TEST(ScanBadInput, UnobstructedWithWrongType) {
  EXPECT_NE(error_of(two_viewpoints("1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1", "1,0"))
                .find("unobstructed[0]: expected true or false"),
            std::string::npos);
}

TEST(ScanBadInput, AsymmetricUnobstructed) {
  EXPECT_NE(error_of(two_viewpoints("1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1", "false,false"))
                .find("viewpoints a -> b: asymmetric unobstructed"),
            std::string::npos);
}

TEST(ScanBadInput, DuplicateViewpointIds) {
  std::string json = two_viewpoints();
  json.replace(json.find("\"b\""), 3, "\"a\"");
  EXPECT_NE(error_of(json).find("viewpoint a: duplicate viewpoint id"), std::string::npos);
}

TEST(ScanBadInput, MissingField) {
  std::string json = two_viewpoints();
  json.replace(json.find("\"included\""), 10, "\"inclxded\"");
  EXPECT_NE(error_of(json).find("viewpoint a: missing field 'included'"), std::string::npos);
}

TEST(ScanBadInput, UnknownViewpointAndScan) {
  const Scan scan = Scan::parse(two_viewpoints(), "s", "ok.json");
  try {
    scan.index("zzz");
    FAIL();
  } catch (const avln::graph::Error& e) {
    EXPECT_STREQ(e.what(), "s: viewpoint zzz: unknown viewpoint");
  }
  auto set = avln::graph::ScanSet::from_scans({Scan::parse(two_viewpoints(), "s", "ok.json")});
  EXPECT_THROW(set.scan("nope"), avln::graph::Error);
  EXPECT_THROW(set.paths("nope"), avln::graph::Error);
}

TEST(ScanBadInput, MissingFileAndFolder) {
  const auto dir = avln::test::temp_dir("scan-bad-input");
  EXPECT_THROW(Scan::load(dir / "nope_connectivity.json"), avln::graph::Error);
  EXPECT_THROW(avln::graph::ScanSet::load(dir / "missing"), avln::graph::Error);
  EXPECT_THROW(avln::graph::ScanSet::load(dir), avln::graph::Error);  // no scans at all
  avln::test::write_file(dir / "scans.txt", "ghost\n");
  try {
    avln::graph::ScanSet::load(dir);
    FAIL();
  } catch (const avln::graph::Error& e) {
    EXPECT_NE(std::string(e.what()).find("ghost_connectivity.json: scan ghost: connectivity file not found"),
              std::string::npos);
  }
}

TEST(ScanBadInput, MissingFolderWithScanNamesNamesTheFolder) {
  const auto missing = avln::test::temp_dir("scan-bad-input-folder") / "missing";
  for (const std::vector<std::string>& names :
       {std::vector<std::string>{}, std::vector<std::string>{"ghost"}}) {
    try {
      avln::graph::ScanSet::load(missing, names);
      FAIL();
    } catch (const avln::graph::Error& e) {
      EXPECT_EQ(e.file(), missing.string());
      EXPECT_EQ(std::string(e.what()), missing.string() + ": not a directory");
    }
  }
}

TEST(ScanBadInput, NoVertexIndexIsOutOfRange) {
  const Scan scan = Scan::parse(two_viewpoints(), "s", "ok.json");
  EXPECT_THROW((void)scan.degree(avln::graph::kNoVertex), std::out_of_range);
  EXPECT_THROW((void)scan.neighbors(avln::graph::kNoVertex), std::out_of_range);
  EXPECT_THROW((void)scan.degree(2), std::out_of_range);
}

TEST(ScanBadInput, ScanListedTwice) {
  const auto dir = avln::test::temp_dir("scan-listed-twice");
  avln::test::write_file(dir / "s_connectivity.json", two_viewpoints());
  try {
    avln::graph::ScanSet::load(dir, {"s", "s"});
    FAIL();
  } catch (const avln::graph::Error& e) {
    EXPECT_EQ(std::string(e.what()), dir.string() + ": scan s: listed twice");
  }
}

TEST(ScanBadInput, EdgeLengthQuantileOutsideUnitInterval) {
  const Scan scan = Scan::parse(two_viewpoints(), "s", "ok.json");
  const ShortestPaths paths(scan);
  const avln::graph::GraphStats stats = avln::graph::compute_stats(scan, paths);
  EXPECT_DOUBLE_EQ(stats.edge_length_quantile(1.0), 1.0);
  for (const double q : {-0.1, 1.5, std::nan("")}) {
    try {
      (void)stats.edge_length_quantile(q);
      FAIL() << q;
    } catch (const avln::graph::Error& e) {
      EXPECT_NE(std::string(e.what()).find("s: quantile "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(": outside [0, 1]"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
