// The top-down plan of one episode (`avln draw`, and the pictures of `avln report`): the scan's
// navigation graph, the ground-truth path, the agent's trajectory, start and goal, the success circle,
// a legend, the instruction as the title and a scale bar in metres.
// Usage: auto picture = avln::pictures::episode_plan(scan, episode, {.trajectory = &result.trajectory});
//        avln::pictures::write_picture(picture, "plan.svg");
//
// Positions: PlanTransform (plan_transform.hpp). Floors: every included viewpoint is a circle coloured
// by its camera height z (legend ramp: the scan's range of z, widened to at least 3 m); viewpoints more than
// kFloorMarginMetres below the lowest or above the highest viewpoint of the episode (reference path and
// trajectory) are on other floors and drawn faded, as are the edges that touch them. Exploration: results
// files and `avln run --stats` carry no per-episode exploration sub-paths (the stats file holds aggregates
// only), so the moves of the trajectory over an edge it walks more than once (either direction), the
// back-and-forth of an exploring agent, are drawn dashed on top of the trajectory line. Distinctive colours,
// for readers of the pixels: the start marker is a square filled with kStartColor, the goal marker a circle
// filled with kGoalColor, both drawn last. SVG classes: edge, viewpoint (data-viewpoint; "other-floor" added
// when faded), reference (polyline), trajectory (polyline of the trajectory's viewpoints, consecutive repeats
// removed), back-and-forth (one line per such move), success-circle, scale-bar (data-metres), and the ids
// start, goal and end (a ring at the trajectory's last viewpoint).
#pragma once

#include <avln/graph/data/dataset.hpp>
#include <avln/graph/data/trajectory.hpp>
#include <avln/graph/scan.hpp>
#include <avln/graph/shortest_paths.hpp>
#include <avln/pictures/picture.hpp>
#include <string>
#include <vector>

namespace avln::pictures {

inline constexpr Color kStartColor{0, 200, 83};
inline constexpr Color kGoalColor{213, 0, 249};
inline constexpr double kFloorMarginMetres = 1.5;

struct EpisodePlanOptions {
  const graph::Trajectory* trajectory = nullptr;  // the agent's, or none
  std::string trajectory_label = "agent";         // its name in the legend and subtitle
  std::string source = "results";                 // names the trajectory's file in errors
  const graph::ShortestPaths* paths = nullptr;    // when given: NE, TL and success in the subtitle
  double success_distance = 3;                    // the success circle's radius (metres)
};

// Throws avln::Error(source, "instr_id <id>", ...) for a trajectory entry naming a viewpoint the scan
// does not have, and graph::Error for a reference path viewpoint it does not have.
Picture episode_plan(const graph::Scan& scan, const graph::Episode& episode,
                     const EpisodePlanOptions& options = {});

// The trajectory's viewpoints as vertices, consecutive repeats removed (throws as episode_plan does).
std::vector<graph::VertexId> trajectory_walk(const graph::Scan& scan, const graph::Episode& episode,
                                             const graph::Trajectory& trajectory, const std::string& source);
// For each move i (walk[i] -> walk[i + 1]): whether the walk crosses that edge, either way, more than once.
std::vector<bool> repeated_moves(const std::vector<graph::VertexId>& walk);

}  // namespace avln::pictures
