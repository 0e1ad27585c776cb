// The synthetic world: real loaders on its files, the file formats, determinism, option errors.
#include <gtest/gtest.h>

#include <avln/graph/data/dataset.hpp>
#include <avln/graph/error.hpp>
#include <avln/graph/io.hpp>
#include <avln/graph/scan_set.hpp>
#include <avln/synthetic/synthetic_world.hpp>
#include <cctype>
#include <set>

#include "synthetic_fixture.hpp"

namespace {

using avln::graph::Dataset;
using avln::graph::ScanSet;
using avln::graph::SyntheticWorld;
using avln::graph::SyntheticWorldOptions;
using avln::test::default_world;

bool is_hex32(std::string_view s) {
  return s.size() == 32 &&
         std::all_of(s.begin(), s.end(), [](char c) { return std::isxdigit(c) && !std::isupper(c); });
}

TEST(SyntheticWorld, DefaultWorldHasTheDocumentedShape) {
  const auto& w = default_world();
  const auto& s = w.world.summary();
  EXPECT_EQ(s.houses, 12u);
  EXPECT_EQ(s.unseen_houses, 4u);
  EXPECT_EQ(w.world.train_scans().size(), 8u);
  EXPECT_EQ(w.world.unseen_scans().size(), 4u);
  EXPECT_EQ(s.paths.at("train"), 8u * 25u);
  EXPECT_EQ(s.instructions.at("train"), 3u * 8u * 25u);
  EXPECT_EQ(s.paths.at("val_seen"), 8u * 4u);
  EXPECT_EQ(s.paths.at("val_unseen"), 4u * 10u);
  EXPECT_EQ(s.paths.at("test"), 4u * 10u);
  EXPECT_GE(s.viewpoints, 12u * 20u);
  EXPECT_LE(s.viewpoints, 12u * 70u);
}

TEST(SyntheticWorld, ConnectivityLoadsWithScanSet) {
  const auto& w = default_world();
  const ScanSet scans = ScanSet::load(w.dir / "connectivity");
  ASSERT_EQ(scans.size(), 12u);
  std::vector<std::string> expected = w.world.train_scans();
  expected.insert(expected.end(), w.world.unseen_scans().begin(), w.world.unseen_scans().end());
  for (std::size_t i = 0; i < scans.size(); ++i) {
    const auto& scan = scans.scan_at(i);
    EXPECT_EQ(scan.name(), expected[i]);
    EXPECT_EQ(scan.name().size(), 11u);
    EXPECT_TRUE(scan.isolated_viewpoints().empty()) << scan.name();
    EXPECT_EQ(scan.num_nodes(), scan.num_included()) << scan.name();
  }
  EXPECT_EQ(w.world.files().at("connectivity/scans.txt").back(), '\n');
}

TEST(SyntheticWorld, ConnectivityEntriesHaveTheRealFields) {
  const auto& w = default_world();
  simdjson::dom::parser parser;
  for (const std::string& scan : w.world.train_scans()) {
    auto root = avln::test::parse_file(parser, w.world, "connectivity/" + scan + "_connectivity.json");
    const std::size_t n = root.get_array().size();
    std::set<std::string> ids;
    for (auto entry : root.get_array()) {
      const std::string id{std::string_view(entry["image_id"])};
      EXPECT_TRUE(is_hex32(id)) << id;
      ids.insert(id);
      auto pose = entry["pose"].get_array();
      ASSERT_EQ(pose.size(), 16u);
      std::vector<double> p;
      for (auto x : pose) p.push_back(double(x));
      EXPECT_EQ(p[12], 0.0);
      EXPECT_EQ(p[13], 0.0);
      EXPECT_EQ(p[14], 0.0);
      EXPECT_EQ(p[15], 1.0);
      // A rotation about z: orthonormal upper-left 3x3.
      EXPECT_NEAR(p[0] * p[0] + p[4] * p[4], 1.0, 1e-5);
      EXPECT_EQ(p[10], 1.0);
      const double height = double(entry["height"]);
      EXPECT_GT(height, 1.0);
      EXPECT_LT(height, 2.0);
      EXPECT_EQ(entry["visible"].get_array().size(), n);
      EXPECT_EQ(entry["unobstructed"].get_array().size(), n);
      (void)bool(entry["included"]);
    }
    EXPECT_EQ(ids.size(), n) << scan;
  }
}

TEST(SyntheticWorld, VisibleAndUnobstructedAreSymmetricAndNested) {
  const auto& w = default_world();
  simdjson::dom::parser parser;
  for (const std::string& scan : w.world.train_scans()) {
    auto root = avln::test::parse_file(parser, w.world, "connectivity/" + scan + "_connectivity.json");
    std::vector<std::vector<bool>> visible, unobstructed;
    for (auto entry : root.get_array()) {
      visible.emplace_back();
      unobstructed.emplace_back();
      for (auto b : entry["visible"].get_array()) visible.back().push_back(bool(b));
      for (auto b : entry["unobstructed"].get_array()) unobstructed.back().push_back(bool(b));
    }
    for (std::size_t i = 0; i < visible.size(); ++i) {
      EXPECT_FALSE(unobstructed[i][i]);
      for (std::size_t j = 0; j < visible.size(); ++j) {
        EXPECT_EQ(visible[i][j], visible[j][i]);
        EXPECT_EQ(unobstructed[i][j], unobstructed[j][i]);
        if (unobstructed[i][j]) {
          EXPECT_TRUE(visible[i][j]) << scan << " " << i << " " << j;
        }
      }
    }
  }
}

TEST(SyntheticWorld, BBoxFilesExistExactlyForIncludedViewpoints) {
  const auto& w = default_world();
  const ScanSet scans = ScanSet::load(w.dir / "connectivity");
  std::size_t bbox_files = 0;
  for (const auto& [path, content] : w.world.files()) bbox_files += path.starts_with("BBox/") ? 1 : 0;
  std::size_t included = 0;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    const auto& scan = scans.scan_at(i);
    for (avln::graph::VertexId v = 0; v < scan.size(); ++v) {
      const std::string file = "BBox/" + scan.name() + "_" + scan.viewpoint_id(v) + ".json";
      EXPECT_EQ(w.world.files().count(file), scan.included(v) ? 1u : 0u) << file;
      included += scan.included(v) ? 1 : 0;
    }
  }
  EXPECT_EQ(bbox_files, included);
}

