// The episode plan (episode_plan.hpp).
#include <fmt/format.h>

#include <algorithm>
#include <avln/graph/error.hpp>
#include <avln/pictures/episode_plan.hpp>
#include <avln/pictures/legend.hpp>
#include <avln/pictures/plan_transform.hpp>
#include <avln/pictures/text_wrap.hpp>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

namespace avln::pictures {
namespace {

constexpr Color kInk{40, 40, 40};
constexpr Color kMuted{110, 110, 110};
constexpr Color kEdge{170, 170, 170};
constexpr Color kReference{44, 160, 44};
constexpr Color kTrajectory{31, 79, 209};
constexpr Color kBackAndForth{255, 127, 14};
constexpr double kOtherFloorAlpha = 0.18;
constexpr double kRampMinMetres = 3;

// Viewpoint colour by height: purple (lowest) - brown - mustard (highest).
Color height_color(double t) {
  static constexpr Color stops[] = {{106, 61, 154}, {177, 89, 40}, {230, 171, 2}};
  t = std::clamp(t, 0.0, 1.0) * 2;
  const int i = std::min(1, static_cast<int>(t));
  const double f = t - i;
  const auto mix = [f](std::uint8_t a, std::uint8_t b) {
    return static_cast<std::uint8_t>(std::lround(a + (b - a) * f));
  };
  return {mix(stops[i].r, stops[i + 1].r), mix(stops[i].g, stops[i + 1].g), mix(stops[i].b, stops[i + 1].b)};
}

struct HeightRange {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double z) {
    lo = std::min(lo, z);
    hi = std::max(hi, z);
  }
  double fraction(double z) const { return hi > lo ? (z - lo) / (hi - lo) : 0.5; }
};

double nice_scale_length(double pixels_per_metre, double max_pixels) {
  double best = 0.1;
  for (double base = 0.1; base <= 1000; base *= 10)
    for (double m : {1.0, 2.0, 5.0})
      if (base * m * pixels_per_metre <= max_pixels) best = base * m;
  return best;
}

std::string metres(double m) { return m < 1 ? fmt::format("{:g} m", m) : fmt::format("{:.0f} m", m); }

void draw_title(Picture& picture, const graph::Episode& episode, const std::string& subtitle) {
  auto lines = wrap_words(episode.instruction.empty() ? "(no instruction)" : episode.instruction, 118, 3);
  for (std::size_t i = 0; i < lines.size(); ++i)
    picture.add(text({kPlanLeft, 26 + 19 * static_cast<double>(i)}, lines[i], 14, kInk)).cls = "title";
  picture.add(text({kPlanLeft, 88}, subtitle, 12, kMuted)).cls = "subtitle";
}

void draw_scale_bar(Picture& picture, double scale) {
  const double length = nice_scale_length(scale, 200);
  const double y = kPlanTop + kPlanSize + 30, x0 = kPlanLeft, x1 = kPlanLeft + length * scale;
  const Stroke bar{kInk, 2};
  auto& s = picture.add(line({x0, y}, {x1, y}, bar));
  s.cls = "scale-bar";
  s.data = {{"metres", fmt::format("{:g}", length)}};
  picture.add(line({x0, y - 5}, {x0, y + 5}, bar));
  picture.add(line({x1, y - 5}, {x1, y + 5}, bar));
  picture.add(text({(x0 + x1) / 2, y - 8}, metres(length), 12, kInk, Anchor::middle));
}

}  // namespace

std::vector<graph::VertexId> trajectory_walk(const graph::Scan& scan, const graph::Episode& episode,
                                             const graph::Trajectory& trajectory, const std::string& source) {
  std::vector<graph::VertexId> walk;
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const auto v = scan.find(trajectory[i].viewpoint);
    if (!v)
      throw avln::Error(source, "instr_id " + episode.instr_id,
                        fmt::format("trajectory entry {}: unknown viewpoint {} (scan {})", i,
                                    trajectory[i].viewpoint, scan.name()));
    if (walk.empty() || walk.back() != *v) walk.push_back(*v);
  }
  return walk;
}

std::vector<bool> repeated_moves(const std::vector<graph::VertexId>& walk) {
  std::map<std::pair<graph::VertexId, graph::VertexId>, int> crossings;
  const auto key = [&](std::size_t i) { return std::minmax(walk[i], walk[i + 1]); };
  for (std::size_t i = 0; i + 1 < walk.size(); ++i) ++crossings[key(i)];
  std::vector<bool> out;
  for (std::size_t i = 0; i + 1 < walk.size(); ++i) out.push_back(crossings[key(i)] > 1);
  return out;
}

