// Bindings of graph::DiscreteMotion, and the simulator-shaped state objects (MatterSim's attribute names)
// that python/MatterSim.py returns from getState().
#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/operators.h>
#include <pybind11/stl.h>

#include <avln/graph/discrete_motion.hpp>
#include <numbers>
#include <string>

#include "bindings.hpp"

namespace avln::python {

namespace {

// MatterSim's ViewPoint: a location with its angles relative to the camera. Positions are the
// simulator's float32 values.
struct ViewPoint {
  std::string viewpointId;
  unsigned ix = 0;
  double x = 0, y = 0, z = 0;
  double rel_heading = 0, rel_elevation = 0, rel_distance = 0;
};

// MatterSim's SimState without images: built once per state, so that its lists are not rebuilt on
// every attribute access.
struct State {
  std::string scanId;
  int step = 0;
  py::object location;
  double heading = 0, elevation = 0;
  int viewIndex = 0;
  py::list navigableLocations;
};

ViewPoint view_point(const graph::Scan& scan, const graph::NavigableLocation& loc) {
  const auto& p = scan.position_f32(loc.viewpoint);
  return {scan.viewpoint_id(loc.viewpoint),
          loc.viewpoint,
          p.x(),
          p.y(),
          p.z(),
          loc.rel_heading,
          loc.rel_elevation,
          loc.rel_distance};
}

State mattersim_state(const graph::DiscreteMotion& motion, const graph::SimState& s) {
  const graph::Scan& scan = motion.scan();
  State out;
  out.scanId = scan.name();
  out.step = s.step;
  out.heading = s.heading;
  out.elevation = s.elevation;
  out.viewIndex = s.view_index;
  const auto nav = motion.navigable(s);
  for (const auto& loc : nav) out.navigableLocations.append(py::cast(view_point(scan, loc)));
  out.location = out.navigableLocations[0];  // entry 0: the current viewpoint, zero relative angles
  return out;
}

}  // namespace

void bind_mattersim(py::module_& m) {
  py::class_<graph::SimState>(m, "SimState", "The discrete simulator's state (graph/discrete_motion.hpp).")
      .def_readonly("ix", &graph::SimState::viewpoint)
      .def_readonly("heading", &graph::SimState::heading)
      .def_readonly("elevation", &graph::SimState::elevation)
      .def_readonly("view_index", &graph::SimState::view_index)
      .def_readonly("step", &graph::SimState::step)
      .def(py::self == py::self)
      .def("__repr__", [](const graph::SimState& s) {
        return fmt::format("<avln.SimState ix {} heading {} elevation {} view {} step {}>", s.viewpoint,
                           s.heading, s.elevation, s.view_index, s.step);
      });
  py::class_<graph::NavigableLocation>(m, "NavigableLocation")
      .def_readonly("ix", &graph::NavigableLocation::viewpoint)
      .def_readonly("rel_heading", &graph::NavigableLocation::rel_heading)
      .def_readonly("rel_elevation", &graph::NavigableLocation::rel_elevation)
      .def_readonly("rel_distance", &graph::NavigableLocation::rel_distance);

  py::class_<ViewPoint>(m, "ViewPoint",
                        "MatterSim's ViewPoint (navigableLocations entries and state.location).")
      .def_readonly("viewpointId", &ViewPoint::viewpointId)
      .def_readonly("ix", &ViewPoint::ix)
      .def_readonly("x", &ViewPoint::x)
      .def_readonly("y", &ViewPoint::y)
      .def_readonly("z", &ViewPoint::z)
      .def_property_readonly(
          "point", [](const ViewPoint& v) { return py::make_tuple(v.x, v.y, v.z); },
          "(x, y, z): the first release's name for the position.")
      .def_readonly("rel_heading", &ViewPoint::rel_heading)
      .def_readonly("rel_elevation", &ViewPoint::rel_elevation)
      .def_readonly("rel_distance", &ViewPoint::rel_distance)
      .def("__repr__", [](const ViewPoint& v) {
        return fmt::format("<MatterSim.ViewPoint {} ix {}>", v.viewpointId, v.ix);
      });
  py::class_<State>(m, "SimulatorState", "MatterSim's SimState; rgb and depth are empty (no rendering).")
      .def_readonly("scanId", &State::scanId)
      .def_readonly("step", &State::step)
      .def_readonly("location", &State::location)
      .def_readonly("heading", &State::heading)
      .def_readonly("elevation", &State::elevation)
      .def_readonly("viewIndex", &State::viewIndex)
      .def_readonly("navigableLocations", &State::navigableLocations)
      .def_property_readonly(
          "rgb",
          [](const State&) {
            return py::array_t<std::uint8_t>({0, 0, 3});
          },
          "An empty (0, 0, 3) uint8 array: nothing is rendered.")
      .def_property_readonly(
          "depth",
          [](const State&) {
            return py::array_t<std::uint16_t>({0, 0, 1});
          },
          "An empty (0, 0, 1) uint16 array: nothing is rendered.")
      .def("__repr__", [](const State& s) {
        return fmt::format("<MatterSim.SimState {} {} view {} step {}>", s.scanId,
                           s.location.attr("viewpointId").cast<std::string>(), s.viewIndex, s.step);
      });

  py::class_<graph::DiscreteMotion>(
      m, "DiscreteMotion", "MatterSim's discretized-view motion on one scan (docs/conventions.md 2).")
      .def(py::init([](const graph::Scan& scan, int width, int height, double vfov, bool restricted) {
             graph::DiscreteMotion::Options options;
             options.width = width;
             options.height = height;
             options.vfov = vfov;
             options.restricted_navigation = restricted;
             return graph::DiscreteMotion(scan, options);
           }),
           py::arg("scan"), py::arg("width") = 640, py::arg("height") = 480,
           py::arg("vfov") = std::numbers::pi / 3, py::arg("restricted_navigation") = true,
           py::keep_alive<1, 2>())
      .def_property_readonly("scan", &graph::DiscreteMotion::scan,
                             py::return_value_policy::reference_internal)
      .def(
          "new_episode",
          [](const graph::DiscreteMotion& motion, py::handle viewpoint, double heading, double elevation) {
            return motion.new_episode(vertex_of(motion.scan(), viewpoint), heading, elevation);
          },
          py::arg("viewpoint"), py::arg("heading"), py::arg("elevation"))
      .def("navigable", &graph::DiscreteMotion::navigable, py::arg("state"))
      .def("make_action", &graph::DiscreteMotion::make_action, py::arg("state"), py::arg("index"),
           py::arg("heading"), py::arg("elevation"))
      .def("mattersim_state", &mattersim_state, py::arg("state"),
           "The state as MatterSim's getState() gives it (scanId, location, navigableLocations, ...).");
}

}  // namespace avln::python
