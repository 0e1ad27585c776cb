// What a synthetic viewpoint sees: the objects within 3 m and, for each of the simulator's 36 views
// (heading (i mod 12) * 30 deg from +y clockwise, elevation (i div 12 - 1) * 30 deg, vfov 60 deg,
// 640x480), the pixel box of the object's projected corners when walls do not hide it.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "synthetic_house.hpp"

namespace avln::graph::synth {
namespace {

constexpr double kRange = 3.0;
constexpr int kWidth = 640;
constexpr int kHeight = 480;

// The box of `o` in view `view` from camera `eye`, if the object shows there.
std::optional<std::array<int, 4>> project(const Object& o, const Eigen::Vector3d& eye, int view) {
  const double h = (view % 12) * std::numbers::pi / 6;
  const double e = (view / 12 - 1) * std::numbers::pi / 6;
  const Eigen::Vector3d forward(std::sin(h) * std::cos(e), std::cos(h) * std::cos(e), std::sin(e));
  const Eigen::Vector3d right(std::cos(h), -std::sin(h), 0);
  const Eigen::Vector3d up = right.cross(forward);
  const double focal = (kHeight / 2.0) / std::tan(std::numbers::pi / 6);
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d p((corner & 1) ? o.hi.x() : o.lo.x(), (corner & 2) ? o.hi.y() : o.lo.y(),
                            (corner & 4) ? o.hi.z() : o.lo.z());
    const Eigen::Vector3d rel = p - eye;
    const double depth = rel.dot(forward);
    if (depth < 0.1) return std::nullopt;  // partly behind the camera
    const double u = kWidth / 2.0 + focal * rel.dot(right) / depth;
    const double v = kHeight / 2.0 - focal * rel.dot(up) / depth;
    x0 = std::min(x0, u), x1 = std::max(x1, u), y0 = std::min(y0, v), y1 = std::max(y1, v);
  }
  const double cx0 = std::clamp(x0, 0.0, double(kWidth)), cx1 = std::clamp(x1, 0.0, double(kWidth));
  const double cy0 = std::clamp(y0, 0.0, double(kHeight)), cy1 = std::clamp(y1, 0.0, double(kHeight));
  if (cx1 - cx0 < 3 || cy1 - cy0 < 3) return std::nullopt;
  // Mostly outside the image: it belongs to a neighbouring view.
  if ((cx1 - cx0) * (cy1 - cy0) < 0.3 * (x1 - x0) * (y1 - y0)) return std::nullopt;
  const int x = static_cast<int>(std::floor(cx0));
  const int y = static_cast<int>(std::floor(cy0));
  return std::array<int, 4>{x, y, static_cast<int>(std::ceil(cx1)) - x, static_cast<int>(std::ceil(cy1)) - y};
}

}  // namespace

std::vector<Sighting> sight_objects(const House& house, const Viewpoint& viewpoint) {
  std::vector<Sighting> out;
  for (std::size_t k = 0; k < house.objects.size(); ++k) {
    const Object& o = house.objects[k];
    if (house.rooms[static_cast<std::size_t>(o.room)].level != viewpoint.level) continue;
    const double distance = (o.center() - viewpoint.position).norm();
    if (distance > kRange) continue;
    Sighting s;
    s.object = static_cast<int>(k);
    s.distance = distance;
    if (clear_of_walls(house, viewpoint.level, viewpoint.position.head<2>(), o.center().head<2>())) {
      for (int view = 0; view < 36; ++view) {
        if (auto box = project(o, viewpoint.position, view)) {
          s.views.push_back(view);
          s.boxes.push_back(*box);
        }
      }
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace avln::graph::synth
