// Where a scan's viewpoints land on an episode plan (`avln draw`): metres (x right, y up, seen from
// above) to pixels (y down), one uniform scale, fitted to the plan square.
// Usage: auto t = avln::pictures::PlanTransform::fit(scan);  Point p = t.to_pixels(scan.position(v));
//
// The documented transform (tests recompute it): over the *included* viewpoints of the scan, take the
// bounding box [x0, x1] x [y0, y1] of the camera positions and span = max(x1 - x0, y1 - y0) + 2 m (1 m
// of margin on each side). Then
//   scale = kPlanSize / span                 (pixels per metre)
//   px = kPlanLeft + kPlanSize / 2 + (x - (x0 + x1) / 2) * scale
//   py = kPlanTop  + kPlanSize / 2 - (y - (y0 + y1) / 2) * scale
// z plays no part in the position (floors are told apart by colour and fading).
#pragma once

#include <Eigen/Core>
#include <avln/graph/scan.hpp>
#include <avln/pictures/picture.hpp>

namespace avln::pictures {

// The episode plan's layout, in pixels.
inline constexpr double kPlanCanvasWidth = 1000, kPlanCanvasHeight = 870;
inline constexpr double kPlanLeft = 20, kPlanTop = 100, kPlanSize = 720;
inline constexpr double kPlanMarginMetres = 1;

struct PlanTransform {
  double scale = 1;                   // pixels per metre
  double centre_x = 0, centre_y = 0;  // metres: the bounding box's centre

  static PlanTransform fit(const graph::Scan& scan);
  Point to_pixels(const Eigen::Vector3d& position) const {
    return {kPlanLeft + kPlanSize / 2 + (position.x() - centre_x) * scale,
            kPlanTop + kPlanSize / 2 - (position.y() - centre_y) * scale};
  }
};

}  // namespace avln::pictures