TEST(SyntheticWorld, BBoxViewsAndBoxesAreValid) {
  const auto& w = default_world();
  simdjson::dom::parser parser;
  std::size_t objects = 0, seen = 0;
  for (const auto& [path, content] : w.world.files()) {
    if (!path.starts_with("BBox/")) continue;
    const std::string viewpoint = path.substr(path.rfind('_') + 1, 32);
    simdjson::dom::object root = parser.parse(content).get_object();
    ASSERT_EQ(root.size(), 1u) << path;
    auto [key, value] = *root.begin();
    EXPECT_EQ(std::string(key), viewpoint);
    std::map<std::string, std::string> names;
    for (auto [id, object] : value.get_object()) {
      ++objects;
      const std::string id_text(id);
      EXPECT_TRUE(!id_text.empty() && std::all_of(id_text.begin(), id_text.end(), ::isdigit)) << id_text;
      const std::string name{std::string_view(object["name"])};
      EXPECT_EQ(name.find(' '), std::string::npos) << name;
      auto views = object["visible_pos"].get_array();
      auto boxes = object["bbox2d"].get_array();
      ASSERT_EQ(views.size(), boxes.size()) << path;
      seen += views.size() > 0 ? 1 : 0;
      int64_t previous = -1;
      for (auto v : views) {
        const int64_t view = int64_t(v);
        EXPECT_GT(view, previous) << path;  // ascending, no duplicates
        EXPECT_LT(view, 36);
        previous = view;
      }
      for (auto b : boxes) {
        std::vector<int64_t> xywh;
        for (auto x : b.get_array()) xywh.push_back(int64_t(x));
        ASSERT_EQ(xywh.size(), 4u);
        EXPECT_GE(xywh[0], 0);
        EXPECT_GE(xywh[1], 0);
        EXPECT_GT(xywh[2], 0);
        EXPECT_GT(xywh[3], 0);
        EXPECT_LE(xywh[0] + xywh[2], 640);
        EXPECT_LE(xywh[1] + xywh[3], 480);
      }
    }
  }
  EXPECT_GT(objects, 0u);
  EXPECT_GT(seen, objects / 2);
}

TEST(SyntheticWorld, ObjectNamesComeFromTheRealVocabulary) {
  AVLN_REQUIRE_DATA();
  std::set<std::string> real;
  simdjson::dom::parser parser;
  for (const auto& entry : std::filesystem::directory_iterator(avln::test::data_dir() / "BBox")) {
    const std::string text = avln::graph::read_text_file(entry.path());
    for (auto [vp, objects] : parser.parse(text).get_object())
      for (auto [id, object] : objects.get_object())
        real.insert(std::string(std::string_view(object["name"])));
  }
  const auto& w = default_world();
  std::set<std::string> used;
  for (const auto& [path, content] : w.world.files()) {
    if (!path.starts_with("BBox/")) continue;
    for (auto [vp, objects] : parser.parse(content).get_object())
      for (auto [id, object] : objects.get_object())
        used.insert(std::string(std::string_view(object["name"])));
  }
  EXPECT_GE(used.size(), 30u);
  for (const std::string& name : used) EXPECT_TRUE(real.count(name)) << name;
}