Picture episode_plan(const graph::Scan& scan, const graph::Episode& episode,
                     const EpisodePlanOptions& options) {
  Picture picture{.width = kPlanCanvasWidth, .height = kPlanCanvasHeight};
  picture.title = fmt::format("{} ({})", episode.instr_id, scan.name());
  const auto transform = PlanTransform::fit(scan);
  const auto at = [&](graph::VertexId v) { return transform.to_pixels(scan.position(v)); };

  std::vector<graph::VertexId> reference;
  for (const auto& id : episode.path) reference.push_back(scan.index(id));
  std::vector<graph::VertexId> walk;
  if (options.trajectory) walk = trajectory_walk(scan, episode, *options.trajectory, options.source);

  // Heights: the colour ramp spans the scan, the episode's own floors span its viewpoints.
  HeightRange all, episode_range;
  for (graph::VertexId v = 0; v < scan.size(); ++v)
    if (scan.included(v)) all.add(scan.position(v).z());
  // The ramp spans at least one storey (kRampMinMetres), so that one floor's small steps stay one colour.
  const double ramp_mid = (all.lo + all.hi) / 2;
  all.add(ramp_mid - kRampMinMetres / 2);
  all.add(ramp_mid + kRampMinMetres / 2);
  for (auto v : reference) episode_range.add(scan.position(v).z());
  for (auto v : walk) episode_range.add(scan.position(v).z());
  const auto other_floor = [&](graph::VertexId v) {
    const double z = scan.position(v).z();
    return z < episode_range.lo - kFloorMarginMetres || z > episode_range.hi + kFloorMarginMetres;
  };

  std::string subtitle = fmt::format("{}  \u00b7  scan {}  \u00b7  {} reference viewpoints", episode.instr_id,
                                     scan.name(), reference.size());
  if (options.trajectory) {
    subtitle += fmt::format("  \u00b7  {}", options.trajectory_label);
    if (options.paths && !walk.empty()) {
      const double ne = options.paths->distance(walk.back(), reference.back());
      subtitle +=
          fmt::format(": NE {:.2f} m, TL {:.2f} m, {}", ne, graph::geodesic_length(*options.paths, walk),
                      ne < options.success_distance ? "success" : "failure");
    }
  }
  draw_title(picture, episode, subtitle);
  picture
      .add(
          rect({kPlanLeft, kPlanTop}, kPlanSize, kPlanSize, Color{250, 250, 250}, Stroke{{220, 220, 220}, 1}))
      .cls = "plan-frame";

  // The graph: other floors first (faded), then the episode's floors.
  for (int pass = 0; pass < 2; ++pass) {
    const bool faded = pass == 0;
    for (graph::VertexId u = 0; u < scan.size(); ++u)
      for (auto v : scan.neighbors(u)) {
        if (v < u || (other_floor(u) || other_floor(v)) != faded) continue;
        auto& e = picture.add(line(at(u), at(v), Stroke{kEdge.with_alpha(faded ? kOtherFloorAlpha : 1), 1}));
        e.cls = faded ? "edge other-floor" : "edge";
      }
    for (graph::VertexId v = 0; v < scan.size(); ++v) {
      if (!scan.included(v) || other_floor(v) != faded) continue;
      const double alpha = faded ? kOtherFloorAlpha : 1;
      auto& c =
          picture.add(circle(at(v), 3.5, height_color(all.fraction(scan.position(v).z())).with_alpha(alpha),
                             Stroke{Color{255, 255, 255}.with_alpha(alpha), 0.8}));
      c.cls = faded ? "viewpoint other-floor" : "viewpoint";
      c.data = {{"viewpoint", scan.viewpoint_id(v)}};
    }
  }

  // Success circle, reference path, trajectory, its back-and-forth moves, markers.
  const auto goal = at(reference.back());
  picture
      .add(circle(goal, options.success_distance * transform.scale, kGoalColor.with_alpha(0.06),
                  Stroke{kGoalColor.with_alpha(0.7), 1.5, {6, 4}}))
      .cls = "success-circle";
  std::vector<Point> reference_points;
  for (auto v : reference) reference_points.push_back(at(v));
  picture.add(polyline(reference_points, Stroke{kReference.with_alpha(0.45), 10})).cls = "reference";
  if (walk.size() > 1) {
    std::vector<Point> points;
    for (auto v : walk) points.push_back(at(v));
    picture.add(polyline(points, Stroke{kTrajectory, 2.5})).cls = "trajectory";
    const auto repeated = repeated_moves(walk);
    for (std::size_t i = 0; i < repeated.size(); ++i) {
      if (!repeated[i]) continue;
      picture.add(line(points[i], points[i + 1], Stroke{{255, 255, 255}, 4.5}));
      auto& d = picture.add(line(points[i], points[i + 1], Stroke{kBackAndForth, 3, {7, 4}}));
      d.cls = "back-and-forth";
      d.data = {{"from", scan.viewpoint_id(walk[i])}, {"to", scan.viewpoint_id(walk[i + 1])}};
    }
  } else if (walk.size() == 1) {
    picture.add(circle(at(walk[0]), 5, std::nullopt, Stroke{kTrajectory, 2.5})).cls = "trajectory";
  }
  if (!walk.empty()) {
    const auto end = at(walk.back());
    picture.add(circle(end, 6.5, std::nullopt, Stroke{{255, 255, 255}, 4.5}));
    picture.add(circle(end, 6.5, std::nullopt, Stroke{kTrajectory, 2.5})).id = "end";
  }
  const auto start = at(reference.front());
  picture.add(rect({start.x - 8, start.y - 8}, 16, 16, kStartColor, Stroke{kInk, 1.2})).id = "start";
  picture.add(circle(goal, 8, kGoalColor, Stroke{kInk, 1.2})).id = "goal";
  draw_scale_bar(picture, transform.scale);

  // Legend (outside the plan square, so that its swatches never sit where the plan's markers are).
  Legend legend(picture, {kPlanLeft + kPlanSize + 20, kPlanTop + 4},
                kPlanCanvasWidth - kPlanLeft - kPlanSize - 30);
  legend.heading("Legend");
  legend.entry(
      [](Picture& p, Point c) {
        p.add(rect({c.x - 6, c.y - 6}, 12, 12, kStartColor, Stroke{kInk, 1}));
      },
      "start");
  legend.entry([](Picture& p, Point c) { p.add(circle(c, 6, kGoalColor, Stroke{kInk, 1})); }, "goal");
  legend.entry(
      [](Picture& p, Point c) {
        p.add(circle(c, 9, kGoalColor.with_alpha(0.06), Stroke{kGoalColor.with_alpha(0.7), 1.5, {4, 3}}));
      },
      fmt::format("{:g} m around the goal (success: graph distance < {:g} m)", options.success_distance,
                  options.success_distance));
  legend.entry(
      [](Picture& p, Point c) {
        p.add(line({c.x - 12, c.y}, {c.x + 12, c.y}, Stroke{kReference.with_alpha(0.45), 10}));
      },
      "ground-truth path");
  if (options.trajectory) {
    legend.entry(
        [](Picture& p, Point c) {
          p.add(line({c.x - 12, c.y}, {c.x + 12, c.y}, Stroke{kTrajectory, 2.5}));
        },
        "trajectory: " + options.trajectory_label);
    legend.entry(
        [](Picture& p, Point c) {
          p.add(line({c.x - 12, c.y}, {c.x + 12, c.y}, Stroke{kBackAndForth, 3, {7, 4}}));
        },
        "edge walked more than once (exploration, back and forth)");
    legend.entry(
        [](Picture& p, Point c) {
          p.add(circle(c, 5.5, std::nullopt, Stroke{kTrajectory, 2.5}));
        },
        "the agent's final viewpoint");
  }
  legend.entry(
      [](Picture& p, Point c) {
        p.add(line({c.x - 12, c.y}, {c.x + 12, c.y}, Stroke{kEdge, 1}));
      },
      "navigable edge");
  legend.entry(
      [&](Picture& p, Point c) {
        p.add(circle(c, 4, height_color(0.5), Stroke{{255, 255, 255}, 0.8}));
      },
      "viewpoint, coloured by camera height z:");
  const double ramp_y = legend.bottom();
  for (int i = 0; i < 8; ++i)
    picture.add(rect({kPlanLeft + kPlanSize + 26 + 22.0 * i, ramp_y}, 22, 10, height_color(i / 7.0)));
  picture.add(text({kPlanLeft + kPlanSize + 26, ramp_y + 24}, fmt::format("{:.1f} m", all.lo), 11, kMuted));
  picture.add(text({kPlanLeft + kPlanSize + 26 + 176, ramp_y + 24}, fmt::format("{:.1f} m", all.hi), 11,
                   kMuted, Anchor::end));
  legend.gap(34);
  legend.entry(
      [&](Picture& p, Point c) {
        p.add(circle(c, 4, height_color(0.5).with_alpha(kOtherFloorAlpha), Stroke{{255, 255, 255}, 0.8}));
      },
      fmt::format("other floors (more than {:g} m below or above the episode), faded", kFloorMarginMetres));
  return picture;
}

}  // namespace avln::pictures
