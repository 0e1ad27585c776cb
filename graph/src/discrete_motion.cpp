#include <fmt/format.h>

#include <algorithm>
#include <avln/graph/discrete_motion.hpp>
#include <avln/graph/error.hpp>
#include <cmath>

namespace avln::graph {
namespace {

constexpr double kTwoPi = std::numbers::pi * 2.0;

void require_finite(double value, const std::string& file, const std::string& item) {
  if (!std::isfinite(value)) throw Error(file, item, fmt::format("not a finite angle ({})", value));
}

std::string viewpoint_item(const Scan& scan, VertexId v) {
  return v < scan.size() ? "viewpoint " + scan.viewpoint_id(v) : fmt::format("viewpoint index {}", v);
}

// MatterSim's setHeadingElevation in discretized mode.
void snap(SimState& state, double heading, double elevation) {
  const int step = heading_step(heading);
  const int row = elevation_row(elevation);
  state.heading = static_cast<double>(step) * kHeadingStep;
  state.elevation = static_cast<double>(row - 1) * kElevationStep;
  state.view_index = kHeadingCount * row + step;
}

// glm::length of a float vec3 (dot product summed x, y, z in float, then sqrtf).
float length_f32(float x, float y, float z) { return std::sqrt(x * x + y * y + z * z); }

}  // namespace

double normalize_heading(double heading) {
  require_finite(heading, "", "heading");
  double h = std::fmod(heading, kTwoPi);
  while (h < 0.0) h += kTwoPi;
  return h;
}

int heading_step(double heading) {
  const long step = std::lround(normalize_heading(heading) / kHeadingStep);
  return step == kHeadingCount ? 0 : static_cast<int>(step);
}

int elevation_row(double elevation) {
  if (std::isnan(elevation)) throw Error("", "elevation", "not a number");
  if (elevation < -kElevationStep / 2.0) return 0;
  if (elevation > kElevationStep / 2.0) return 2;
  return 1;
}

int view_index(double heading, double elevation) {
  return kHeadingCount * elevation_row(elevation) + heading_step(heading);
}

double NavigableLocation::angular_distance() const {
  return std::sqrt(rel_heading * rel_heading + rel_elevation * rel_elevation);
}

DiscreteMotion::DiscreteMotion(const Scan& scan) : DiscreteMotion(scan, Options{}) {}

DiscreteMotion::DiscreteMotion(const Scan& scan, Options options) : scan_(&scan), options_(options) {
  if (options_.width <= 0 || options_.height <= 0)
    throw Error(scan.name(), "options", fmt::format("bad image size {}x{}", options_.width, options_.height));
  if (!(options_.vfov > 0.0 && options_.vfov < std::numbers::pi))
    throw Error(scan.name(), "options", fmt::format("vfov {} outside (0, pi)", options_.vfov));
  cos_half_fov_ = std::cos(options_.vfov * options_.width / options_.height / 2.0);
}

SimState DiscreteMotion::new_episode(VertexId viewpoint, double heading, double elevation) const {
  if (viewpoint >= scan_->size())
    throw Error(scan_->name(), viewpoint_item(*scan_, viewpoint), "out of range");
  if (!scan_->included(viewpoint))
    throw Error(scan_->name(), viewpoint_item(*scan_, viewpoint), "excluded viewpoint");
  if (!std::isfinite(heading) || !std::isfinite(elevation)) {
    const std::string item = viewpoint_item(*scan_, viewpoint);
    require_finite(heading, scan_->name(), item + " heading");
    require_finite(elevation, scan_->name(), item + " elevation");
  }
  SimState state;
  state.viewpoint = viewpoint;
  snap(state, heading, elevation);
  return state;
}

void DiscreteMotion::check_state(const SimState& state) const {
  if (state.viewpoint >= scan_->size() || !scan_->included(state.viewpoint))
    throw Error(scan_->name(), viewpoint_item(*scan_, state.viewpoint), "not a valid simulator location");
}

std::vector<NavigableLocation> DiscreteMotion::navigable(const SimState& state) const {
  check_state(state);
  const VertexId here = state.viewpoint;
  const Eigen::Vector3f& origin = scan_->position_f32(here);
  const double adjusted_heading = std::numbers::pi / 2.0 - state.heading;
  const float cam_x = static_cast<float>(std::cos(adjusted_heading));
  const float cam_y = static_cast<float>(std::sin(adjusted_heading));

  std::vector<NavigableLocation> out;
  out.reserve(scan_->degree(here) + 1);
  out.push_back({here, 0.0, 0.0, 0.0});
  for (const VertexId n : scan_->neighbors(here)) {
    const Eigen::Vector3f& target = scan_->position_f32(n);
    const float tx = target.x() - origin.x();
    const float ty = target.y() - origin.y();
    const float tz = target.z() - origin.z();
    const float xy_length = length_f32(tx, ty, 0.0f);
    if (xy_length == 0.0f) continue;  // glm::normalize gives NaN: never navigable
    const float inv = 1.0f / xy_length;
    const double cos_angle = static_cast<double>((tx * inv) * cam_x + (ty * inv) * cam_y + 0.0f * 0.0f);
    if (options_.restricted_navigation && !(cos_angle >= cos_half_fov_)) continue;
    NavigableLocation loc;
    loc.viewpoint = n;
    loc.rel_distance = static_cast<double>(length_f32(tx, ty, tz));
    loc.rel_elevation = std::atan2(static_cast<double>(tz), static_cast<double>(xy_length)) - state.elevation;
    loc.rel_heading = std::atan2(static_cast<double>(tx * cam_y - ty * cam_x),
                                 static_cast<double>(tx * cam_x + ty * cam_y));
    out.push_back(loc);
  }
  std::sort(out.begin(), out.end(), [](const NavigableLocation& a, const NavigableLocation& b) {
    return a.angular_distance() < b.angular_distance();
  });
  return out;
}

SimState DiscreteMotion::make_action(const SimState& state, int index, double heading_delta,
                                     double elevation_delta) const {
  check_state(state);
  if (std::isnan(heading_delta) || std::isnan(elevation_delta))
    throw Error(scan_->name(), viewpoint_item(*scan_, state.viewpoint), "action angle is NaN");
  SimState next = state;
  if (index != 0) {
    const auto nav = navigable(state);
    if (index < 0 || static_cast<std::size_t>(index) >= nav.size())
      throw Error(scan_->name(), viewpoint_item(*scan_, state.viewpoint),
                  fmt::format("invalid action index {} ({} navigable locations)", index, nav.size()));
    next.viewpoint = nav[static_cast<std::size_t>(index)].viewpoint;
  }
  next.step += 1;
  const double dh = heading_delta > 0.0 ? kHeadingStep : heading_delta < 0.0 ? -kHeadingStep : 0.0;
  const double de = elevation_delta > 0.0 ? kElevationStep : elevation_delta < 0.0 ? -kElevationStep : 0.0;
  snap(next, state.heading + dh, state.elevation + de);
  return next;
}

}  // namespace avln::graph