TEST(SyntheticWorld, DatasetLoaderReadsEverySplitAndValidates) {
  const auto& w = default_world();
  const ScanSet scans = ScanSet::load(w.dir / "connectivity");
  for (const std::string split : {"train", "val_seen", "val_unseen", "test"}) {
    const Dataset data = Dataset::load(w.dir / "R2R" / ("R2R_" + split + ".json"));
    EXPECT_EQ(data.paths().size(), w.world.summary().paths.at(split)) << split;
    EXPECT_EQ(data.episodes().size(), w.world.summary().instructions.at(split)) << split;
    EXPECT_NO_THROW(data.validate(scans)) << split;
    for (const auto& ep : data.episodes()) EXPECT_EQ(ep.has_goal(), split != "test");
  }
}

TEST(SyntheticWorld, GeometryHasWallsRoomsAndDoorsAroundTheViewpoints) {
  const auto& w = default_world();
  const ScanSet scans = ScanSet::load(w.dir / "connectivity");
  simdjson::dom::parser parser;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    const auto& scan = scans.scan_at(i);
    auto root = avln::test::parse_file(parser, w.world, "geometry/" + scan.name() + "_geometry.json");
    EXPECT_EQ(std::string_view(root["scan"]), scan.name());
    auto box_of = [](simdjson::dom::element e) {
      std::vector<double> b;
      for (auto x : e.get_array()) b.push_back(double(x));
      return b;
    };
    std::vector<std::vector<double>> walls, rooms;
    for (auto wall : root["walls"].get_array()) walls.push_back(box_of(wall["box"]));
    std::map<std::string, int> kinds;
    for (auto room : root["rooms"].get_array()) {
      rooms.push_back(box_of(room["box"]));
      ++kinds[std::string(std::string_view(room["kind"]))];
    }
    EXPECT_GE(walls.size(), 4u);
    EXPECT_GE(root["doors"].get_array().size(), rooms.size() - root["floors"].get_array().size());
    // Ambiguity: some room has two doors out.
    std::map<int64_t, int> doors_of;
    for (auto door : root["doors"].get_array())
      for (auto room : door["rooms"].get_array()) ++doors_of[int64_t(room)];
    EXPECT_TRUE(std::any_of(doors_of.begin(), doors_of.end(), [](const auto& d) { return d.second >= 2; }))
        << scan.name();
    // Ambiguity: some kind appears twice.
    EXPECT_TRUE(std::any_of(kinds.begin(), kinds.end(), [](const auto& k) { return k.second >= 2; }))
        << scan.name();
    for (avln::graph::VertexId v = 0; v < scan.size(); ++v) {
      const auto& p = scan.position(v);
      const bool in_room = std::any_of(rooms.begin(), rooms.end(), [&](const auto& b) {
        return p.x() >= b[0] && p.x() <= b[3] && p.y() >= b[1] && p.y() <= b[4] && p.z() >= b[2] &&
               p.z() <= b[5] + 3;
      });
      EXPECT_TRUE(in_room) << scan.name() << " " << v;
      for (const auto& b : walls) {
        const bool inside =
            p.x() > b[0] && p.x() < b[3] && p.y() > b[1] && p.y() < b[4] && p.z() > b[2] && p.z() < b[5];
        EXPECT_FALSE(inside) << scan.name() << " viewpoint " << v << " inside a wall";
      }
    }
  }
}

TEST(SyntheticWorld, SomeHousesHaveStairs) {
  const auto& w = default_world();
  simdjson::dom::parser parser;
  std::size_t with_stairs = 0;
  for (const auto& [path, content] : w.world.files()) {
    if (!path.starts_with("geometry/")) continue;
    auto root = parser.parse(content);
    const std::size_t floors = root["floors"].get_array().size();
    EXPECT_EQ(root["stairs"].get_array().size(), floors - 1) << path;
    with_stairs += floors == 2 ? 1 : 0;
  }
  EXPECT_GE(with_stairs, 1u);
}

