#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <avln/graph/discrete_motion.hpp>
#include <avln/graph/error.hpp>
#include <avln/graph/panorama.hpp>
#include <cmath>

namespace avln::graph {
namespace {

// math.radians(30) as the Python envs compute it.
constexpr double kRadians30 = 30.0 * (std::numbers::pi / 180.0);

void check_view(int view, const std::string& file) {
  if (view < 0 || view >= kViewCount) throw Error(file, fmt::format("view {}", view), "outside 0..35");
}

}  // namespace

double view_heading(int view) {
  check_view(view, "");
  return static_cast<double>(view % kHeadingCount) * kHeadingStep;
}

double view_elevation(int view) {
  check_view(view, "");
  return static_cast<double>(view / kHeadingCount - 1) * kElevationStep;
}

std::vector<float> angle_feature(double heading, double elevation, int size) {
  if (size <= 0 || size % 4 != 0)
    throw Error("", "angle feature size", fmt::format("{} is not a positive multiple of 4", size));
  const std::array<float, 4> block{
      static_cast<float>(std::sin(heading)), static_cast<float>(std::cos(heading)),
      static_cast<float>(std::sin(elevation)), static_cast<float>(std::cos(elevation))};
  std::vector<float> out(static_cast<std::size_t>(size));
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = block[i % 4];
  return out;
}

std::vector<Candidate> panorama_candidates(const Scan& scan, VertexId v, int agent_view) {
  check_view(agent_view, scan.name());
  const double base_heading = (agent_view % kHeadingCount) * kRadians30;
  const DiscreteMotion sim(scan);
  SimState state = sim.new_episode(v, 0.0, -kRadians30);
  std::vector<Candidate> out;
  out.reserve(scan.degree(v));
  for (int ix = 0; ix < kViewCount; ++ix) {
    if (ix > 0) state = sim.make_action(state, 0, 1.0, ix % kHeadingCount == 0 ? 1.0 : 0.0);
    const auto nav = sim.navigable(state);
    const double heading = state.heading - base_heading;
    for (std::size_t j = 1; j < nav.size(); ++j) {
      const NavigableLocation& loc = nav[j];
      const double distance = loc.angular_distance();
      auto it = std::find_if(out.begin(), out.end(),
                             [&](const Candidate& c) { return c.viewpoint == loc.viewpoint; });
      if (it != out.end() && !(distance < it->angular_distance)) continue;
      if (it == out.end()) it = out.insert(out.end(), Candidate{});
      it->viewpoint = loc.viewpoint;
      it->point_id = ix;
      it->nav_index = static_cast<int>(j);
      it->heading = heading + loc.rel_heading;
      it->elevation = state.elevation + loc.rel_elevation;
      it->absolute_heading = state.heading + loc.rel_heading;
      it->angular_distance = distance;
      it->distance = loc.rel_distance;
    }
  }
  return out;
}

int closed_form_point_id(const Scan& scan, VertexId from, VertexId to) {
  const auto item = [&] {
    return fmt::format("edge {} -> {}", from < scan.size() ? scan.viewpoint_id(from) : "?",
                       to < scan.size() ? scan.viewpoint_id(to) : "?");
  };
  if (from >= scan.size() || to >= scan.size() || !scan.adjacent(from, to))
    throw Error(scan.name(), item(), "not neighbours");
  const Eigen::Vector3f t = scan.position_f32(to) - scan.position_f32(from);
  const float xy = std::sqrt(t.x() * t.x() + t.y() * t.y());
  if (xy == 0.0f) throw Error(scan.name(), item(), "no horizontal offset");
  double heading = std::atan2(static_cast<double>(t.x()), static_cast<double>(t.y()));
  if (heading < 0.0) heading += 2.0 * std::numbers::pi;
  const double elevation = std::atan2(static_cast<double>(t.z()), static_cast<double>(xy));
  const int col = static_cast<int>(std::lround(heading / kRadians30) % kHeadingCount);
  int row = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(elevation - (k - 1) * kRadians30) < std::abs(elevation - (row - 1) * kRadians30)) row = k;
  return kHeadingCount * row + col;
}

}  // namespace avln::graph
