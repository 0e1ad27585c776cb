#include <fmt/format.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>

#include <algorithm>
#include <avln/continuous/ompl_bridge.hpp>
#include <avln/continuous/ompl_planner_data.hpp>
#include <avln/planners/error.hpp>
#include <cmath>

namespace avln::planners {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

Eigen::Vector3d point_of(const ob::State* state) {
  const auto* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
  return {values[0], values[1], values[2]};
}

class FreeSpaceChecker : public ob::StateValidityChecker {
 public:
  FreeSpaceChecker(const ob::SpaceInformationPtr& si, const graph::FreeSpaceMap& map)
      : ob::StateValidityChecker(si), map_(map) {}
  bool isValid(const ob::State* state) const override { return map_.is_free(point_of(state)); }

 private:
  const graph::FreeSpaceMap& map_;
};

class FreeSpaceMotion : public ob::MotionValidator {
 public:
  FreeSpaceMotion(const ob::SpaceInformationPtr& si, const graph::FreeSpaceMap& map)
      : ob::MotionValidator(si), map_(map) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = map_.segment_free(point_of(s1), point_of(s2));
    ok ? ++valid_ : ++invalid_;
    return ok;
  }

  // Walks the segment in half-voxel steps; lastValid gets the last free sample and its fraction.
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& lastValid) const override {
    const Eigen::Vector3d a = point_of(s1);
    const Eigen::Vector3d b = point_of(s2);
    const auto steps = static_cast<unsigned>(std::ceil((b - a).norm() / (map_.resolution() / 2))) + 1;
    double last = 0;
    for (unsigned i = 1; i <= steps; ++i) {
      const double t = static_cast<double>(i) / steps;
      if (!map_.segment_free(a + last * (b - a), a + t * (b - a))) {
        if (lastValid.first) si_->getStateSpace()->interpolate(s1, s2, last, lastValid.first);
        lastValid.second = last;
        ++invalid_;
        return false;
      }
      last = t;
    }
    ++valid_;
    return true;
  }

 private:
  const graph::FreeSpaceMap& map_;
};

// The roadmap sampler with an explicit seed, so that a plan does not depend on OMPL's global seed.
class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint32_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

// Greedy shortcutting: from each kept waypoint, jump to the farthest later one in free sight.
std::vector<Eigen::Vector3d> shortcut(const graph::FreeSpaceMap& map,
                                      const std::vector<Eigen::Vector3d>& path) {
  std::vector<Eigen::Vector3d> out = {path.front()};
  std::size_t i = 0;
  while (i + 1 < path.size()) {
    std::size_t j = path.size() - 1;
    while (j > i + 1 && !map.segment_free(path[i], path[j])) --j;
    out.push_back(path[j]);
    i = j;
  }
  return out;
}

}  // namespace

OmplPlanner::OmplPlanner(const graph::Scan& scan, graph::FreeSpaceMap map, OmplPlanOptions options)
    : scan_(&scan), map_(std::move(map)), options_(options) {
  if (!std::isfinite(options_.time_limit) || options_.time_limit <= 0)
    throw Error(scan.name(), "time limit",
                fmt::format("{} s is not a positive finite duration", options_.time_limit));
}

OmplPath OmplPlanner::plan(std::string_view from, std::string_view to) const {
  return plan(scan_->index(from), scan_->index(to));
}

OmplPath OmplPlanner::plan(graph::VertexId from, graph::VertexId to) const {
  const graph::Scan& scan = *scan_;
  for (graph::VertexId v : {from, to}) {
    if (v >= scan.size())
      throw Error(scan.name(), fmt::format("viewpoint #{}", v),
                  fmt::format("index out of range ({} viewpoints)", scan.size()));
    if (!map_.is_free(scan.position(v)))
      throw Error(scan.name(), "viewpoint " + scan.viewpoint_id(v),
                  "camera not in free space (excluded or isolated)");
  }
  if (from == to) return {{scan.position(from)}, 0.0};

  auto space = scan_state_space(scan);
  const std::uint32_t seed = options_.seed;
  space->setStateSamplerAllocator(
      [seed](const ob::StateSpace* s) { return std::make_shared<SeededSampler>(s, seed); });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<FreeSpaceChecker>(si, map_));
  si->setMotionValidator(std::make_shared<FreeSpaceMotion>(si, map_));
  si->setup();

  const ob::PlannerDataPtr roadmap = scan_planner_data(scan, si);
  auto planner = std::make_shared<og::LazyPRM>(*roadmap);
  // OMPL 1.5's ~LazyPRM does not free the states of its roadmap (those copied from `roadmap` and those
  // it samples); clear() does. The solution path holds copies of its own. Found by LeakSanitizer.
  struct ClearOnExit {
    og::LazyPRM& planner;
    ~ClearOnExit() { planner.clear(); }
  } const clear_on_exit{*planner};
  auto problem = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<ob::RealVectorStateSpace> start(space), goal(space);
  for (unsigned k = 0; k < 3; ++k) {
    start[k] = scan.position(from)[k];
    goal[k] = scan.position(to)[k];
  }
  problem->setStartAndGoalStates(start.get(), goal.get());
  planner->setProblemDefinition(problem);
  planner->setup();

  unsigned checks = 0;
  const unsigned max_checks = options_.max_iterations;
  const ob::PlannerTerminationCondition ptc = ob::plannerOrTerminationCondition(
      ob::timedPlannerTerminationCondition(options_.time_limit),
      ob::PlannerTerminationCondition([&checks, max_checks] { return ++checks > max_checks; }));
  if (planner->solve(ptc) != ob::PlannerStatus::EXACT_SOLUTION) return {};

  const auto& solution = *problem->getSolutionPath()->as<og::PathGeometric>();
  std::vector<Eigen::Vector3d> waypoints;
  for (unsigned i = 0; i < solution.getStateCount(); ++i) {
    const Eigen::Vector3d p = point_of(solution.getState(i));
    if (waypoints.empty() || p != waypoints.back()) waypoints.push_back(p);
  }
  if (options_.shortcut) waypoints = shortcut(map_, waypoints);
  const double length = polyline_length(waypoints);
  return {std::move(waypoints), length};
}

std::vector<Eigen::Vector3d> graph_path_polyline(const graph::Scan& scan,
                                                 std::span<const graph::VertexId> path) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(path.size());
  for (graph::VertexId v : path) {
    if (v >= scan.size())
      throw Error(scan.name(), fmt::format("viewpoint #{}", v),
                  fmt::format("index out of range ({} viewpoints)", scan.size()));
    out.push_back(scan.position(v));
  }
  return out;
}

double polyline_length(std::span<const Eigen::Vector3d> polyline) {
  double length = 0;
  for (std::size_t i = 0; i + 1 < polyline.size(); ++i) length += (polyline[i + 1] - polyline[i]).norm();
  return length;
}

}  // namespace avln::planners
