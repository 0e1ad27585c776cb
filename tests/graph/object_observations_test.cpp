// Object-annotation observations: hand-checked values on real REVERIE files, encodings, bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <avln/graph/error.hpp>
#include <avln/graph/features/object_observations.hpp>
#include <cmath>
#include <numeric>

#include "test_data.hpp"

namespace {

using avln::graph::FeatureMatrix;
using avln::graph::Normalisation;
using avln::graph::ObjectEncoding;
using avln::graph::ObjectObservations;
using avln::graph::ObjectWeight;
using avln::graph::ScanSet;

constexpr double kImageArea = 640.0 * 480.0;

const ScanSet& three_scans() {
  static const ScanSet scans =
      ScanSet::load(avln::test::data_dir() / "connectivity", {"1LXtFkjw3qL", "SN83YJsR3w2", "ARNzJeq3xxb"});
  return scans;
}

ObjectObservations load_three(const ObjectEncoding& encoding) {
  return ObjectObservations::load(avln::test::data_dir() / "BBox", three_scans(), encoding);
}

std::size_t dim_of(const ObjectObservations& o, const std::string& word) {
  const auto& vocabulary = o.vocabulary();
  const auto found = std::find(vocabulary.begin(), vocabulary.end(), word);
  EXPECT_NE(found, vocabulary.end()) << word;
  return static_cast<std::size_t>(found - vocabulary.begin());
}

float row_sum(const FeatureMatrix& m, int view) { return m.row(view).sum(); }

TEST(ObjectObservationsReal, LoadsAllFilesWithTheirVocabulary) {
  AVLN_REQUIRE_DATA();
  const auto objects = ObjectObservations::load(avln::test::data_dir() / "BBox", avln::test::real_scans());
  EXPECT_EQ(objects.size(), 10567u);
  EXPECT_EQ(objects.missing(), 0u);
  // Words split at '#', counted once per object entry (checked with a Python one-liner over the folder).
  ASSERT_EQ(objects.dim(), 882u);
  const std::vector<std::string> top(objects.vocabulary().begin(), objects.vocabulary().begin() + 6);
  EXPECT_EQ(top, (std::vector<std::string>{"chair", "picture", "window", "table", "cabinet", "pillow"}));
  EXPECT_EQ(objects.vocabulary().back(), "yoga");
  EXPECT_TRUE(objects.has("1LXtFkjw3qL", "3678af49806f4220b821c23d4ec3d33b"));
  EXPECT_FALSE(objects.has("1LXtFkjw3qL", "0000"));
}

// 1LXtFkjw3qL_3678af49806f4220b821c23d4ec3d33b.json:
// {"408": {"name": "light", "visible_pos": [24, 25, 35], "bbox2d": [[308, 0, 81, 60], [167, 0, 90, 41], [445,
// 0, 55, 19]]}} light: view 24 = 81*60/307200 = 0.0158203125, view 25 = 90*41/307200 = 0.01201171875,
//        view 35 = 55*19/307200 = 0.00340169270833; every other entry 0.
TEST(ObjectObservationsReal, SingleObjectAreaFractions) {
  AVLN_REQUIRE_DATA();
  const auto objects = load_three({.min_count = 1});
  const FeatureMatrix m = objects.views("1LXtFkjw3qL", "3678af49806f4220b821c23d4ec3d33b");
  ASSERT_EQ(m.rows(), 36);
  const auto light = static_cast<Eigen::Index>(dim_of(objects, "light"));
  EXPECT_FLOAT_EQ(m(24, light), 0.0158203125f);
  EXPECT_FLOAT_EQ(m(25, light), 0.01201171875f);
  EXPECT_FLOAT_EQ(m(35, light), 0.00340169270833f);
  EXPECT_FLOAT_EQ(m.sum(), 0.0158203125f + 0.01201171875f + 0.00340169270833f);
}

// SN83YJsR3w2_07ede124c32b4d89ba8cc1f01091d322.json: two "box" objects:
// 209: views [7, 8, 9, 10], boxes [[457,321,183,159], [315,284,150,196], ...]
// 211: views [6, 7, 8],     boxes [[446,292,146,173], [285,256,103,166], [97,274,111,176]]
// view 7: (183*159 + 103*166) / 307200 = (29097 + 17098) / 307200 = 0.150374348958
// view 8: (150*196 + 111*176) / 307200 = (29400 + 19536) / 307200 = 0.159296875
TEST(ObjectObservationsReal, SameWordSumsOverObjects) {
  AVLN_REQUIRE_DATA();
  const auto objects = load_three({});
  const FeatureMatrix m = objects.views("SN83YJsR3w2", "07ede124c32b4d89ba8cc1f01091d322");
  const auto box = static_cast<Eigen::Index>(dim_of(objects, "box"));
  EXPECT_FLOAT_EQ(m(7, box), 0.150374348958f);
  EXPECT_FLOAT_EQ(m(8, box), 0.159296875f);
  EXPECT_FLOAT_EQ(m(6, box), float(146 * 173 / kImageArea));
  EXPECT_EQ(m(11, box), 0.0f);

  const auto binary = load_three({.weight = ObjectWeight::binary});
  const FeatureMatrix b = binary.views("SN83YJsR3w2", "07ede124c32b4d89ba8cc1f01091d322");
  EXPECT_EQ(b(7, box), 1.0f);
  EXPECT_EQ(b.sum(), 5.0f);  // views 6..10
}

// ARNzJeq3xxb_a74656ded04545c2b00ab4328c5ff5d6.json: "toilet" and "trash#can", both in views 1, 2, 3;
// view 1: toilet 84*149 = 12516 px, trash#can 47*78 = 3666 px (both words get it).
// none: toilet 0.0407421875, trash = can = 0.01193359375
// l1:   toilet 12516/19848 = 0.630592503, trash = can = 3666/19848 = 0.184703748
// l2:   toilet 12516/sqrt(12516^2 + 2*3666^2) = 0.923874053, trash = can = 0.270607405
TEST(ObjectObservationsReal, MultiWordNamesAndNormalisations) {
  AVLN_REQUIRE_DATA();
  const std::string scan = "ARNzJeq3xxb", vp = "a74656ded04545c2b00ab4328c5ff5d6";
  const auto none = load_three({});
  const auto toilet = static_cast<Eigen::Index>(dim_of(none, "toilet"));
  const auto trash = static_cast<Eigen::Index>(dim_of(none, "trash"));
  const auto can = static_cast<Eigen::Index>(dim_of(none, "can"));
  const FeatureMatrix m = none.views(scan, vp);
  EXPECT_FLOAT_EQ(m(1, toilet), 0.0407421875f);
  EXPECT_FLOAT_EQ(m(1, trash), 0.01193359375f);
  EXPECT_FLOAT_EQ(m(1, can), 0.01193359375f);

  const FeatureMatrix l1 = load_three({.normalisation = Normalisation::l1}).views(scan, vp);
  EXPECT_FLOAT_EQ(l1(1, toilet), 0.630592503f);
  EXPECT_FLOAT_EQ(l1(1, can), 0.184703748f);
  EXPECT_FLOAT_EQ(row_sum(l1, 1), 1.0f);
  EXPECT_EQ(row_sum(l1, 0), 0.0f);  // no object: stays zero

  const FeatureMatrix l2 = load_three({.normalisation = Normalisation::l2}).views(scan, vp);
  EXPECT_FLOAT_EQ(l2(1, toilet), 0.923874053f);
  EXPECT_FLOAT_EQ(l2(1, trash), 0.270607405f);
  EXPECT_FLOAT_EQ(l2.row(2).norm(), 1.0f);
}

TEST(ObjectObservationsReal, CutOffHashingAndGivenVocabulary) {
  AVLN_REQUIRE_DATA();
  const auto all = load_three({});
  const auto cut = load_three({.min_count = 5});
  EXPECT_LT(cut.dim(), all.dim());
  EXPECT_GT(cut.dim(), 0u);
  EXPECT_TRUE(std::equal(cut.vocabulary().begin(), cut.vocabulary().end(), all.vocabulary().begin()));

  const std::string scan = "ARNzJeq3xxb", vp = "a74656ded04545c2b00ab4328c5ff5d6";
  const auto hashed = load_three({.hash_dims = 64});
  EXPECT_EQ(hashed.dim(), 64u);
  EXPECT_TRUE(hashed.vocabulary().empty());
  const FeatureMatrix h = hashed.views(scan, vp);
  EXPECT_FLOAT_EQ(h.row(1).sum(), float((12516.0 + 2 * 3666.0) / kImageArea));  // 3 words, any buckets

  const auto given = load_three({.vocabulary = {"can", "toilet", "not-a-word"}});
  ASSERT_EQ(given.dim(), 3u);
  const FeatureMatrix g = given.views(scan, vp);
  EXPECT_FLOAT_EQ(g(1, 0), 0.01193359375f);
  EXPECT_FLOAT_EQ(g(1, 1), 0.0407421875f);
  EXPECT_EQ(g.col(2).sum(), 0.0f);
}

// ---- bad input, on a tiny generated scan "tinyScan001" of viewpoints aaa, bbb (included), ccc (excluded)

const ScanSet& tiny_scans() {
  static const ScanSet scans = [] {
    const std::string pose0 = "[1,0,0,0, 0,1,0,0, 0,0,1,1.5, 0,0,0,1]";
    const std::string pose1 = "[1,0,0,2, 0,1,0,0, 0,0,1,1.5, 0,0,0,1]";
    const std::string json = R"([
      {"image_id": "aaa", "pose": )" +
                             pose0 + R"(, "included": true, "unobstructed": [false, true, false]},
      {"image_id": "bbb", "pose": )" +
                             pose1 + R"(, "included": true, "unobstructed": [true, false, false]},
      {"image_id": "ccc", "pose": )" +
                             pose1 + R"(, "included": false, "unobstructed": [false, false, false]}])";
    std::vector<avln::graph::Scan> list;
    list.push_back(avln::graph::Scan::parse(json, "tinyScan001", "tinyScan001_connectivity.json"));
    return ScanSet::from_scans(std::move(list), 1);
  }();
  return scans;
}

const std::string kEmptyB = R"({"bbb": {}})";

// Writes aaa with `aaa_json` and bbb empty; returns the folder.
std::filesystem::path tiny_folder(const std::string& name, const std::string& aaa_json) {
  const auto dir = avln::test::temp_dir("objects-" + name);
  avln::test::write_file(dir / "tinyScan001_aaa.json", aaa_json);
  avln::test::write_file(dir / "tinyScan001_bbb.json", kEmptyB);
  return dir;
}

std::string load_error(const std::filesystem::path& dir, const ObjectEncoding& encoding = {}) {
  try {
    ObjectObservations::load(dir, tiny_scans(), encoding);
  } catch (const avln::graph::Error& e) {
    return e.what();
  }
  return "no error";
}

std::string object_json(const std::string& visible, const std::string& boxes) {
  return R"({"aaa": {"7": {"name": "kitchen#cabinet", "visible_pos": )" + visible + R"(, "bbox2d": )" +
         boxes + "}}}";
}

TEST(ObjectObservationsTiny, ValidFolderAndEmptyViewpoint) {
  const auto dir = tiny_folder("valid", object_json("[12]", "[[0, 0, 640, 480]]"));
  const auto objects = ObjectObservations::load(dir, tiny_scans());
  EXPECT_EQ(objects.vocabulary(), (std::vector<std::string>{"cabinet", "kitchen"}));
  const FeatureMatrix a = objects.views("tinyScan001", "aaa");
  EXPECT_EQ(a(12, 0), 1.0f);
  EXPECT_EQ(a(12, 1), 1.0f);
  EXPECT_EQ(a.sum(), 2.0f);
  EXPECT_EQ(objects.views("tinyScan001", "bbb").sum(), 0.0f);
  EXPECT_FALSE(objects.has("tinyScan001", "ccc"));
}

TEST(ObjectObservationsTiny, UnknownViewpointWhenRead) {
  const auto objects = ObjectObservations::load(tiny_folder("read", R"({"aaa": {}})"), tiny_scans());
  try {
    objects.views("tinyScan001", "ccc");
    FAIL() << "no error";
  } catch (const avln::graph::Error& e) {
    EXPECT_NE(std::string(e.what()).find("scan tinyScan001 viewpoint ccc: no object observations"),
              std::string::npos)
        << e.what();
  }
}

TEST(ObjectObservationsTiny, NotJson) {
  const auto dir = tiny_folder("notjson", R"({"aaa": {"7": )");
  const std::string what = load_error(dir);
  EXPECT_NE(what.find("tinyScan001_aaa.json: not valid JSON"), std::string::npos) << what;
}

TEST(ObjectObservationsTiny, ViewIndexOutsideRange) {
  const std::string what = load_error(tiny_folder("view", object_json("[36]", "[[0, 0, 10, 10]]")));
  EXPECT_NE(what.find("tinyScan001_aaa.json: viewpoint aaa object 7.visible_pos[0]: view 36 outside 0..35"),
            std::string::npos)
      << what;
}

TEST(ObjectObservationsTiny, BoxOutsideImage) {
  const std::string what =
      load_error(tiny_folder("box", object_json("[3, 4]", "[[0, 0, 10, 10], [600, 0, 41, 10]]")));
  EXPECT_NE(what.find("tinyScan001_aaa.json: viewpoint aaa object 7.bbox2d[1]: box [600, 0, 41, 10] outside"),
            std::string::npos)
      << what;
}

TEST(ObjectObservationsTiny, EmptyBox) {
  const std::string what = load_error(tiny_folder("emptybox", object_json("[3]", "[[5, 5, 0, 10]]")));
  EXPECT_NE(what.find("tinyScan001_aaa.json: viewpoint aaa object 7.bbox2d[0]: box [5, 5, 0, 10]"),
            std::string::npos)
      << what;
}

TEST(ObjectObservationsTiny, ViewsAndBoxesDiffer) {
  const std::string what = load_error(tiny_folder("lengths", object_json("[3, 4]", "[[0, 0, 10, 10]]")));
  EXPECT_NE(what.find("tinyScan001_aaa.json: viewpoint aaa object 7: visible_pos has 2 views but bbox2d 1"),
            std::string::npos)
      << what;
}

TEST(ObjectObservationsTiny, TopLevelKeyNotTheFileName) {
  const std::string what = load_error(tiny_folder("key", R"({"bbb": {}})"));
  EXPECT_NE(
      what.find("tinyScan001_aaa.json: viewpoint bbb: top-level key does not match the file's viewpoint aaa"),
      std::string::npos)
      << what;
}

TEST(ObjectObservationsTiny, FileNamingAnUnknownViewpoint) {
  const auto dir = tiny_folder("unknown", R"({"aaa": {}})");
  avln::test::write_file(dir / "tinyScan001_zzz.json", R"({"zzz": {}})");
  const std::string what = load_error(dir);
  EXPECT_NE(what.find("tinyScan001_zzz.json: viewpoint zzz: not an included viewpoint of scan tinyScan001"),
            std::string::npos)
      << what;
}

TEST(ObjectObservationsTiny, FileOfAnExcludedViewpoint) {
  const auto dir = tiny_folder("excluded", R"({"aaa": {}})");
  avln::test::write_file(dir / "tinyScan001_ccc.json", R"({"ccc": {}})");
  EXPECT_NE(load_error(dir).find("viewpoint ccc: not an included viewpoint"), std::string::npos);
}

TEST(ObjectObservationsTiny, MissingFileIsAnErrorUnlessAllowed) {
  const auto dir = avln::test::temp_dir("objects-missing");
  avln::test::write_file(dir / "tinyScan001_bbb.json", kEmptyB);
  avln::test::write_file(dir / "otherScan_xyz.json", "not json at all");  // other scans are ignored
  const std::string what = load_error(dir);
  EXPECT_NE(what.find("objects-missing: scan tinyScan001 viewpoint aaa: no object annotation file"),
            std::string::npos)
      << what;
  const auto objects = ObjectObservations::load(dir, tiny_scans(), {.allow_missing = true});
  EXPECT_EQ(objects.missing(), 1u);
  EXPECT_TRUE(objects.has("tinyScan001", "aaa"));
  EXPECT_EQ(objects.views("tinyScan001", "aaa").sum(), 0.0f);
}

TEST(ObjectObservationsTiny, RepeatedWordInGivenVocabulary) {
  const auto dir = tiny_folder("vocab", R"({"aaa": {}})");
  const std::string what = load_error(dir, {.vocabulary = {"a", "b", "a"}});
  EXPECT_NE(what.find("word 'a': appears twice"), std::string::npos) << what;
}

TEST(ObjectObservationsTiny, HashDimsTooLarge) {
  const auto dir = tiny_folder("hash", R"({"aaa": {}})");
  EXPECT_NE(load_error(dir, {.hash_dims = std::size_t{1} << 40})
                .find("ObjectEncoding.hash_dims: 1099511627776 exceeds"),
            std::string::npos);
}

TEST(ObjectObservationsReal, SameResultWithAnyThreadCount) {
  AVLN_REQUIRE_DATA();
  const auto one = load_three({.threads = 1});
  const auto four = load_three({.threads = 4});
  ASSERT_EQ(one.vocabulary(), four.vocabulary());
  for (std::size_t s = 0; s < three_scans().size(); ++s) {
    const auto& scan = three_scans().scan_at(s);
    for (avln::graph::VertexId v = 0; v < scan.size(); ++v) {
      if (!scan.included(v)) continue;
      ASSERT_EQ(one.views(scan.name(), scan.viewpoint_id(v)), four.views(scan.name(), scan.viewpoint_id(v)));
    }
  }
}

}  // namespace
