// Instructions of the synthetic world agree with their routes: the first turn, the stairs, the goal
// landmark; they are sentences with paraphrase variety.
#include <gtest/gtest.h>

#include <avln/graph/data/dataset.hpp>
#include <avln/graph/data/tokenizer.hpp>
#include <avln/graph/scan_set.hpp>
#include <cctype>
#include <cmath>
#include <numbers>
#include <set>

#include "synthetic_fixture.hpp"

namespace {

using avln::graph::Dataset;
using avln::graph::ScanSet;
using avln::test::default_world;

const ScanSet& world_scans() {
  static const ScanSet scans = ScanSet::load(default_world().dir / "connectivity");
  return scans;
}

std::vector<avln::graph::PathRecord> train_records() {
  return Dataset::load(default_world().dir / "R2R" / "R2R_train.json").paths();
}

// The first clause: up to the first ',', '.' or " and ".
std::string first_clause(const std::string& s) {
  std::size_t end = std::min(s.find(','), s.find('.'));
  end = std::min(end, s.find(" and "));
  return s.substr(0, end);
}

double relative_degrees(double from, double to) {
  return std::remainder(to - from, 2 * std::numbers::pi) * 180 / std::numbers::pi;
}

TEST(SyntheticInstructions, AreSentences) {
  for (const auto& r : train_records()) {
    for (const auto& text : r.instructions) {
      ASSERT_FALSE(text.empty());
      EXPECT_TRUE(std::isupper(static_cast<unsigned char>(text.front()))) << text;
      EXPECT_EQ(text.back(), '.') << text;
      EXPECT_EQ(text.find("  "), std::string::npos) << text;
      EXPECT_EQ(text.find('#'), std::string::npos) << text;
    }
  }
}

TEST(SyntheticInstructions, FirstClauseFollowsTheInitialTurn) {
  const auto& scans = world_scans();
  std::size_t checked = 0;
  for (const auto& r : train_records()) {
    const auto& scan = scans.scan(r.scan);
    const auto& a = scan.position(scan.index(r.path[0]));
    const auto& b = scan.position(scan.index(r.path[1]));
    double move = std::atan2(b.x() - a.x(), b.y() - a.y());
    const double rel = relative_degrees(r.heading, move);
    for (const auto& text : r.instructions) {
      const std::string clause = first_clause(text);
      if (rel > 45 && rel < 135) {
        EXPECT_NE(clause.find("right"), std::string::npos) << rel << ": " << text;
      }
      if (rel < -45 && rel > -135) {
        EXPECT_NE(clause.find("left"), std::string::npos) << rel << ": " << text;
      }
      if (std::fabs(rel) > 155) {
        const bool around =
            clause.find("around") != std::string::npos || clause.find("other way") != std::string::npos;
        EXPECT_TRUE(around) << rel << ": " << text;
      }
      if (std::fabs(rel) < 30) {
        const bool ahead = clause.find("forward") != std::string::npos ||
                           clause.find("straight") != std::string::npos ||
                           clause.find("ahead") != std::string::npos;
        EXPECT_TRUE(ahead) << rel << ": " << text;
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, 600u);
}

TEST(SyntheticInstructions, LevelChangesMentionTheStairs) {
  const auto& scans = world_scans();
  std::size_t climbing = 0;
  for (const std::string split : {"train", "val_seen", "val_unseen"}) {
    const Dataset data = Dataset::load(default_world().dir / "R2R" / ("R2R_" + split + ".json"));
    for (const auto& r : data.paths()) {
      const auto& scan = scans.scan(r.scan);
      bool stairs = false;
      for (std::size_t i = 1; i < r.path.size(); ++i)
        stairs = stairs || std::fabs(scan.position(scan.index(r.path[i])).z() -
                                     scan.position(scan.index(r.path[i - 1])).z()) > 0.5;
      if (!stairs) continue;
      ++climbing;
      for (const auto& text : r.instructions)
        EXPECT_TRUE(text.find("stairs") != std::string::npos || text.find("downstairs") != std::string::npos)
            << text;
    }
  }
  EXPECT_GT(climbing, 0u);
}

TEST(SyntheticInstructions, GoalLandmarkIsSeenFromTheGoal) {
  simdjson::dom::parser parser;
  std::size_t landmarks = 0;
  for (const auto& r : train_records()) {
    const std::string bbox =
        default_world().world.files().at("BBox/" + r.scan + "_" + r.path.back() + ".json");
    std::set<std::string> seen;
    for (auto [vp, objects] : parser.parse(bbox).get_object()) {
      for (auto [id, object] : objects.get_object()) {
        if (object["visible_pos"].get_array().size() == 0) continue;
        std::string name{std::string_view(object["name"])};
        std::replace(name.begin(), name.end(), '#', ' ');
        seen.insert(name);
      }
    }
    for (const auto& text : r.instructions) {
      const std::string marker = " next to the ";
      const auto at = text.rfind(marker);
      if (at == std::string::npos) continue;
      std::string object = text.substr(at + marker.size());
      object = object.substr(0, object.find(" in the "));
      if (object.ends_with(".")) object.pop_back();
      EXPECT_TRUE(seen.count(object)) << object << " not seen from the goal of path " << r.path_id;
      ++landmarks;
    }
  }
  EXPECT_GT(landmarks, 30u);
}

TEST(SyntheticInstructions, HaveParaphraseVarietyAndRoomNames) {
  std::set<std::string> vocabulary, first_words;
  std::size_t with_room = 0, total = 0;
  for (const auto& r : train_records()) {
    for (const auto& text : r.instructions) {
      const auto tokens = avln::graph::split_sentence(text);
      vocabulary.insert(tokens.begin(), tokens.end());
      first_words.insert(tokens.front());
      for (const char* room : {"bedroom", "bathroom", "kitchen", "hallway", "living room", "dining room",
                               "office", "laundry room", "family room"})
        if (text.find(room) != std::string::npos) {
          ++with_room;
          break;
        }
      ++total;
    }
  }
  EXPECT_GE(vocabulary.size(), 80u);
  EXPECT_GE(first_words.size(), 5u);
  EXPECT_GT(with_room, total * 9 / 10);
}

}  // namespace
