// Instructions for synthetic routes from a small grammar: turns from the relative headings (left,
// right, straight, around), stairs up or down, rooms left and entered, objects passed, and the goal
// landmark, each rendered with paraphrase variety.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>
#include <set>

#include "synthetic_house.hpp"

namespace avln::graph::synth {
namespace {

enum class Kind { forward, turn, exit, enter, stairs, pass };

struct Event {
  Kind kind;
  std::string what;    // turn direction, room kind, object text, "up"/"down"
  bool other = false;  // Enter: a room of the same kind as the one just left
};

struct Goal {
  std::string landmark;  // object text, or empty
  std::string room;      // room kind ("other <kind>" for a second room of the kind just left), or empty
  bool doorway = false;
};

std::string text_of(const std::string& label) {
  std::string out = label;
  std::replace(out.begin(), out.end(), '#', ' ');
  return out;
}

const std::set<std::string>& minor_objects() {
  static const std::set<std::string> names{"light", "toilet#paper", "cushion", "pillow", "towel"};
  return names;
}

// The nearest visible object within `range` of a viewpoint that is not yet mentioned.
std::string landmark(const House& house, const std::vector<Sighting>& seen, double range,
                     const std::set<std::string>& mentioned) {
  const Sighting* best = nullptr;
  for (const Sighting& s : seen) {
    const std::string& name = house.objects[static_cast<std::size_t>(s.object)].name;
    if (s.views.empty() || s.distance > range || minor_objects().count(name) || mentioned.count(name))
      continue;
    if (!best || s.distance < best->distance) best = &s;
  }
  return best ? house.objects[static_cast<std::size_t>(best->object)].name : std::string();
}

// Left, right, around or straight; `straight` up to `threshold` degrees either way.
std::string turn_of(double from, double to, double threshold) {
  const double rel = std::remainder(to - from, 2 * std::numbers::pi);  // [-pi, pi], positive = right
  const double deg = rel * 180 / std::numbers::pi;
  if (std::fabs(deg) <= threshold) return "straight";
  if (std::fabs(deg) >= 145) return "around";
  return deg > 0 ? "right" : "left";
}

class Describer {
 public:
  Describer(const House& house, const Scan& scan, const std::vector<std::vector<Sighting>>& sightings,
            const Route& route)
      : house_(house) {
    const auto& path = route.path;
    std::set<std::string> mentioned;
    double heading = route.heading;
    int inside = room_of(path.front());
    for (std::size_t i = 1; i < path.size(); ++i) {
      const Eigen::Vector3d& a = scan.position(path[i - 1]);
      const Eigen::Vector3d& b = scan.position(path[i]);
      const double h = heading_of(a, b);
      // The first turn is from the initial heading; later ones only when clearly a turn.
      const std::string turn = turn_of(heading, h, i == 1 ? 35.0 : 50.0);
      heading = h;
      if (i == 1 && turn == "straight") events_.push_back({Kind::forward, ""});
      if (turn != "straight") events_.push_back({Kind::turn, turn});
      const Viewpoint& v = house.viewpoints[path[i]];
      if (std::fabs(b.z() - a.z()) > 0.5) {
        if (events_.empty() || events_.back().kind != Kind::stairs)
          events_.push_back({Kind::stairs, b.z() > a.z() ? "up" : "down"});
        inside = -1;
      } else if (v.place == Place::door) {
        if (inside >= 0) events_.push_back({Kind::exit, kind(inside)});
        left_ = inside >= 0 ? inside : left_;
        inside = -1;
      } else if (v.place == Place::room && v.where != inside) {
        if (inside >= 0) {
          events_.push_back({Kind::exit, kind(inside)});
          left_ = inside;
        }
        const bool other = left_ >= 0 && left_ != v.where && kind(left_) == kind(v.where);
        events_.push_back({Kind::enter, kind(v.where), other});
        inside = v.where;
      }
      if (i + 1 < path.size()) {
        const std::string passed = landmark(house, sightings[path[i]], 2.0, mentioned);
        if (!passed.empty()) {
          events_.push_back({Kind::pass, text_of(passed)});
          mentioned.insert(passed);
        }
      }
    }
    const Viewpoint& goal = house.viewpoints[path.back()];
    const std::string end = landmark(house, sightings[path.back()], 2.5, mentioned);
    goal_.landmark = end.empty() ? "" : text_of(end);
    goal_.doorway = goal.place == Place::door;
    if (goal.place == Place::room) goal_.room = kind(goal.where);
    if (goal_.doorway) {
      const Door& d = house.doors[static_cast<std::size_t>(goal.where)];
      const int ahead = d.room_a == left_ ? d.room_b : d.room_a;
      goal_.room = kind(ahead);
      if (left_ >= 0 && ahead != left_ && kind(left_) == goal_.room) goal_.room = "other " + goal_.room;
    }
  }

