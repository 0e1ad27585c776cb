#include <fmt/format.h>

#include <algorithm>
#include <avln/continuous/ompl_planner_data.hpp>
#include <avln/planners/error.hpp>
#include <cmath>
#include <limits>
#include <vector>

namespace avln::planners {

namespace ob = ompl::base;

std::shared_ptr<ob::RealVectorStateSpace> scan_state_space(const graph::Scan& scan, double margin) {
  if (!std::isfinite(margin) || margin <= 0)
    throw Error(scan.name(), "state space margin", fmt::format("{} is not a positive finite length", margin));
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (graph::VertexId v = 0; v < scan.size(); ++v) {
    if (!scan.included(v)) continue;
    const Eigen::Vector3d& p = scan.position(v);
    lo = lo.cwiseMin(p - Eigen::Vector3d(0, 0, scan.height(v)));
    hi = hi.cwiseMax(p);
  }
  if (!lo.allFinite()) throw Error(scan.name(), "state space", "the scan has no included viewpoint");
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds bounds(3);
  for (unsigned k = 0; k < 3; ++k) {
    bounds.setLow(k, lo[k] - margin);
    bounds.setHigh(k, hi[k] + margin);
  }
  space->setBounds(bounds);
  return space;
}

ob::PlannerDataPtr scan_planner_data(const graph::Scan& scan, const ob::SpaceInformationPtr& si) {
  if (!si || !dynamic_cast<const ob::RealVectorStateSpace*>(si->getStateSpace().get()) ||
      si->getStateDimension() != 3)
    throw Error(scan.name(), "planner data", "the state space must be a RealVectorStateSpace(3)");
  auto data = std::make_shared<ob::PlannerData>(si);
  std::vector<ob::State*> states;
  std::vector<unsigned> vertex_of(scan.size(), ob::PlannerData::INVALID_INDEX);
  for (graph::VertexId v = 0; v < scan.size(); ++v) {
    if (!scan.included(v)) continue;
    ob::State* state = si->allocState();
    auto* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
    for (int k = 0; k < 3; ++k) values[k] = scan.position(v)[k];
    states.push_back(state);
    vertex_of[v] = data->addVertex(ob::PlannerDataVertex(state, static_cast<int>(v)));
  }
  for (graph::VertexId u = 0; u < scan.size(); ++u) {
    const auto neighbors = scan.neighbors(u);
    const auto lengths = scan.neighbor_lengths(u);
    for (std::size_t i = 0; i < neighbors.size(); ++i)
      data->addEdge(vertex_of[u], vertex_of[neighbors[i]], ob::PlannerDataEdge(), ob::Cost(lengths[i]));
  }
  data->decoupleFromPlanner();  // the PlannerData now holds its own copies of the states
  for (ob::State* state : states) si->freeState(state);
  return data;
}

}  // namespace avln::planners
