// What the tests expect of an episode plan, recomputed from the documentation of
// examples/avln/pictures/include/avln/pictures/plan_transform.hpp and episode_plan.hpp (not from the
// drawing code): the metres-to-pixels transform and the markers' colours.
// Usage: auto t = avln::test::PlanExpectation::of(scan);  auto [x, y] = t.pixel(scan.position(v));
#pragma once

#include <algorithm>
#include <avln/graph/scan.hpp>
#include <limits>
#include <utility>

namespace avln::test {

struct PlanExpectation {
  static constexpr double kLeft = 20, kTop = 100, kSize = 720;  // the plan square
  static constexpr int kStart[3] = {0, 200, 83};                // start marker fill
  static constexpr int kGoal[3] = {213, 0, 249};                // goal marker fill
  double scale = 0, mid_x = 0, mid_y = 0;

  static PlanExpectation of(const graph::Scan& scan) {
    double x0 = std::numeric_limits<double>::max(), x1 = -x0, y0 = x0, y1 = -x0;
    for (graph::VertexId v = 0; v < scan.size(); ++v) {
      if (!scan.included(v)) continue;
      x0 = std::min(x0, scan.position(v).x());
      x1 = std::max(x1, scan.position(v).x());
      y0 = std::min(y0, scan.position(v).y());
      y1 = std::max(y1, scan.position(v).y());
    }
    return {kSize / (std::max(x1 - x0, y1 - y0) + 2), (x0 + x1) / 2, (y0 + y1) / 2};
  }
  std::pair<double, double> pixel(const Eigen::Vector3d& p) const {
    return {kLeft + kSize / 2 + (p.x() - mid_x) * scale, kTop + kSize / 2 - (p.y() - mid_y) * scale};
  }
};

}  // namespace avln::test
