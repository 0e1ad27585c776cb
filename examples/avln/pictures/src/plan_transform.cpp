// The plan's metres-to-pixels transform (plan_transform.hpp).
#include <algorithm>
#include <avln/pictures/plan_transform.hpp>
#include <limits>

namespace avln::pictures {

PlanTransform PlanTransform::fit(const graph::Scan& scan) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  double x0 = inf, x1 = -inf, y0 = inf, y1 = -inf;
  for (graph::VertexId v = 0; v < scan.size(); ++v) {
    if (!scan.included(v)) continue;
    const auto& p = scan.position(v);
    x0 = std::min(x0, p.x());
    x1 = std::max(x1, p.x());
    y0 = std::min(y0, p.y());
    y1 = std::max(y1, p.y());
  }
  if (x0 > x1) x0 = x1 = y0 = y1 = 0;  // no included viewpoint: a 2 m square around the origin
  const double span = std::max(x1 - x0, y1 - y0) + 2 * kPlanMarginMetres;
  return {.scale = kPlanSize / span, .centre_x = (x0 + x1) / 2, .centre_y = (y0 + y1) / 2};
}

}  // namespace avln::pictures