  std::string render(Random& rng) const {
    const double keep_pass = rng.uniform(0.1, 0.7);
    const int most_passes = rng.between(0, 2);
    const double keep_turn = rng.uniform(0.3, 0.8);
    std::vector<std::string> clauses;
    int passes = 0;
    for (std::size_t i = 0; i < events_.size(); ++i) {
      const Event& e = events_[i];
      switch (e.kind) {
        case Kind::forward:
          clauses.push_back(rng.pick(std::vector<std::string>{
              "walk forward", "go straight", "head straight ahead", "walk straight", "move forward"}));
          break;
        case Kind::turn:
          if (i > 0 && !rng.chance(keep_turn)) break;
          clauses.push_back(turn(e.what, rng));
          break;
        case Kind::exit:
          if (i + 2 < events_.size() && events_[i + 1].kind == Kind::turn &&
              events_[i + 2].kind == Kind::enter) {
            const Event& next = events_[i + 2];
            const std::string into = (next.other ? "the other " : "the ") + next.what;
            const std::string& side = events_[i + 1].what;
            clauses.push_back(
                side == "around"
                    ? "leave the " + e.what + ", turn around and go into " + into
                    : rng.pick(std::vector<std::string>{
                          "exit the " + e.what + " and turn " + side + " into " + into,
                          "leave the " + e.what + " and go " + side + " into " + into,
                          "walk out of the " + e.what + " and take a " + side + " into " + into}));
            i += 2;
          } else if (i + 1 < events_.size() && events_[i + 1].kind == Kind::enter) {
            const Event& next = events_[i + 1];
            const std::string into = (next.other ? "the other " : "the ") + next.what;
            clauses.push_back(rng.pick(std::vector<std::string>{
                "walk out of the " + e.what + " into " + into, "leave the " + e.what + " and go into " + into,
                "go through the door into " + into, "exit the " + e.what + " and enter " + into}));
            ++i;
          } else {
            clauses.push_back(rng.pick(std::vector<std::string>{"exit the " + e.what, "leave the " + e.what,
                                                                "walk out of the " + e.what,
                                                                "go out the door of the " + e.what}));
          }
          break;
        case Kind::enter: {
          const std::string room = (e.other ? "the other " : "the ") + e.what;
          if (i + 2 < events_.size() && events_[i + 1].kind == Kind::exit &&
              events_[i + 2].kind == Kind::enter) {
            // Straight through a room: "walk through the hallway into the kitchen".
            const Event& next = events_[i + 2];
            const std::string into = (next.other ? "the other " : "the ") + next.what;
            clauses.push_back(rng.pick(std::vector<std::string>{"walk through " + room + " into " + into,
                                                                "go through " + room + " to " + into,
                                                                "cross " + room + " into " + into}));
            i += 2;
            break;
          }
          clauses.push_back(rng.pick(std::vector<std::string>{"enter " + room, "walk into " + room,
                                                              "go into " + room, "head into " + room,
                                                              "step into " + room, "continue into " + room}));
          break;
        }
        case Kind::stairs:
          clauses.push_back(
              e.what == "up" ? rng.pick(std::vector<std::string>{"go up the stairs", "walk up the stairs",
                                                                 "climb the stairs", "take the stairs up"})
                             : rng.pick(std::vector<std::string>{"go down the stairs", "walk down the stairs",
                                                                 "take the stairs down", "head downstairs"}));
          break;
        case Kind::pass:
          if (passes >= most_passes || !rng.chance(keep_pass)) break;
          ++passes;
          clauses.push_back(rng.pick(std::vector<std::string>{
              "walk past the " + e.what, "go past the " + e.what, "pass the " + e.what,
              "continue past the " + e.what, "walk by the " + e.what, "go by the " + e.what}));
          break;
      }
    }
    clauses.push_back(stop(rng));
    return join(clauses, rng);
  }