TEST(SyntheticWorld, SameSeedSameBytes) {
  const auto a = SyntheticWorld::generate(avln::test::small_world(5));
  const auto b = SyntheticWorld::generate(avln::test::small_world(5));
  EXPECT_EQ(a.files(), b.files());
  EXPECT_EQ(default_world().world.files(), SyntheticWorld::generate({}).files());
}

TEST(SyntheticWorld, DifferentSeedDifferentFiles) {
  const auto a = SyntheticWorld::generate(avln::test::small_world(5));
  const auto b = SyntheticWorld::generate(avln::test::small_world(6));
  EXPECT_NE(a.files(), b.files());
  EXPECT_NE(a.files().at("R2R/R2R_train.json"), b.files().at("R2R/R2R_train.json"));
  EXPECT_NE(a.train_scans(), b.train_scans());
}

TEST(SyntheticWorld, HousesDoNotDependOnRouteCounts) {
  auto options = avln::test::small_world(9);
  const auto a = SyntheticWorld::generate(options);
  options.train_paths_per_house = 7;
  const auto b = SyntheticWorld::generate(options);
  const std::string file = "connectivity/" + a.train_scans().front() + "_connectivity.json";
  EXPECT_EQ(a.files().at(file), b.files().at(file));
  EXPECT_NE(a.files().at("R2R/R2R_train.json"), b.files().at("R2R/R2R_train.json"));
}

TEST(SyntheticWorld, WrittenFilesEqualTheFilesInMemory) {
  const auto& w = default_world();
  for (const auto& [path, content] : w.world.files()) {
    ASSERT_EQ(avln::graph::read_text_file(w.dir / path), content) << path;
  }
}

// --- option errors: one test each, the message names the generator and the option ---

void expect_option_error(const SyntheticWorldOptions& options, const std::string& expected) {
  try {
    SyntheticWorld::generate(options);
    FAIL() << "no error for " << expected;
  } catch (const avln::graph::Error& e) {
    EXPECT_EQ(e.file(), "synthetic world");
    EXPECT_EQ(std::string(e.what()), expected);
  }
}

TEST(SyntheticWorldOptions, NoHouses) {
  SyntheticWorldOptions o;
  o.houses = 0;
  expect_option_error(o, "synthetic world: houses: must be in 1..1000, got 0");
}

TEST(SyntheticWorldOptions, MoreUnseenThanHouses) {
  SyntheticWorldOptions o;
  o.houses = 3;
  o.unseen_houses = 4;
  expect_option_error(o, "synthetic world: unseen houses: must be in 0..3 (the number of houses), got 4");
}

TEST(SyntheticWorldOptions, NegativePaths) {
  SyntheticWorldOptions o;
  o.train_paths_per_house = -1;
  expect_option_error(o, "synthetic world: train paths per house: must be in 0..10000, got -1");
}

TEST(SyntheticWorldOptions, NoInstructions) {
  SyntheticWorldOptions o;
  o.instructions_per_path = 0;
  expect_option_error(o, "synthetic world: instructions per path: must be in 1..10, got 0");
}

TEST(SyntheticWorldOptions, RoomRangeReversed) {
  SyntheticWorldOptions o;
  o.min_rooms = 8;
  o.max_rooms = 6;
  expect_option_error(o, "synthetic world: rooms: need 4 <= min_rooms <= max_rooms <= 12, got 8..6");
}

TEST(SyntheticWorldOptions, TwoFloorFractionOutOfRange) {
  SyntheticWorldOptions o;
  o.two_floor_fraction = 1.5;
  expect_option_error(o, "synthetic world: two floor fraction: must be in [0, 1], got 1.5");
}

TEST(SyntheticWorldOptions, SpacingTooSmall) {
  SyntheticWorldOptions o;
  o.viewpoint_spacing = 0.2;
  expect_option_error(o, "synthetic world: viewpoint spacing: must be in [1, 4] m, got 0.2");
}

TEST(SyntheticWorldOptions, EdgeRangeBelowSpacing) {
  SyntheticWorldOptions o;
  o.max_edge_length = 2.0;
  expect_option_error(o,
                      "synthetic world: max edge length: must be in [viewpoint spacing + 0.5, 10] m, got 2");
}

TEST(SyntheticWorld, WriteIntoAFileFailsWithTheFolderNamed) {
  const auto dir = avln::test::temp_dir("synthetic-write-error");
  avln::test::write_file(dir / "blocker", "x");
  const auto world = SyntheticWorld::generate(avln::test::small_world(1));
  try {
    world.write(dir / "blocker");
    FAIL() << "no error";
  } catch (const avln::graph::Error& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "blocker").string()), std::string::npos) << e.what();
  }
}

}  // namespace
