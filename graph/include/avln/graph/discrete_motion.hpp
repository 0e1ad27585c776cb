// A rendering-free model of MatterSim's discretized-view mode (640x480, 60 degree VFOV, restricted
// navigation): heading/elevation snapping, the 36-view index, navigable locations with the field-of-
// view test and sort, and makeAction. Reproduces the simulator's float32/double arithmetic.
// Usage: avln::graph::DiscreteMotion sim(scan);
//        auto s = sim.new_episode(scan.index(start), 4.767, 0.0);   // snapped to 270 degrees, view 21
//        auto nav = sim.navigable(s);                                // nav[0] is the current viewpoint
//        s = sim.make_action(s, 1, 0, 0);                             // move to the most central neighbour
// Lifetime: keeps a pointer to the scan, which must outlive it (constructing from a temporary does not
// compile). Stateless between calls (the state is the caller's SimState): its const members may be
// called from any number of threads.
#pragma once

#include <avln/graph/scan.hpp>
#include <numbers>
#include <vector>

namespace avln::graph {

inline constexpr int kHeadingCount = 12;
// 30 degrees, computed as MatterSim does (M_PI * 2.0 / headingCount).
inline constexpr double kHeadingStep = std::numbers::pi * 2.0 / kHeadingCount;
// 30 degrees (MatterSim's elevationIncrement, M_PI / 6.0).
inline constexpr double kElevationStep = std::numbers::pi / 6.0;

// fmod(heading, 2pi), adding 2pi while negative (MatterSim). Throws graph::Error for NaN or infinity.
double normalize_heading(double heading);
// Heading snapped to the 30-degree grid: lround(normalized h / 30deg), 12 becoming 0.
int heading_step(double heading);
// Elevation row: 0 (down, e < -15 deg), 1 (horizon), 2 (up, e > 15 deg). Throws graph::Error for NaN.
int elevation_row(double elevation);
// 12 * row + step.
int view_index(double heading, double elevation);

struct SimState {
  VertexId viewpoint = kNoVertex;
  double heading = 0;    // snapped, in [0, 2pi)
  double elevation = 0;  // snapped: -pi/6, 0 or pi/6
  int view_index = 12;
  int step = 0;  // number of makeAction calls since new_episode (MatterSim's state.step)

  bool operator==(const SimState&) const = default;
};

struct NavigableLocation {
  VertexId viewpoint = kNoVertex;
  double rel_heading = 0;    // (-pi, pi], positive to the right
  double rel_elevation = 0;  // atan2(dz, |dxy|) minus the camera elevation
  double rel_distance = 0;   // metres (float32 length)

  // MatterSim's sort key: sqrt(rel_heading^2 + rel_elevation^2).
  double angular_distance() const;
};

class DiscreteMotion {
 public:
  struct Options {
    int width = 640;
    int height = 480;
    double vfov = std::numbers::pi / 3;  // 60 degrees
    bool restricted_navigation = true;
  };

  explicit DiscreteMotion(const Scan& scan);
  // Throws graph::Error for a non-positive size or a vfov outside (0, pi).
  DiscreteMotion(const Scan& scan, Options options);
  // Would keep a dangling pointer.
  explicit DiscreteMotion(const Scan&& scan) = delete;
  DiscreteMotion(const Scan&& scan, Options options) = delete;

  const Scan& scan() const noexcept { return *scan_; }
  const Options& options() const noexcept { return options_; }

  // Throws graph::Error for an excluded or out-of-range viewpoint. NaN angles are an error too.
  SimState new_episode(VertexId viewpoint, double heading, double elevation) const;
  // The simulator's navigableLocations for this state: entry 0 is the current viewpoint, then the
  // visible neighbours sorted by sqrt(rel_heading^2 + rel_elevation^2). Neighbours with no horizontal
  // offset are never navigable.
  std::vector<NavigableLocation> navigable(const SimState& state) const;
  // First moves to navigable(state)[index] (0 = stay), then applies sign(heading_delta) and
  // sign(elevation_delta) 30-degree turns and snaps. Throws graph::Error for a bad index or NaN delta.
  SimState make_action(const SimState& state, int index, double heading_delta, double elevation_delta) const;

 private:
  void check_state(const SimState& state) const;

  const Scan* scan_;
  Options options_;
  double cos_half_fov_;
};

}  // namespace avln::graph
