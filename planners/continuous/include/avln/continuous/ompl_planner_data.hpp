// A scan's navigation graph as OMPL planner data, for OMPL planners and tools.
// Usage: auto si = std::make_shared<ompl::base::SpaceInformation>(avln::planners::scan_state_space(scan));
//        ompl::base::PlannerDataPtr pd = avln::planners::scan_planner_data(scan, si);
//
// Vertices are the included viewpoints in index order (isolated ones too, without edges), each a
// camera position in a RealVectorStateSpace(3) with the viewpoint index as its tag; every navigation
// edge is two directed edges (u -> v, v -> u) costing its Euclidean length. The PlannerData owns its
// states. This header exposes OMPL: a consumer needs OMPL's headers (avln::planners links ompl::ompl).
#pragma once

#include <ompl/base/PlannerData.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <avln/graph/scan.hpp>
#include <memory>

namespace avln::planners {

// The bounding box of the included viewpoints, from the floor below them (camera height) to the
// cameras, grown by `margin` metres on every side. Throws planners::Error when the scan has no
// included viewpoint or the margin is not a positive finite number.
std::shared_ptr<ompl::base::RealVectorStateSpace> scan_state_space(const graph::Scan& scan,
                                                                   double margin = 1.0);

// The navigation graph over `si` (whose state space must be a RealVectorStateSpace(3), as from
// scan_state_space), else throws planners::Error. (PlannerData can be neither copied nor moved.)
ompl::base::PlannerDataPtr scan_planner_data(const graph::Scan& scan,
                                             const ompl::base::SpaceInformationPtr& si);

}  // namespace avln::planners