 private:
  int room_of(VertexId v) const {
    const Viewpoint& p = house_.viewpoints[v];
    return p.place == Place::room ? p.where : -1;
  }
  const std::string& kind(int room) const { return house_.rooms[static_cast<std::size_t>(room)].kind; }

  static std::string turn(const std::string& direction, Random& rng) {
    if (direction == "around")
      return rng.pick(
          std::vector<std::string>{"turn around", "turn all the way around", "turn to face the other way"});
    return rng.pick(std::vector<std::string>{"turn " + direction, "make a " + direction,
                                             "take a " + direction, "turn to your " + direction,
                                             "go " + direction});
  }

  std::string stop(Random& rng) const {
    const std::string verb = rng.pick(std::vector<std::string>{"stop", "wait", "stand"});
    if (goal_.doorway)
      return rng.pick(std::vector<std::string>{verb + " in the doorway",
                                               verb + " in the doorway of the " + goal_.room,
                                               verb + " at the door to the " + goal_.room});
    if (!goal_.landmark.empty()) {
      std::string out = rng.pick(std::vector<std::string>{
          verb + " next to the " + goal_.landmark, verb + " by the " + goal_.landmark,
          verb + " in front of the " + goal_.landmark, verb + " near the " + goal_.landmark,
          verb + " when you reach the " + goal_.landmark});
      if (!goal_.room.empty() && rng.chance(0.3)) out += " in the " + goal_.room;
      return out;
    }
    return rng.pick(std::vector<std::string>{verb + " in the " + goal_.room,
                                             verb + " inside the " + goal_.room,
                                             "stop once you are in the " + goal_.room});
  }

  static std::string join(const std::vector<std::string>& clauses, Random& rng) {
    std::string out;
    bool sentence_start = true;
    int in_sentence = 0;
    for (std::size_t i = 0; i < clauses.size(); ++i) {
      std::string c = clauses[i];
      if (sentence_start) c[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(c[0])));
      out += c;
      ++in_sentence;
      if (i + 1 == clauses.size()) break;
      const bool last = i + 2 == clauses.size();
      if (in_sentence >= 2 && rng.chance(0.6)) {
        out += ". ";
        sentence_start = true;
        in_sentence = 0;
      } else {
        out += last ? rng.pick(std::vector<std::string>{" and ", ", then ", " and "})
                    : rng.pick(std::vector<std::string>{", ", " and ", ", then "});
        sentence_start = false;
      }
    }
    return out + ".";
  }

  const House& house_;
  std::vector<Event> events_;
  Goal goal_;
  int left_ = -1;  // the last room left
};

}  // namespace

std::vector<std::string> describe_route(const House& house, const Scan& scan,
                                        const std::vector<std::vector<Sighting>>& sightings,
                                        const Route& route, Random& rng, int count) {
  const Describer describer(house, scan, sightings, route);
  std::vector<std::string> out;
  for (int attempt = 0; attempt < 20 * count && static_cast<int>(out.size()) < count; ++attempt) {
    std::string text = describer.render(rng);
    if (std::find(out.begin(), out.end(), text) == out.end()) out.push_back(std::move(text));
  }
  while (static_cast<int>(out.size()) < count) out.push_back(out.back());
  return out;
}

}  // namespace avln::graph::synth
